# Halo carving and halo remeshing (issue 5). The gtests run the whole chain on a synthetic
# heart-in-box model; the python tests run the CLI on a synthetic heart-in-torso model
# (synthetic.py: the committed sample meshes/tiny.vtu has no room for a halo) and read the
# results with meshio.
ecgtwin_add_gtest(test_remesh SOURCES remesh_test.cpp LIBS ecgtwin::remesh)
ecgtwin_add_python_test(NAME remesh_pipeline SCRIPT "${CMAKE_CURRENT_SOURCE_DIR}/pipeline_test.py")
ecgtwin_add_python_test(NAME remesh_robustness SCRIPT "${CMAKE_CURRENT_SOURCE_DIR}/robustness_test.py")
ecgtwin_add_gtest(test_optimize SOURCES optimize_test.cpp LIBS ecgtwin::remesh TBB::tbb)
ecgtwin_add_python_test(NAME remesh_morph SCRIPT "${CMAKE_CURRENT_SOURCE_DIR}/morph_test.py")
