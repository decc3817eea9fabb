# smawave: stress waves in a shape-memory-alloy (NiTi) rod.
# Layers are CMake library targets that link only to the layers below them:
#   core -> sundials -> material -> point -> scene -> reference -> rod -> config -> analysis -> io -> workflows -> calibrate -> cli
cmake_minimum_required(VERSION 3.25)
project(smawave VERSION 0.1.0 LANGUAGES CXX
        DESCRIPTION "Stress waves in a NiTi shape-memory-alloy rod")

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(SMAWAVE_SANITIZE "Build with address and undefined-behaviour sanitizers" OFF)
option(SMAWAVE_BUILD_TESTS "Build the Boost.Test suite" ON)
option(SMAWAVE_BUILD_BENCHMARKS "Build the Google Benchmark programs (if installed)" ON)
option(SMAWAVE_BUILD_PYTHON "Build the Python module (pybind11, python3-dev)" ON)

include(GNUInstallDirs)
include(cmake/Dependencies.cmake)
include(cmake/Layers.cmake)

add_subdirectory(src/core)
add_subdirectory(src/sundials)
add_subdirectory(src/material)
add_subdirectory(src/point)
add_subdirectory(src/scene)
add_subdirectory(src/reference)
add_subdirectory(src/rod)
add_subdirectory(src/config)
add_subdirectory(src/analysis)
add_subdirectory(src/io)
add_subdirectory(src/workflows)
add_subdirectory(src/calibrate)
add_subdirectory(src/cli)
add_subdirectory(python)
include(cmake/Install.cmake)

if(SMAWAVE_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(SMAWAVE_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
