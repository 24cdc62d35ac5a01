cmake_minimum_required(VERSION 3.25)
project(covey VERSION 0.1.0 LANGUAGES CXX)

# Release by default: the simulators are benchmarked, and Debug is 10x slower.
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(COVEY_WERROR "Treat warnings as errors" OFF)
option(COVEY_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(COVEY_NATIVE "Tune for this machine's CPU (-march=native)" OFF)
option(COVEY_BUILD_TESTS "Build the GoogleTest suite" ON)
option(COVEY_BUILD_BENCH "Build the Google Benchmark programs" ON)
option(COVEY_WITH_TORCH "Build the learning code (needs LibTorch)" ON)

add_compile_options(-Wall -Wextra)
if(COVEY_WERROR)
  add_compile_options(-Werror)
endif()
# Reference-exact simulation: a fused multiply-add rounds once where numpy rounds twice, and
# contact forces amplify that last-bit difference about 1000-fold per step. Never fuse.
add_compile_options(-ffp-contract=off -fno-fast-math)
if(COVEY_NATIVE)
  add_compile_options(-march=native)
endif()
if(COVEY_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(Threads REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(tomlplusplus REQUIRED)
if(COVEY_WITH_TORCH)
  find_package(Torch REQUIRED)
endif()

# The simulation library: core, comm, env, envs. Never links LibTorch, so it builds fast.
file(GLOB_RECURSE COVEY_SIM_SOURCES CONFIGURE_DEPENDS
  ${PROJECT_SOURCE_DIR}/covey/core/*.cpp
  ${PROJECT_SOURCE_DIR}/covey/comm/*.cpp
  ${PROJECT_SOURCE_DIR}/covey/env/*.cpp
  ${PROJECT_SOURCE_DIR}/covey/envs/*.cpp)
add_library(covey_sim STATIC ${COVEY_SIM_SOURCES})
target_include_directories(covey_sim PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(covey_sim PUBLIC nlohmann_json::nlohmann_json Threads::Threads ${CMAKE_DL_LIBS})
# Env families register themselves from static objects that nothing references, which a plain
# static link would drop: every target links the simulation library whole.
set(COVEY_SIM_WHOLE "$<LINK_LIBRARY:WHOLE_ARCHIVE,covey_sim>")

# The learning library: models, algorithms, trainer, evaluation. The only code that includes
# LibTorch; a precompiled header keeps its heavy headers from being parsed once per file, and unity
# batches of 8 files compile LibTorch's inline code once per batch instead of once per file (a
# clean build of covey_sim + covey_learn took 264 CPU-seconds instead of 537). The learning tests
# and the covey program, whose learning commands include LibTorch, are batched the same way.
if(COVEY_WITH_TORCH)
  file(GLOB_RECURSE COVEY_LEARN_SOURCES CONFIGURE_DEPENDS
    ${PROJECT_SOURCE_DIR}/covey/nn/*.cpp
    ${PROJECT_SOURCE_DIR}/covey/algos/*.cpp
    ${PROJECT_SOURCE_DIR}/covey/train/*.cpp
    ${PROJECT_SOURCE_DIR}/covey/eval/*.cpp)
  add_library(covey_learn STATIC ${COVEY_LEARN_SOURCES})
  target_link_libraries(covey_learn PUBLIC ${COVEY_SIM_WHOLE} ${TORCH_LIBRARIES} tomlplusplus::tomlplusplus)
  target_precompile_headers(covey_learn PRIVATE <torch/torch.h>)
  set_target_properties(covey_learn PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 8)
  # LibTorch's headers trip these warnings; they are not ours to fix.
  target_compile_options(covey_learn PUBLIC -Wno-unused-parameter -Wno-maybe-uninitialized)
endif()

file(GLOB_RECURSE COVEY_APP_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/apps/covey/*.cpp)
if(NOT COVEY_WITH_TORCH)
  list(FILTER COVEY_APP_SOURCES EXCLUDE REGEX "apps/covey/learn/")
endif()
add_executable(covey ${COVEY_APP_SOURCES})
target_link_libraries(covey PRIVATE CLI11::CLI11)
target_include_directories(covey PRIVATE ${PROJECT_SOURCE_DIR})
if(COVEY_WITH_TORCH)
  # covey_learn brings the simulation library, whole; naming it again would link it twice.
  target_link_libraries(covey PRIVATE covey_learn)
  target_compile_definitions(covey PRIVATE COVEY_WITH_TORCH=1)
  set_target_properties(covey PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 8)
else()
  target_link_libraries(covey PRIVATE ${COVEY_SIM_WHOLE})
endif()

if(COVEY_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  file(GLOB_RECURSE COVEY_TEST_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/tests/*.cpp)
  # Tests of the learning code are a program of their own, so the simulator tests build and run
  # without LibTorch.
  set(COVEY_LEARN_TEST_SOURCES ${COVEY_TEST_SOURCES})
  list(FILTER COVEY_LEARN_TEST_SOURCES INCLUDE REGEX "tests/(nn|algos|train|eval|learn)/")
  list(FILTER COVEY_TEST_SOURCES EXCLUDE REGEX "tests/(nn|algos|train|eval|learn)/")
  add_executable(covey_tests ${COVEY_TEST_SOURCES})
  target_link_libraries(covey_tests PRIVATE ${COVEY_SIM_WHOLE} GTest::gtest GTest::gtest_main)
  # The CLI tests run the covey program, so it must be built first.
  add_dependencies(covey_tests covey)
  target_compile_definitions(covey_tests PRIVATE
    COVEY_TEST_DATA_DIR="${PROJECT_SOURCE_DIR}/tests/data"
    COVEY_BINARY="$<TARGET_FILE:covey>")
  include(GoogleTest)
  gtest_discover_tests(covey_tests DISCOVERY_TIMEOUT 60)
  if(COVEY_WITH_TORCH AND COVEY_LEARN_TEST_SOURCES)
    add_executable(covey_learn_tests ${COVEY_LEARN_TEST_SOURCES}
      ${PROJECT_SOURCE_DIR}/tests/test_support.cpp)
    target_link_libraries(covey_learn_tests PRIVATE covey_learn GTest::gtest GTest::gtest_main)
    target_precompile_headers(covey_learn_tests PRIVATE <torch/torch.h>)
    set_target_properties(covey_learn_tests PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 8)
    add_dependencies(covey_learn_tests covey)
    target_compile_definitions(covey_learn_tests PRIVATE
      COVEY_TEST_DATA_DIR="${PROJECT_SOURCE_DIR}/tests/data"
      COVEY_BINARY="$<TARGET_FILE:covey>")
    gtest_discover_tests(covey_learn_tests DISCOVERY_TIMEOUT 120)
  endif()
endif()

if(COVEY_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  file(GLOB_RECURSE COVEY_BENCH_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/bench/*.cpp)
  if(COVEY_BENCH_SOURCES)
    add_executable(covey_bench ${COVEY_BENCH_SOURCES})
    target_link_libraries(covey_bench PRIVATE ${COVEY_SIM_WHOLE} benchmark::benchmark)
  endif()
endif()
