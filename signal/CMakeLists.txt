# The ECG type shared by forward/ (which computes ECGs) and analysis/ (which reads and
# compares them): the lead names and their canonical spelling. core is PUBLIC, as for
# every library: its typed errors (core/errors.h) are what callers catch.
ecgtwin_library(signal
  SOURCES ecg.cpp
  PUBLIC ecgtwin::core Eigen3::Eigen)
