# libFuzzer targets for every parser and the ABI's point-cloud entry points (docs/reliability.md
# "Fuzzing"). A standalone project: the main build uses GCC, libFuzzer needs clang, so this is
# configured on its own (tests/fuzz/run_fuzz.sh does it):
#   CC=clang CXX=clang++ cmake -G Ninja -S tests/fuzz -B build-fuzz
# It adds the repository's runtime/ as a subdirectory, so the library code fuzzed is exactly
# the library's, compiled with -fsanitize=fuzzer-no-link,address,undefined; the targets link
# with -fsanitize=fuzzer,address,undefined.
cmake_minimum_required(VERSION 3.25)
project(roam_fuzz LANGUAGES C CXX)

if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "tests/fuzz needs clang (libFuzzer): configure with CC=clang CXX=clang++")
endif()

get_filename_component(ROAM_REPO_DIR "${CMAKE_CURRENT_SOURCE_DIR}/../.." ABSOLUTE)
# runtime/CMakeLists.txt finds plugin_api/ and sdk/schema/ through PROJECT_SOURCE_DIR and names
# the shared library's SOVERSION from PROJECT_VERSION: give it the values the main build has.
set(PROJECT_SOURCE_DIR "${ROAM_REPO_DIR}")
set(PROJECT_VERSION 0.1.0)
set(PROJECT_VERSION_MAJOR 0)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_C_STANDARD 99)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
# -O1 -g with assertions ON (no NDEBUG): an Eigen or library assert that hostile input can
# reach is a bug worth seeing, and -O1 keeps the sanitizer reports readable.
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Fuzz CACHE STRING "" FORCE)
endif()
set(CMAKE_CXX_FLAGS_FUZZ "-O1 -g -fno-omit-frame-pointer")
set(CMAKE_C_FLAGS_FUZZ "-O1 -g -fno-omit-frame-pointer")
# Except Eigen's own index asserts: under libFuzzer's comparison tracing they took ~40% of the
# time of the encoder in fuzz_object_points. AddressSanitizer still sees any access outside an
# allocation or a stack object (what it cannot see: a Vec3 index past 2 inside a larger struct).
add_compile_definitions(EIGEN_NO_DEBUG)

# Undefined behaviour must stop the run (libFuzzer only notices a crash), hence no recovery.
set(ROAM_SANITIZERS "address,undefined" CACHE STRING "Sanitizers besides libFuzzer")
set(roam_sanitize_flags -fsanitize=${ROAM_SANITIZERS} -fno-sanitize-recover=all)
# Everything compiled below (runtime, third-party headers it includes, the targets) is
# instrumented for coverage; only the targets link libFuzzer's main.
add_compile_options(-fsanitize=fuzzer-no-link ${roam_sanitize_flags})
add_link_options(${roam_sanitize_flags})

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(nlohmann_json CONFIG REQUIRED)
# tinygltf: instrumented from its header (tinygltf_instrumented.cpp) under the name the runtime
# links, unless ROAM_FUZZ_SYSTEM_TINYGLTF asks for Debian's uninstrumented shared library.
option(ROAM_FUZZ_SYSTEM_TINYGLTF "Link the system libtinygltf.so instead of compiling it instrumented" OFF)
if(ROAM_FUZZ_SYSTEM_TINYGLTF)
  find_package(TinyGLTF CONFIG REQUIRED)
else()
  find_path(ROAM_TINYGLTF_INCLUDE_DIR tiny_gltf.h REQUIRED)
  add_library(roam_fuzz_tinygltf STATIC tinygltf_instrumented.cpp)
  target_include_directories(roam_fuzz_tinygltf PUBLIC ${ROAM_TINYGLTF_INCLUDE_DIR})
  target_link_libraries(roam_fuzz_tinygltf PUBLIC nlohmann_json::nlohmann_json)
  add_library(TinyGLTF::TinyGLTF ALIAS roam_fuzz_tinygltf)
endif()

# EXCLUDE_FROM_ALL: only what the targets link is built (not libroam.so).
add_subdirectory(${ROAM_REPO_DIR}/runtime ${CMAKE_CURRENT_BINARY_DIR}/runtime EXCLUDE_FROM_ALL)
# The NDF network code is loops over floats: libFuzzer's comparison tracing there gives no
# useful feedback and took ~60% of fuzz_object_points' time. Edge coverage and both
# sanitizers stay on.
file(GLOB roam_ndf_sources ${ROAM_REPO_DIR}/runtime/ndf/*.cpp)
set_source_files_properties(${roam_ndf_sources} DIRECTORY ${ROAM_REPO_DIR}/runtime
                            PROPERTIES COMPILE_OPTIONS "-fno-sanitize-coverage=trace-cmp")

# The ABI functions, linked statically into the ABI targets: the same sources as libroam.so
# (runtime/CMakeLists.txt), without the shared library's version script, so the sanitizer
# runtime and coverage counters need no dynamic-symbol plumbing.
file(GLOB roam_capi_sources CONFIGURE_DEPENDS ${ROAM_REPO_DIR}/runtime/capi/*.cpp)
add_library(roam_capi_fuzz STATIC ${roam_capi_sources})
target_link_libraries(roam_capi_fuzz PUBLIC roam_runtime)
target_include_directories(roam_capi_fuzz PUBLIC ${ROAM_REPO_DIR}/plugin_api)
target_compile_definitions(roam_capi_fuzz PRIVATE ROAM_BUILDING_LIBRARY)

set(roam_fuzz_paths
  ROAM_FUZZ_TEST_DATA_DIR="${ROAM_REPO_DIR}/tests/data"
  ROAM_FUZZ_DEFAULT_BUNDLE="${ROAM_REPO_DIR}/sdk/models/roam_default.roam")

# One executable per target: fuzz_<name>.cpp -> roam_fuzz_<name>.
set(ROAM_FUZZ_TARGETS bvh asf amc obj gltf bundle object_points goal_submit)
foreach(name IN LISTS ROAM_FUZZ_TARGETS)
  add_executable(fuzz_${name} fuzz_${name}.cpp)
  target_compile_options(fuzz_${name} PRIVATE -fsanitize=fuzzer -Wall -Wextra)
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  target_include_directories(fuzz_${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(fuzz_${name} PRIVATE ${roam_fuzz_paths})
  if(name MATCHES "^(object_points|goal_submit)$")
    target_link_libraries(fuzz_${name} PRIVATE roam_capi_fuzz)
  else()
    target_link_libraries(fuzz_${name} PRIVATE roam_runtime)
  endif()
endforeach()
