cmake_minimum_required(VERSION 3.25)
project(floatarm VERSION 0.1.0 LANGUAGES CXX)

# floatarm: parameter studies and optimisation of the Carter & Cherchas (1998)
# inverse-kinematics updating algorithm for arms on free-floating bases.
# Layers point one way: core <- study <- server. Each layer is one target whose
# public include directory holds only its own headers, so an include against
# the direction fails to build.

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(FLOATARM_WERROR "Treat warnings as errors" OFF)
option(FLOATARM_BUILD_TESTS "Build the GoogleTest suites" ON)
option(FLOATARM_BUILD_BENCH "Build the Google Benchmark programs" ON)
option(FLOATARM_WITH_MUJOCO "Build the MuJoCo cross-checks and reference benchmarks" ON)
option(FLOATARM_WITH_POSTGRESQL "Build the PostgreSQL store backend (libpq) for many machines" ON)
option(FLOATARM_BROWSER_TESTS "Run the dashboard's browser tests (node, playwright-core, /usr/bin/chromium)" ON)
set(FLOATARM_SANITIZE "" CACHE STRING "Sanitizers to build with, e.g. address,undefined")
# The libFuzzer targets of tests/fuzz (docs/fuzzing.md): clang only, in a build
# folder of their own, which builds `floatarm_fuzz` (the targets and the
# libraries they link), not the whole project.
option(FLOATARM_FUZZ "Build the libFuzzer targets (clang; everything under ASan/UBSan)" OFF)

add_compile_options(-Wall -Wextra -Wpedantic)
if(FLOATARM_WERROR)
  add_compile_options(-Werror)
endif()
if(FLOATARM_SANITIZE)
  add_compile_options(-fsanitize=${FLOATARM_SANITIZE} -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=${FLOATARM_SANITIZE})
endif()
if(FLOATARM_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "FLOATARM_FUZZ needs clang (libFuzzer): -DCMAKE_CXX_COMPILER=clang++")
  endif()
  if(FLOATARM_SANITIZE)
    message(FATAL_ERROR "FLOATARM_FUZZ sets its own sanitizers; leave FLOATARM_SANITIZE empty")
  endif()
  # Libraries get the fuzzer's coverage instrumentation without its main();
  # the targets link -fsanitize=fuzzer (tests/fuzz/CMakeLists.txt).
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer
                      -fno-sanitize-recover=all)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(Boost 1.74 REQUIRED)
find_package(Threads REQUIRED)

add_subdirectory(core)
add_subdirectory(study)
find_package(nlohmann_json 3.11 REQUIRED)
add_subdirectory(server)

if(FLOATARM_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
  add_subdirectory(tests)
endif()

if(FLOATARM_FUZZ)
  add_subdirectory(tests/fuzz)
endif()

if(FLOATARM_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()
