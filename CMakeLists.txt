cmake_minimum_required(VERSION 3.16)
# C is enabled because Debian's VTK 9.1 (pulled in by PCL) needs it for its VTK::mpi target.
project(pcl_hierarchical_seg VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(HPS_BUILD_APPS "Build the command-line and viewer apps" ON)
option(HPS_BUILD_TESTS "Build the test suite" ON)
option(HPS_BUILD_BENCH "Build the benchmarks" ON)

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(HpsDependencies)
include(HpsWarnings)

add_subdirectory(pcl_hierarchical_seg)
if(HPS_BUILD_APPS)
  add_subdirectory(apps)
endif()
if(HPS_BUILD_TESTS)
  enable_testing()
  add_subdirectory(test)
endif()
if(HPS_BUILD_BENCH)
  add_subdirectory(bench)
endif()

include(HpsInstall)
