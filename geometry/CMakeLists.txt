# Geometry proper: tag tables, boundaries and defects, quality, hashes and reports,
# submeshes, axes and transformations, clearance, test blocks. It uses core and io.
ecgtwin_library(geometry
  SOURCES
    axes.cpp axes_long_axis.cpp boundary.cpp clearance.cpp make_block.cpp mesh_defects.cpp
    mesh_hash.cpp mesh_quality.cpp mesh_report.cpp submesh.cpp tag_table.cpp transform.cpp
  PUBLIC ecgtwin::core Eigen3::Eigen nlohmann_json::nlohmann_json
  PRIVATE ecgtwin::io TBB::tbb CGAL::CGAL)
