# analysis/: readers, filters, R peaks, beats, comparison metrics (issue 9).
ecgtwin_add_gtest(analysis_unit
  SOURCES test_filters.cpp test_wfdb.cpp test_metrics.cpp test_beats.cpp test_fiducial.cpp test_real_records.cpp
  LIBS ecgtwin::analysis)
ecgtwin_add_python_test(NAME analysis_filters_vs_scipy SCRIPT ${CMAKE_CURRENT_SOURCE_DIR}/filters_vs_scipy.py)
ecgtwin_add_python_test(NAME analysis_cli SCRIPT ${CMAKE_CURRENT_SOURCE_DIR}/cli_beats_compare.py)
