// Remesh library tests: the bounded runner, spheres, the Gmsh fill and the whole
// halo + remesh chain on a synthetic heart-in-box model (exact conformity by ids).
#include "geometry/boundary.h"
#include "geometry/errors.h"
#include "geometry/mesh_quality.h"
#include "model_fixture.h"
#include "remesh/bounded.h"
#include "remesh/halo.h"
#include "remesh/remesh.h"
#include "remesh/sphere.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <csignal>
#include <cstring>
#include <map>
#include <thread>

using namespace ecgtwin;

TEST(Bounded, ReturnsTheChildsBytes) {
  EXPECT_EQ(run_bounded("t", 10, [] { return std::string("a\0b", 3); }), std::string("a\0b", 3));
}

TEST(Bounded, TimeoutBecomesAlgorithmError) {
  try {
    run_bounded("slow", 0.3, [] { std::this_thread::sleep_for(std::chrono::seconds(20)); return std::string(); });
    FAIL() << "no exception";
  } catch (const AlgorithmError& e) {
    EXPECT_NE(std::string(e.what()).find("slow: timed out"), std::string::npos) << e.what();
  }
}

TEST(Bounded, CrashAndExceptionBecomeAlgorithmError) {
  EXPECT_THROW(run_bounded("crash", 10, [] { std::raise(SIGSEGV); return std::string(); }), AlgorithmError);
  try {
    run_bounded("w", 10, []() -> std::string { throw std::runtime_error("boom"); });
    FAIL();
  } catch (const AlgorithmError& e) {
    EXPECT_STREQ(e.what(), "w: boom");
  }
}

TEST(Sphere, IcosphereIsClosedOutwardAndOnTheSphere) {
  const Eigen::Vector3d c(1, 2, 3);
  for (int level : {0, 2}) {
    const SurfaceMesh s = icosphere(c, 50, level);
    EXPECT_EQ(s.F.rows(), 20 << (2 * level));
    EXPECT_EQ(s.V.rows(), 10 * (1 << (2 * level)) + 2);
    const SurfaceCheck k = check_surface(s.V, s.F);
    EXPECT_TRUE(k.closed() && k.oriented());
    EXPECT_GT(k.enclosed_volume, 0);
    for (long v = 0; v < s.V.rows(); ++v) EXPECT_NEAR((s.V.row(v).transpose() - c).norm(), 50, 1e-9);
    const double r = inscribed_radius(s.V, s.F, c);
    EXPECT_LT(r, 50);
    EXPECT_GT(r, 50 * (level == 0 ? 0.79 : 0.98));
  }
}

TEST(Fill, CanonicalKeepsOrientation) {
  RegionMesh m;
  m.V.resize(5, 3);
  m.V << 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1, 1, 1, 1;
  m.T.resize(1, 4);
  m.T << 3, 1, 2, 0; // negative? orient first
  if (tet_signed_volume(m.V.row(3), m.V.row(1), m.V.row(2), m.V.row(0)) < 0) std::swap(m.T(0, 2), m.T(0, 3));
  const RegionMesh before = m;
  canonicalize(m, 4);
  EXPECT_EQ(m.T(0, 0), 0);
  EXPECT_GT(tet_signed_volume(m.V.row(m.T(0, 0)), m.V.row(m.T(0, 1)), m.V.row(m.T(0, 2)), m.V.row(m.T(0, 3))), 0);
  // A missing boundary face is reported.
  Tris none(0, 3);
  EXPECT_NE(check_region(m, none, m.V.topRows(4)), "");
}

namespace {
struct Chain {
  TagTable table = default_tag_table();
  TetMesh model = test::make_heart_in_box();
  HaloParts parts;
  HaloDir dir;
  Chain() {
    HaloOptions o;
    o.max_translation = 8, o.max_rotation = 10, o.max_scale = 1.05, o.margin = 2, o.clearance = 4;
    parts = carve_halo(model, table, o);
    write_halo("chain_halo", parts, "synthetic", table);
    dir = read_halo_dir("chain_halo/halo.json");
  }
};
const Chain& chain() {
  static const Chain c;
  return c;
}

TetMesh moved_heart(const TetMesh& heart, const Eigen::Vector3d& shift, double deg) {
  TetMesh h = heart;
  const Eigen::Matrix3d R = Eigen::AngleAxisd(deg * M_PI / 180, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  for (long v = 0; v < h.V.rows(); ++v) h.V.row(v) = (R * h.V.row(v).transpose() + shift).transpose();
  for (long t = 0; t < h.fibre.rows(); ++t) h.fibre.row(t) = (R * h.fibre.row(t).transpose()).transpose();
  return h;
}

bool same_bits(const Points& a, const Points& b) {
  return a.rows() == b.rows() && std::memcmp(a.data(), b.data(), size_t(a.size()) * sizeof(double)) == 0;
}
} // namespace

TEST(Halo, SplitsTheModelAndEndsOnTheSphere) {
  const Chain& c = chain();
  const HaloParts& p = c.parts;
  EXPECT_EQ(p.heart.T.rows(), (c.model.tag.array() <= 2).count());
  // Kept outer cells are the model's cells, bit for bit.
  for (long t = 0; t < p.outer.T.rows(); ++t) {
    const int parent = p.outer_cell_parent(t);
    if (parent < 0) { EXPECT_EQ(p.outer.tag(t), 13); continue; }
    EXPECT_EQ(p.outer.tag(t), c.model.tag(parent));
    for (int k = 0; k < 4; ++k) {
      const int v = p.outer.T(t, k);
      ASSERT_GE(p.outer_point_parent(v), 0);
      EXPECT_EQ(p.outer_point_parent(v), c.model.T(parent, k));
    }
  }
  for (long v = 0; v < p.outer.V.rows(); ++v)
    if (p.outer_point_parent(v) >= 0) {
      EXPECT_TRUE((p.outer.V.row(v).array() == c.model.V.row(p.outer_point_parent(v)).array()).all());
    }
  // The outer's inner boundary is exactly the sphere's triangles.
  const Boundary b = boundary_of(c.dir.outer, {12, 13});
  long inner = 0;
  for (long f = 0; f < b.F.rows(); ++f) {
    const bool on_box = (c.dir.outer.V.row(b.F(f, 0)).cwiseAbs().maxCoeff() > 119.999);
    if (!on_box) ++inner;
  }
  EXPECT_EQ(inner, c.dir.sphere_triangles.rows());
  EXPECT_GT(p.layer_quality.min_volume, 0);
  EXPECT_FALSE(p.cut.empty());
  EXPECT_EQ(p.cut[0].tag, 12);
  EXPECT_NEAR(c.dir.sphere.radius, p.sphere.radius, 1e-12);
}

TEST(Remesh, ConformsExactlyByIds) {
  const Chain& c = chain();
  const TetMesh heart = moved_heart(c.dir.heart, {3, -2, 4}, 6);
  RemeshReport r;
  const TetMesh m = remesh_variant(c.dir, heart, c.table, {}, r);
  const long no = c.dir.outer.V.rows(), nh = heart.V.rows(), to = c.dir.outer.T.rows(), th = heart.T.rows();
  // Outer and heart points and cells identical, same ids.
  EXPECT_TRUE(same_bits(m.V.topRows(no), c.dir.outer.V));
  EXPECT_TRUE(same_bits(m.V.middleRows(no, nh), heart.V));
  EXPECT_TRUE(m.T.topRows(to) == c.dir.outer.T);
  EXPECT_TRUE(m.T.middleRows(to, th) == (heart.T.array() + int(no)).matrix());
  EXPECT_TRUE(m.tag.head(to) == c.dir.outer.tag);
  EXPECT_TRUE(m.tag.segment(to, th) == heart.tag);
  EXPECT_TRUE((m.tag.tail(m.T.rows() - to - th).array() == 13).all());
  EXPECT_TRUE(m.fibre.middleRows(to, th) == heart.fibre);
  EXPECT_TRUE(m.cell_data.at("region_id").topRows(to) == c.dir.outer.cell_data.at("region_id"));
  EXPECT_TRUE(m.point_data.at("potential").middleRows(no, nh) == heart.point_data.at("potential"));
  // No duplicate points.
  std::vector<std::array<double, 3>> pts;
  for (long v = 0; v < m.V.rows(); ++v) pts.push_back({m.V(v, 0), m.V(v, 1), m.V(v, 2)});
  std::sort(pts.begin(), pts.end());
  EXPECT_EQ(std::adjacent_find(pts.begin(), pts.end()), pts.end());
  // Every face is used by 1 (model boundary) or 2 tets; every sphere and heart-surface
  // triangle by exactly one halo tet and one outer/heart tet.
  const auto faces = sorted_tet_faces(m.T);
  std::map<std::array<int, 3>, std::vector<int>> users;
  for (const auto& f : faces) users[{f.v[0], f.v[1], f.v[2]}].push_back(int(f.code / 4));
  for (const auto& [f, u] : users) {
    ASSERT_LE(u.size(), 2u);
    if (u.size() == 1) {
      EXPECT_LT(u[0], to + th) << "a halo face on the model boundary";
    }
  }
  auto check_interface = [&](const Tris& F, int offset) {
    for (long f = 0; f < F.rows(); ++f) {
      std::array<int, 3> k{F(f, 0) + offset, F(f, 1) + offset, F(f, 2) + offset};
      std::sort(k.begin(), k.end());
      const auto& u = users.at(k);
      ASSERT_EQ(u.size(), 2u);
      // one new halo tet (index >= to + th) and one outer (< to) or heart tet
      EXPECT_EQ((u[0] >= to + th) + (u[1] >= to + th), 1);
      EXPECT_EQ(std::min(u[0], u[1]) < to, offset == 0);
    }
  };
  check_interface(c.dir.sphere_triangles, 0);
  check_interface(heart_surface(heart, c.table), int(no));
  // Quality.
  const TetQuality q = tet_quality(m.V, m.T);
  EXPECT_GT(q.volume.minCoeff(), 0);
  double halo_min = 180;
  for (long t = to + th; t < m.T.rows(); ++t) halo_min = std::min(halo_min, q.min_dihedral(t));
  EXPECT_GE(halo_min, 12.0) << r.method;
  EXPECT_EQ(halo_min, r.final.min_dihedral);
  EXPECT_NEAR(r.final.total_volume + q.volume.head(to + th).sum(), 240.0 * 240 * 240, 1e-6 * 240 * 240 * 240);
}

TEST(Remesh, IsDeterministic) {
  const Chain& c = chain();
  const TetMesh heart = moved_heart(c.dir.heart, {-4, 1, 2}, -5);
  RemeshReport r1, r2;
  const TetMesh a = remesh_variant(c.dir, heart, c.table, {}, r1);
  const TetMesh b = remesh_variant(c.dir, heart, c.table, {}, r2);
  EXPECT_TRUE(same_bits(a.V, b.V));
  EXPECT_TRUE(a.T == b.T);
}

TEST(Remesh, RefusesAHeartWithinTheClearanceBeforeMeshing) {
  const Chain& c = chain();
  const TetMesh heart = moved_heart(c.dir.heart, {30, 0, 0}, 0);
  RemeshReport r;
  try {
    remesh_variant(c.dir, heart, c.table, {}, r);
    FAIL() << "accepted";
  } catch (const AlgorithmError& e) {
    EXPECT_NE(std::string(e.what()).find("remesh: clearance"), std::string::npos) << e.what();
    EXPECT_EQ(r.seconds_gmsh, 0);
  }
}

TEST(Remesh, RefusesAnotherConnectivity) {
  const Chain& c = chain();
  TetMesh heart = c.dir.heart;
  std::swap(heart.T(0, 0), heart.T(0, 1));
  RemeshReport r;
  EXPECT_THROW(remesh_variant(c.dir, heart, c.table, {}, r), UsageError);
}
