# The patchlight command-line program.
add_executable(patchlight)
target_sources(patchlight PRIVATE
  patchlight_main.cpp
  cli_render.cpp
  cli_cad_mesh.cpp
  cli_frames.cpp
  cli_cad_colors.cpp
  cli_shorthands.cpp
  cli_eval.cpp
  cli_info.cpp
  cli_model.cpp
  progress_bar.cpp
)
# patchlight study: normal-accuracy studies.
target_sources(patchlight PRIVATE cli_study.cpp)
target_link_libraries(patchlight PRIVATE render surfaces shading CLI11::CLI11 patchlight_warnings)
# The program lands at the top of the build tree: build/release/patchlight.
set_target_properties(patchlight PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${PROJECT_BINARY_DIR}")
