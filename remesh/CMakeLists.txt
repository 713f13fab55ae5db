# ecgtwin::remesh: halo carving (ecgtwin halo) and per-variant halo remeshing (ecgtwin
# remesh) with Gmsh (initial tetrahedralisation) and CGAL (tetrahedral remeshing).
find_path(GMSH_INCLUDE_DIR gmsh.h REQUIRED)
find_library(GMSH_LIBRARY gmsh REQUIRED)
ecgtwin_library(remesh LIBS ecgtwin::geometry CGAL::CGAL SuiteSparse::CHOLMOD ${GMSH_LIBRARY})
target_include_directories(ecgtwin_remesh SYSTEM PUBLIC "${GMSH_INCLUDE_DIR}")
