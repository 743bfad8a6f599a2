# Language bindings over the C ABI (bindings/README.md); each folder brings its own tests.
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/python/CMakeLists.txt)
  add_subdirectory(python)
endif()
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/csharp/CMakeLists.txt)
  add_subdirectory(csharp)
endif()
