// Epicardial breakthrough sites on a slab "wall" with a known activation field: two
// point fronts starting on the bottom face at 0 and 8 ms give exactly those two sites;
// their transmural breakthroughs on the top face lie within the radius of an earlier
// site and are not separate sites. Blood-facing faces are not epicardium.
#include "forward/eikonal_breakthrough.h"
#include "core/errors.h"
#include "geometry/make_block.h"

#include <gtest/gtest.h>

using namespace ecgtwin;

namespace {
Eigen::VectorXd two_fronts(const TetMesh& m, const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  Eigen::VectorXd T(m.V.rows());
  for (Eigen::Index i = 0; i < m.V.rows(); ++i) {
    const Eigen::Vector3d x = m.V.row(i).transpose();
    T[i] = std::min((x - a).norm() / 0.5, (x - b).norm() / 0.5 + 8);
  }
  return T;
}
} // namespace

TEST(Breakthrough, TwoFrontsOnASlab) {
  BlockOptions bo;
  bo.nx = bo.ny = 30;
  bo.nz = 3;
  bo.size = Eigen::Vector3d(60, 60, 6);
  const TetMesh m = make_block(bo); // tag 1 = myocardium
  const Eigen::Vector3d a(16, 16, 0), b(44, 44, 0);
  const auto s = forward::breakthrough_sites(m, default_tag_table(), two_fronts(m, a, b));
  ASSERT_EQ(s.size(), 2u);
  EXPECT_NEAR((s[0].xyz - a).norm(), 0, 1e-12);
  EXPECT_DOUBLE_EQ(s[0].time_ms, 0);
  EXPECT_NEAR((s[1].xyz - b).norm(), 0, 1e-12);
  EXPECT_DOUBLE_EQ(s[1].time_ms, 8);
  // A smaller radius than the wall thickness also finds the top-face breakthroughs.
  forward::BreakthroughOptions o;
  o.radius_mm = 4;
  const auto s4 = forward::breakthrough_sites(m, default_tag_table(), two_fronts(m, a, b), o);
  ASSERT_EQ(s4.size(), 4u);
  EXPECT_NEAR((s4[2].xyz - Eigen::Vector3d(16, 16, 6)).norm(), 0, 1e-12);
  EXPECT_DOUBLE_EQ(s4[2].time_ms, 12);
  EXPECT_THROW(forward::breakthrough_sites(m, default_tag_table(), Eigen::VectorXd::Zero(3)), UsageError);
}

TEST(Breakthrough, BloodFacingFacesAreNotEpicardium) {
  BlockOptions bo;
  bo.nx = bo.ny = 30;
  bo.nz = 3;
  bo.size = Eigen::Vector3d(60, 60, 6);
  TetMesh m = make_block(bo);
  // A layer of blood below z = 2 mm: the bottom face of the muscle now faces blood.
  for (Eigen::Index t = 0; t < m.T.rows(); ++t) {
    double z = 0;
    for (int k = 0; k < 4; ++k) z += m.V(m.T(t, k), 2) / 4;
    if (z < 2) m.tag[t] = 2; // lv_blood
  }
  const Eigen::Vector3d a(16, 16, 2), b(44, 44, 2);
  Eigen::VectorXd T = two_fronts(m, a, b);
  for (Eigen::Index i = 0; i < m.V.rows(); ++i)
    if (m.V(i, 2) < 2 - 1e-9) T[i] = NAN; // passive blood nodes
  const auto s = forward::breakthrough_sites(m, default_tag_table(), T);
  // The earliest epicardial nodes are now on the top face (4 mm above the sources) or at
  // the side walls; none lies on the blood interface z = 2 in the interior.
  ASSERT_FALSE(s.empty());
  for (const auto& x : s) {
    if (x.xyz.x() > 0 && x.xyz.x() < 60 && x.xyz.y() > 0 && x.xyz.y() < 60) {
      EXPECT_GT(x.xyz.z(), 2 + 1e-9);
    }
  }
  EXPECT_NEAR((s[0].xyz - Eigen::Vector3d(16, 16, 6)).norm(), 0, 1e-12);
  EXPECT_DOUBLE_EQ(s[0].time_ms, 8);
}
