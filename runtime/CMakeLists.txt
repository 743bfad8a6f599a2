# roam_runtime: the internal static library (everything but the C ABI glue).
# roam: the shared library hosts link; it exports only the functions of plugin_api/roam.h.
set(ROAM_RUNTIME_DIRS common math skeleton motion io geometry retarget ik ndf gps lnsm control bundle)
set(runtime_sources)
foreach(dir IN LISTS ROAM_RUNTIME_DIRS)
  file(GLOB dir_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/*.cpp)
  list(APPEND runtime_sources ${dir_sources})
endforeach()

add_library(roam_runtime STATIC ${runtime_sources})
target_include_directories(roam_runtime PUBLIC ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/plugin_api)
target_link_libraries(roam_runtime PUBLIC Eigen3::Eigen PRIVATE TinyGLTF::TinyGLTF nlohmann_json::nlohmann_json)
target_compile_options(roam_runtime PRIVATE -Wall -Wextra)

# The model bundle schema (docs/bundle.md): flatc generates its header into the build tree,
# never committed. The include dir is public so tests can build malformed bundles directly;
# only runtime/bundle/bundle_io.cpp includes it in the library.
find_package(FlatBuffers CONFIG REQUIRED)
set(roam_bundle_schema ${PROJECT_SOURCE_DIR}/sdk/schema/roam_bundle.fbs)
set(roam_generated_dir ${CMAKE_CURRENT_BINARY_DIR}/generated)
add_custom_command(
  OUTPUT ${roam_generated_dir}/roam_bundle_generated.h
  COMMAND flatbuffers::flatc --cpp -o ${roam_generated_dir} ${roam_bundle_schema}
  DEPENDS ${roam_bundle_schema} flatbuffers::flatc
  COMMENT "flatc: generating roam_bundle_generated.h"
  VERBATIM)
add_custom_target(roam_bundle_schema DEPENDS ${roam_generated_dir}/roam_bundle_generated.h)
add_dependencies(roam_runtime roam_bundle_schema)
target_include_directories(roam_runtime PUBLIC ${roam_generated_dir})
target_link_libraries(roam_runtime PUBLIC flatbuffers::flatbuffers)

set_target_properties(roam_runtime PROPERTIES CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)

file(GLOB capi_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/capi/*.cpp)
add_library(roam SHARED ${capi_sources})
target_link_libraries(roam PRIVATE roam_runtime)
target_include_directories(roam PUBLIC ${PROJECT_SOURCE_DIR}/plugin_api)
target_compile_definitions(roam PRIVATE ROAM_BUILDING_LIBRARY)
target_compile_options(roam PRIVATE -Wall -Wextra)
set_target_properties(roam PROPERTIES
  CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON
  VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR})
# Keep static-library symbols (Eigen, tinygltf glue, our C++) out of the dynamic table.
target_link_options(roam PRIVATE -Wl,--exclude-libs,ALL -Wl,--version-script=${CMAKE_CURRENT_SOURCE_DIR}/capi/exports.map)
set_target_properties(roam PROPERTIES LINK_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/capi/exports.map)
