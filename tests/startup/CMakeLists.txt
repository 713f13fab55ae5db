# The binary loads at start-up only what every verb needs; Gmsh, CHOLMOD and the AMG
# module are opened on first use (docs/architecture.md). Timings: bench/startup/.
ecgtwin_add_python_test(NAME startup_on_demand_libraries SCRIPT "${CMAKE_CURRENT_SOURCE_DIR}/on_demand.py")
ecgtwin_add_python_test(NAME startup_huge_pages SCRIPT "${CMAKE_CURRENT_SOURCE_DIR}/huge_pages.py")
