# shading: the Phong illumination model. Knows nothing of patches or pixels.
add_library(shading)
add_library(patchlight::shading ALIAS shading)
target_sources(shading PRIVATE
  phong.cpp
  materials.cpp
)
target_link_libraries(shading
  PUBLIC patchlight_root glm::glm
  PRIVATE patchlight_warnings)
