# The installed package links, end to end:
#   1. cmake --install BUILD_DIR into a fresh prefix BUILD_DIR/link_test/prefix;
#   2. the installed tree has the headers (together they compile from the installed include
#      root alone), the program and the package files, and its CMake files name no path of
#      the source or build tree (the prefix can be moved);
#   3. samples/link_example, a separate project, configures against the prefix through
#      find_package(patchlight) alone, builds, and runs;
#   4. its output holds the evaluated point, the normal and the teapot's patch count, and the
#      image it wrote exists and is not empty;
#   5. the OpenImageIO and OpenEXR modules are installed in <libdir>/patchlight, and the
#      installed program writes a .tif and an .exr through them (found from its own folder, no
#      PATCHLIGHT_OIIO_MODULE or PATCHLIGHT_EXR_MODULE), while the program itself links none of
#      OpenImageIO, OpenEXR, MPI (its module is installed there too) and Highway's library.
#
# cmake -DBUILD_DIR=... -DSOURCE_DIR=... -DCXX_COMPILER=... [-DBUILD_TYPE=...]
#       [-DGENERATOR=...] [-DCXX_FLAGS=...] [-DLINKER_FLAGS=...] -P install_link_test.cmake
# tests/CMakeLists.txt passes the main build's compiler and flags, so a sanitizer build's
# archives link into a sanitizer-built sample.
cmake_minimum_required(VERSION 3.25)
foreach(_var BUILD_DIR SOURCE_DIR CXX_COMPILER)
  if(NOT DEFINED ${_var})
    message(FATAL_ERROR "install_link_test.cmake: -D${_var}=... is required")
  endif()
endforeach()
if(NOT BUILD_TYPE)
  set(BUILD_TYPE Release)
endif()

set(_work "${BUILD_DIR}/link_test")
set(_prefix "${_work}/prefix")
set(_sample_build "${_work}/build")
set(_image "${_work}/link_example.png")
# A clean prefix and a fresh configure every run: what a first-time user does.
file(REMOVE_RECURSE "${_work}")
file(MAKE_DIRECTORY "${_work}")

# Runs a command; on failure stops with its output. The output lands in ${out_var}.
function(run_step name out_var)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE _rc OUTPUT_VARIABLE _out ERROR_VARIABLE _err)
  if(NOT _rc EQUAL 0)
    message(FATAL_ERROR "${name} failed (${_rc}):\n${ARGN}\n--- stdout\n${_out}\n--- stderr\n${_err}")
  endif()
  set(${out_var} "${_out}" PARENT_SCOPE)
endfunction()

# 1. Install.
run_step("cmake --install" _out "${CMAKE_COMMAND}" --install "${BUILD_DIR}" --prefix "${_prefix}")

# 2. The installed tree. The library dir may be lib or lib64 (GNUInstallDirs).
file(GLOB _config_dirs "${_prefix}/lib*/cmake/patchlight")
if(NOT _config_dirs)
  message(FATAL_ERROR "no lib*/cmake/patchlight under ${_prefix}")
endif()
list(GET _config_dirs 0 _config_dir)
foreach(_file
    "${_prefix}/include/patchlight/surfaces/surface.h"
    "${_prefix}/include/patchlight/surfaces/bezier_patch.h"
    "${_prefix}/include/patchlight/shading/phong.h"
    "${_prefix}/include/patchlight/render/renderer.h"
    "${_prefix}/include/patchlight/render/io/image_io.h"
    "${_prefix}/bin/patchlight"
    "${_config_dir}/patchlightConfig.cmake"
    "${_config_dir}/patchlightConfigVersion.cmake"
    "${_config_dir}/patchlightTargets.cmake"
    "${_config_dir}/FindOpenSubdiv.cmake"
    "${_config_dir}/../../patchlight/patchlight_oiio.so")
  if(NOT EXISTS "${_file}")
    message(FATAL_ERROR "not installed: ${_file}")
  endif()
endforeach()
# A build with MPI has the MPI module, and installs it with the others.
if(EXISTS "${BUILD_DIR}/patchlight_mpi.so"
   AND NOT EXISTS "${_config_dir}/../../patchlight/patchlight_mpi.so")
  message(FATAL_ERROR "not installed: ${_config_dir}/../../patchlight/patchlight_mpi.so")
endif()
# The pipeline's inner stages stay private (cmake/Install.cmake lists the public headers).
foreach(_private render/dicer.h render/rasterizer.h render/film.h render/io/png_writer.h
        surfaces/text_tokens.h)
  if(EXISTS "${_prefix}/include/patchlight/${_private}")
    message(FATAL_ERROR "a private header is installed: ${_private}")
  endif()
endforeach()
file(GLOB _cmake_files "${_config_dir}/*.cmake")
foreach(_file IN LISTS _cmake_files)
  file(READ "${_file}" _text)
  foreach(_tree "${SOURCE_DIR}" "${BUILD_DIR}")
    string(FIND "${_text}" "${_tree}" _at)
    if(NOT _at EQUAL -1)
      message(FATAL_ERROR "${_file} names the tree it was built in (${_tree}): not relocatable")
    endif()
  endforeach()
endforeach()
# The installed headers compile from the installed include root alone (no header reaches for
# a file that is not installed, e.g. a generated one or one under samples/). GLM is the only third-party
# header they may use, and it is on the compiler's default path (Debian's libglm-dev).
file(GLOB_RECURSE _headers RELATIVE "${_prefix}/include/patchlight" "${_prefix}/include/patchlight/*.h")
list(SORT _headers)
set(_all_headers "")
foreach(_h IN LISTS _headers)
  string(APPEND _all_headers "#include \"${_h}\"\n")
endforeach()
file(WRITE "${_work}/all_headers.cpp" "${_all_headers}")
run_step("compile every installed header" _out "${CXX_COMPILER}" -std=c++20 -fsyntax-only
         "-I${_prefix}/include/patchlight" "${_work}/all_headers.cpp")
# The installed program runs (its libraries are static; the shared ones are the system's).
run_step("patchlight info" _info "${_prefix}/bin/patchlight" info builtin:teapot)

# 3. Configure, build and run the sample against the prefix, with nothing but the prefix path.
set(_configure "${CMAKE_COMMAND}" -S "${SOURCE_DIR}/samples/link_example" -B "${_sample_build}"
    "-DCMAKE_PREFIX_PATH=${_prefix}" "-DCMAKE_BUILD_TYPE=${BUILD_TYPE}"
    "-DCMAKE_CXX_COMPILER=${CXX_COMPILER}" "-DCMAKE_CXX_FLAGS=${CXX_FLAGS}"
    "-DCMAKE_EXE_LINKER_FLAGS=${LINKER_FLAGS}")
if(GENERATOR)
  list(APPEND _configure -G "${GENERATOR}")
endif()
run_step("configure link_example" _out ${_configure})
# find_package must have found this prefix, not some other patchlight on the machine.
file(STRINGS "${_sample_build}/CMakeCache.txt" _found REGEX "^patchlight_DIR:")
string(REGEX REPLACE "^patchlight_DIR:[A-Z]+=" "" _found "${_found}")
file(REAL_PATH "${_found}" _found)
file(REAL_PATH "${_config_dir}" _expected)
if(NOT _found STREQUAL _expected)
  message(FATAL_ERROR "find_package(patchlight) found ${_found}, expected ${_expected}")
endif()
run_step("build link_example" _out "${CMAKE_COMMAND}" --build "${_sample_build}")
run_step("run link_example" _run "${_sample_build}/link_example" "${_image}")

# Fails unless `path`, written by `writer`, exists and is not empty; its size goes to `out`.
function(expect_nonempty_file path writer out)
  if(NOT EXISTS "${path}")
    message(FATAL_ERROR "${writer} wrote no ${path}")
  endif()
  file(SIZE "${path}" _size)
  if(_size EQUAL 0)
    message(FATAL_ERROR "${path} is empty")
  endif()
  set(${out} ${_size} PARENT_SCOPE)
endfunction()

# 4. What it printed and wrote.
foreach(_expect "P(0.25,0.5) = (" "N(0.25,0.5) = (" "defined=1" "builtin:teapot: 32 patches"
                "rendered 160x120" "wrote ${_image}")
  string(FIND "${_run}" "${_expect}" _at)
  if(_at EQUAL -1)
    message(FATAL_ERROR "link_example's output lacks '${_expect}':\n${_run}")
  endif()
endforeach()
expect_nonempty_file("${_image}" "link_example" _bytes)
message(STATUS "link_example:\n${_run}image: ${_bytes} bytes")

# 5. The modules, through the installed program alone: no environment variable pointing at the
# build tree, so the program must find <prefix>/bin/../<libdir>/patchlight/patchlight_oiio.so
# (TIFF) and patchlight_exr.so (EXR).
foreach(_ext tif exr)
  set(_out_image "${_work}/installed.${_ext}")
  run_step("installed patchlight writes a .${_ext} through its module" _out
           "${CMAKE_COMMAND}" -E env --unset=PATCHLIGHT_OIIO_MODULE --unset=PATCHLIGHT_EXR_MODULE
           "${_prefix}/bin/patchlight" render builtin:teapot --size 32x24 -q -o "${_out_image}")
  expect_nonempty_file("${_out_image}" "the installed patchlight" _bytes)
  message(STATUS "installed module: ${_out_image} (${_bytes} bytes) written through it")
endforeach()
run_step("ldd of the installed program" _ldd ldd "${_prefix}/bin/patchlight")
foreach(_lib OpenImageIO OpenEXR libmpi libhwy)
  string(FIND "${_ldd}" "${_lib}" _at)
  if(NOT _at EQUAL -1)
    message(FATAL_ERROR "the installed patchlight links ${_lib}:\n${_ldd}")
  endif()
endforeach()
