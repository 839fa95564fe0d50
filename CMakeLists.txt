cmake_minimum_required(VERSION 3.22)
project(motionopt VERSION 0.1.0 LANGUAGES CXX)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
# Nothing here reads errno after a math function; without it the compiler inlines sqrt (no
# library fallback) and vectorises Adam's update. IEEE results are unchanged, bit for bit.
add_compile_options(-fno-math-errno)

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_CXX_COMPILER_LAUNCHER ${CCACHE_PROGRAM})
endif()

# Reference data (PARC cases) lives beside the checkout, never inside it.
set(MOTIONOPT_SHARED_DIR "${CMAKE_SOURCE_DIR}/../shared" CACHE PATH "Folder holding shared/parc test data")
option(MOTIONOPT_BUILD_TESTS "Build the tests" ON)
option(MOTIONOPT_BUILD_BENCHMARKS "Build the Google Benchmark programs" ON)
option(MOTIONOPT_BUILD_FUZZERS "Build libFuzzer targets (needs clang)" OFF)

# OpenVDB's Find module ships inside libopenvdb-dev.
list(APPEND CMAKE_MODULE_PATH /usr/lib/x86_64-linux-gnu/cmake/OpenVDB /usr/lib/cmake/OpenVDB)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(TBB REQUIRED)
# Debian's FindOpenVDB.cmake prints a debugging line ("COMPONENT = openvdb") as a plain
# message; errors and warnings still show.
set(MOTIONOPT_SAVED_LOG_LEVEL "${CMAKE_MESSAGE_LOG_LEVEL}")
set(CMAKE_MESSAGE_LOG_LEVEL WARNING)
find_package(OpenVDB REQUIRED)
set(CMAKE_MESSAGE_LOG_LEVEL "${MOTIONOPT_SAVED_LOG_LEVEL}")
find_package(embree 3 REQUIRED)
find_package(CGAL REQUIRED)
find_package(pugixml REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(CLI11 CONFIG REQUIRED)
find_package(Threads REQUIRED)

include(${CMAKE_SOURCE_DIR}/cmake/MotionoptHelpers.cmake)
add_library(motionopt_warnings INTERFACE)
target_compile_options(motionopt_warnings INTERFACE -Wall -Wextra)

add_subdirectory(kinematics)
add_subdirectory(io)
add_subdirectory(geometry)
add_subdirectory(optim)
add_subdirectory(experiments)
add_subdirectory(python)

if(MOTIONOPT_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  add_subdirectory(benchmarks)
endif()

if(MOTIONOPT_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
  add_subdirectory(tests)
endif()
