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
# Every target compiles as position-independent code: the layers are shared libraries, and one
# precompiled LibTorch header then serves every learning target.
set(CMAKE_POSITION_INDEPENDENT_CODE ON)

option(COVEY_WERROR "Treat warnings as errors" OFF)
option(COVEY_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(COVEY_NATIVE "Tune for this machine's CPU (-march=native)" OFF)
option(COVEY_BUILD_TESTS "Build the GoogleTest suite" ON)
option(COVEY_BUILD_BENCH "Build the Google Benchmark programs" ON)
option(COVEY_WITH_TORCH "Build the learning code (needs LibTorch)" ON)
option(COVEY_BUILD_PYTHON "Build the Python package (needs pybind11 and Debian's python3)" ON)
option(COVEY_BUILD_FUZZ "Build the libFuzzer harnesses of fuzz/ (needs clang; make fuzz)" OFF)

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
if(COVEY_BUILD_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "COVEY_BUILD_FUZZ needs clang (libFuzzer): -DCMAKE_CXX_COMPILER=clang++ (make fuzz does this)")
  endif()
  # Every library with coverage for libFuzzer's guidance and both sanitizers: a harness fails on a
  # crash, a sanitizer report, a hang or an allocation past its limit (scripts/fuzz.sh).
  add_compile_options(-fsanitize=address,undefined,fuzzer-no-link -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

include(GNUInstallDirs)
find_package(Threads REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(tomlplusplus REQUIRED)
if(COVEY_WITH_TORCH)
  find_package(Torch REQUIRED)
endif()

# One shared library per layer, each linked with --no-undefined to exactly the layers it uses, so a
# new dependency edge fails the build (docs/architecture.md draws the graph; a test checks the
# include directions). Read "uses":
#   core ← env ← comm ← envs/<family>            (never LibTorch: the simulators build fast)
#   core, comm ← nn ← policy (+ env) ← rl ← algos, eval ← train ← apps/covey
# -fno-semantic-interposition keeps calls inside a library direct, as in a static build.
add_compile_options(-fno-semantic-interposition)
# Env families and env wrappers (comm's observation sharing) register themselves from static
# initialisers, so nothing references them by name; Debian's GCC passes --as-needed, which would
# drop such a library from a program. Every link therefore keeps every library it names.
add_link_options(LINKER:--no-as-needed)
function(covey_layer name)
  cmake_parse_arguments(L "RECURSE" "" "DIRS;USES" ${ARGN})
  set(sources "")
  foreach(dir ${L_DIRS})
    if(L_RECURSE)
      file(GLOB_RECURSE found CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/${dir}/*.cpp)
    else()
      file(GLOB found CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/${dir}/*.cpp)
    endif()
    list(APPEND sources ${found})
  endforeach()
  add_library(${name} SHARED ${sources})
  target_include_directories(${name} PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
                                            $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  set_property(GLOBAL APPEND PROPERTY COVEY_LAYERS ${name})
  # covey::<layer>, the name an installed package gives it too (cmake/CoveyInstall.cmake). The
  # layers find each other beside themselves, in the build tree as where they are installed.
  string(REGEX REPLACE "^covey_" "" short ${name})
  add_library(covey::${short} ALIAS ${name})
  set_target_properties(${name} PROPERTIES EXPORT_NAME ${short} INSTALL_RPATH "$ORIGIN" BUILD_WITH_INSTALL_RPATH ON)
  target_link_libraries(${name} PUBLIC ${L_USES})
  # (Not in the fuzz build: clang links the sanitizer and coverage runtimes into the harness
  # programs, which then resolve the libraries' references to them.)
  if(NOT COVEY_BUILD_FUZZ)
    target_link_options(${name} PRIVATE LINKER:--no-undefined)
  endif()
  # No <name>_EXPORTS macro (covey exports everything): the learning layers' compile lines are then
  # identical, so they share one precompiled LibTorch header.
  set_target_properties(${name} PROPERTIES DEFINE_SYMBOL "")
  # Unity batches of 8 files: the heavy headers (LibTorch's, nlohmann-json's, toml++'s) are parsed
  # once per batch instead of once per file (below: what that saved on the learning layers).
  set_target_properties(${name} PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 8)
endfunction()

covey_layer(covey_core DIRS covey/core USES nlohmann_json::nlohmann_json Threads::Threads ${CMAKE_DL_LIBS})
# OpenSSL's libcrypto for the SHA-256 of a checkpoint's files (covey/core/sha256.h); private, so
# that nothing built against covey needs its headers.
find_package(OpenSSL REQUIRED COMPONENTS Crypto)
target_link_libraries(covey_core PRIVATE OpenSSL::Crypto)
covey_layer(covey_env DIRS covey/env USES covey_core)
covey_layer(covey_comm DIRS covey/comm USES covey_env)
# Run configs: TOML parsing and validation, without LibTorch (algorithms register their schemas).
covey_layer(covey_config DIRS covey/config USES covey_env tomlplusplus::tomlplusplus)
set(COVEY_ENV_FAMILIES "")
file(GLOB COVEY_FAMILY_DIRS LIST_DIRECTORIES true ${PROJECT_SOURCE_DIR}/covey/envs/*)
foreach(dir ${COVEY_FAMILY_DIRS})
  if(IS_DIRECTORY ${dir})
    get_filename_component(family ${dir} NAME)
    covey_layer(covey_envs_${family} DIRS covey/envs/${family} USES covey_env covey_comm)
    list(APPEND COVEY_ENV_FAMILIES covey::envs_${family})  # the alias: the installed package's name too
  endif()
endforeach()
# Every env family and the comm wrappers: what apps and tests link to have every env. LibTorch's
# link flags switch --as-needed back on after its own libraries, so the families are also wrapped
# in a --no-as-needed group of their own, wherever they land on the link line.
set(CMAKE_LINK_LIBRARY_USING_covey_registering "LINKER:--push-state,--no-as-needed" "<LINK_ITEM>" "LINKER:--pop-state")
set(CMAKE_LINK_LIBRARY_USING_covey_registering_SUPPORTED TRUE)
add_library(covey_envs INTERFACE)
target_link_libraries(covey_envs INTERFACE covey_comm "$<LINK_LIBRARY:covey_registering,${COVEY_ENV_FAMILIES}>")

# The learning layers: the only code that includes LibTorch. A precompiled header keeps its heavy
# headers from being parsed once per file, and unity batches of 8 files compile LibTorch's inline
# code once per batch instead of once per file (a clean build of the learning code took 264
# CPU-seconds instead of 537). The learning tests and the covey program, whose learning commands
# include LibTorch, are batched the same way.
# Under the sanitizers the learning code and the tests' own code compile at -O1: the sanitizer
# build is CI's largest step, and they are most of it (one unity batch of covey_algos: 93
# CPU-seconds at -O2, 60 at -O1; of covey_tests: 89 and 42), while the sanitized training runs
# spend their time in LibTorch's own kernels. The simulation code keeps -O2: its sanitized tests
# run for minutes. The targets that share the precompiled header all take the same level, so that
# each compiles as the header was made.
set(COVEY_SANITIZE_LIGHT_OPT "")
if(COVEY_SANITIZE)
  set(COVEY_SANITIZE_LIGHT_OPT -O1)
endif()
if(COVEY_WITH_TORCH)
  # The BLAS LibTorch itself calls (libblas.so.3, OpenBLAS's by the Makefile's packages), for the
  # hand-written small-MLP kernels' sgemm (covey/rl/mlp_kernel.h).
  find_library(COVEY_BLAS NAMES blas REQUIRED)
  covey_layer(covey_nn DIRS covey/nn USES covey_core covey_comm ${TORCH_LIBRARIES})
  # The deployment layer: loading a trained team and acting (no optimiser, trainer or algorithm).
  # zlib for the policy file's CRC-32 (covey/policy/policy_file.h).
  find_package(ZLIB REQUIRED)
  covey_layer(covey_policy DIRS covey/policy USES covey_env covey_comm covey_nn ZLIB::ZLIB)
  target_compile_definitions(covey_policy PRIVATE COVEY_VERSION="${PROJECT_VERSION}")
  covey_layer(covey_rl DIRS covey/rl USES covey_env covey_nn covey_policy ${COVEY_BLAS})
  covey_layer(covey_algos RECURSE DIRS covey/algos USES covey_rl covey_config)
  covey_layer(covey_eval DIRS covey/eval USES covey_rl)
  covey_layer(covey_train DIRS covey/train USES covey_algos covey_eval covey_config)
  target_precompile_headers(covey_nn PRIVATE <torch/torch.h>)
  foreach(layer covey_nn covey_policy covey_rl covey_algos covey_eval covey_train)
    if(NOT layer STREQUAL covey_nn)
      target_precompile_headers(${layer} REUSE_FROM covey_nn)
    endif()
    # LibTorch's headers trip these warnings; they are not ours to fix (clang has no
    # maybe-uninitialized: the sanitizer build is clang's).
    target_compile_options(${layer} PUBLIC -Wno-unused-parameter $<$<CXX_COMPILER_ID:GNU>:-Wno-maybe-uninitialized>)
    target_compile_options(${layer} PRIVATE ${COVEY_SANITIZE_LIGHT_OPT})
  endforeach()
endif()
# A program that includes LibTorch takes the layers' precompiled header too. GCC uses a header
# only under the options it was made with, and it compiles a program as -fPIE, the libraries as
# -fPIC; -fPIC code links into a program as well, so the program compiles as the libraries do.
# (Its own header cost 34 CPU-seconds per program; covey's two batches without one, 30 more.)
function(covey_use_torch_pch target)
  set_target_properties(${target} PROPERTIES POSITION_INDEPENDENT_CODE OFF)
  target_compile_options(${target} PRIVATE -fPIC ${COVEY_SANITIZE_LIGHT_OPT})
  target_precompile_headers(${target} REUSE_FROM covey_nn)
endfunction()

file(GLOB_RECURSE COVEY_APP_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/apps/covey/*.cpp)
if(NOT COVEY_WITH_TORCH)
  list(FILTER COVEY_APP_SOURCES EXCLUDE REGEX "apps/covey/learn/")
endif()
if(COVEY_WITH_TORCH)
  # covey render's JavaScript, compiled into the program as strings (apps/covey/learn/embedded_scripts.h):
  # the generic drawing, every env family's covey/envs/<family>/draw.js and the player. Editing
  # one re-runs this configure step; the generated file changes only when a script does.
  file(GLOB COVEY_DRAWINGS CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/covey/envs/*/draw.js)
  set(embedded "// Generated by CMakeLists.txt from the scripts it names; do not edit.\n")
  string(APPEND embedded "#include \"apps/covey/learn/embedded_scripts.h\"\n\nnamespace covey::cli {\n\n")
  string(APPEND embedded "const std::vector<EmbeddedScript>& embedded_scripts() {\n")
  string(APPEND embedded "  static const std::vector<EmbeddedScript> scripts = {\n")
  foreach(js ${PROJECT_SOURCE_DIR}/covey/env/draw.js ${COVEY_DRAWINGS} ${PROJECT_SOURCE_DIR}/apps/covey/learn/replay_page.js)
    set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${js})
    file(READ ${js} text)
    if(text MATCHES "\\)covey_js\"")
      message(FATAL_ERROR "${js} contains the raw-string delimiter )covey_js\"")
    endif()
    file(RELATIVE_PATH relative ${PROJECT_SOURCE_DIR} ${js})
    string(APPEND embedded "      {\"${relative}\", R\"covey_js(${text})covey_js\"},\n")
  endforeach()
  string(APPEND embedded "  };\n  return scripts;\n}\n\n}  // namespace covey::cli\n")
  file(WRITE ${CMAKE_BINARY_DIR}/generated/embedded_scripts.cpp.new "${embedded}")
  configure_file(${CMAKE_BINARY_DIR}/generated/embedded_scripts.cpp.new
                 ${CMAKE_BINARY_DIR}/generated/embedded_scripts.cpp COPYONLY)
  list(APPEND COVEY_APP_SOURCES ${CMAKE_BINARY_DIR}/generated/embedded_scripts.cpp)
endif()
add_executable(covey ${COVEY_APP_SOURCES})
target_link_libraries(covey PRIVATE covey_env covey_comm covey_envs CLI11::CLI11)
target_include_directories(covey PRIVATE ${PROJECT_SOURCE_DIR})
if(COVEY_WITH_TORCH)
  target_link_libraries(covey PRIVATE covey_train)
  target_compile_definitions(covey PRIVATE COVEY_WITH_TORCH=1)
  set_target_properties(covey PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 8)
  covey_use_torch_pch(covey)
endif()

# The Python package (docs/python.md): python/covey/*.py and the native module _envs, assembled in
# build/python/covey so that PYTHONPATH=build/python imports it. Built against Debian's own
# interpreter, whose python3-dev, python3-numpy and pybind11-dev serve it: another python3 earlier
# on PATH (a pyenv, a venv) must not be picked up, so the interpreter is named, not searched for.
if(COVEY_BUILD_PYTHON)
  set(Python_EXECUTABLE /usr/bin/python3)
  find_package(Python 3.9 REQUIRED COMPONENTS Interpreter Development.Module)
  set(PYBIND11_FINDPYTHON ON)
  find_package(pybind11 2.6 CONFIG REQUIRED)
  pybind11_add_module(covey_python_envs MODULE NO_EXTRAS ${PROJECT_SOURCE_DIR}/python/src/envs_module.cpp)
  target_link_libraries(covey_python_envs PRIVATE covey_env covey_envs)
  target_include_directories(covey_python_envs PRIVATE ${PROJECT_SOURCE_DIR})
  # $ORIGIN first: an installed package (setup.py) carries covey's libraries beside its modules.
  set_target_properties(covey_python_envs PROPERTIES OUTPUT_NAME _envs BUILD_RPATH "\$ORIGIN"
                        LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/python/covey)
  file(GLOB COVEY_PYTHON_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/python/covey/*.py)
  foreach(py ${COVEY_PYTHON_SOURCES})
    get_filename_component(file ${py} NAME)
    add_custom_command(OUTPUT ${CMAKE_BINARY_DIR}/python/covey/${file}
                       COMMAND ${CMAKE_COMMAND} -E copy ${py} ${CMAKE_BINARY_DIR}/python/covey/${file}
                       DEPENDS ${py})
    list(APPEND COVEY_PYTHON_COPIES ${CMAKE_BINARY_DIR}/python/covey/${file})
  endforeach()
  set(COVEY_PYTHON_MODULES covey_python_envs)
  if(COVEY_WITH_TORCH)
    # Trained policies (covey.load_policy): the one module that links LibTorch, imported on first use.
    pybind11_add_module(covey_python_policy MODULE NO_EXTRAS ${PROJECT_SOURCE_DIR}/python/src/policy_module.cpp)
    target_link_libraries(covey_python_policy PRIVATE covey_policy covey_envs)
    target_precompile_headers(covey_python_policy REUSE_FROM covey_nn)
    target_include_directories(covey_python_policy PRIVATE ${PROJECT_SOURCE_DIR})
    set_target_properties(covey_python_policy PROPERTIES OUTPUT_NAME _policy BUILD_RPATH "\$ORIGIN"
                          LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/python/covey)
    list(APPEND COVEY_PYTHON_MODULES covey_python_policy)
  endif()
  add_custom_target(covey_python ALL DEPENDS ${COVEY_PYTHON_COPIES} ${COVEY_PYTHON_MODULES})
endif()

if(COVEY_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  file(GLOB_RECURSE COVEY_TEST_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/tests/*.cpp)
  # Tests of the learning code are a program of their own, so the simulator tests build and run
  # without LibTorch.
  set(COVEY_LEARN_TEST_SOURCES ${COVEY_TEST_SOURCES})
  list(FILTER COVEY_LEARN_TEST_SOURCES INCLUDE REGEX "tests/(nn|rl|algos|train|eval|learn)/")
  list(FILTER COVEY_TEST_SOURCES EXCLUDE REGEX "tests/(nn|rl|algos|train|eval|learn)/")
  add_executable(covey_tests ${COVEY_TEST_SOURCES})
  # Batches of 8, as the learning layers: GoogleTest's and nlohmann-json's headers are then parsed
  # once per batch, not once per file.
  set_target_properties(covey_tests PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 8)
  # Under the sanitizers the tests' own code compiles at -O1, the code they test at -O2 (above).
  target_compile_options(covey_tests PRIVATE ${COVEY_SANITIZE_LIGHT_OPT})
  target_link_libraries(covey_tests PRIVATE covey_env covey_comm covey_config covey_envs GTest::gtest GTest::gtest_main)
  # The CLI tests run the covey program, so it must be built first. Under the sanitizers they run
  # covey_sim instead: the program's own sources without the learning commands, hence without
  # LibTorch. Each of the tests' hundreds of runs of the full program loads LibTorch under ASan
  # and has LeakSanitizer scan its heap at exit, 1.8 s a run: more than half the time of the
  # sanitized simulation tests. The learning commands run sanitized in scripts/sanitized_training.sh.
  set(COVEY_TESTED_PROGRAM covey)
  if(COVEY_SANITIZE AND COVEY_WITH_TORCH)
    set(COVEY_SIM_APP_SOURCES ${COVEY_APP_SOURCES})
    list(FILTER COVEY_SIM_APP_SOURCES EXCLUDE REGEX "apps/covey/learn/|generated/")
    add_executable(covey_sim ${COVEY_SIM_APP_SOURCES})
    target_link_libraries(covey_sim PRIVATE covey_env covey_comm covey_envs CLI11::CLI11)
    target_include_directories(covey_sim PRIVATE ${PROJECT_SOURCE_DIR})
    set(COVEY_TESTED_PROGRAM covey_sim)
  endif()
  add_dependencies(covey_tests ${COVEY_TESTED_PROGRAM})
  target_compile_definitions(covey_tests PRIVATE
    COVEY_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    COVEY_TEST_DATA_DIR="${PROJECT_SOURCE_DIR}/tests/data"
    COVEY_BINARY="$<TARGET_FILE:${COVEY_TESTED_PROGRAM}>")
  include(GoogleTest)
  # Labelled, so that the sanitizer build (make sanitize) runs these and nothing else.
  gtest_discover_tests(covey_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS simulation)
  # The studies' shared runner (experiments/grid_runs.sh): resuming, and keeping results apart.
  add_test(NAME Scripts.GridRunsTrainOnceKeepFinishedRunsAndRestoreThem
           COMMAND ${PROJECT_SOURCE_DIR}/tests/scripts/grid_runs_test.sh ${PROJECT_SOURCE_DIR})
  # make soak's watcher (scripts/soak.sh): sampling, counting checkpoints, failing on growth.
  add_test(NAME Scripts.SoakPassesFlatMemoryAndFailsGrowthOrADeadRun
           COMMAND ${PROJECT_SOURCE_DIR}/tests/scripts/soak_test.sh ${PROJECT_SOURCE_DIR})
  if(COVEY_BUILD_PYTHON)
    # The Python package's pytest suite (tests/python/), on Debian's python3 and python3-pytest.
    add_test(NAME Python.Pytest
             COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider ${PROJECT_SOURCE_DIR}/tests/python)
    set_tests_properties(Python.Pytest PROPERTIES
      ENVIRONMENT "PYTHONPATH=${CMAKE_BINARY_DIR}/python;COVEY_BINARY=$<TARGET_FILE:covey>;COVEY_SOURCE_DIR=${PROJECT_SOURCE_DIR};COVEY_BUILD_DIR=${CMAKE_BINARY_DIR}")
  endif()
  if(COVEY_WITH_TORCH AND COVEY_LEARN_TEST_SOURCES)
    add_executable(covey_learn_tests ${COVEY_LEARN_TEST_SOURCES}
      ${PROJECT_SOURCE_DIR}/tests/test_support.cpp)
    target_link_libraries(covey_learn_tests PRIVATE covey_train covey_envs GTest::gtest GTest::gtest_main)
    covey_use_torch_pch(covey_learn_tests)
    set_target_properties(covey_learn_tests PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 8)
    add_dependencies(covey_learn_tests covey)
    target_compile_definitions(covey_learn_tests PRIVATE
      COVEY_TEST_DATA_DIR="${PROJECT_SOURCE_DIR}/tests/data"
      COVEY_BINARY="$<TARGET_FILE:covey>")
    # Shards, not one process per test: loading LibTorch costs each process 0.7 CPU-seconds, which
    # one process per test (266 of them) paid 186 times over. Each shard is one run of the program
    # over every COVEY_LEARN_TEST_SHARDS-th test (GoogleTest's sharding); a failing shard's output
    # names the test. One test alone: build/covey_learn_tests --gtest_filter=Suite.Name.
    set(COVEY_LEARN_TEST_SHARDS 6)
    math(EXPR last_shard "${COVEY_LEARN_TEST_SHARDS} - 1")
    foreach(shard RANGE ${last_shard})
      math(EXPR shown "${shard} + 1")
      add_test(NAME LearnTests.Shard${shown}of${COVEY_LEARN_TEST_SHARDS}
               COMMAND covey_learn_tests --gtest_brief=1)
      set_tests_properties(LearnTests.Shard${shown}of${COVEY_LEARN_TEST_SHARDS} PROPERTIES
        ENVIRONMENT "GTEST_TOTAL_SHARDS=${COVEY_LEARN_TEST_SHARDS};GTEST_SHARD_INDEX=${shard}")
    endforeach()
    # covey as an installed package: find_package(covey) from examples/deploy, an exported team, pkg-config.
    add_test(NAME Deploy.AnInstalledPackageBuildsTheExampleAndRunsAnExportedTeam
             COMMAND ${PROJECT_SOURCE_DIR}/tests/deploy/install_and_run.sh ${CMAKE_BINARY_DIR} ${PROJECT_SOURCE_DIR})
    # covey report's and covey render's pages in a real browser: Debian's chromium, headless (tests/browser/).
    add_test(NAME Browser.ReportAndReplayOpenInChromiumWithoutErrorsOrRequests
             COMMAND python3 ${PROJECT_SOURCE_DIR}/tests/browser/page_check.py $<TARGET_FILE:covey>
                     ${CMAKE_BINARY_DIR}/browser-check)
  endif()
endif()

if(COVEY_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  file(GLOB COVEY_BENCH_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/bench/*.cpp)
  if(COVEY_BENCH_SOURCES)
    add_executable(covey_bench ${COVEY_BENCH_SOURCES})
    target_link_libraries(covey_bench PRIVATE covey_env covey_envs benchmark::benchmark)
  endif()
  # LibTorch's arithmetic at the learners' shapes (bench/learn/), a program of its own as the tests are.
  file(GLOB COVEY_LEARN_BENCH_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/bench/learn/*.cpp)
  if(COVEY_WITH_TORCH AND COVEY_LEARN_BENCH_SOURCES)
    add_executable(covey_learn_bench ${COVEY_LEARN_BENCH_SOURCES})
    target_link_libraries(covey_learn_bench PRIVATE covey_policy covey_envs benchmark::benchmark)
    covey_use_torch_pch(covey_learn_bench)
  endif()
endif()

# The fuzz harnesses (fuzz/<name>_fuzz.cpp -> fuzz_<name>), over the simulation and config layers.
if(COVEY_BUILD_FUZZ)
  file(GLOB COVEY_FUZZ_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/fuzz/*_fuzz.cpp)
  add_custom_target(covey_fuzzers)
  foreach(src ${COVEY_FUZZ_SOURCES})
    get_filename_component(name ${src} NAME_WE)
    string(REGEX REPLACE "_fuzz$" "" name ${name})
    add_executable(fuzz_${name} ${src} ${PROJECT_SOURCE_DIR}/fuzz/fuzz_support.cpp)
    target_link_libraries(fuzz_${name} PRIVATE covey_env covey_comm covey_envs covey_config)
    target_include_directories(fuzz_${name} PRIVATE ${PROJECT_SOURCE_DIR})
    target_compile_definitions(fuzz_${name} PRIVATE COVEY_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
    target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
    add_dependencies(covey_fuzzers fuzz_${name})
  endforeach()
  # The checkpoint's JSON readers in the learning layers are written without LibTorch, so the
  # checkpoint and runner harnesses compile them in (this build has no LibTorch).
  find_package(ZLIB REQUIRED)
  target_sources(fuzz_checkpoint_json PRIVATE
    ${PROJECT_SOURCE_DIR}/covey/train/loop_state.cpp ${PROJECT_SOURCE_DIR}/covey/nn/model_options.cpp
    ${PROJECT_SOURCE_DIR}/covey/policy/networked_options.cpp ${PROJECT_SOURCE_DIR}/covey/policy/policy_manifest.cpp
    ${PROJECT_SOURCE_DIR}/covey/policy/policy_file.cpp)
  target_link_libraries(fuzz_checkpoint_json PRIVATE ZLIB::ZLIB)
  target_compile_definitions(fuzz_checkpoint_json PRIVATE COVEY_VERSION="${PROJECT_VERSION}")
  # The runner's part of state.json: the env side every training family shares, without LibTorch.
  target_sources(fuzz_runner_state PRIVATE ${PROJECT_SOURCE_DIR}/covey/rl/training_envs.cpp)
endif()

# cmake --install: headers, the layers' libraries, the covey program and the package files
# (find_package(covey), pkg-config); docs/deploy.md.
include(cmake/CoveyInstall.cmake)
