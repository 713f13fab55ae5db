# Mesh formats of the `formats` work: openCARP, .vtx, Gmsh, MEDIT, assimp surfaces; the
# meshio external-client test; and the bounded fuzz run (label "fuzz").
file(GLOB sources CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp")
ecgtwin_add_gtest(test_io_formats SOURCES ${sources} LIBS ecgtwin::core ecgtwin::io ecgtwin::geometry)

# A small converter of our own for the external-client test (independent of the CLI).
add_executable(io_formats_tool io_formats_tool.cpp)
target_link_libraries(io_formats_tool PRIVATE ecgtwin::core ecgtwin::io ecgtwin::geometry)
ecgtwin_add_python_test(NAME io_formats_meshio
  SCRIPT "${CMAKE_CURRENT_SOURCE_DIR}/meshio_client.py" ARGS $<TARGET_FILE:io_formats_tool>)

# Bounded fuzz run of every reader (fuzz/run.sh: its own clang+ASan/UBSan build in
# build/fuzz, 20 s per target, two targets at a time). Label "fuzz": `ctest -LE fuzz`
# leaves it out.
add_test(NAME fuzz_readers COMMAND bash "${PROJECT_SOURCE_DIR}/fuzz/run.sh" 20)
set_tests_properties(fuzz_readers PROPERTIES TIMEOUT 1500 LABELS fuzz)
