cmake_minimum_required(VERSION 3.22)
project(cliffhop
  VERSION 0.1.0
  DESCRIPTION "Planning and budgeting climbs of tethered rocket-hopping robots on low-gravity cliffs"
  LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(CLIFFHOP_BUILD_TESTS "Build the unit tests" ON)
option(CLIFFHOP_BUILD_BENCHMARKS "Build the benchmarks (Google Benchmark)" ON)
option(CLIFFHOP_BUILD_APPS "Build the cliffhop command" ON)
option(CLIFFHOP_WARNINGS_AS_ERRORS "Treat compiler warnings as errors" OFF)
option(CLIFFHOP_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)

list(APPEND CMAKE_MODULE_PATH "${CMAKE_CURRENT_SOURCE_DIR}/cmake")
include(GNUInstallDirs)
include(CliffhopOptions)
include(CliffhopDependencies)
include(CliffhopModule)

add_subdirectory(core)
add_subdirectory(terrain)
add_subdirectory(dynamics)
add_subdirectory(hop)
add_subdirectory(formation)
add_subdirectory(planner)
add_subdirectory(simulation)
add_subdirectory(analysis)
add_subdirectory(api)
if(CLIFFHOP_BUILD_APPS)
  add_subdirectory(apps)
endif()

if(CLIFFHOP_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(CLIFFHOP_BUILD_BENCHMARKS)
  add_subdirectory(benchmarks)
endif()

include(CliffhopInstall)
