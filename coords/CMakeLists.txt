# Universal torso coordinates, electrode placement and perturbation (Embree ray casts).
ecgtwin_library(coords
  SOURCES
   electrode_sets.cpp electrodes.cpp layout_io.cpp nearest_node.cpp perturb.cpp
   ray_cast.cpp sections.cpp skin.cpp utc.cpp utc_io.cpp
  PUBLIC ecgtwin::core ecgtwin::io ecgtwin::geometry
  PRIVATE embree TBB::tbb)
