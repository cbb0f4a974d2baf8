# libFuzzer targets for the readers of user files (clang only; see cmake/Fuzzing.cmake,
# which instruments every library for coverage and ASan/UBSan before they are added).
# They are built in the sanitizer build (CMakePresets.json "sanitize"), beside the unit tests:
#   build/sanitize/fuzz/fuzz_bpt_reader fuzz/corpus/bpt -max_total_time=60
# `make fuzz` runs each for FUZZ_SECONDS; `make fuzz-smoke` for 30 s (fuzz/run_fuzzers.sh).
foreach(reader bpt_reader obj_cage_reader obj_freeform_reader scene_file)
  add_executable(fuzz_${reader} fuzz_${reader}.cpp)
  target_link_options(fuzz_${reader} PRIVATE -fsanitize=fuzzer)
  target_link_libraries(fuzz_${reader} PRIVATE patchlight_root patchlight_warnings)
endforeach()
target_link_libraries(fuzz_bpt_reader PRIVATE surfaces)
target_link_libraries(fuzz_obj_cage_reader PRIVATE surfaces)
target_link_libraries(fuzz_obj_freeform_reader PRIVATE surfaces)
# The scene reader is part of the render library: a scene's camera animation is checked by
# resolving it (render/scene/camera_path.h), which frames the scene as Render does.
target_link_libraries(fuzz_scene_file PRIVATE render nlohmann_json::nlohmann_json glm::glm)
