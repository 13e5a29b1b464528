cmake_minimum_required(VERSION 3.25)
project(dtr VERSION 0.1.0 LANGUAGES C CXX)
# The package and the units install under /usr (deploy/robot.yaml: BIN /usr/bin).
if(CMAKE_INSTALL_PREFIX_INITIALIZED_TO_DEFAULT)
  set(CMAKE_INSTALL_PREFIX /usr CACHE PATH "Install prefix" FORCE)
endif()

# Every target is made by the helpers in cmake/dtr.cmake (C++17, warnings as errors,
# dtr::name aliases, one test registration).
# ccache, when present, makes rebuilds (CI after a session, the sanitizer preset) cheap.
find_program(DTR_CCACHE ccache)
if(DTR_CCACHE)
  set(CMAKE_CXX_COMPILER_LAUNCHER ${DTR_CCACHE})
  set(CMAKE_C_COMPILER_LAUNCHER ${DTR_CCACHE})
endif()

# Before include(dtr): the helper writes it into <build>/dtr_paths.env for the tests.
set(DTR_CONFIG_DIR ${CMAKE_CURRENT_SOURCE_DIR}/config CACHE PATH "Default configuration directory")
list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(dtr)

option(DTR_BUILD_TESTS "Build the tests" ON)
option(DTR_BUILD_BENCHMARKS "Build the benchmarks" ON)
set(DTR_ONLY "" CACHE STRING
  "Build only these folders of components/ and tests/ (a ;-list, e.g. \"scip;canopen\"; common, dds and dds_tools always); empty = all")


find_package(fastcdr REQUIRED)
find_package(fastrtps 2.9 REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(urdfdom REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(spdlog REQUIRED)
find_package(CLI11 REQUIRED)
find_package(Threads REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)  # JSON read and written (foxglove, launch, tests)
if(DTR_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
endif()

add_subdirectory(idl)
add_subdirectory(components)
# Every benchmark is added here (bench/CMakeLists.txt lists them), after every component.
if(DTR_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
if(DTR_BUILD_TESTS)
  add_subdirectory(tests)
endif()
if(DTR_FUZZ)
  add_subdirectory(tests/fuzz)  # libFuzzer harnesses (preset fuzz, docs/fuzzing.md)
endif()

include(packaging)
