# libtorch trainers. Only here: the runtime library never links libtorch.
find_package(Torch CONFIG QUIET)
if(NOT Torch_FOUND)
  message(STATUS "libtorch not found (Debian libtorch-dev): trainers are not built")
  return()
endif()

# Everything a trainer shares: checkpoints, torch <-> bundle tensors (and the sdk's progress bar).
add_library(roam_trainer_common INTERFACE)  # headers only
target_include_directories(roam_trainer_common INTERFACE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(roam_trainer_common INTERFACE roam_runtime roam_sdk_console ${TORCH_LIBRARIES})

# The NDF network in libtorch and its bundle loader: used by the trainer and by the libtorch
# goal-pose reference below.
add_library(roam_torch_ndf STATIC ${CMAKE_CURRENT_SOURCE_DIR}/ndf/ndf_net.cpp ${CMAKE_CURRENT_SOURCE_DIR}/ndf/ndf_load.cpp)
target_link_libraries(roam_torch_ndf PUBLIC roam_trainer_common)

file(GLOB ndf_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/ndf/*.cpp)
list(REMOVE_ITEM ndf_sources ${CMAKE_CURRENT_SOURCE_DIR}/ndf/ndf_net.cpp ${CMAKE_CURRENT_SOURCE_DIR}/ndf/ndf_load.cpp)
add_executable(roam-train-ndf ${ndf_sources})
target_link_libraries(roam-train-ndf PRIVATE roam_torch_ndf roam_sdk_seats)

# The goal-pose energy with libtorch autograd: the reference of tests/bench/bench_goal_torch.cpp.
add_library(roam_torch_gps STATIC ${CMAKE_CURRENT_SOURCE_DIR}/gps/spd_torch.cpp)
target_link_libraries(roam_torch_gps PUBLIC roam_torch_ndf)

# The l-NSM motion network trainer over the motion database (sdk/motiondb).
file(GLOB lnsm_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/lnsm/*.cpp)
add_executable(roam-train-lnsm ${lnsm_sources})
target_link_libraries(roam-train-lnsm PRIVATE roam_trainer_common roam_sdk_motiondb)
