cmake_minimum_required(VERSION 3.20)
project(farm_cosim VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(FARM_BUILD_TESTS "Build the test suite" ON)
option(FARM_BUILD_BENCH "Build the benchmarks" ON)
# Sanitizers for every target of the tree, e.g. -DFARM_SANITIZE=address,undefined or
# -DFARM_SANITIZE=thread (clang or gcc). Every report is fatal (-fno-sanitize-recover=all), so a
# test that trips one fails. scripts/ci-sanitizers builds and runs the suites under them.
set(FARM_SANITIZE "" CACHE STRING "Sanitizers to build with: address,undefined | thread | empty")
# libFuzzer targets of fuzz/ (clang only): -DFARM_FUZZ=ON; scripts/ci-fuzz runs them.
option(FARM_FUZZ "Build the libFuzzer targets of fuzz/ (clang)" OFF)
if(FARM_SANITIZE)
  add_compile_options(-fsanitize=${FARM_SANITIZE} -fno-sanitize-recover=all
                      -fno-omit-frame-pointer)
  add_link_options(-fsanitize=${FARM_SANITIZE})
endif()
if(FARM_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "FARM_FUZZ needs clang (libFuzzer): -DCMAKE_CXX_COMPILER=clang++")
  endif()
  # Coverage for libFuzzer in every library the targets link; the tests of the same build tree
  # link it too (the sanitizer runtime has the hooks), so one instrumented build serves both.
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()

# Warnings are errors of design: the tree builds clean with -Wall -Wextra.
add_compile_options(-Wall -Wextra -Wpedantic)
# Bit-identical results whatever the optimisation flags: no fused multiply-add contraction.
add_compile_options(-ffp-contract=off)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(SUNDIALS 6 REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(CLI11 REQUIRED)
find_package(spdlog REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(FFTW3 REQUIRED IMPORTED_TARGET fftw3)
pkg_check_modules(XXHASH REQUIRED IMPORTED_TARGET libxxhash)

# The version string that goes into every manifest.json.
set(FARM_VERSION "${PROJECT_VERSION}")
execute_process(COMMAND git -C ${CMAKE_SOURCE_DIR} describe --always --dirty
                OUTPUT_VARIABLE FARM_GIT_DESCRIBE OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
if(FARM_GIT_DESCRIBE)
  set(FARM_VERSION "${PROJECT_VERSION}+${FARM_GIT_DESCRIBE}")
endif()

if(FARM_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
endif()

# farm_module_tests(MODULE LIBRARIES...): MODULE/tests/test_<block>.cpp, one file per block, into
# one GoogleTest executable MODULE_tests; every TEST is its own CTest test, labelled MODULE.
function(farm_module_tests module)
  if(NOT FARM_BUILD_TESTS)
    return()
  endif()
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/tests/test_*.cpp)
  if(NOT sources)
    return()
  endif()
  add_executable(${module}_tests ${sources})
  target_link_libraries(${module}_tests PRIVATE ${ARGN} GTest::gtest GTest::gtest_main GTest::gmock)
  target_include_directories(${module}_tests PRIVATE ${CMAKE_SOURCE_DIR}/tests/support)
  target_compile_definitions(${module}_tests PRIVATE FARM_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
                                                     FARM_BINARY_DIR="${CMAKE_BINARY_DIR}")
  gtest_discover_tests(${module}_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600 LABELS ${module})
endfunction()

# Dependencies run one way (docs/architecture.md): core; the pure blocks (plant, the agent's
# control, the farm controller's dispatch); scenario; transport; the roles' nodes and services;
# farmsim last.
add_subdirectory(core)
add_subdirectory(idl)
add_subdirectory(transport)
add_subdirectory(plant)
add_subdirectory(turbine_agent)
add_subdirectory(farm_controller)
add_subdirectory(scenario)
add_subdirectory(recorder)
add_subdirectory(farmsim)

if(FARM_BUILD_TESTS)
  add_subdirectory(tests)
endif()
if(FARM_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(FARM_FUZZ)
  add_subdirectory(fuzz)
endif()
