# VTU read/write throughput against meshio: see vtu_vs_meshio.py.
add_executable(bench_io_make_block make_block_vtu.cpp)
target_link_libraries(bench_io_make_block PRIVATE ecgtwin::core ecgtwin::io ecgtwin::geometry)
add_executable(bench_io_read_write read_write.cpp)
target_link_libraries(bench_io_read_write PRIVATE ecgtwin::core ecgtwin::io ecgtwin::geometry)
