# wbcd: real-time whole-body control daemon for the TowrISIR wheeled-legged robot.
cmake_minimum_required(VERSION 3.25)
project(wbcd VERSION 0.1.0 LANGUAGES CXX)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
# Release is -O2 without -march=native: the robot PC is not the build machine.
set(CMAKE_CXX_FLAGS_RELEASE "-O2 -DNDEBUG" CACHE STRING "" FORCE)

option(WBCD_BUILD_TESTS "Build the gtest suites" ON)
option(WBCD_BUILD_BENCHMARKS "Build wbcd-bench (Google Benchmark)" ON)
option(WBCD_WERROR "Treat warnings as errors (on in CI)" OFF)
option(WBCD_CHECK_RUNTIME_MALLOC
       "Compile tests with EIGEN_RUNTIME_NO_MALLOC to prove hot paths allocate nothing" ON)

list(APPEND CMAKE_MODULE_PATH "${CMAKE_CURRENT_SOURCE_DIR}/cmake")
include(WbcdTargetSettings)
include(WbcdDependencies)
include(WbcdTesting)

add_subdirectory(wbc)
add_subdirectory(sim_backend)
add_subdirectory(daemon)
add_subdirectory(tools)

if(WBCD_BUILD_TESTS)
  enable_testing()
  add_subdirectory(test)
endif()
