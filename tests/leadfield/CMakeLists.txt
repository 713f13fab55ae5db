file(GLOB sources CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp")
ecgtwin_add_gtest(test_leadfield SOURCES ${sources} LIBS ecgtwin::forward)
ecgtwin_add_python_test(NAME ecg_pipeline_tiny SCRIPT "${CMAKE_CURRENT_SOURCE_DIR}/ecg_pipeline.py")
ecgtwin_add_python_test(NAME leadfield_solvers_tiny SCRIPT "${CMAKE_CURRENT_SOURCE_DIR}/leadfield_solvers.py")
