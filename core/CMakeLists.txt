# The shared vocabulary at the bottom of the layers: the mesh model, the typed errors,
# atomic file writing, the typed JSON reader, number parsing, huge-page advice and the
# process start-up routine. It uses no other ecgtwin library.
ecgtwin_library(core
  SOURCES
    atomic_file.cpp errors.cpp huge_pages.cpp json_file.cpp mesh.cpp parse_number.cpp
    process.cpp
  PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json)
