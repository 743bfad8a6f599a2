find_package(doctest CONFIG REQUIRED)
include(doctest)

# Tests write their files here; it must exist before the first test runs.
file(MAKE_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/output)

# Shared data (../shared/data) is optional: tests that need it skip with a message.
set(ROAM_SHARED_DATA_DIR "${PROJECT_SOURCE_DIR}/../shared/data" CACHE PATH "Optional shared data folder")

# Where tests find data and put output (tests/unit/test_paths.h reads these).
set(roam_test_paths
  ROAM_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data"
  ROAM_SDK_DIR="${PROJECT_SOURCE_DIR}/sdk"
  ROAM_SHARED_DATA_DIR="${ROAM_SHARED_DATA_DIR}"
  ROAM_TEST_OUTPUT_DIR="${CMAKE_CURRENT_BINARY_DIR}/output")

# Unit tests link the internal runtime library directly.
# ROAM_UNIT_TESTS narrows the build to some files while developing (main.cpp always).
set(ROAM_UNIT_TESTS "*" CACHE STRING "Glob of unit test files to build, without .cpp")
file(GLOB unit_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/unit/${ROAM_UNIT_TESTS}.cpp)
list(APPEND unit_sources ${CMAKE_CURRENT_SOURCE_DIR}/unit/main.cpp ${CMAKE_CURRENT_SOURCE_DIR}/unit/allocation_counter.cpp)
list(REMOVE_DUPLICATES unit_sources)
add_executable(roam_tests ${unit_sources})
target_link_libraries(roam_tests PRIVATE roam_runtime doctest::doctest TinyGLTF::TinyGLTF nlohmann_json::nlohmann_json)
target_include_directories(roam_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/unit)
target_compile_definitions(roam_tests PRIVATE ${roam_test_paths})
doctest_discover_tests(roam_tests)

# ABI tests go through the shared library only, like a host; one file is compiled as C99.
file(GLOB abi_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/abi/*.cpp ${CMAKE_CURRENT_SOURCE_DIR}/abi/*.c)
list(APPEND abi_sources ${CMAKE_CURRENT_SOURCE_DIR}/unit/main.cpp ${CMAKE_CURRENT_SOURCE_DIR}/unit/allocation_counter.cpp)
add_executable(roam_abi_tests ${abi_sources})
target_link_libraries(roam_abi_tests PRIVATE roam doctest::doctest)
target_include_directories(roam_abi_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/unit)
target_compile_definitions(roam_abi_tests PRIVATE ${roam_test_paths})
set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/abi/header_c99.c PROPERTIES COMPILE_OPTIONS "-std=c99;-pedantic-errors;-Wall;-Wextra;-Werror")
doctest_discover_tests(roam_abi_tests)

# Tests of the offline tools in sdk/ (they link the sdk libraries, never libtorch).
file(GLOB sdk_test_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/sdk/*.cpp)
if(sdk_test_sources AND TARGET roam_sdk_seats)
  add_executable(roam_sdk_tests ${sdk_test_sources} ${CMAKE_CURRENT_SOURCE_DIR}/unit/main.cpp)
  target_link_libraries(roam_sdk_tests PRIVATE roam_sdk_seats roam_sdk_motiondb roam_sdk_animation roam_sdk_eval doctest::doctest)
  target_include_directories(roam_sdk_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/unit)
  target_compile_definitions(roam_sdk_tests PRIVATE ${roam_test_paths})
  doctest_discover_tests(roam_sdk_tests)
endif()

# The l-NSM trainer: 50 steps of a tiny network on the bundled walk clip (no shared data
# needed) must lower the training loss, and the Eigen runtime must match libtorch.
if(TARGET roam-train-lnsm)
  add_test(NAME trainer.lnsm_smoke
           COMMAND roam-train-lnsm --data ${PROJECT_SOURCE_DIR}/sdk/data/motion --validation-clips none --steps 50 --batch 64
                   --encoder 32 --gating 16 --experts 2 --expert 32 --eval-every 25 --expect-improvement
                   --bundle ${CMAKE_CURRENT_BINARY_DIR}/output/lnsm_smoke.roam)
  set_tests_properties(trainer.lnsm_smoke PROPERTIES
                       PASS_REGULAR_EXPRESSION "training loss \\(dropout off.*Eigen runtime vs libtorch.*wrote .*lnsm_smoke.roam"
                       TIMEOUT 300)
endif()

# The NDF trainer runs end to end on a tiny budget and writes a bundle (libtorch only here).
if(TARGET roam-train-ndf)
  add_test(NAME trainer.ndf_smoke
           COMMAND roam-train-ndf --steps 4 --batch 2 --points 128 --queries 256 --eval-shapes 2 --eval-every 2
                   --checkpoint ${CMAKE_CURRENT_BINARY_DIR}/output/ndf_smoke.pt --out ${CMAKE_CURRENT_BINARY_DIR}/output/ndf_smoke.roam)
  set_tests_properties(trainer.ndf_smoke PROPERTIES PASS_REGULAR_EXPRESSION "validation \\(2 procedural seats\\).*wrote .*ndf_smoke.roam"
                       TIMEOUT 300 FIXTURES_SETUP ndf_checkpoint)
  # Resuming continues from the checkpoint's step rather than starting over.
  add_test(NAME trainer.ndf_resume
           COMMAND roam-train-ndf --steps 6 --batch 2 --points 128 --queries 256 --eval-shapes 2 --eval-every 2
                   --checkpoint ${CMAKE_CURRENT_BINARY_DIR}/output/ndf_smoke.pt --resume)
  set_tests_properties(trainer.ndf_resume PROPERTIES PASS_REGULAR_EXPRESSION "resumed from .*ndf_smoke.pt at step 4.*step 6:"
                       TIMEOUT 300 FIXTURES_REQUIRED ndf_checkpoint)
endif()

if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/bench/CMakeLists.txt)
  add_subdirectory(bench)
endif()

if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/viewer/CMakeLists.txt)
  add_subdirectory(viewer)
endif()

add_test(NAME abi.exports_only_roam_h
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/abi/check_exports.sh $<TARGET_FILE:roam> ${PROJECT_SOURCE_DIR}/plugin_api/roam.h)

# The sample host runs headless as a test.
set(walk_clip ${PROJECT_SOURCE_DIR}/sdk/data/motion/bandai/dataset-1_walk_normal_001.bvh)
add_test(NAME host.info COMMAND roam_host info)
set_tests_properties(host.info PROPERTIES PASS_REGULAR_EXPRESSION "canonical skeleton: 27 joints.*LeftToeEnd")
add_test(NAME host.retarget COMMAND roam_host retarget --input ${walk_clip}
         --out ${CMAKE_CURRENT_BINARY_DIR}/output/host_walk.gltf --bvh ${CMAKE_CURRENT_BINARY_DIR}/output/host_walk.bvh)
set_tests_properties(host.retarget PROPERTIES PASS_REGULAR_EXPRESSION "195 frames at 30 fps.*wrote .*host_walk.bvh"
                     FIXTURES_SETUP host_walk_gltf)
add_test(NAME host.retarget_missing_file COMMAND roam_host retarget --input /no/such.bvh --out ${CMAKE_CURRENT_BINARY_DIR}/output/x.gltf)
set_tests_properties(host.retarget_missing_file PROPERTIES WILL_FAIL TRUE)

# roam_host goal on a test chair placed in the world; pose.json must follow its schema.
set(test_chair ${CMAKE_CURRENT_SOURCE_DIR}/data/seats/chair_910000.obj)
add_test(NAME host.goal COMMAND roam_host goal --object ${test_chair} --yaw 30 --translate 0.5,0.2,-1
         --out ${CMAKE_CURRENT_BINARY_DIR}/output/host_pose.json --gltf ${CMAKE_CURRENT_BINARY_DIR}/output/host_pose.glb)
set_tests_properties(host.goal PROPERTIES PASS_REGULAR_EXPRESSION "wrote .*host_pose.json.*wrote .*host_pose.glb"
                     FIXTURES_SETUP host_pose)
add_test(NAME host.goal_pose_json COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/host/check_pose_json.py
         ${CMAKE_CURRENT_BINARY_DIR}/output/host_pose.json 0.455 0.2)
set_tests_properties(host.goal_pose_json PROPERTIES FIXTURES_REQUIRED host_pose)
# roam_host animate: a character walks up to the test chair and sits; anim.json must follow
# its schema and end on the goal.
add_test(NAME host.animate COMMAND roam_host animate --object ${test_chair} --start 0.8,2.5 --frames 240
         --out ${CMAKE_CURRENT_BINARY_DIR}/output/host_anim.json --gltf ${CMAKE_CURRENT_BINARY_DIR}/output/host_anim.gltf)
set_tests_properties(host.animate PROPERTIES PASS_REGULAR_EXPRESSION "reached_approach.*seated.*wrote .*host_anim.json.*wrote .*host_anim.gltf"
                     FIXTURES_SETUP host_anim)
add_test(NAME host.animate_anim_json COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/host/check_anim_json.py
         ${CMAKE_CURRENT_BINARY_DIR}/output/host_anim.json 240)
set_tests_properties(host.animate_anim_json PROPERTIES FIXTURES_REQUIRED host_anim)
add_test(NAME host.goal_bad_object COMMAND roam_host goal --object ${CMAKE_CURRENT_BINARY_DIR}/output/missing.obj
         --out ${CMAKE_CURRENT_BINARY_DIR}/output/never.json)
set_tests_properties(host.goal_bad_object PROPERTIES WILL_FAIL TRUE)

# The evaluation suite's quick mode (docs/results.md): 3 procedural seats and the bundled
# chair, every ablation, Goal PE, shape change and rotation, then its files are checked.
if(TARGET roam-eval)
  add_test(NAME eval.quick COMMAND roam-eval --bundle ${PROJECT_SOURCE_DIR}/sdk/models/roam_default.roam --quick
           --seats ${PROJECT_SOURCE_DIR}/sdk/data/seats --out ${CMAKE_CURRENT_BINARY_DIR}/output/eval_quick)
  set_tests_properties(eval.quick PROPERTIES PASS_REGULAR_EXPRESSION "full +plausible.*Goal PE blending.*object rotation.*wrote .*results.md"
                       TIMEOUT 600 FIXTURES_SETUP eval_quick)
  add_test(NAME eval.quick_outputs COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/tools/check_eval_outputs.py
           ${CMAKE_CURRENT_BINARY_DIR}/output/eval_quick 4 1)
  set_tests_properties(eval.quick_outputs PROPERTIES FIXTURES_REQUIRED eval_quick)
  # The same seed again, one solver thread instead of two: every row must come out the same.
  add_test(NAME eval.quick_repeat COMMAND roam-eval --bundle ${PROJECT_SOURCE_DIR}/sdk/models/roam_default.roam --quick --no-report
           --threads 1 --seats ${PROJECT_SOURCE_DIR}/sdk/data/seats --out ${CMAKE_CURRENT_BINARY_DIR}/output/eval_quick_repeat)
  set_tests_properties(eval.quick_repeat PROPERTIES TIMEOUT 600 FIXTURES_SETUP eval_quick_repeat)
  add_test(NAME eval.quick_reproducible COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/tools/compare_eval_runs.py
           ${CMAKE_CURRENT_BINARY_DIR}/output/eval_quick ${CMAKE_CURRENT_BINARY_DIR}/output/eval_quick_repeat)
  set_tests_properties(eval.quick_reproducible PROPERTIES FIXTURES_REQUIRED "eval_quick;eval_quick_repeat")
endif()
if(TARGET roam-eval)
  add_test(NAME eval.bad_bundle COMMAND roam-eval --bundle ${CMAKE_CURRENT_BINARY_DIR}/output/missing.roam --quick
           --out ${CMAKE_CURRENT_BINARY_DIR}/output/eval_never)
  set_tests_properties(eval.bad_bundle PROPERTIES WILL_FAIL TRUE)
endif()
if(TARGET roam-eval)
  add_test(NAME eval.bad_count COMMAND roam-eval --bundle ${PROJECT_SOURCE_DIR}/sdk/models/roam_default.roam --starts x
           --out ${CMAKE_CURRENT_BINARY_DIR}/output/eval_never)
  set_tests_properties(eval.bad_count PROPERTIES WILL_FAIL TRUE)
endif()
