cmake_minimum_required(VERSION 3.25)
project(roam VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_C_STANDARD 99)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "" FORCE)
endif()

# Native code is faster (AVX-512 here) but changes ABI and portability; the shipped
# library is built portable, benchmarks may turn this on for the whole build.
option(ROAM_NATIVE "Compile everything with -march=native" OFF)
option(ROAM_BUILD_TESTS "Build the doctest suite" ON)
if(ROAM_NATIVE)
  add_compile_options(-march=native)
endif()

# Sanitizer builds of everything (sdk/roam test --sanitize address|thread, docs/reliability.md):
# "address" = AddressSanitizer + LeakSanitizer + UndefinedBehaviorSanitizer, any finding fatal;
# "thread" = ThreadSanitizer. The libtorch trainers are left out (Debian's libtorch is not
# instrumented), and so are the bindings' tests (their interpreters would need the runtime preloaded).
set(ROAM_SANITIZE "" CACHE STRING "Sanitizers for the whole build: address or thread (empty: none)")
if(ROAM_SANITIZE STREQUAL "address")
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
elseif(ROAM_SANITIZE STREQUAL "thread")
  add_compile_options(-fsanitize=thread -fno-omit-frame-pointer)
  add_link_options(-fsanitize=thread)
elseif(NOT ROAM_SANITIZE STREQUAL "")
  message(FATAL_ERROR "ROAM_SANITIZE must be address, thread or empty, not '${ROAM_SANITIZE}'")
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(TinyGLTF CONFIG REQUIRED)
find_package(nlohmann_json CONFIG REQUIRED)

add_subdirectory(runtime)
add_subdirectory(sdk)
add_subdirectory(samples)
if(ROAM_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
  if(ROAM_SANITIZE STREQUAL "")
    add_subdirectory(bindings)
  endif()
endif()
