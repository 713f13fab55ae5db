// openCARP text and binary sets, .lon variants, µm<->mm through read_mesh/write_mesh, .vtx,
// .pts point lists.
#include "core/errors.h"
#include "io/formats.h"
#include "io/read_mesh.h"
#include "io/pts.h"
#include "io/vtx.h"
#include "test_meshes.h"

using namespace ecgtwin;
using namespace ecgtwin::test;

namespace {
WriteOptions text() {
  WriteOptions o;
  o.binary = false;
  return o;
}
} // namespace

TEST(OpenCarp, TextRoundTripIsExact) {
  const TetMesh m = tagged_block();
  io::write_opencarp("oc_text", m, text());
  const TetMesh r = io::read_opencarp("oc_text", false);
  EXPECT_MAT_EQ(r.V, m.V);
  EXPECT_MAT_EQ(r.T, m.T);
  EXPECT_MAT_EQ(r.tag, m.tag);
  EXPECT_MAT_EQ(r.fibre, m.fibre);
  EXPECT_MAT_EQ(r.sheet, m.sheet);
  EXPECT_EQ(slurp("oc_text.lon").substr(0, 2), "2\n");
}

TEST(OpenCarp, FibresOnlyAndNoFibres) {
  TetMesh m = tagged_block();
  m.sheet.resize(0, 3);
  io::write_opencarp("oc_fib", m, text());
  EXPECT_EQ(slurp("oc_fib.lon").substr(0, 2), "1\n");
  TetMesh r = io::read_opencarp("oc_fib", false);
  EXPECT_MAT_EQ(r.fibre, m.fibre);
  EXPECT_EQ(r.sheet.rows(), 0);
  // Without fibres no .lon is written, and a stale one of the same name is removed.
  m.fibre.resize(0, 3);
  io::write_opencarp("oc_fib", m, text());
  EXPECT_FALSE(exists("oc_fib.lon"));
  r = io::read_opencarp("oc_fib", false);
  EXPECT_EQ(r.fibre.rows(), 0);
}

TEST(OpenCarp, LonWithoutCountLine) {
  // openCARP also reads fibre files without the count line: 3 or 6 values per line.
  spit("oc_lon.pts", "4\n0 0 0\n1000 0 0\n0 1000 0\n0 0 1000\n");
  spit("oc_lon.elem", "1\nTt 0 1 2 3 7\n");
  spit("oc_lon.lon", "1 0 0 0 1 0\n");
  TetMesh r = io::read_opencarp("oc_lon", false);
  ASSERT_EQ(r.sheet.rows(), 1);
  EXPECT_EQ(r.sheet(0, 1), 1.0);
  EXPECT_EQ(r.tag(0), 7);
  spit("oc_lon.lon", "0.5 0.5 0\n");
  r = io::read_opencarp("oc_lon", false);
  EXPECT_EQ(r.fibre(0, 0), 0.5);
  EXPECT_EQ(r.sheet.rows(), 0);
  // An element line without a tag gets tag 0 (the tag is optional in openCARP).
  spit("oc_lon.elem", "1\nTt 0 1 2 3\n");
  EXPECT_EQ(io::read_opencarp("oc_lon", false).tag(0), 0);
}

TEST(OpenCarp, BinaryRoundTripIsBitIdentical) {
  const TetMesh m = tagged_block();
  WriteOptions bin;
  bin.binary = true;
  io::write_opencarp("oc_bin", m, bin);
  EXPECT_EQ(slurp("oc_bin.bpts").size(), 1024 + 12 * static_cast<size_t>(m.V.rows()));
  EXPECT_EQ(slurp("oc_bin.belem").size(), 1024 + 24 * static_cast<size_t>(m.T.rows()));
  const TetMesh r = io::read_opencarp("oc_bin", true);
  EXPECT_MAT_EQ(r.V, m.V.cast<float>().cast<double>().eval());
  EXPECT_MAT_EQ(r.T, m.T);
  EXPECT_MAT_EQ(r.tag, m.tag);
  EXPECT_MAT_EQ(r.fibre, m.fibre.cast<float>().cast<double>().eval());
  EXPECT_MAT_EQ(r.sheet, m.sheet.cast<float>().cast<double>().eval());
  io::write_opencarp("oc_bin2", r, bin);
  for (const char* ext : {".bpts", ".belem", ".blon"})
    EXPECT_EQ(slurp(std::string("oc_bin") + ext), slurp(std::string("oc_bin2") + ext)) << ext;
}

TEST(OpenCarp, BinaryRefusesOtherElementTypes) {
  const TetMesh m = tagged_block();
  WriteOptions bin;
  io::write_opencarp("oc_hex", m, bin);
  std::string e = slurp("oc_hex.belem");
  const int32_t hexa = 1;
  std::memcpy(&e[1024], &hexa, 4);
  spit("oc_hex.belem", e);
  try {
    io::read_opencarp("oc_hex", true);
    FAIL() << "hexahedron accepted";
  } catch (const FormatError& err) {
    EXPECT_NE(std::string(err.what()).find("oc_hex.belem: byte 1024: element 0: element type Hx"),
              std::string::npos) << err.what();
  }
}

TEST(OpenCarp, UnitsThroughReadWriteMesh) {
  const TetMesh m = tagged_block();
  write_mesh("oc_units.elem", m, text()); // mm in memory, µm in the file
  const TetMesh raw = io::read_opencarp("oc_units", false);
  EXPECT_TRUE(raw.V.isApprox(m.V * 1000.0, 1e-14));
  EXPECT_NEAR(raw.V(1, 0), (m.V(1, 0)) * 1000.0, 1e-9);
  const TetMesh back = read_mesh("oc_units.pts");
  EXPECT_TRUE(back.V.isApprox(m.V, 1e-14));
  ReadOptions as_mm;
  as_mm.units = "mm"; // --units overrides the format's µm
  EXPECT_TRUE(read_mesh("oc_units.elem", as_mm).V.isApprox(m.V * 1000.0, 1e-14));
}

TEST(OpenCarp, ErrorsNameFileAndLine) {
  spit("oc_bad.pts", "3\n0 0 0\n1 nan 0\n0 1 0\n");
  spit("oc_bad.elem", "1\nTt 0 1 2 3 1\n");
  try {
    io::read_opencarp("oc_bad", false);
    FAIL();
  } catch (const FormatError& e) {
    EXPECT_NE(std::string(e.what()).find("oc_bad.pts:3:"), std::string::npos) << e.what();
  }
  spit("oc_bad.pts", "4\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n");
  spit("oc_bad.elem", "2\nTt 0 1 2 3 1\nTr 0 1 2 1\n");
  EXPECT_THROW(io::read_opencarp("oc_bad", false), FormatError);
  spit("oc_bad.elem", "1\nTt 0 1 2 4 1\n");
  EXPECT_THROW(io::read_opencarp("oc_bad", false), FormatError);
  spit("oc_bad.elem", "1\nTt 0 1 1 3 1\n");
  EXPECT_THROW(io::read_opencarp("oc_bad", false), FormatError);
  spit("oc_bad.elem", "99999999\nTt 0 1 2 3 1\n"); // count larger than the file can hold
  EXPECT_THROW(io::read_opencarp("oc_bad", false), FormatError);
}

TEST(Vtx, RoundTripAndValidation) {
  VertexList v;
  v.ids = {3, 0, 7};
  v.domain = "intra";
  write_vtx("stim.vtx", v, 8);
  EXPECT_EQ(slurp("stim.vtx"), "3\nintra\n3\n0\n7\n");
  const VertexList r = read_vtx("stim.vtx", 8);
  EXPECT_EQ(r.ids, v.ids);
  EXPECT_EQ(r.domain, "intra");
  EXPECT_THROW(read_vtx("stim.vtx", 7), FormatError); // id 7 out of range
  EXPECT_THROW(write_vtx("stim2.vtx", v, 7), UsageError);
  EXPECT_FALSE(exists("stim2.vtx"));
  spit("bad.vtx", "2\nboth\n1\n2\n");
  EXPECT_THROW(read_vtx("bad.vtx"), FormatError);
  spit("bad.vtx", "3\nextra\n1\n2\n");
  EXPECT_THROW(read_vtx("bad.vtx"), FormatError);
}

// read_pts returns the file's numbers: the points of the openCARP mesh reader (a second
// reader of the same file) on the .pts that write_mesh writes in µm, and refuses what
// that reader refuses, naming file and line.
TEST(Pts, PointListsAsTheMeshReaderReadsThem) {
  const TetMesh m = tagged_block();
  write_mesh("pts_list.elem", m, text());
  const Points p = read_pts("pts_list.pts");
  EXPECT_MAT_EQ(p, io::read_opencarp("pts_list", false).V);
  EXPECT_TRUE(p.isApprox(m.V * 1000.0, 1e-14));
  spit("pts_empty.pts", "0\n");
  EXPECT_EQ(read_pts("pts_empty.pts").rows(), 0);
  for (const char* text : {"3\n0 0 0\n1 nan 0\n0 1 0\n", "3\n0 0 0\n1 x 0\n0 1 0\n",
                           "3\n0 0 0\n1 1e999 0\n0 1 0\n", "3\n0 0 0\n1 0 0\n0 1 0\n7\n",
                           "4\n0 0 0\n1 0 0\n0 1 0\n", "-1\n", "2.5\n0 0 0\n"}) {
    spit("pts_bad.pts", text);
    try {
      read_pts("pts_bad.pts");
      ADD_FAILURE() << text << " was accepted";
    } catch (const FormatError& e) {
      EXPECT_EQ(std::string(e.what()).rfind("pts_bad.pts:", 0), 0u) << e.what();
    }
  }
}
