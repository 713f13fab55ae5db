// Round trips through every VTK variant we write (VTU/VTP binary, zlib, ASCII; legacy
// VTK binary and ASCII): every array must come back bit-identical.
#include "io/read_mesh.h"
#include "geometry/make_block.h"
#include "core/atomic_file.h"

#include <gtest/gtest.h>

#include <tbb/global_control.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <random>

namespace ecgtwin {
namespace {

TetMesh sample_mesh() {
  BlockOptions o;
  o.nx = 4;
  o.ny = 3;
  o.nz = 2;
  o.size = {1.7, 2.3, 0.9};
  o.origin = {-0.3, 1e-7, 12.5};
  TetMesh m = make_block(o);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1, 1);
  for (Eigen::Index i = 0; i < m.V.size(); ++i) m.V.data()[i] += 1e-3 * u(rng); // not round
  const auto nt = m.T.rows();
  m.fibre.resize(nt, 3);
  m.sheet.resize(nt, 3);
  for (Eigen::Index t = 0; t < nt; ++t) {
    m.tag(t) = int(t % 5) - 1; // includes -1 and 0
    Eigen::Vector3d f(u(rng), u(rng), u(rng)), s(u(rng), u(rng), u(rng));
    m.fibre.row(t) = f.normalized();
    m.sheet.row(t) = (s - s.dot(f.normalized()) * f.normalized()).normalized();
  }
  DataArray w(nt, 1), pd(m.V.rows(), 3), ps(m.V.rows(), 1);
  for (Eigen::Index i = 0; i < w.size(); ++i) w.data()[i] = u(rng) * 1e300;
  for (Eigen::Index i = 0; i < pd.size(); ++i) pd.data()[i] = u(rng) / 3;
  for (Eigen::Index i = 0; i < ps.size(); ++i) ps.data()[i] = std::ldexp(u(rng), -1060); // subnormal
  m.cell_data["weight w"] = w;
  m.point_data["grad"] = pd;
  m.point_data["phi"] = ps;
  return m;
}

SurfaceMesh sample_surface() {
  const TetMesh t = sample_mesh();
  SurfaceMesh s;
  s.V = t.V;
  s.F = t.T.leftCols(3);
  s.label = t.tag;
  s.point_data = t.point_data;
  s.cell_data = t.cell_data;
  return s;
}

void expect_same_arrays(const DataArrays& a, const DataArrays& b) {
  ASSERT_EQ(a.size(), b.size());
  for (const auto& [name, x] : a) {
    ASSERT_TRUE(b.count(name)) << name;
    EXPECT_TRUE(x == b.at(name)) << name; // exact, bit for bit (no NaNs here)
  }
}

struct Variant {
  const char* ext;
  bool binary, compress;
};

// Readable, stable test names ("vtu_binary_zlib") instead of the bytes of the struct.
std::string variant_name(const ::testing::TestParamInfo<Variant>& info) {
  return std::string(info.param.ext) + (info.param.binary ? "_binary" : "_ascii") +
         (info.param.compress ? "_zlib" : "");
}

class VolumeRoundTrip : public ::testing::TestWithParam<Variant> {};

TEST_P(VolumeRoundTrip, ArraysBitIdentical) {
  const Variant v = GetParam();
  const TetMesh m = sample_mesh();
  const std::string path = std::string("rt_vol_") + (v.binary ? "b" : "a") +
                           (v.compress ? "z" : "") + "." + v.ext;
  WriteOptions o;
  o.binary = v.binary;
  o.compress = v.compress;
  write_mesh(path, m, o);
  const TetMesh r = read_mesh(path);
  EXPECT_TRUE(r.V == m.V);
  EXPECT_TRUE(r.T == m.T);
  EXPECT_TRUE(r.tag == m.tag);
  EXPECT_TRUE(r.fibre == m.fibre);
  EXPECT_TRUE(r.sheet == m.sheet);
  expect_same_arrays(r.point_data, m.point_data);
  expect_same_arrays(r.cell_data, m.cell_data);
}

INSTANTIATE_TEST_SUITE_P(Vtk, VolumeRoundTrip,
                         ::testing::Values(Variant{"vtu", true, false}, Variant{"vtu", true, true},
                                           Variant{"vtu", false, false}, Variant{"vtk", true, false},
                                           Variant{"vtk", false, false}),
                         variant_name);

class SurfaceRoundTrip : public ::testing::TestWithParam<Variant> {};

TEST_P(SurfaceRoundTrip, ArraysBitIdentical) {
  const Variant v = GetParam();
  const SurfaceMesh m = sample_surface();
  const std::string path = std::string("rt_surf_") + (v.binary ? "b" : "a") +
                           (v.compress ? "z" : "") + "." + v.ext;
  WriteOptions o;
  o.binary = v.binary;
  o.compress = v.compress;
  write_surface(path, m, o);
  const SurfaceMesh r = read_surface(path);
  EXPECT_TRUE(r.V == m.V);
  EXPECT_TRUE(r.F == m.F);
  EXPECT_TRUE(r.label == m.label);
  expect_same_arrays(r.point_data, m.point_data);
  expect_same_arrays(r.cell_data, m.cell_data);
}

INSTANTIATE_TEST_SUITE_P(Vtk, SurfaceRoundTrip,
                         ::testing::Values(Variant{"vtp", true, false}, Variant{"vtp", true, true},
                                           Variant{"vtp", false, false}, Variant{"vtk", true, false},
                                           Variant{"vtk", false, false}),
                         variant_name);

TEST(VtkRoundTrip, EmptyAndUntaggedMeshes) {
  TetMesh m = make_block({});
  m.tag.setZero();
  for (const char* path : {"rt_plain.vtu", "rt_plain.vtk"}) {
    write_mesh(path, m);
    const TetMesh r = read_mesh(path);
    EXPECT_TRUE(r.T == m.T) << path;
    EXPECT_EQ(r.fibre.rows(), 0) << path;
    EXPECT_TRUE(r.cell_data.empty()) << path;
  }
  SurfaceMesh s; // no points, no triangles, no labels
  for (const char* path : {"rt_empty.vtp", "rt_empty.vtk"}) {
    write_surface(path, s);
    const SurfaceMesh r = read_surface(path);
    EXPECT_EQ(r.V.rows(), 0) << path;
    EXPECT_EQ(r.F.rows(), 0) << path;
    EXPECT_EQ(r.label.size(), 0) << path;
  }
}

TEST(VtkRoundTrip, ZlibOutputIndependentOfThreads) {
  BlockOptions o;
  o.nx = o.ny = o.nz = 12; // several 32 KiB blocks per array
  const TetMesh m = make_block(o);
  WriteOptions w;
  w.compress = true;
  write_mesh("rt_threads_a.vtu", m, w);
  std::string a, b;
  {
    tbb::global_control one(tbb::global_control::max_allowed_parallelism, 1);
    write_mesh("rt_threads_b.vtu", m, w);
  }
  a = read_file("rt_threads_a.vtu");
  b = read_file("rt_threads_b.vtu");
  EXPECT_GT(a.size(), 1000u);
  EXPECT_EQ(a, b);
}

} // namespace
} // namespace ecgtwin

namespace ecgtwin {
namespace {

// The real heart surface of ../shared (ParaView output: appended base64, zlib, UInt32
// headers, Float32 points, a UInt8 point array) reads, and survives our VTP and legacy
// writers bit for bit.
TEST(VtkRealData, SharedHeartSurfaceRoundTrips) {
  const char* env = std::getenv("ECGTWIN_SHARED");
  const std::string shared = env ? env : ECGTWIN_SHARED_DEFAULT;
  const std::string path = shared + "/data/meshes/cobiveco-geo1/heart.vtp";
  if (!std::ifstream(path)) GTEST_SKIP() << path << " absent";
  const SurfaceMesh h = read_surface(path);
  ASSERT_GT(h.F.rows(), 1000);
  ASSERT_TRUE(h.point_data.count("class"));
  EXPECT_GE(h.point_data.at("class").minCoeff(), 1); // the file's RangeMin/RangeMax
  EXPECT_LE(h.point_data.at("class").maxCoeff(), 4);
  for (const char* out : {"rt_heart.vtp", "rt_heart.vtk"}) {
    write_surface(out, h);
    const SurfaceMesh r = read_surface(out);
    EXPECT_TRUE(r.V == h.V) << out;
    EXPECT_TRUE(r.F == h.F) << out;
    EXPECT_TRUE(r.point_data.at("class") == h.point_data.at("class")) << out;
  }
}

} // namespace
} // namespace ecgtwin
