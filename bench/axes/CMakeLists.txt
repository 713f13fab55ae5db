# Benchmarks of issue 4: transform of a 5M-tet heart, clearance queries; issue 21: the axes
# (with the openings' plane search) of a biventricular heart cut at the base. Run:
#   ninja -C build bench_axes && build/bench/axes/bench_axes
add_executable(bench_axes bench_axes.cpp)
target_link_libraries(bench_axes PRIVATE benchmark::benchmark ecgtwin::core ecgtwin::io ecgtwin::geometry)
# The generated biventricular heart of the long-axis tests.
target_include_directories(bench_axes PRIVATE "${PROJECT_SOURCE_DIR}/tests/axes")
