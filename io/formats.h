#pragma once
/// Per-format reader/writer pairs behind read_mesh/write_mesh. Each reads and writes the
/// numbers as the file stores them (no unit conversion: read_mesh does that), validates
/// everything it reads (counts, ids in range, finite numbers) and throws FormatError with
/// file and line (text) or byte offset (binary). Writers write to the stream they are
/// given; read_mesh/write_mesh wrap them in an AtomicFile. Each pair lives in its own
/// file io/<format>.cpp.
#include "io/read_mesh.h"

#include <ostream>
#include <string>

namespace ecgtwin::io {

// VTK XML (vtk_xml.cpp): ASCII, base64 inline binary, raw appended, zlib.
TetMesh read_vtu(const std::string& path);
SurfaceMesh read_vtp(const std::string& path);
void write_vtu(std::ostream& os, const TetMesh& mesh, const WriteOptions& options);
void write_vtp(std::ostream& os, const SurfaceMesh& mesh, const WriteOptions& options);

// VTK legacy (vtk_legacy.cpp): ASCII and binary (big-endian), UNSTRUCTURED_GRID and
// POLYDATA.
TetMesh read_vtk(const std::string& path);
SurfaceMesh read_vtk_surface(const std::string& path);
void write_vtk(std::ostream& os, const TetMesh& mesh, const WriteOptions& options);
void write_vtk_surface(std::ostream& os, const SurfaceMesh& mesh, const WriteOptions& options);

// openCARP (opencarp.cpp): base.pts/.elem/.lon text, base.bpts/.belem binary. `base` is
// the path without extension; the .lon file is optional on read. Writes all files of
// the set atomically.
TetMesh read_opencarp(const std::string& base, bool binary);
void write_opencarp(const std::string& base, const TetMesh& mesh, const WriteOptions& options);

// Gmsh MSH 4.1 (gmsh.cpp): ASCII and binary; physical tags are tissue tags.
TetMesh read_msh(const std::string& path);
SurfaceMesh read_msh_surface(const std::string& path);
void write_msh(std::ostream& os, const TetMesh& mesh, const WriteOptions& options);
void write_msh_surface(std::ostream& os, const SurfaceMesh& mesh, const WriteOptions& options);

// MEDIT .mesh (medit.cpp): ASCII; tetra references are tissue tags.
TetMesh read_medit(const std::string& path);
SurfaceMesh read_medit_surface(const std::string& path);
void write_medit(std::ostream& os, const TetMesh& mesh, const WriteOptions& options);
void write_medit_surface(std::ostream& os, const SurfaceMesh& mesh, const WriteOptions& options);

// STL, OBJ, PLY, OFF through assimp (assimp_surface.cpp).
SurfaceMesh read_assimp(const std::string& path);
/// `ext` ("stl", "obj", "ply", "off") picks the exporter; written via ExportToBlob.
void write_assimp(std::ostream& os, const std::string& ext, const SurfaceMesh& mesh,
                  const WriteOptions& options);

} // namespace ecgtwin::io
