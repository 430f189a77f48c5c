cmake_minimum_required(VERSION 3.20)
project(mpsdem VERSION 0.1.0 LANGUAGES CXX)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(MPSDEM_BUILD_TESTS "Build the test suite" ON)
option(MPSDEM_BUILD_BENCH "Build the benchmarks" ON)
option(MPSDEM_NATIVE "Optimise for this machine's CPU (-march=native)" OFF)
option(MPSDEM_FUZZ "Build the libFuzzer target for the case reader (clang; scripts/fuzz)" OFF)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(tomlplusplus REQUIRED)
find_package(CLI11 REQUIRED)
find_package(fmt REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(OpenMP REQUIRED COMPONENTS CXX)

# The version recorded in run.json: git describe when available.
execute_process(COMMAND git describe --always --dirty --tags
  WORKING_DIRECTORY ${CMAKE_SOURCE_DIR} OUTPUT_VARIABLE MPSDEM_GIT_DESCRIBE
  OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
if(NOT MPSDEM_GIT_DESCRIBE)
  set(MPSDEM_GIT_DESCRIBE "unknown")
endif()

add_library(mpsdem_warnings INTERFACE)
target_compile_options(mpsdem_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow)
if(MPSDEM_NATIVE)
  add_compile_options(-march=native)
endif()

add_subdirectory(src)
add_subdirectory(apps/mpsdem)
if(MPSDEM_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(MPSDEM_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(MPSDEM_FUZZ)
  add_subdirectory(fuzz)
endif()
