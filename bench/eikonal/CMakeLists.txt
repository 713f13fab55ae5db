# Eikonal benchmarks: point-source accuracy and speed on a block, the layered slab against
# Fermat's principle (eikonal_fermat), speed on a heart (JSON on stdout), and
# the side-by-side comparison with fim-python (compare_fim_python.py, see docs/forward_eikonal.md).
add_executable(eikonal_block eikonal_block.cpp)
target_link_libraries(eikonal_block PRIVATE ecgtwin::forward nlohmann_json::nlohmann_json TBB::tbb)
add_executable(eikonal_order eikonal_order.cpp)
target_link_libraries(eikonal_order PRIVATE ecgtwin::forward nlohmann_json::nlohmann_json TBB::tbb)
add_executable(eikonal_fronts eikonal_fronts.cpp)
target_link_libraries(eikonal_fronts PRIVATE ecgtwin::forward nlohmann_json::nlohmann_json TBB::tbb)
add_executable(eikonal_layers eikonal_layers.cpp)
target_link_libraries(eikonal_layers PRIVATE ecgtwin::forward nlohmann_json::nlohmann_json TBB::tbb)
add_executable(eikonal_heart eikonal_heart.cpp)
target_link_libraries(eikonal_heart PRIVATE ecgtwin::forward ecgtwin::core ecgtwin::io ecgtwin::geometry nlohmann_json::nlohmann_json TBB::tbb)
add_executable(eikonal_fermat eikonal_fermat.cpp)
target_link_libraries(eikonal_fermat PRIVATE ecgtwin::forward nlohmann_json::nlohmann_json TBB::tbb)
