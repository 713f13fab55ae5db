// Clearance. Verification: for a cube heart [4,8]³ centred in a sphere, the clearance is
// r − half-diagonal exactly; inside a box [0,12]³ of torso tissue it is the gap to the box
// (4 mm), to a lung slab x ∈ [0,2] it is 2 mm, and 0 once the heart crosses a surface.
#include "geometry/boundary.h"
#include "geometry/clearance.h"
#include "core/errors.h"
#include "geometry/make_block.h"
#include "geometry/transform.h"

#include <Eigen/Geometry>
#include <gtest/gtest.h>
#include <random>

using namespace ecgtwin;

namespace {

// [0,12]³, 1 mm cubes; cells with centroid in [4,8]³ are myocardium (1), x < 2 lungs (7)
// if `lungs`, the rest torso (12).
TetMesh box_model(bool lungs) {
  BlockOptions o;
  o.nx = o.ny = o.nz = 12;
  o.size = {12, 12, 12};
  o.tag = 12;
  TetMesh m = make_block(o);
  for (Eigen::Index t = 0; t < m.T.rows(); ++t) {
    Eigen::Vector3d g = Eigen::Vector3d::Zero();
    for (int k = 0; k < 4; ++k) g += m.V.row(m.T(t, k)).transpose() / 4.0;
    if (g.minCoeff() > 4 && g.maxCoeff() < 8) m.tag[t] = 1;
    else if (lungs && g.x() < 2) m.tag[t] = 7;
  }
  return m;
}

Points moved(const Points& V, const Eigen::Vector3d& d) {
  Points W = V;
  W.rowwise() += d.transpose();
  return W;
}

} // namespace

TEST(Clearance, HaloSphereIsExact) {
  const TetMesh m = box_model(false);
  const Tris F = heart_surface(m, default_tag_table());
  EXPECT_EQ(F.rows(), 6 * 4 * 4 * 2);
  const HaloSphere halo{{6, 6, 6}, 10};
  const Clearance c = halo_clearance(m.V, F, halo);
  EXPECT_NEAR(c.distance, 10 - 2 * std::sqrt(3.0), 1e-12);
  EXPECT_NEAR((c.obstacle_point - halo.centre).norm(), 10, 1e-12);
  const Clearance d = halo_clearance(moved(m.V, {3, 0, 0}), F, halo);
  EXPECT_NEAR(d.distance, 10 - std::sqrt(25.0 + 4 + 4), 1e-12);
  EXPECT_THROW(require_clearance(d, 6.0, "variant x"), AlgorithmError);
  try {
    require_clearance(d, 6.0, "variant x");
  } catch (const AlgorithmError& e) {
    const std::string w = e.what();
    EXPECT_NE(w.find("halo boundary"), std::string::npos) << w;
    EXPECT_NE(w.find("heart point (11.000, "), std::string::npos) << w;
  }
  EXPECT_NO_THROW(require_clearance(d, 1.0, "variant x"));
  EXPECT_NEAR(mean_edge_length(m.V, F), (2 + std::sqrt(2.0)) / 3, 1e-12);
}

TEST(Clearance, TorsoSurfaceAndOrgans) {
  const TetMesh m = box_model(false);
  const TagTable tt = default_tag_table();
  const SurfaceMesh obstacles = obstacle_surface(m, tt);
  EXPECT_EQ(obstacles.F.rows(), 6 * 12 * 12 * 2) << "only the outer skin, not the heart's old place";
  const ObstacleTree tree(obstacles, tt);
  const Tris F = heart_surface(m, tt);
  EXPECT_NEAR(tree.query(m.V, F).distance, 4.0, 1e-12);
  EXPECT_NEAR(tree.query(moved(m.V, {3, 0, 0}), F).distance, 1.0, 1e-12);
  const Clearance crossed = tree.query(moved(m.V, {5, 0, 0}), F);
  EXPECT_EQ(crossed.distance, 0.0);
  EXPECT_NE(crossed.obstacle.find("crossed"), std::string::npos);

  const TetMesh lm = box_model(true);
  const SurfaceMesh lo = obstacle_surface(lm, tt);
  const ObstacleTree ltree(lo, tt);
  const Clearance c = ltree.query(lm.V, F);
  EXPECT_NEAR(c.distance, 2.0, 1e-12);
  EXPECT_NEAR(c.obstacle_point.x(), 2.0, 1e-12);
  EXPECT_NEAR(ltree.query(moved(lm.V, {-1.5, 0, 0}), F).distance, 0.5, 1e-12);
  EXPECT_NEAR(ltree.query(moved(lm.V, {1.5, 0, 0}), F).distance, 2.5, 1e-12);
}

TEST(Clearance, RotatedHeartAgainstHalo) {
  // A rotation about the cube's centre by 45° about z brings the corners to radius
  // sqrt(2·2² + 2²)... the farthest point stays at the half-diagonal: rotation about the
  // centre never changes the distance to a concentric sphere.
  const TetMesh m = box_model(false);
  const Tris F = heart_surface(m, default_tag_table());
  Eigen::Affine3d a = Eigen::Affine3d::Identity();
  a.translate(Eigen::Vector3d(6, 6, 6)).rotate(Eigen::AngleAxisd(0.8, Eigen::Vector3d(1, 1, 0).normalized()))
      .translate(Eigen::Vector3d(-6, -6, -6));
  TetMesh r = m;
  transform_mesh(r, a.matrix());
  EXPECT_NEAR(halo_clearance(r.V, F, {{6, 6, 6}, 10}).distance, 10 - 2 * std::sqrt(3.0), 1e-12);
}

namespace {
// Closest point of triangle abc to p (Ericson, Real-Time Collision Detection, 5.1.5).
Eigen::Vector3d closest_on_triangle(const Eigen::Vector3d& p, const Eigen::Vector3d& a,
                                    const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
  const Eigen::Vector3d ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0 && d2 <= 0) return a;
  const Eigen::Vector3d bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0 && d4 <= d3) return b;
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return a + d1 / (d1 - d3) * ab;
  const Eigen::Vector3d cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0 && d5 <= d6) return c;
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return a + d2 / (d2 - d6) * ac;
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && d4 - d3 >= 0 && d5 - d6 >= 0) return b + (d4 - d3) / ((d4 - d3) + (d5 - d6)) * (c - b);
  const double den = 1 / (va + vb + vc);
  return a + ab * vb * den + ac * vc * den;
}
} // namespace

// The pruned (branch-and-bound) tree query equals brute force: every heart-surface vertex
// against every obstacle triangle, for a heart rotated off the grid and moved obliquely.
TEST(Clearance, PrunedQueryEqualsBruteForce) {
  const TagTable tt = default_tag_table();
  const TetMesh lm = box_model(true);
  const SurfaceMesh obs = obstacle_surface(lm, tt);
  const ObstacleTree tree(obs, tt);
  const Tris F = heart_surface(lm, tt);
  const Eigen::Matrix3d R = (Eigen::AngleAxisd(0.2, Eigen::Vector3d(1, 2, 3).normalized())).toRotationMatrix();
  const Eigen::Vector3d c(6, 6, 6);
  for (const Eigen::Vector3d& d : {Eigen::Vector3d(-0.8, 0.7, -0.4), Eigen::Vector3d(0.9, -1.1, 0.6)}) {
    Points W = lm.V;
    for (Eigen::Index v = 0; v < W.rows(); ++v) W.row(v) = (R * (lm.V.row(v).transpose() - c) + c + d).transpose();
    double best = 1e300;
    std::vector<char> used(size_t(W.rows()), 0);
    for (Eigen::Index f = 0; f < F.rows(); ++f)
      for (int k = 0; k < 3; ++k) used[size_t(F(f, k))] = 1;
    for (Eigen::Index v = 0; v < W.rows(); ++v) {
      if (!used[size_t(v)]) continue;
      const Eigen::Vector3d p = W.row(v).transpose();
      for (Eigen::Index f = 0; f < obs.F.rows(); ++f) {
        const Eigen::Vector3d q = closest_on_triangle(p, obs.V.row(obs.F(f, 0)).transpose(),
                                                      obs.V.row(obs.F(f, 1)).transpose(), obs.V.row(obs.F(f, 2)).transpose());
        best = std::min(best, (p - q).norm());
      }
    }
    const Clearance got = tree.query(W, F);
    EXPECT_GT(best, 0.1);
    EXPECT_NEAR(got.distance, best, 1e-12) << "shift " << d.transpose();
  }
}

// Issue 25 item 4: `cohort --plan study` wrote clearance_mm null (an unset +inf and an
// uninitialised closest point) for some variants. The query's sphere test pruned the very
// vertex that set the bound (rounding), so no vertex was measured. A one-tet heart, whose
// only sampled vertex is vertex 0, in random oblique frames: every query must be finite,
// equal brute force, and name a closest point on the obstacle.
TEST(Clearance, EveryVariantIsMeasuredInRandomFrames) {
  const TagTable tt = default_tag_table();
  std::mt19937 rng(25);
  std::uniform_real_distribution<double> u(0, 1);
  int finite = 0;
  for (int trial = 0; trial < 60; ++trial) {
    const Eigen::Matrix3d R =
        Eigen::AngleAxisd(6.28 * u(rng), Eigen::Vector3d(u(rng) - 0.5, u(rng) - 0.5, u(rng) - 0.5).normalized())
            .toRotationMatrix();
    TetMesh box = box_model(true);
    for (Eigen::Index t = 0; t < box.tag.size(); ++t)
      if (box.tag[t] == 1) box.tag[t] = 12;
    for (Eigen::Index v = 0; v < box.V.rows(); ++v) box.V.row(v) = (R * box.V.row(v).transpose()).transpose();
    const SurfaceMesh obs = obstacle_surface(box, tt);
    const ObstacleTree tree(obs, tt);
    for (int shot = 0; shot < 8; ++shot) {
      TetMesh heart;
      heart.V.resize(4, 3);
      const Eigen::Vector3d at(3 + 6 * u(rng), 3 + 6 * u(rng), 3 + 6 * u(rng));
      for (int k = 0; k < 4; ++k) {
        const Eigen::Vector3d x = at + 0.4 * Eigen::Vector3d(k == 1, k == 2, k == 3) * (0.5 + u(rng));
        heart.V.row(k) = (R * x).transpose();
      }
      heart.T.resize(1, 4);
      heart.T << 0, 1, 2, 3;
      heart.tag = Eigen::VectorXi::Constant(1, 1);
      const Tris F = heart_surface(heart, tt);
      double best = 1e300;
      for (int v = 0; v < 4; ++v)
        for (Eigen::Index f = 0; f < obs.F.rows(); ++f) {
          const Eigen::Vector3d p = heart.V.row(v).transpose();
          const Eigen::Vector3d q = closest_on_triangle(p, obs.V.row(obs.F(f, 0)).transpose(),
                                                        obs.V.row(obs.F(f, 1)).transpose(), obs.V.row(obs.F(f, 2)).transpose());
          best = std::min(best, (p - q).norm());
        }
      const Clearance got = tree.query(heart.V, F);
      ASSERT_TRUE(std::isfinite(got.distance)) << "trial " << trial << " shot " << shot;
      ASSERT_TRUE(got.obstacle_point.allFinite());
      EXPECT_NEAR(got.distance, best, 1e-9);
      EXPECT_NEAR((got.obstacle_point - got.heart_point).norm(), got.distance, 1e-9);
      finite += std::isfinite(got.distance);
    }
  }
  EXPECT_EQ(finite, 480);
}
