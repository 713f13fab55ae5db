// Gmsh MSH 4.1 (ASCII, binary, both endiannesses, sparse unsorted node tags, physical
// tags) and MEDIT .mesh round trips and reading quirks.
#include "core/errors.h"
#include "io/formats.h"
#include "io/formats_binary.h"
#include "io/read_mesh.h"
#include "test_meshes.h"

#include <cstring>

using namespace ecgtwin;
using namespace ecgtwin::test;

namespace {

void write_to(const std::string& path, const TetMesh& m, bool binary) {
  WriteOptions o;
  o.binary = binary;
  write_mesh(path, m, o);
}

void expect_same(const TetMesh& r, const TetMesh& m) {
  EXPECT_MAT_EQ(r.V, m.V);
  EXPECT_MAT_EQ(r.T, m.T);
  EXPECT_MAT_EQ(r.tag, m.tag);
}

/// Numbers of a tiny MSH 4.1 file: node tags 30, 10, 20, 40 (sparse, unsorted) in two
/// blocks, one tet in volume entity 7 whose physical tag is 42, one boundary triangle.
struct Tiny {
  std::string out;
  bool binary, swap;
  void size(uint64_t v) { binary ? raw(v) : text(std::to_string(v) + " "); }
  void integer(int32_t v) { binary ? raw(v) : text(std::to_string(v) + " "); }
  void real(double v) { binary ? raw(v) : text(std::to_string(v) + " "); }
  template <class T> void raw(T v) {
    if (swap) v = io::byte_swapped(v);
    out.append(reinterpret_cast<const char*>(&v), sizeof v);
  }
  void text(const std::string& s) { out += s; }
  void nl() { if (!binary) out += "\n"; }
  std::string build() {
    text(std::string("$MeshFormat\n4.1 ") + (binary ? "1" : "0") + " 8\n");
    if (binary) { raw(int32_t{1}); text("\n"); }
    text("$EndMeshFormat\n$PhysicalNames\n1\n3 42 \"my heart\"\n$EndPhysicalNames\n");
    text("$Entities\n");
    size(0); size(0); size(1); size(1); nl();
    integer(3); for (int k = 0; k < 6; ++k) real(0); size(0); size(0); nl();
    integer(7); for (int k = 0; k < 6; ++k) real(0); size(1); integer(42); size(0); nl();
    if (binary) text("\n");
    text("$EndEntities\n$Nodes\n");
    size(2); size(4); size(10); size(40); nl();
    integer(3); integer(7); integer(0); size(2); nl();
    size(30); nl(); size(10); nl();
    real(3); real(0); real(0); nl(); real(1); real(0); real(0); nl();
    integer(3); integer(7); integer(0); size(2); nl();
    size(20); nl(); size(40); nl();
    real(2); real(0); real(0); nl(); real(4); real(0); real(0); nl();
    if (binary) text("\n");
    text("$EndNodes\n$Elements\n");
    size(2); size(2); size(1); size(2); nl();
    integer(2); integer(3); integer(2); size(1); nl();
    size(1); size(10); size(20); size(30); nl();
    integer(3); integer(7); integer(4); size(1); nl();
    size(2); size(10); size(20); size(30); size(40); nl();
    if (binary) text("\n");
    text("$EndElements\n$NodeData\n1\n\"ignored\"\n$EndNodeData\n");
    return out;
  }
};

} // namespace

TEST(Gmsh, AsciiAndBinaryRoundTrips) {
  const TetMesh m = tagged_block();
  write_to("g_ascii.msh", m, false);
  write_to("g_bin.msh", m, true);
  expect_same(read_mesh("g_ascii.msh"), m);
  const TetMesh b = read_mesh("g_bin.msh");
  expect_same(b, m);
  write_to("g_bin2.msh", b, true);
  EXPECT_EQ(slurp("g_bin.msh"), slurp("g_bin2.msh")); // bit-identical
  EXPECT_NE(slurp("g_ascii.msh").find("4.1 0 8"), std::string::npos);
}

TEST(Gmsh, SurfaceRoundTrips) {
  const SurfaceMesh s = labelled_surface();
  for (bool binary : {false, true}) {
    WriteOptions o;
    o.binary = binary;
    write_surface("g_surf.msh", s, o);
    const SurfaceMesh r = read_surface("g_surf.msh");
    EXPECT_MAT_EQ(r.V, s.V);
    EXPECT_MAT_EQ(r.F, s.F);
    EXPECT_MAT_EQ(r.label, s.label);
  }
  SurfaceMesh plain = s;
  plain.label.resize(0);
  write_surface("g_plain.msh", plain);
  EXPECT_EQ(read_surface("g_plain.msh").label.size(), 0); // no labels in, none out
}

TEST(Gmsh, SparseTagsPhysicalTagsAndBothEndiannesses) {
  for (int variant = 0; variant < 3; ++variant) {
    Tiny t{"", variant > 0, variant == 2};
    const std::string path = "g_tiny" + std::to_string(variant) + ".msh";
    spit(path, t.build());
    const TetMesh m = read_mesh(path);
    ASSERT_EQ(m.V.rows(), 4) << path;
    // Rows in node-tag order 10, 20, 30, 40 -> x = 1, 2, 3, 4.
    for (int i = 0; i < 4; ++i) EXPECT_EQ(m.V(i, 0), i + 1) << path;
    ASSERT_EQ(m.T.rows(), 1) << path; // the triangle is a boundary element: skipped
    EXPECT_EQ(m.T(0, 0), 0);
    EXPECT_EQ(m.T(0, 3), 3);
    EXPECT_EQ(m.tag(0), 42) << path; // physical tag of entity 7
    EXPECT_THROW(read_surface(path), FormatError); // tetrahedra are refused for a surface
  }
}

TEST(Gmsh, RefusesAndReports) {
  Tiny t{"", false, false};
  std::string text = t.build();
  text.replace(text.find("3 7 4 1"), 7, "3 7 5 1"); // hexahedron type, with 4 nodes given
  spit("g_hex.msh", text);
  try {
    read_mesh("g_hex.msh");
    FAIL();
  } catch (const FormatError& e) {
    EXPECT_NE(std::string(e.what()).find("g_hex.msh:"), std::string::npos) << e.what();
  }
  spit("g_v2.msh", "$MeshFormat\n2.2 0 8\n$EndMeshFormat\n");
  EXPECT_THROW(read_mesh("g_v2.msh"), FormatError);
  spit("g_empty.msh", "");
  EXPECT_THROW(read_mesh("g_empty.msh"), FormatError);
}

TEST(Medit, VolumeAndSurfaceRoundTrips) {
  const TetMesh m = tagged_block();
  write_mesh("md.mesh", m);
  expect_same(read_mesh("md.mesh"), m);
  const SurfaceMesh s = labelled_surface();
  write_surface("md_surf.mesh", s);
  const SurfaceMesh r = read_surface("md_surf.mesh");
  EXPECT_MAT_EQ(r.V, s.V);
  EXPECT_MAT_EQ(r.F, s.F);
  EXPECT_MAT_EQ(r.label, s.label);
}

TEST(Medit, CaseInsensitiveSplitKeywordsAndComments) {
  spit("md_odd.mesh",
       "# a comment\nMESHVERSIONFORMATTED\n1\ndimension\n3\nvertices # four\n4\n"
       "0 0 0 1\n1 0 0 1\n0 1 0 1\n0 0 1 1\nEdges 1\n1 2 0\nCorners 1 1\n"
       "TETRAHEDRA\n1\n1 2 3 4 9\nTriangles\n1\n1 2 3 0\nend\n");
  const TetMesh m = read_mesh("md_odd.mesh");
  ASSERT_EQ(m.T.rows(), 1);
  EXPECT_EQ(m.T(0, 3), 3);
  EXPECT_EQ(m.tag(0), 9);
  EXPECT_EQ(m.V(1, 0), 1.0);
  spit("md_hex.mesh", "MeshVersionFormatted 2 Dimension 3 Vertices 0 Hexahedra 1 1 2 3 4 5 6 7 8 0 End");
  EXPECT_THROW(read_mesh("md_hex.mesh"), FormatError);
  spit("md_ids.mesh", "MeshVersionFormatted 2\nDimension 3\nVertices\n1\n0 0 0 0\nTetrahedra\n1\n1 1 1 1 0\n");
  try {
    read_mesh("md_ids.mesh");
    FAIL();
  } catch (const FormatError& e) {
    EXPECT_NE(std::string(e.what()).find("md_ids.mesh:8:"), std::string::npos) << e.what();
  }
}
