# The C# binding (bindings/csharp/README.md). The build has three parts:
#  - Roam.dll, from Roam.cs alone. This proves the binding compiles without the test.
#  - RoamTest.exe, from tests/RoamTest.cs against Roam.dll.
#  - roam_csharp_struct_sizes, a C program that gen_struct_sizes.py generates from
#    plugin_api/roam.h. It prints each struct's sizeof and field offsets, each constant and each
#    function. The C# test compares them with its declarations, so a field added to the header
#    fails csharp.console until Roam.cs has it.
# Needs Mono's mcs and mono (Debian mono-mcs and mono-runtime, installed by sdk/setup.sh) and python3.
find_program(ROAM_MCS mcs)
find_program(ROAM_MONO mono)
find_package(Python3 COMPONENTS Interpreter QUIET)
if(NOT ROAM_MCS OR NOT ROAM_MONO OR NOT Python3_Interpreter_FOUND)
  message(STATUS "C# binding: mcs, mono or python3 not found; csharp.console is not built "
                 "(sdk/setup.sh installs mono-mcs mono-runtime)")
  return()
endif()

set(header ${PROJECT_SOURCE_DIR}/plugin_api/roam.h)
set(struct_sizes_c ${CMAKE_CURRENT_BINARY_DIR}/struct_sizes.c)
add_custom_command(
  OUTPUT ${struct_sizes_c}
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/gen_struct_sizes.py ${header} ${struct_sizes_c}
  DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/gen_struct_sizes.py ${header}
  COMMENT "Generating struct_sizes.c from roam.h"
  VERBATIM)
add_executable(roam_csharp_struct_sizes ${struct_sizes_c})
target_include_directories(roam_csharp_struct_sizes PRIVATE ${PROJECT_SOURCE_DIR}/plugin_api)
set_target_properties(roam_csharp_struct_sizes PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)

set(roam_dll ${CMAKE_CURRENT_BINARY_DIR}/Roam.dll)
set(test_exe ${CMAKE_CURRENT_BINARY_DIR}/RoamTest.exe)
set(mcs_flags -nologo -unsafe -debug -warn:4 -optimize+)
add_custom_command(
  OUTPUT ${roam_dll}
  COMMAND ${ROAM_MCS} ${mcs_flags} -target:library -out:${roam_dll} ${CMAKE_CURRENT_SOURCE_DIR}/Roam.cs
  DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/Roam.cs
  COMMENT "Compiling Roam.dll with mcs"
  VERBATIM)
add_custom_command(
  OUTPUT ${test_exe}
  COMMAND ${ROAM_MCS} ${mcs_flags} -target:exe -r:${roam_dll} -out:${test_exe} ${CMAKE_CURRENT_SOURCE_DIR}/tests/RoamTest.cs
  DEPENDS ${roam_dll} ${CMAKE_CURRENT_SOURCE_DIR}/tests/RoamTest.cs
  COMMENT "Compiling RoamTest.exe with mcs"
  VERBATIM)
add_custom_target(roam_csharp ALL DEPENDS ${roam_dll} ${test_exe})
add_dependencies(roam_csharp roam roam_csharp_struct_sizes)

# Finding libroam: DllImport("roam") makes Mono dlopen "libroam.so" (it adds the lib prefix and
# .so suffix itself). It searches the assembly's directory and then the loader path, so the test
# prepends the library's build directory to LD_LIBRARY_PATH. The other choice is a <dllmap>
# in RoamTest.exe.config. That is Mono-only (.NET ignores it), and it would pin an absolute
# path. A Unity player resolves the same name from its Plugins folder.
add_test(NAME csharp.console
         COMMAND ${ROAM_MONO} --debug ${test_exe} $<TARGET_FILE:roam_csharp_struct_sizes>
                 ${PROJECT_SOURCE_DIR}/sdk/models/roam_default.roam
                 ${PROJECT_SOURCE_DIR}/sdk/data/seats/blendswap-cc-0-antiquechair.obj ${CMAKE_CURRENT_BINARY_DIR})
# PASS_REGULAR_EXPRESSION makes ctest ignore the exit code. The pass line is printed only when
# every check passed, and the fail expression catches a crash after it.
set_tests_properties(csharp.console PROPERTIES
  ENVIRONMENT_MODIFICATION "LD_LIBRARY_PATH=path_list_prepend:$<TARGET_FILE_DIR:roam>"
  PASS_REGULAR_EXPRESSION "RoamTest: all [0-9]+ checks passed"
  FAIL_REGULAR_EXPRESSION "FAIL:|RoamTest: FAILED|Unhandled Exception|SIGSEGV|SIGABRT|Native Crash"
  TIMEOUT 600
  LABELS csharp)
