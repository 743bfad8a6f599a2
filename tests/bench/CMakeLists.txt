# Benchmarks (Google Benchmark, Debian libbenchmark-dev). Not ctest tests, except one tiny
# smoke run so the binary is known to start; run roam_bench by hand for figures
# (docs/performance.md says how they were taken).
find_package(benchmark CONFIG REQUIRED)
find_package(Threads REQUIRED)

add_executable(roam_bench bench_ndf.cpp bench_goal.cpp bench_lnsm.cpp bench_character.cpp)
target_link_libraries(roam_bench PRIVATE roam_runtime roam benchmark::benchmark Threads::Threads)
target_compile_definitions(roam_bench PRIVATE ROAM_SDK_DIR="${PROJECT_SOURCE_DIR}/sdk" ROAM_TEST_DATA_DIR="${PROJECT_SOURCE_DIR}/tests/data")
target_compile_options(roam_bench PRIVATE -Wall -Wextra)

# With libtorch present, the same binary also times the libtorch-autograd goal-pose energy.
if(TARGET roam_torch_gps)
  find_package(Torch CONFIG REQUIRED)  # its imported targets are per directory
  target_sources(roam_bench PRIVATE bench_goal_torch.cpp)
  target_link_libraries(roam_bench PRIVATE roam_torch_gps)
endif()

add_test(NAME bench.ndf_smoke COMMAND roam_bench --benchmark_filter=BM_NdfDescriptorGradient/1/ --benchmark_min_time=0.001)
add_test(NAME bench.lnsm_smoke COMMAND roam_bench --benchmark_filter=BM_LnsmStep/1$ --benchmark_min_time=0.001)
add_test(NAME bench.roam_step_smoke COMMAND roam_bench --benchmark_filter=BM_RoamStep/1$ --benchmark_min_time=0.001)
add_test(NAME bench.memory_smoke COMMAND roam_bench --benchmark_filter=BM_CharacterMemory)
set_tests_properties(bench.memory_smoke PROPERTIES PASS_REGULAR_EXPRESSION "per_character_KB=")
