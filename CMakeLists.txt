# wbcd: real-time whole-body control daemon for the TowrISIR wheeled-legged robot.
cmake_minimum_required(VERSION 3.25)
project(wbcd VERSION 0.1.0 LANGUAGES CXX)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
# Release is -O2 without -march=native: the robot PC is not the build machine.
# WBCD_KEEP_ASSERTS (the ci preset) keeps assert and eigen_assert in it: the test build runs at
# release speed with Eigen's bounds, size and (WBCD_CHECK_RUNTIME_MALLOC) heap checks live.
option(WBCD_KEEP_ASSERTS "Release without -DNDEBUG (asserts on)" OFF)
if(WBCD_KEEP_ASSERTS)
  set(CMAKE_CXX_FLAGS_RELEASE "-O2" CACHE STRING "" FORCE)
else()
  set(CMAKE_CXX_FLAGS_RELEASE "-O2 -DNDEBUG" CACHE STRING "" FORCE)
endif()

option(WBCD_BUILD_TESTS "Build the gtest suites" ON)
option(WBCD_BUILD_BENCHMARKS "Build wbcd-bench (Google Benchmark)" ON)
option(WBCD_WERROR "Treat warnings as errors (on in CI)" OFF)
# EIGEN_RUNTIME_NO_MALLOC on every target that uses wbc (one definition for all translation
# units: no ODR mix). Its checks are asserts, so it proves something only without NDEBUG: the
# ci preset (WBCD_KEEP_ASSERTS) and the debug preset turn it on; scripts/test runs the first.
option(WBCD_CHECK_RUNTIME_MALLOC "Compile with EIGEN_RUNTIME_NO_MALLOC (Eigen asserts on heap use)"
       OFF)

list(APPEND CMAKE_MODULE_PATH "${CMAKE_CURRENT_SOURCE_DIR}/cmake")
include(WbcdTargetSettings)
include(WbcdDependencies)
include(WbcdTesting)

add_subdirectory(common)
add_subdirectory(wbc)
add_subdirectory(lcmtypes)
add_subdirectory(hal)
add_subdirectory(estimation)
add_subdirectory(planner)
add_subdirectory(sim_backend)
add_subdirectory(scenario)
add_subdirectory(daemon)
add_subdirectory(tools)
add_subdirectory(systemd)

if(WBCD_BUILD_TESTS)
  enable_testing()
  add_subdirectory(test)
endif()
