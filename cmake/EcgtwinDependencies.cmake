# Every third-party dependency, found once; all come from Debian 12 packages
# (scripts/debian-packages.txt).
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(TBB REQUIRED)
find_package(ZLIB REQUIRED)
find_package(assimp REQUIRED)
find_package(embree 3 REQUIRED)
find_package(CGAL 5.5 REQUIRED)
find_package(Threads REQUIRED)

# CHOLMOD: SuiteSparse::CHOLMOD, also used by the installed package config.
include("${CMAKE_CURRENT_LIST_DIR}/EcgtwinFindCholmod.cmake")
