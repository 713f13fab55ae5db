# Lead-field benchmarks (JSON on stdout): set-up and 9 solves on a ~1M-node block model,
# a 600 ms ECG from the lead weights vs one forward solve per sample (bench_leadfield.cpp),
# the six tissue removals on a model (tissue_removal.py), and the electrode experiment's
# sets in one call vs separate calls and bspm per solver (sets_and_bspm.py). See
# docs/forward_leadfield.md.
add_executable(bench_leadfield bench_leadfield.cpp)
target_link_libraries(bench_leadfield PRIVATE ecgtwin::forward nlohmann_json::nlohmann_json TBB::tbb)
# The shortcuts (looser AMG tolerance, warm starts of tissue removals) against the full
# solve on a model file: ECG error per lead, CG iterations, CPU (docs/forward_leadfield.md).
add_executable(bench_shortcuts bench_shortcuts.cpp)
target_link_libraries(bench_shortcuts PRIVATE ecgtwin::forward nlohmann_json::nlohmann_json)
# The share of a variant's lead-field CPU that the outer cells' assembly takes (what
# reusing it across anatomy variants could save; docs/forward_leadfield.md).
add_executable(bench_outer_share bench_outer_share.cpp)
target_link_libraries(bench_outer_share PRIVATE ecgtwin::forward nlohmann_json::nlohmann_json TBB::tbb)
