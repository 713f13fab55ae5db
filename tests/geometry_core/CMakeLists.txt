file(GLOB sources CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp")
ecgtwin_add_gtest(test_geometry_core SOURCES ${sources} LIBS ecgtwin::core ecgtwin::io ecgtwin::geometry)
