# The patchlight command-line program.
add_executable(patchlight)
target_sources(patchlight PRIVATE
  patchlight_main.cpp
  cli_render.cpp
  cli_render_args.cpp
  cli_cad_mesh.cpp
  cli_frames.cpp
  cli_cad_colors.cpp
  cli_shorthands.cpp
  cli_eval.cpp
  cli_info.cpp
  cli_model.cpp
  cli_region.cpp
  cli_merge.cpp
  progress_bar.cpp
)
# Under mpirun the ranks share a frame's tiles and a study's cells (samples/mpi_session.h);
# without MPI the same header is implemented for one process.
target_sources(patchlight PRIVATE render_shared.cpp study_shared.cpp allowed_cores.cpp)
# MPI itself is in patchlight_mpi.so (samples/mpi_module.h), loaded only when an MPI launcher
# started the process: the program links no MPI library, whose loading would cost every run
# 2.5-3.5 ms. A MODULE like patchlight_oiio, next to the program in the build tree.
if(PATCHLIGHT_WITH_MPI)
  target_sources(patchlight PRIVATE mpi_session.cpp)
  add_library(patchlight_mpi MODULE mpi/mpi_module_impl.cpp)
  target_link_libraries(patchlight_mpi PRIVATE patchlight_root patchlight_warnings MPI::MPI_CXX
                        Threads::Threads)
  set_target_properties(patchlight_mpi PROPERTIES
    PREFIX ""
    OUTPUT_NAME patchlight_mpi
    LIBRARY_OUTPUT_DIRECTORY "${PROJECT_BINARY_DIR}"
    CXX_VISIBILITY_PRESET hidden
    VISIBILITY_INLINES_HIDDEN ON)
  add_dependencies(patchlight patchlight_mpi)
else()
  target_sources(patchlight PRIVATE mpi_session_none.cpp)
endif()
# patchlight study: normal-accuracy studies.
target_sources(patchlight PRIVATE cli_study.cpp)
target_link_libraries(patchlight PRIVATE render surfaces shading CLI11::CLI11 patchlight_warnings)
# The program lands at the top of the build tree: build/release/patchlight.
set_target_properties(patchlight PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${PROJECT_BINARY_DIR}")
