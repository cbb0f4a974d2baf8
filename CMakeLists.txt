cmake_minimum_required(VERSION 3.25)
project(patchlight VERSION 0.1.0 LANGUAGES CXX)

# Release unless told otherwise: renders are the product.
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(PATCHLIGHT_BUILD_TESTS "Build the unit tests" ON)
option(PATCHLIGHT_BUILD_BENCHMARKS "Build the Google Benchmark suite in bench/" ON)
option(PATCHLIGHT_BUILD_FUZZERS "Build the libFuzzer targets in fuzz/ (clang only)" OFF)
# Off by default so binaries run on any x86-64; on for a build that stays on this machine.
option(PATCHLIGHT_NATIVE "Optimize for this machine's CPU (-O3 -march=native)" OFF)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
list(APPEND CMAKE_MODULE_PATH "${CMAKE_CURRENT_SOURCE_DIR}/cmake")

# --- third-party libraries (Debian packages) ---------------------------------------------------
find_package(OpenSubdiv 3.5 REQUIRED)  # cmake/FindOpenSubdiv.cmake: Debian's config is broken
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(glm REQUIRED)
find_package(TBB REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(Threads REQUIRED)
find_package(ZLIB REQUIRED)  # the PNG writer (render/io/png_writer.cpp)
# Google Highway: the batched Bézier kernels, one per instruction set, picked at run time
# (surfaces/bezier_kernels.cpp). Debian ships its CMake config. patchlight uses its headers
# only: the run-time choice is patchlight's own (surfaces/vector_targets.h), because Debian's
# libhwy.so costs every process 4-5 ms before main. patchlight_hwy carries the include path;
# only tests/vector_targets_test.cpp links the library, to compare the two choices.
find_package(hwy 1.0 REQUIRED)
add_library(patchlight_hwy INTERFACE)
target_include_directories(patchlight_hwy SYSTEM INTERFACE
  $<BUILD_INTERFACE:$<TARGET_PROPERTY:hwy::hwy,INTERFACE_INCLUDE_DIRECTORIES>>)
# MPI, optional: `mpirun -np N patchlight render|study` shares the work between processes
# (samples/mpi_session.h). Open MPI on Debian (scripts/install-deps.sh); without it, or with
# -DPATCHLIGHT_WITH_MPI=OFF, the program is built for one process. No deprecated C++ bindings.
set(MPI_CXX_SKIP_MPICXX ON)
find_package(MPI COMPONENTS CXX)
option(PATCHLIGHT_WITH_MPI "Share render and study work between the ranks of mpirun" ${MPI_CXX_FOUND})
if(PATCHLIGHT_WITH_MPI AND NOT MPI_CXX_FOUND)
  message(FATAL_ERROR "PATCHLIGHT_WITH_MPI is ON but no MPI for C++ was found")
endif()
# Debian's OpenImageIOConfig.cmake names a missing /usr/include/opencv4; pkg-config works.
# Only the patchlight_oiio module links it (render/CMakeLists.txt).
find_package(PkgConfig REQUIRED)
pkg_check_modules(OpenImageIO REQUIRED IMPORTED_TARGET OpenImageIO>=2.4)
# OpenEXR 3 (Debian's libopenexr-dev, the library OpenImageIO itself writes EXR with): EXR
# output without loading OpenImageIO. Only the patchlight_exr module links it.
find_package(OpenEXR 3 CONFIG REQUIRED)

# --- warnings: one INTERFACE target every patchlight target links ---------------------------
add_library(patchlight_warnings INTERFACE)
target_compile_options(patchlight_warnings INTERFACE -Wall -Wextra -Wpedantic)

# PATCHLIGHT_NATIVE: the vector units of this CPU (AVX2/AVX-512 where present) for every
# target; the portable default is the compiler's baseline x86-64 (SSE2).
if(PATCHLIGHT_NATIVE)
  add_compile_options(-O3 -march=native)
endif()

# Includes are rooted at the repository root: #include "surfaces/bezier_patch.h".
add_library(patchlight_root INTERFACE)
target_include_directories(patchlight_root INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}>
  $<BUILD_INTERFACE:${CMAKE_CURRENT_BINARY_DIR}/generated>)

if(PATCHLIGHT_BUILD_FUZZERS)
  include(Fuzzing)  # cmake/Fuzzing.cmake: instruments every library added below
endif()

add_subdirectory(surfaces)
add_subdirectory(shading)
add_subdirectory(render)
add_subdirectory(samples)
# cmake --install: headers, libraries, the program and the patchlight CMake package.
include(Install)  # cmake/Install.cmake

if(PATCHLIGHT_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(PATCHLIGHT_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
if(PATCHLIGHT_BUILD_FUZZERS)
  add_subdirectory(fuzz)
endif()
