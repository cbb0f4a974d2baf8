# surfaces: patches, their evaluation and normals, model readers, tessellation and mesh normals.
# Knows nothing of shading or rendering (no link to either).
add_library(surfaces)
add_library(patchlight::surfaces ALIAS surfaces)

# Core interface and Bézier patches.
target_sources(surfaces PRIVATE
  bezier_patch.cpp
  bezier_kernels.cpp  # Highway: compiled once per instruction set, picked at run time
  normal.cpp
  bpt_reader.cpp
  builtin_models.cpp
  model_info.cpp
  model_loader.cpp
  text_tokens.cpp
  vector_targets.cpp  # which vector units the CPU runs, and Highway's dispatch over it
  hwy_runtime.cpp
)

# The batched kernels reproduce the general path's results bit for bit: neither may contract
# a·b + c into a fused multiply-add (which GCC does by default in C++ where the target has
# FMA: the Highway AVX2/AVX-512 targets, or a -march=native build).
set_source_files_properties(bezier_patch.cpp bezier_kernels.cpp normal.cpp
  PROPERTIES COMPILE_OPTIONS -ffp-contract=off)

# Parameter-space tessellation (grids at given edge rates, stitched), and the closed-form
# surfaces the tessellation and render tests use as ground truth.
target_sources(surfaces PRIVATE
  tessellation.cpp
  analytic_surfaces.cpp
)

# Subdivision surfaces through OpenSubdiv Bfr.
target_sources(surfaces PRIVATE
  obj_cage_reader.cpp
  subdivision_surface.cpp
  subdivision_cage.cpp  # the cage in OpenSubdiv's terms: its checks and its Far refiner
  subdivision_pieces.cpp  # Far's adaptive patches as Bézier pieces, checked against Bfr
)

# CAD input: B-spline / NURBS surfaces converted to Bézier patches, OBJ free-form surfaces, and
# a PatchSet concatenating several (an OBJ with both faces and free-form surfaces).
target_sources(surfaces PRIVATE
  bspline.cpp
  obj_freeform_reader.cpp
  composite_patch_set.cpp
)

# Trimmed surfaces: 2-D rational trim curves, a face's trim domain (exact point test,
# conservative box test) and a PatchSet whose patches carry their face's trims.
target_sources(surfaces PRIVATE
  trim_curve.cpp
  trim_domain.cpp
  trim_patch_set.cpp
  trim_obj.cpp
)

# CAD files (STEP, IGES, BREP): the reader that turns the OpenCASCADE module's B-spline pieces
# and pcurves into trimmed Bézier patches, and the module's loader, which looks next to the
# program, in <prefix>/<libdir>/patchlight relative to it, then in the compiled-in install
# folder (surfaces/cad_module.h).
include(GNUInstallDirs)
target_sources(surfaces PRIVATE
  cad_module.cpp
  dynamic_module.cpp
  cad_reader.cpp
  cad_info.cpp
  cad_mesh.cpp
  cad_mesh_study.cpp
)
set_source_files_properties(dynamic_module.cpp PROPERTIES COMPILE_DEFINITIONS
  "PATCHLIGHT_INSTALL_LIBDIR=\"${CMAKE_INSTALL_LIBDIR}\";PATCHLIGHT_INSTALL_FULL_LIBDIR=\"${CMAKE_INSTALL_FULL_LIBDIR}\"")

# Mesh-derived normals (welded grids per patch, the vertex-normal estimators) and the
# normal-accuracy study over them.
target_sources(surfaces PRIVATE
  mesh_normals.cpp
  normal_study.cpp
)

# The built-in teapot: samples/models/teapot.bpt compiled in as a string, parsed by the same
# .bpt reader as any file.
set(PATCHLIGHT_TEAPOT_BPT "${PROJECT_SOURCE_DIR}/samples/models/teapot.bpt")
set(_teapot_cpp "${PROJECT_BINARY_DIR}/generated/teapot_data.cpp")
add_custom_command(
  OUTPUT "${_teapot_cpp}"
  COMMAND ${CMAKE_COMMAND} -DINPUT=${PATCHLIGHT_TEAPOT_BPT} -DOUTPUT=${_teapot_cpp}
          -DSYMBOL=kTeapotBpt -P "${PROJECT_SOURCE_DIR}/cmake/EmbedText.cmake"
  DEPENDS "${PATCHLIGHT_TEAPOT_BPT}" "${PROJECT_SOURCE_DIR}/cmake/EmbedText.cmake"
  COMMENT "Embedding the built-in teapot")
target_sources(surfaces PRIVATE "${_teapot_cpp}")

target_link_libraries(surfaces
  PUBLIC patchlight_root glm::glm
  PRIVATE patchlight_warnings Eigen3::Eigen OpenSubdiv::osdCPU TBB::tbb patchlight_hwy)
target_link_libraries(surfaces PRIVATE ${CMAKE_DL_LIBS})

# patchlight_cad.so: the only code that includes OpenCASCADE (surfaces/cad/: the reader, and
# cad_mesh_impl.cpp, OpenCASCADE's own tessellation for the normal study).
# A MODULE: nothing links it; surfaces loads it by path when a CAD file is opened, so other
# inputs never pay for loading OpenCASCADE's toolkits. It includes surfaces' headers but links
# no patchlight archive (it hands back plain structs; the reader builds patches from them). In
# the build tree it sits next to the patchlight program (PROJECT_BINARY_DIR).
find_package(OCCT 7.6 REQUIRED COMPONENTS
  TKernel TKMath TKG2d TKG3d TKGeomBase TKGeomAlgo TKBRep TKTopAlgo TKXSBase TKSTEP TKIGES
  # XDE (surfaces/cad/cad_xde_impl.cpp): the XCAF document and its tools, and the STEP and IGES
  # readers into it.
  TKCDF TKLCAF TKXCAF TKXDESTEP TKXDEIGES
  TKMesh)
add_library(patchlight_cad MODULE cad/cad_module_impl.cpp cad/cad_xde_impl.cpp
  cad/cad_mesh_impl.cpp)
target_link_libraries(patchlight_cad PRIVATE patchlight_root glm::glm patchlight_warnings OCCT::OCCT)
set_target_properties(patchlight_cad PROPERTIES
  PREFIX ""
  OUTPUT_NAME patchlight_cad
  LIBRARY_OUTPUT_DIRECTORY "${PROJECT_BINARY_DIR}"
  CXX_VISIBILITY_PRESET hidden
  VISIBILITY_INLINES_HIDDEN ON)
# Whatever builds surfaces (the program, the tests) builds the module too.
add_dependencies(surfaces patchlight_cad)
