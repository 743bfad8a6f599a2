# The sample host uses only the public C ABI, as an engine would.
file(GLOB host_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(roam_host ${host_sources})
target_link_libraries(roam_host PRIVATE roam)
# The shipped bundle in the source tree; `--bundle FILE` overrides it.
target_compile_definitions(roam_host PRIVATE ROAM_DEFAULT_BUNDLE="${PROJECT_SOURCE_DIR}/sdk/models/roam_default.roam")
