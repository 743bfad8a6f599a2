# The Python binding (bindings/python/README.md): build_roam_cffi.py derives a cffi cdef from
# plugin_api/roam.h and compiles the extension module _roam_cffi against libroam into this
# build directory; the package itself (bindings/python/roam) is used from the source tree.
# Always Debian's interpreter: the python3 first on PATH may lack python3-cffi.
set(ROAM_PYTHON /usr/bin/python3 CACHE FILEPATH "Python interpreter for the binding (needs cffi, numpy, pytest)")

execute_process(
  COMMAND ${ROAM_PYTHON} -c "import cffi, numpy, sysconfig; print(sysconfig.get_config_var('EXT_SUFFIX'))"
  RESULT_VARIABLE roam_python_rc OUTPUT_VARIABLE roam_python_ext_suffix ERROR_QUIET OUTPUT_STRIP_TRAILING_WHITESPACE)
if(NOT roam_python_rc EQUAL 0 OR NOT roam_python_ext_suffix)
  message(STATUS "Python binding skipped: ${ROAM_PYTHON} lacks cffi or numpy (sdk/setup.sh installs python3-cffi python3-numpy python3-dev python3-pytest)")
  return()
endif()

set(roam_cffi_module ${CMAKE_CURRENT_BINARY_DIR}/_roam_cffi${roam_python_ext_suffix})
add_custom_command(
  OUTPUT ${roam_cffi_module}
  COMMAND ${ROAM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/build_roam_cffi.py --quiet
          --header ${PROJECT_SOURCE_DIR}/plugin_api/roam.h
          --lib-dir $<TARGET_FILE_DIR:roam>
          --out-dir ${CMAKE_CURRENT_BINARY_DIR}
  DEPENDS roam ${CMAKE_CURRENT_SOURCE_DIR}/build_roam_cffi.py ${PROJECT_SOURCE_DIR}/plugin_api/roam.h
  WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}
  COMMENT "cffi: building the Python extension _roam_cffi from roam.h"
  VERBATIM)
add_custom_target(roam_python ALL DEPENDS ${roam_cffi_module})

execute_process(COMMAND ${ROAM_PYTHON} -c "import pytest" RESULT_VARIABLE roam_pytest_rc OUTPUT_QUIET ERROR_QUIET)
set(roam_python_env
  "ROAM_PYTHON_BUILD=${CMAKE_CURRENT_BINARY_DIR}"
  "ROAM_BUNDLE=${PROJECT_SOURCE_DIR}/sdk/models/roam_default.roam"
  "ROAM_SDK_DIR=${PROJECT_SOURCE_DIR}/sdk"
  "ROAM_HEADER=${PROJECT_SOURCE_DIR}/plugin_api/roam.h"
  "ROAM_LIBRARY=$<TARGET_FILE:roam>"
  "PYTHONDONTWRITEBYTECODE=1")
if(roam_pytest_rc EQUAL 0)
  add_test(NAME python.pytest
           COMMAND ${ROAM_PYTHON} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/tests
           WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  set_tests_properties(python.pytest PROPERTIES ENVIRONMENT "${roam_python_env}" TIMEOUT 300 LABELS python)
else()
  message(STATUS "Python binding: ${ROAM_PYTHON} lacks pytest, so the test python.pytest is not added")
endif()
add_test(NAME python.example
         COMMAND ${ROAM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/examples/sit_on_seat.py
         WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
set_tests_properties(python.example PROPERTIES ENVIRONMENT "${roam_python_env}" TIMEOUT 300 LABELS python
                     PASS_REGULAR_EXPRESSION "seated at frame [0-9]+")
