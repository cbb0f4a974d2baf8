# render: camera, dicing rates, tile rasterizer, visibility samples, shading pass, film, images.
# The only library that talks to OpenImageIO.
add_library(render)
add_library(patchlight::render ALIAS render)
target_sources(render PRIVATE
  camera.cpp
  dicer.cpp
  rasterizer.cpp
  film.cpp
  sample_shading.cpp
  renderer.cpp
  image_io.cpp
)
# Scene files (JSON) and the command line's light/material/mode shorthands.
target_sources(render PRIVATE
  scene_file.cpp
)
# The error heat map (colour map and colour bar) of the Error mode.
target_sources(render PRIVATE
  error_map.cpp
)
# AOVs: per-pixel depth, normal, position, (u,v), patch and error channels for EXR (issue 8).
target_sources(render PRIVATE
  aov.cpp
)
# Reconstruction filters: OpenImageIO 2.4's Filter2D family without OpenImageIO (issue 6:
# the film no longer loads it). No FMA contraction, so values match Debian's baseline build.
target_sources(render PRIVATE
  filters.cpp
)
set_source_files_properties(filters.cpp PROPERTIES COMPILE_OPTIONS -ffp-contract=off)
target_link_libraries(render
  PUBLIC patchlight_root surfaces shading glm::glm
  PRIVATE patchlight_warnings PkgConfig::OpenImageIO TBB::tbb
  PRIVATE nlohmann_json::nlohmann_json)
