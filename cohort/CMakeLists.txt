# Cohort planning: the variants of a reference heart (study, grid, Sobol, Latin hypercube,
# Saltelli designs), their clearances, plan.json and the Makefile text of the cohort. It
# uses geometry's axes, transformations and clearance, nothing else.
ecgtwin_library(cohort
  SOURCES cohort.cpp sobol.cpp
  PUBLIC ecgtwin::core ecgtwin::geometry Eigen3::Eigen
  PRIVATE nlohmann_json::nlohmann_json)
