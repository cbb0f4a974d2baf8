# shading: the Phong illumination model. Knows nothing of patches or pixels.
add_library(shading)
add_library(patchlight::shading ALIAS shading)
target_sources(shading PRIVATE
  phong.cpp
  phong_batch.cpp  # Highway: compiled once per instruction set, picked at run time
  materials.cpp
)
# The batch repeats Shade's operations in Shade's order (phong_batch.h): neither may contract
# a multiply and an add into one fused operation (the Highway AVX2/AVX-512 targets, or a
# -march=native build, would).
set_source_files_properties(phong.cpp phong_batch.cpp PROPERTIES COMPILE_OPTIONS -ffp-contract=off)
target_link_libraries(shading
  PUBLIC patchlight_root glm::glm
  PRIVATE patchlight_warnings patchlight_hwy)
