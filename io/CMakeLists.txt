# Every file format: meshes and surfaces (VTK legacy and XML, openCARP, Gmsh, Medit,
# assimp's surface formats), vertex lists (.vtx, .pts) and the forward model's arrays
# (.igb, .npy, .dat), dispatched by extension in read_mesh.cpp. It uses core only.
ecgtwin_library(io
  SOURCES
    assimp_surface.cpp dat.cpp formats_text.cpp gmsh.cpp gmsh_read.cpp igb.cpp medit.cpp
    npy.cpp opencarp.cpp opencarp_binary.cpp pts.cpp read_mesh.cpp vtk_common.cpp
    vtk_legacy.cpp vtk_legacy_write.cpp vtk_xml.cpp vtk_xml_codec.cpp vtk_xml_dom.cpp
    vtk_xml_read.cpp vtx.cpp
  PUBLIC ecgtwin::core
  PRIVATE TBB::tbb ZLIB::ZLIB assimp::assimp)
