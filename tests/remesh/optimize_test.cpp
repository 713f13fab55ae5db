// The tet optimiser on its own (remesh/optimize.h): a 3-2 flip with a known result, and a
// block whose interior points are displaced into bad (sliver) tets, with its boundary
// frozen: quality rises, nothing inverts, the boundary and frozen points are unchanged,
// volume is conserved, and the result is byte-identical from run to run and at 1 and 2
// threads.
#include "geometry/make_block.h"
#include "geometry/mesh_quality.h"
#include "remesh/optimize.h"

#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <algorithm>
#include <array>
#include <cstring>
#include <map>
#include <random>
#include <set>

using namespace ecgtwin;

namespace {
double min_angle(const Points& V, const Tets& T) {
  return T.rows() ? tet_quality(V, T).min_dihedral.minCoeff() : 0;
}
double volume(const Points& V, const Tets& T) {
  return T.rows() ? tet_quality(V, T).volume.sum() : 0;
}
std::set<std::array<int, 4>> tet_sets(const Tets& T) {
  std::set<std::array<int, 4>> s;
  for (long t = 0; t < T.rows(); ++t) {
    std::array<int, 4> a{T(t, 0), T(t, 1), T(t, 2), T(t, 3)};
    std::sort(a.begin(), a.end());
    s.insert(a);
  }
  return s;
}
// Faces used by one tet, as sorted triples (the region's boundary).
Tris boundary_faces(const Tets& T) {
  std::map<std::array<int, 3>, int> n;
  static const int fk[4][3] = {{1, 2, 3}, {0, 2, 3}, {0, 1, 3}, {0, 1, 2}};
  for (long t = 0; t < T.rows(); ++t)
    for (const auto& f : fk) {
      std::array<int, 3> a{T(t, f[0]), T(t, f[1]), T(t, f[2])};
      std::sort(a.begin(), a.end());
      ++n[a];
    }
  std::vector<std::array<int, 3>> b;
  for (const auto& [f, c] : n)
    if (c == 1) b.push_back(f);
  Tris F(long(b.size()), 3);
  for (size_t i = 0; i < b.size(); ++i) F.row(long(i)) << b[i][0], b[i][1], b[i][2];
  return F;
}

// A 6^3 Kuhn block (60 mm) with its boundary points first (frozen) and every interior point
// displaced by up to 0.45 of a cell along each axis (halved where that inverts a tet) (fixed seed): valid, with many
// slivers. The bound checked below, 20 deg, is two thirds of the target (30 deg): the
// unperturbed block has 45 deg everywhere, so every bad tet is the result of the displacement
// and can be undone by moving free points back.
struct BadBlock {
  Points V;
  Tets T;
  int n_frozen = 0;
  BadBlock() {
    BlockOptions o;
    o.nx = o.ny = o.nz = 6;
    o.size = {60, 60, 60};
    const TetMesh b = make_block(o);
    std::vector<int> order, pos(size_t(b.V.rows()));
    auto on_boundary = [&](long v) { return (b.V.row(v).array() == 0).any() || (b.V.row(v).array() == 60).any(); };
    for (long v = 0; v < b.V.rows(); ++v)
      if (on_boundary(v)) order.push_back(int(v));
    n_frozen = int(order.size());
    for (long v = 0; v < b.V.rows(); ++v)
      if (!on_boundary(v)) order.push_back(int(v));
    V.resize(b.V.rows(), 3);
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> u(-4.5, 4.5);
    for (size_t i = 0; i < order.size(); ++i) {
      pos[size_t(order[i])] = int(i);
      V.row(long(i)) = b.V.row(order[i]);
      if (long(i) >= n_frozen) V.row(long(i)) += Eigen::RowVector3d(u(rng), u(rng), u(rng));
    }
    T = b.T;
    for (long t = 0; t < T.rows(); ++t)
      for (int k = 0; k < 4; ++k) T(t, k) = pos[size_t(b.T(t, k))];
    // Halve the displacement of the free points of inverted tets until none is inverted.
    for (int round = 0; round < 20; ++round) {
      const Eigen::VectorXd vol = tet_quality(V, T).volume;
      if (vol.minCoeff() > 0) break;
      std::vector<char> halve(size_t(V.rows()), 0);
      for (long t = 0; t < T.rows(); ++t)
        if (!(vol(t) > 0))
          for (int k = 0; k < 4; ++k) halve[size_t(T(t, k))] = T(t, k) >= n_frozen;
      for (long i = n_frozen; i < V.rows(); ++i)
        if (halve[size_t(i)]) V.row(i) = 0.5 * (V.row(i) + b.V.row(order[size_t(i)]));
    }
  }
};
} // namespace

TEST(Optimize, MinDihedralMatchesTheGeometryLibrary) {
  // tet_min_dihedral computes one atan2 instead of six: random tets, flat and needle-like
  // ones, and near-ties (regular tets, slightly perturbed: six almost equal angles).
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1, 1);
  const Eigen::Vector3d regular[4] = {{1, 1, 1}, {1, -1, -1}, {-1, -1, 1}, {-1, 1, -1}};  // positive
  int ties = 0;
  for (int i = 0; i < 200000; ++i) {
    Eigen::Vector3d p[4];
    for (auto& x : p) x = {u(rng), u(rng), u(rng)};
    if (i % 4 == 1) p[3] = p[0] + 1e-7 * p[3] + 0.5 * (p[1] - p[0]);      // nearly flat
    if (i % 4 == 2) p[1] = p[0] + 1e-6 * p[1];                              // a very short edge
    if (i % 4 == 3)
      for (int k = 0; k < 4; ++k) p[k] = regular[k] + std::ldexp(1.0, -40 - i % 13) * p[k];  // near-ties
    const auto a = tet_dihedral_angles(p[0], p[1], p[2], p[3]);
    const double q = remesh::tet_min_dihedral(p[0], p[1], p[2], p[3]);
    if (tet_signed_volume(p[0], p[1], p[2], p[3]) > 0) {
      // the same function as the quality summaries: equal bit for bit, not only close
      EXPECT_EQ(q, *std::min_element(a.begin(), a.end()));
      EXPECT_EQ(q, tet_min_dihedral_angle(p[0], p[1], p[2], p[3]));
      ties += i % 4 == 3;
    } else {
      EXPECT_EQ(q, -1);
    }
  }
  EXPECT_GT(ties, 40000);  // the near-ties were positive tets, compared
}

TEST(Optimize, ThreeTetsAroundALongEdgeBecomeTwo) {
  // Edge a-b (length 4) through an equilateral triangle r0 r1 r2 of circumradius 1: three
  // skinny tets around it; removing it (3-2 flip) gives the two tets r0 r1 r2 + a and + b.
  Points V(5, 3);
  V << 1, 0, 0, -0.5, std::sqrt(0.75), 0, -0.5, -std::sqrt(0.75), 0, 0, 0, 2, 0, 0, -2;
  const int a = 3, b = 4;
  Tets T(3, 4);
  for (int i = 0; i < 3; ++i) {
    T.row(i) << a, b, i, (i + 1) % 3;
    if (tet_signed_volume(V.row(T(i, 0)), V.row(T(i, 1)), V.row(T(i, 2)), V.row(T(i, 3))) < 0) std::swap(T(i, 2), T(i, 3));
  }
  remesh::OptimizeOptions o;
  o.target_deg = 60, o.insert = false;
  remesh::OptimizeReport r;
  const remesh::RegionMesh m = remesh::optimize_tets(V, T, 5, o, r);
  EXPECT_EQ(tet_sets(m.T), (std::set<std::array<int, 4>>{{0, 1, 2, 3}, {0, 1, 2, 4}}));
  EXPECT_EQ(r.flips32, 1);
  EXPECT_EQ(r.flips23 + r.edge_removals + r.smooths + r.insertions, 0);
  EXPECT_GT(min_angle(m.V, m.T), min_angle(V, T));
  EXPECT_GT(tet_quality(m.V, m.T).volume.minCoeff(), 0);
  EXPECT_NEAR(volume(m.V, m.T), volume(V, T), 1e-12);
  EXPECT_EQ(std::memcmp(m.V.data(), V.data(), sizeof(double) * 15), 0);
}

TEST(Optimize, RaisesTheWorstAngleWithTheBoundaryFrozen) {
  const BadBlock bb;
  const double before = min_angle(bb.V, bb.T);
  const Tris boundary = boundary_faces(bb.T);
  remesh::OptimizeOptions o;
  o.target_deg = 30;
  remesh::OptimizeReport r;
  remesh::RegionMesh m;
  {
    tbb::global_control one(tbb::global_control::max_allowed_parallelism, 1);
    m = remesh::optimize_tets(bb.V, bb.T, bb.n_frozen, o, r);
  }
  const double after = min_angle(m.V, m.T);
  std::printf("bad block: %ld tets, min dihedral %.2f -> %.2f deg (%ld tets), flips 2-3 %ld, 3-2 %ld, edge removals %ld, "
              "smooths %ld, insertions %ld, %d passes\n",
              long(bb.T.rows()), before, after, long(m.T.rows()), r.flips23, r.flips32, r.edge_removals, r.smooths,
              r.insertions, r.passes);
  EXPECT_GT(tet_quality(bb.V, bb.T).volume.minCoeff(), 0);
  EXPECT_NEAR(r.before_min_deg, before, 1e-9);
  EXPECT_NEAR(r.after_min_deg, after, 1e-9);
  EXPECT_LT(before, 5);
  EXPECT_GE(after, 20);  // see the bound's reason above the block
  EXPECT_GT(tet_quality(m.V, m.T).volume.minCoeff(), 0);
  // The boundary triangles are those of the input, each used exactly once; every other
  // face twice (check_region); the frozen points bit-identical.
  EXPECT_EQ(remesh::check_region(m, boundary, bb.V.topRows(bb.n_frozen)), "");
  EXPECT_EQ(boundary_faces(m.T), boundary);
  const Points Vf = m.V.topRows(bb.n_frozen), Bf = bb.V.topRows(bb.n_frozen);
  EXPECT_EQ(std::memcmp(Vf.data(), Bf.data(), sizeof(double) * size_t(Vf.size())), 0);
  EXPECT_NEAR(volume(m.V, m.T), 60.0 * 60 * 60, 1e-9 * 60 * 60 * 60);
  // Byte-identical when run again, at 2 threads.
  remesh::OptimizeReport r2;
  remesh::RegionMesh m2;
  {
    tbb::global_control two(tbb::global_control::max_allowed_parallelism, 2);
    m2 = remesh::optimize_tets(bb.V, bb.T, bb.n_frozen, o, r2);
  }
  ASSERT_EQ(m2.V.rows(), m.V.rows());
  ASSERT_EQ(m2.T.rows(), m.T.rows());
  EXPECT_EQ(std::memcmp(m2.V.data(), m.V.data(), sizeof(double) * size_t(m.V.size())), 0);
  EXPECT_TRUE(m2.T == m.T);
  EXPECT_EQ(r2.flips23 + r2.flips32 + r2.smooths + r2.insertions, r.flips23 + r.flips32 + r.smooths + r.insertions);
}

TEST(Optimize, BoundedRunIsCanonicalAndChecked) {
  const BadBlock bb;
  remesh::RegionMesh in;
  in.V = bb.V, in.T = bb.T;
  remesh::OptimizeOptions o;
  o.target_deg = 30;
  remesh::OptimizeReport r;
  const remesh::RegionMesh m = remesh::optimize_halo(in, bb.n_frozen, boundary_faces(bb.T), o, 60, r);
  EXPECT_GT(r.after_min_deg, r.before_min_deg);
  EXPECT_NEAR(min_angle(m.V, m.T), r.after_min_deg, 1e-9);
  // canonical: tets sorted
  for (long t = 1; t < m.T.rows(); ++t)
    EXPECT_TRUE(std::lexicographical_compare(m.T.row(t - 1).data(), m.T.row(t - 1).data() + 4, m.T.row(t).data(), m.T.row(t).data() + 4) ||
                m.T.row(t - 1) == m.T.row(t));
}

// A free point in no tet is refused by check_region (the demo's sobol-004 variant had one:
// an insertion cavity that held a whole vertex star left that vertex in no tet).
TEST(Optimize, CheckRegionRefusesAPointInNoTet) {
  const BadBlock bb;
  const Tris boundary = boundary_faces(bb.T);
  remesh::RegionMesh m;
  m.V = bb.V, m.T = bb.T;
  EXPECT_EQ(remesh::check_region(m, boundary, bb.V.topRows(bb.n_frozen)), "");
  m.V.conservativeResize(m.V.rows() + 1, 3);
  m.V.row(m.V.rows() - 1) = m.V.row(bb.n_frozen);
  EXPECT_EQ(remesh::check_region(m, boundary, bb.V.topRows(bb.n_frozen)),
            "point " + std::to_string(m.V.rows() - 1) + " is in no tet");
}
