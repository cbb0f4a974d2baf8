# Google Benchmark: timing lives here, never in ctest asserts.
find_package(benchmark REQUIRED)
add_executable(patchlight_bench)
target_sources(patchlight_bench PRIVATE
  eval_bench.cpp
  dice_bench.cpp
  render_bench.cpp
  trim_bench.cpp
  cad_bench.cpp  # CAD parts: load and render against OpenCASCADE's BRepMesh alone
  peak_bench.cpp  # the core's peak flop/s (docs/performance.md); AVX-512/AVX2 by target attributes
)
target_link_libraries(patchlight_bench PRIVATE render surfaces shading benchmark::benchmark_main
                      patchlight_hwy patchlight_warnings)
target_compile_definitions(patchlight_bench PRIVATE
  PATCHLIGHT_BENCH_DATA_DIR="${PROJECT_SOURCE_DIR}/tests/data"
  PATCHLIGHT_BENCH_CAD_MODULE="$<TARGET_FILE:patchlight_cad>")
add_dependencies(patchlight_bench patchlight_cad)

# The per-tile cost map behind bench/scaling_sim.py (docs/cluster.md, "Scaling"): CSV out.
add_executable(patchlight_tile_costs tile_costs.cpp)
target_link_libraries(patchlight_tile_costs PRIVATE render surfaces shading patchlight_warnings)

# bench/two_cores.py end to end, one small set: it keeps up with the benchmark's output and the
# program's flags. What it measures is not asserted (timings are never ctest asserts).
find_package(Python3 COMPONENTS Interpreter)
if(Python3_Interpreter_FOUND)
  add_test(NAME bench_two_cores_script
           COMMAND Python3::Interpreter ${CMAKE_CURRENT_SOURCE_DIR}/two_cores.py --sets 1 --runs 1
                   --size 64x36 --patchlight $<TARGET_FILE:patchlight>
                   --bench $<TARGET_FILE:patchlight_bench>)
  set_tests_properties(bench_two_cores_script PROPERTIES
                       PASS_REGULAR_EXPRESSION "medians of the sets: ceiling [0-9.]+x, render [0-9.]+x")
endif()
