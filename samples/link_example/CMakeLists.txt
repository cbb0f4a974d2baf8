# A separate project that uses an installed patchlight: not part of the main build.
#
#   cmake --install build/release --prefix PREFIX
#   cmake -S samples/link_example -B build/link_example -DCMAKE_PREFIX_PATH=PREFIX
#   cmake --build build/link_example && build/link_example/link_example out.png
#
# tests/install_link_test.cmake does exactly this in the test suite (ctest -R install_link).
cmake_minimum_required(VERSION 3.25)
project(patchlight_link_example LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)  # the public headers use std::span and designated initializers
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)

# Brings patchlight::surfaces, ::shading, ::render and the libraries they need (GLM, Eigen,
# oneTBB, OpenSubdiv, zlib, nlohmann-json). Not OpenImageIO: the PNG this sample writes needs
# none, and EXR/TIFF output loads patchlight's OpenEXR/OpenImageIO module at run time.
find_package(patchlight 0.1 REQUIRED)

add_executable(link_example link_example.cpp)
# render links surfaces and shading: one line gives the whole library and its include path.
target_link_libraries(link_example PRIVATE patchlight::render)
