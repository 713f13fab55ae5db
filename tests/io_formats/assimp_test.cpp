// STL (ASCII/binary), OBJ, PLY (ASCII/binary), OFF through assimp: round trips (vertices in
// first-use order, float32 coordinates: what these formats and assimp keep) and refusals.
#include "core/errors.h"
#include "io/read_mesh.h"
#include "test_meshes.h"

using namespace ecgtwin;
using namespace ecgtwin::test;

TEST(Assimp, RoundTripsOfEveryFormat) {
  const SurfaceMesh s = canonical_float(labelled_surface());
  struct Case { const char* path; bool binary; };
  for (const Case c : {Case{"a_ascii.stl", false}, Case{"a_bin.stl", true}, Case{"a.obj", false},
                       Case{"a_ascii.ply", false}, Case{"a_bin.ply", true}, Case{"a.off", false}}) {
    WriteOptions o;
    o.binary = c.binary;
    write_surface(c.path, s, o);
    const SurfaceMesh r = read_surface(c.path);
    EXPECT_MAT_EQ(r.V, s.V);
    EXPECT_MAT_EQ(r.F, s.F);
    EXPECT_EQ(r.label.size(), 0) << c.path; // labels are not stored by these formats
    if (c.binary) {
      write_surface(std::string("again_") + c.path, r, o);
      EXPECT_EQ(slurp(c.path), slurp(std::string("again_") + c.path)) << c.path;
    }
  }
  EXPECT_EQ(slurp("a_bin.stl").size(), 84 + 50 * static_cast<size_t>(s.F.rows()));
  EXPECT_EQ(slurp("a_ascii.stl").substr(0, 5), "solid");
}

TEST(Assimp, RefusesNonTrianglesAndReportsErrors) {
  spit("quad.off", "OFF\n4 1 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n4 0 1 2 3\n");
  try {
    read_surface("quad.off");
    FAIL() << "quad accepted";
  } catch (const FormatError& e) {
    EXPECT_NE(std::string(e.what()).find("quad.off"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("only triangles"), std::string::npos) << e.what();
  }
  spit("empty.stl", "");
  EXPECT_THROW(read_surface("empty.stl"), FormatError);
  spit("garbage.ply", "ply\nformat ascii 1.0\nelement vertex 99\nend_header\n1 2\n");
  EXPECT_THROW(read_surface("garbage.ply"), FormatError);
}
