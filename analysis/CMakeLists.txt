# Recordings (WFDB, ECG CSV), filters, R peaks, beats, comparison metrics. core is
# PUBLIC: callers catch its typed errors (core/errors.h).
ecgtwin_library(analysis
  SOURCES
   beats.cpp beats_io.cpp compare.cpp ecg.cpp ecg_csv.cpp
   ecg_filter.cpp lead_checks.cpp r_peaks.cpp sos_filter.cpp sos_run.cpp
   wfdb.cpp wfdb_annotations.cpp wfdb_signals.cpp
  PUBLIC ecgtwin::core ecgtwin::signal Eigen3::Eigen nlohmann_json::nlohmann_json)
