# Google Benchmark: timing lives here, never in ctest asserts.
find_package(benchmark REQUIRED)
add_executable(patchlight_bench)
target_sources(patchlight_bench PRIVATE
  eval_bench.cpp
  dice_bench.cpp
  render_bench.cpp
  trim_bench.cpp
  peak_bench.cpp  # the core's peak flop/s (docs/performance.md); AVX-512/AVX2 by target attributes
)
target_link_libraries(patchlight_bench PRIVATE render surfaces shading benchmark::benchmark_main
                      hwy::hwy patchlight_warnings)

# The per-tile cost map behind bench/scaling_sim.py (docs/cluster.md, "Scaling"): CSV out.
add_executable(patchlight_tile_costs tile_costs.cpp)
target_link_libraries(patchlight_tile_costs PRIVATE render surfaces shading patchlight_warnings)
