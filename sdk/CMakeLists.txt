# Offline tools. Nothing here links into libroam; libtorch appears only under trainers/.

# What every offline tool's console shares (the progress bar).
add_library(roam_sdk_console STATIC ${CMAKE_CURRENT_SOURCE_DIR}/console/progress.cpp)
target_include_directories(roam_sdk_console PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_options(roam_sdk_console PRIVATE -Wall -Wextra)
file(GLOB seat_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/seats/*.cpp)
if(seat_sources)
  # Procedural seats with exact occupancy, and the NDF occupancy dataset builder.
  add_library(roam_sdk_seats STATIC ${seat_sources})
  target_include_directories(roam_sdk_seats PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(roam_sdk_seats PUBLIC roam_runtime)
  # No fused multiply-adds behind our back: a seed gives the same shapes on every machine.
  target_compile_options(roam_sdk_seats PRIVATE -Wall -Wextra -ffp-contract=off)
endif()

# The motion database builder (docs/motion-database.md): import, retarget, label, augment.
file(GLOB motiondb_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/motiondb/*.cpp)
add_library(roam_sdk_motiondb STATIC ${motiondb_sources})
target_include_directories(roam_sdk_motiondb PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(roam_sdk_motiondb PUBLIC roam_runtime)
target_compile_options(roam_sdk_motiondb PRIVATE -Wall -Wextra)
target_compile_definitions(roam_sdk_motiondb PUBLIC ROAM_MOTIONDB_ANNOTATIONS="${CMAKE_CURRENT_SOURCE_DIR}/motiondb/annotations")

# Characters stepped and measured offline (Goal PE, skating): tools, tests, the evaluator.
file(GLOB animation_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/animation/*.cpp)
add_library(roam_sdk_animation STATIC ${animation_sources})
target_include_directories(roam_sdk_animation PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(roam_sdk_animation PUBLIC roam_runtime)
target_compile_options(roam_sdk_animation PRIVATE -Wall -Wextra)

# The evaluation suite (docs/results.md): penetration of a capsule body, ragdoll stability in
# Bullet (Debian libbullet-dev, found through pkg-config), shape-change measures, curves.
find_package(PkgConfig REQUIRED)
pkg_check_modules(BULLET REQUIRED IMPORTED_TARGET bullet)
file(GLOB eval_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/eval/*.cpp)
add_library(roam_sdk_eval STATIC ${eval_sources})
target_include_directories(roam_sdk_eval PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
find_package(nlohmann_json CONFIG REQUIRED)
target_link_libraries(roam_sdk_eval PUBLIC roam_sdk_seats roam_sdk_animation roam_sdk_console nlohmann_json::nlohmann_json PRIVATE PkgConfig::BULLET)
target_compile_options(roam_sdk_eval PRIVATE -Wall -Wextra)

file(GLOB tool_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/tools/*_main.cpp)
foreach(source IN LISTS tool_sources)
  get_filename_component(name ${source} NAME_WE)
  string(REPLACE "_main" "" name ${name})
  add_executable(roam-${name} ${source})
  target_link_libraries(roam-${name} PRIVATE roam_sdk_seats roam_sdk_motiondb roam_sdk_animation)
  if(name STREQUAL "eval")
    target_link_libraries(roam-${name} PRIVATE roam_sdk_eval)
    target_compile_definitions(roam-${name} PRIVATE ROAM_EVAL_REPORT_SCRIPT="${CMAKE_CURRENT_SOURCE_DIR}/tools/report/eval_report.py")
  endif()
endforeach()

option(ROAM_BUILD_TRAINERS "Build the libtorch trainers (needs Debian libtorch-dev)" ON)
if(ROAM_BUILD_TRAINERS AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/trainers/CMakeLists.txt)
  add_subdirectory(trainers)
endif()
