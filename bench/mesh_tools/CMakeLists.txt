# Mesh tools throughput on a generated block (not run by ctest):
#   bench_mesh_tools --benchmark_counters_tabular=true   (ECGTWIN_BENCH_N cubes per side, default 60)
add_executable(bench_mesh_tools bench_mesh_tools.cpp)
target_link_libraries(bench_mesh_tools PRIVATE ecgtwin::core ecgtwin::io ecgtwin::geometry benchmark::benchmark)
