# `cmake --install <build> --prefix P`: patchlight as a library another project links.
#
#   P/include/patchlight/{surfaces,shading,render}/...   the public headers, repo-rooted:
#                                                        #include "render/renderer.h"
#   P/lib/libpatchlight_{surfaces,shading,render}.a      the three libraries (static by default)
#   P/bin/patchlight                                     the command-line program
#   P/lib/patchlight/patchlight_oiio.so                  the OpenImageIO module the program and
#                                                        the library dlopen() for TIFF,
#                                                        image reading and colour-bar text
#   P/lib/patchlight/patchlight_exr.so                   the OpenEXR module they dlopen() to
#                                                        write EXR
#   P/lib/patchlight/patchlight_cad.so                   the OpenCASCADE module the library
#                                                        dlopen()s to read STEP/IGES/BREP
#   P/lib/cmake/patchlight/                              patchlightConfig.cmake, ...Version,
#                                                        patchlightTargets.cmake, FindOpenSubdiv
#
# A consumer writes find_package(patchlight REQUIRED) and
# target_link_libraries(app PRIVATE patchlight::render) and gets the include path, surfaces,
# shading and every third-party library the static archives need (samples/link_example).
# OpenImageIO is not among them: only the module links it.
#
# Nothing generated needs installing: the built-in teapot's text (generated/teapot_data.cpp)
# is compiled into the surfaces archive, and no public header is generated.
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

set(PATCHLIGHT_INSTALL_CMAKEDIR "${CMAKE_INSTALL_LIBDIR}/cmake/patchlight")

# The installed include root keeps the repository's layout under include/patchlight, so the
# same #include lines work in the tree and against an installed prefix.
target_include_directories(patchlight_root INTERFACE
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/patchlight>)

# Installed archives get a prefixed file name: a bare librender.a in /usr/local/lib would
# collide with any other project's "render". Target names inside the export stay short.
foreach(_lib surfaces shading render)
  set_target_properties(${_lib} PROPERTIES OUTPUT_NAME patchlight_${_lib} EXPORT_NAME ${_lib})
endforeach()
# The INTERFACE helpers travel in the export because the archives name them: patchlight_root
# carries the include path; patchlight_warnings and patchlight_hwy (Highway's headers) are
# PRIVATE links, which a static library records as $<LINK_ONLY:...> (they add nothing to the
# consumer).
set_target_properties(patchlight_root PROPERTIES EXPORT_NAME root)
set_target_properties(patchlight_warnings PROPERTIES EXPORT_NAME warnings)
set_target_properties(patchlight_hwy PROPERTIES EXPORT_NAME hwy_headers)

install(TARGETS surfaces shading render patchlight_root patchlight_warnings patchlight_hwy
  EXPORT patchlightTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(TARGETS patchlight RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
# The module is not in the export (nothing links it): render finds it at run time as
# <program dir>/../<libdir>/patchlight/, or at the compiled-in <prefix>/<libdir>/patchlight/
# (render/io/oiio_module.h).
install(TARGETS patchlight_oiio LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}/patchlight)
# The same for the OpenEXR module (render/io/exr_module.h), which writes EXR.
install(TARGETS patchlight_exr LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}/patchlight)
# The same for the CAD module (surfaces/cad_module.h); OpenCASCADE is not in the export either.
install(TARGETS patchlight_cad LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}/patchlight)
# The same for the MPI module (samples/mpi_module.h), loaded only under an MPI launcher.
if(TARGET patchlight_mpi)
  install(TARGETS patchlight_mpi LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}/patchlight)
endif()

# Only the public headers: what a program that loads, evaluates and renders models includes.
# The pipeline's inner stages (dicer, rasterizer, shading pass, film, filters, AOV tiles), the
# image encoders and the module loader are private to the archives. tests/install_link_test
# compiles every installed header alone, so a public header that includes a private one fails.
set(PATCHLIGHT_PUBLIC_HEADERS
  surfaces/analytic_surfaces.h surfaces/bezier_patch.h surfaces/bpt_reader.h surfaces/bspline.h
  surfaces/builtin_models.h surfaces/cad_module.h surfaces/cad_reader.h
  surfaces/composite_patch_set.h surfaces/mesh_normal_source.h surfaces/mesh_normals.h
  surfaces/model_info.h surfaces/model_loader.h surfaces/normal.h surfaces/normal_study.h
  surfaces/obj_cage_reader.h surfaces/obj_freeform_reader.h surfaces/subdivision_surface.h
  surfaces/surface.h surfaces/tessellation.h surfaces/trim_curve.h surfaces/trim_domain.h
  surfaces/trim_map.h surfaces/trim_patch_set.h
  shading/materials.h shading/phong.h
  render/camera.h render/image.h render/limits.h render/options.h render/pixel_allocator.h
  render/renderer.h
  render/scene/scene.h render/scene/framing.h render/scene/render_settings.h
  render/scene/scene_file.h render/scene/camera_path.h
  render/io/image_io.h
  render/post/error_map.h)
foreach(_header IN LISTS PATCHLIGHT_PUBLIC_HEADERS)
  get_filename_component(_dir "${_header}" DIRECTORY)
  install(FILES "${PROJECT_SOURCE_DIR}/${_header}"
    DESTINATION "${CMAKE_INSTALL_INCLUDEDIR}/patchlight/${_dir}")
endforeach()

install(EXPORT patchlightTargets
  NAMESPACE patchlight::
  FILE patchlightTargets.cmake
  DESTINATION "${PATCHLIGHT_INSTALL_CMAKEDIR}")

configure_package_config_file(
  "${PROJECT_SOURCE_DIR}/cmake/patchlightConfig.cmake.in"
  "${PROJECT_BINARY_DIR}/patchlightConfig.cmake"
  INSTALL_DESTINATION "${PATCHLIGHT_INSTALL_CMAKEDIR}")
# 0.x: only the same minor version is compatible (the API still moves between minors).
write_basic_package_version_file(
  "${PROJECT_BINARY_DIR}/patchlightConfigVersion.cmake"
  VERSION "${PROJECT_VERSION}"
  COMPATIBILITY SameMinorVersion)
install(FILES
  "${PROJECT_BINARY_DIR}/patchlightConfig.cmake"
  "${PROJECT_BINARY_DIR}/patchlightConfigVersion.cmake"
  "${PROJECT_SOURCE_DIR}/cmake/FindOpenSubdiv.cmake"
  DESTINATION "${PATCHLIGHT_INSTALL_CMAKEDIR}")
