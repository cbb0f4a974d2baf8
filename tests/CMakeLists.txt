# One unit_tests binary, one file per file under test (tests/<file>_test.cpp).
find_package(GTest REQUIRED)
include(GoogleTest)

add_executable(unit_tests)

# Bézier patches, normals, readers, built-in models.
target_sources(unit_tests PRIVATE
  bezier_patch_test.cpp
  normal_test.cpp
  bpt_reader_test.cpp
  model_info_test.cpp
)
# The vector kernels on every instruction set this CPU runs (forced through Highway).
target_sources(unit_tests PRIVATE bezier_kernels_test.cpp film_kernels_test.cpp
                                  phong_batch_test.cpp png_kernels_test.cpp
                                  raster_kernels_test.cpp shading_points_test.cpp)
target_link_libraries(unit_tests PRIVATE patchlight_hwy)

# Shading, and scene files.
target_sources(unit_tests PRIVATE
  phong_test.cpp
  scene_file_test.cpp
  render_settings_test.cpp
  camera_path_test.cpp
)
# The command line's shorthands, compiled from samples/ (the program itself is not a library).
target_sources(unit_tests PRIVATE
  cli_shorthands_test.cpp
  ${PROJECT_SOURCE_DIR}/samples/cli_shorthands.cpp
  cli_frames_test.cpp
  ${PROJECT_SOURCE_DIR}/samples/cli_frames.cpp
)

# Tessellation and rendering.
target_sources(unit_tests PRIVATE
  tessellation_test.cpp
  camera_test.cpp
  render_test.cpp
  render_invariants_test.cpp
  render_costs_test.cpp  # the cost map behind bench/scaling_sim.py
  occlusion_test.cpp
  screen_cost_test.cpp  # hidden patches not diced, grids diced on first need and freed
  exact_hits_test.cpp
  image_io_test.cpp
  pixel_allocator_test.cpp  # image buffers that read zero untouched
  aov_test.cpp
  region_test.cpp  # render --region, region files, their assembly
)

# Golden images.
target_sources(unit_tests PRIVATE
  golden_test.cpp
)

# Subdivision surfaces.
target_sources(unit_tests PRIVATE
  obj_cage_reader_test.cpp
  subdivision_surface_test.cpp
  subdivision_surface_faces_test.cpp
  subdivision_bezier_test.cpp  # regular faces through the Bézier kernels, against Bfr
  subdivision_pieces_test.cpp  # the other quads through their Far pieces, against Bfr
)
# B-spline / NURBS conversion and OBJ free-form surfaces.
target_sources(unit_tests PRIVATE
  bspline_test.cpp
  obj_freeform_reader_test.cpp
)
# Trimmed surfaces: trim curves, a face's trim domain, trimmed patch sets.
target_sources(unit_tests PRIVATE
  trim_curve_test.cpp
  trim_domain_test.cpp
  trim_patch_set_test.cpp
  trim_render_test.cpp
  sliver_degeneracy_test.cpp
)
# Mesh-derived normals and the normal-accuracy study (its JSON is checked with nlohmann-json).
target_sources(unit_tests PRIVATE
  mesh_normals_test.cpp
  normal_study_test.cpp
  refined_cage_study_test.cpp
)
target_link_libraries(unit_tests PRIVATE nlohmann_json::nlohmann_json)
# The subdivision tests hold Bfr against Far (uniform refinement, limit masks) directly.
target_link_libraries(unit_tests PRIVATE OpenSubdiv::osdCPU)

target_compile_definitions(unit_tests PRIVATE
  PATCHLIGHT_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data"
  PATCHLIGHT_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  PATCHLIGHT_TEST_OUTPUT_DIR="${CMAKE_CURRENT_BINARY_DIR}/output")
target_link_libraries(unit_tests PRIVATE render surfaces shading GTest::gtest_main
                      patchlight_warnings)
# Tests that read images, write EXR/TIFF or draw colour bars load patchlight's OpenImageIO
# module; unit_tests is not next to it, so it is named (tests/oiio_module_test.cpp also sets it
# for a direct run of the binary).
gtest_discover_tests(unit_tests DISCOVERY_TIMEOUT 60
                     PROPERTIES ENVIRONMENT "PATCHLIGHT_OIIO_MODULE=$<TARGET_FILE:patchlight_oiio>")

# patchlight's own choice of vector unit (surfaces/vector_targets.h) against Highway's, from
# Debian's libhwy.so: a program of its own, the only one that links the library (patchlight's
# archives define the two functions it would otherwise provide).
add_executable(vector_targets_test vector_targets_test.cpp
                                   ${PROJECT_SOURCE_DIR}/surfaces/vector_targets.cpp)
target_link_libraries(vector_targets_test PRIVATE patchlight_root hwy::hwy GTest::gtest_main
                      patchlight_warnings)
target_compile_definitions(vector_targets_test PRIVATE
  PATCHLIGHT_TEST_PROGRAM="$<TARGET_FILE:patchlight>")
add_dependencies(vector_targets_test patchlight)
gtest_discover_tests(vector_targets_test DISCOVERY_TIMEOUT 60)

# Legal but nasty geometry renders without NaN.
target_sources(unit_tests PRIVATE
  nasty_geometry_test.cpp
)

# Bad input end to end: the program on every malformed file of tests/bad_inputs/cases.txt
# (exit status, one-line message, no output written or replaced).
find_package(Python3 COMPONENTS Interpreter)
if(Python3_Interpreter_FOUND)
  add_test(NAME bad_inputs
           COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/bad_inputs/run_bad_inputs.py
                   $<TARGET_FILE:patchlight>)
  set_tests_properties(bad_inputs PROPERTIES
                       ENVIRONMENT "PATCHLIGHT_OIIO_MODULE=$<TARGET_FILE:patchlight_oiio>")
  # Regions through the program: render --region splits merged (patchlight merge, oiiotool)
  # equal the whole render, PNG byte for byte, EXR in every channel.
  add_test(NAME cli_region
           COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/cli_region_test.py
                   $<TARGET_FILE:patchlight>)
  set_tests_properties(cli_region PROPERTIES TIMEOUT 300
                       ENVIRONMENT "PATCHLIGHT_OIIO_MODULE=$<TARGET_FILE:patchlight_oiio>")
  # Trims through the program: eval's in_domain column and info's trim summary.
  add_test(NAME cli_trim
           COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/cli_trim_test.py
                   $<TARGET_FILE:patchlight>)
  # render --frames: one by one, as a range and with --skip-existing, the same files.
  add_test(NAME cli_frames
           COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/cli_frames_test.py
                   $<TARGET_FILE:patchlight>)
  set_tests_properties(cli_frames PROPERTIES
                       ENVIRONMENT "PATCHLIGHT_OIIO_MODULE=$<TARGET_FILE:patchlight_oiio>")
endif()
# A frame rendered as shares of its tiles (the hook of samples/render_shared.cpp), pasted.
target_sources(unit_tests PRIVATE tile_share_test.cpp)
# patchlight under mpirun: the same bytes as one process (builds with MPI only).
if(PATCHLIGHT_WITH_MPI)
  add_subdirectory(mpi)
endif()
# Reconstruction filters against OpenImageIO's Filter2D.
target_sources(unit_tests PRIVATE
  filters_test.cpp
)
target_link_libraries(unit_tests PRIVATE PkgConfig::OpenImageIO)  # the oracle: its Filter2D
# Render modes, the illumination model through the renderer, and the error heat map.
target_sources(unit_tests PRIVATE
  modes_test.cpp
)
# The installed package links: cmake --install into <build>/link_test/prefix, then
# samples/link_example, a separate project, built against it with find_package and run.
add_test(NAME install_link_example
         COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${PROJECT_BINARY_DIR} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
                 -DCXX_COMPILER=${CMAKE_CXX_COMPILER} -DBUILD_TYPE=$<CONFIG>
                 -DGENERATOR=${CMAKE_GENERATOR} "-DCXX_FLAGS=${CMAKE_CXX_FLAGS}"
                 "-DLINKER_FLAGS=${CMAKE_EXE_LINKER_FLAGS}"
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/install_link_test.cmake)
set_tests_properties(install_link_example PROPERTIES TIMEOUT 300)
# Images without OpenImageIO at startup: the native PNG writer against OpenImageIO's
# (read back through it), the OpenImageIO module (loading, refusal when missing, a PNG render
# that neither links nor loads OpenImageIO, through the patchlight program), the embedded
# turbo colour map against Google's published colours in a written PNG, and the error heat map
# after the render (its colour bar's text goes through the module).
target_sources(unit_tests PRIVATE
  png_writer_test.cpp
  oiio_module_test.cpp
  turbo_table_test.cpp
  error_map_test.cpp
)
# The EXR writer of the OpenEXR module against OpenImageIO's (read back through it); the test
# points the loader at the build's module (unit_tests is not next to it).
target_sources(unit_tests PRIVATE exr_writer_test.cpp)
target_link_libraries(unit_tests PRIVATE PkgConfig::OpenImageIO ZLIB::ZLIB TBB::tbb)
target_compile_definitions(unit_tests PRIVATE
  PATCHLIGHT_TEST_OIIO_MODULE="$<TARGET_FILE:patchlight_oiio>"
  PATCHLIGHT_TEST_EXR_MODULE="$<TARGET_FILE:patchlight_exr>"
  PATCHLIGHT_TEST_PROGRAM="$<TARGET_FILE:patchlight>")
add_dependencies(unit_tests patchlight patchlight_oiio patchlight_exr)
# CAD files through the OpenCASCADE module, held against OpenCASCADE itself: the test
# links the toolkits directly for its oracle (evaluation and BRepClass_FaceClassifier); the
# program never does. The half-angle axis map of converted circular axes. XDE (names, colours,
# assemblies) read directly for cad_xde_test, and primitives for the assembly writer below.
find_package(OCCT 7.6 REQUIRED COMPONENTS
  TKernel TKMath TKG2d TKG3d TKGeomBase TKGeomAlgo TKBRep TKTopAlgo TKXSBase TKSTEP
  TKIGES TKPrim TKCDF TKLCAF TKXCAF TKXDESTEP TKXDEIGES)
target_sources(unit_tests PRIVATE
  cad_reader_test.cpp
  cad_render_test.cpp
  cad_xde_test.cpp
  cad_mesh_test.cpp
  trim_map_test.cpp
)
target_link_libraries(unit_tests PRIVATE OCCT::OCCT)
target_compile_definitions(unit_tests PRIVATE
  PATCHLIGHT_TEST_CAD_MODULE="$<TARGET_FILE:patchlight_cad>")
add_dependencies(unit_tests patchlight_cad)
# The assembly test files (tests/data/cad/linkage.step, .igs), written by OpenCASCADE's XDE
# writers; built on request only: `cmake --build build --target make_cad_assembly`.
add_executable(make_cad_assembly EXCLUDE_FROM_ALL tools/make_cad_assembly.cpp)
target_link_libraries(make_cad_assembly PRIVATE OCCT::OCCT)
# The render-farm job scripts of samples/cluster: frame chunks and a region grid with its merge,
# byte for byte against unsplit renders; once under a one-node Slurm on 127.0.0.1 (skipped,
# exit 77, when its daemons cannot start; one at a time), once under xargs without a scheduler.
# The script uses python3 to pick free ports and to compare EXRs.
if(Python3_Interpreter_FOUND)
  foreach(farm_mode slurm local)
    add_test(NAME cluster_${farm_mode}
             COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cluster_farm_test.sh ${farm_mode}
                     $<TARGET_FILE:patchlight> ${CMAKE_CURRENT_BINARY_DIR}/cluster_${farm_mode})
    set_tests_properties(cluster_${farm_mode} PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 120
                         ENVIRONMENT "PATCHLIGHT_OIIO_MODULE=$<TARGET_FILE:patchlight_oiio>")
  endforeach()
  set_tests_properties(cluster_slurm PROPERTIES RESOURCE_LOCK slurm)
endif()
