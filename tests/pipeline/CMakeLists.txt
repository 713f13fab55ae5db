# The study pipelines on the tiny model (reduced sets) and the report in headless Chromium.
ecgtwin_add_python_test(NAME pipeline_make_tiny SCRIPT "${CMAKE_CURRENT_SOURCE_DIR}/make_tiny.py")
set_tests_properties(pipeline_make_tiny PROPERTIES TIMEOUT 300)
