# render: camera, dicing rates, tile rasterizer, visibility samples, shading pass, film, images.
# It links no OpenImageIO (process startup): PNG is written with zlib, and what needs
# OpenImageIO is in the patchlight_oiio module below, dlopen()ed on first need.
add_library(render)
add_library(patchlight::render ALIAS render)
target_sources(render PRIVATE
  camera.cpp
  dicer.cpp
  rasterizer.cpp
  film.cpp
  sample_shading.cpp
  shading_setup.cpp
  shading_points.cpp  # Highway: compiled once per instruction set, picked at run time
  exact_hits.cpp
  patch_table.cpp
  renderer.cpp
)
# scene/: scene files (JSON), layered render settings, the framing of a scene that names no
# camera, and animated cameras (the frames of --frames).
target_sources(render PRIVATE
  scene/scene_file.cpp
  scene/camera_path.cpp
  scene/camera_path_reader.cpp
  scene/render_settings.cpp
  scene/framing.cpp
)
# post/: after the render, the error heat map (colour map and colour bar) of the Error mode.
target_sources(render PRIVATE
  post/error_map.cpp
)
# Regions of a frame: parsing, cropping and assembly (render --region, patchlight merge).
target_sources(render PRIVATE
  image_region.cpp
)
# AOVs: per-pixel depth, normal, position, (u,v), patch and error channels for EXR.
target_sources(render PRIVATE
  aov.cpp
)
# Reconstruction filters: OpenImageIO 2.4's Filter2D family without OpenImageIO, so the film
# does not load it. No FMA contraction, so values match Debian's baseline build.
target_sources(render PRIVATE
  filters.cpp
)
set_source_files_properties(filters.cpp PROPERTIES COMPILE_OPTIONS -ffp-contract=off)
# The phong mode's world-space kernel repeats the scalar rule's operations in its order
# (shading_points.h): no fused multiply-adds.
set_source_files_properties(shading_points.cpp PROPERTIES COMPILE_OPTIONS -ffp-contract=off)
# The film's separable resolve, one kernel per instruction set (Highway), the same bits on each:
# no FMA contraction.
target_sources(render PRIVATE
  film_kernels.cpp
)
set_source_files_properties(film_kernels.cpp PROPERTIES COMPILE_OPTIONS -ffp-contract=off)
# The rasterizer's coverage and jitter loops, one kernel per instruction set (Highway), the same
# bits on each: no FMA contraction.
target_sources(render PRIVATE
  raster_kernels.cpp
)
set_source_files_properties(raster_kernels.cpp PROPERTIES COMPILE_OPTIONS -ffp-contract=off)
target_link_libraries(render
  PUBLIC patchlight_root surfaces shading glm::glm
  PRIVATE patchlight_warnings TBB::tbb patchlight_hwy
  PRIVATE nlohmann_json::nlohmann_json)

# io/: images without OpenImageIO at startup: the native PNG writer (zlib), and the loader
# of the OpenImageIO module, which looks next to the program, in <prefix>/<libdir>/patchlight
# relative to it, then in the compiled-in install folder (render/io/oiio_module.h).
include(GNUInstallDirs)
target_sources(render PRIVATE
  io/image_io.cpp
  io/png_writer.cpp
  io/png_kernels.cpp  # Highway: compiled once per instruction set, picked at run time
  io/oiio_module.cpp
  io/exr_module.cpp
)
target_link_libraries(render PRIVATE ZLIB::ZLIB)

# patchlight_oiio.so: EXR/TIFF output, image reading and text drawing through OpenImageIO
# (render/io/oiio/oiio_module_impl.cpp). A MODULE: nothing links it; render loads it by path. It
# includes render's headers but links no patchlight archive. In the build tree it sits next to
# the patchlight program (PROJECT_BINARY_DIR), where the loader looks first.
add_library(patchlight_oiio MODULE io/oiio/oiio_module_impl.cpp)
target_link_libraries(patchlight_oiio PRIVATE patchlight_root glm::glm patchlight_warnings
                      PkgConfig::OpenImageIO)
set_target_properties(patchlight_oiio PROPERTIES
  PREFIX ""
  OUTPUT_NAME patchlight_oiio
  LIBRARY_OUTPUT_DIRECTORY "${PROJECT_BINARY_DIR}"
  CXX_VISIBILITY_PRESET hidden
  VISIBILITY_INLINES_HIDDEN ON)
# Programs that may need it (EXR/TIFF output, colour bars) build it too.
add_dependencies(render patchlight_oiio)

# patchlight_exr.so: EXR output through OpenEXR's own library (render/io/exr/exr_module_impl.cpp),
# so an EXR render loads five small libraries instead of OpenImageIO's ~260 shared objects
# (docs/performance.md). A MODULE like patchlight_oiio, next to the program in the build tree.
add_library(patchlight_exr MODULE io/exr/exr_module_impl.cpp)
target_link_libraries(patchlight_exr PRIVATE patchlight_root glm::glm patchlight_warnings
                      OpenEXR::OpenEXR)
set_target_properties(patchlight_exr PROPERTIES
  PREFIX ""
  OUTPUT_NAME patchlight_exr
  LIBRARY_OUTPUT_DIRECTORY "${PROJECT_BINARY_DIR}"
  CXX_VISIBILITY_PRESET hidden
  VISIBILITY_INLINES_HIDDEN ON)
add_dependencies(render patchlight_exr)
