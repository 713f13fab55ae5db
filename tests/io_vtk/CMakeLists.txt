# VTK-family mesh I/O (io/vtk_*): round trips, error messages, files written by
# meshio and VTK, and meshio/VTK reading ours.
file(GLOB sources CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp")
ecgtwin_add_gtest(test_io_vtk SOURCES ${sources} LIBS ecgtwin::core ecgtwin::io ecgtwin::geometry)

# A converter with the VTK writer options (ASCII, zlib), for the external-client test;
# `ecgtwin convert` is used as well once it exists.
add_executable(io_vtk_convert vtk_convert_tool.cpp)
target_link_libraries(io_vtk_convert PRIVATE ecgtwin::core ecgtwin::io ecgtwin::geometry)


ecgtwin_add_python_test(NAME io_vtk_external_clients
  SCRIPT "${CMAKE_CURRENT_SOURCE_DIR}/external_clients.py"
  ARGS "$<TARGET_FILE:io_vtk_convert>")
