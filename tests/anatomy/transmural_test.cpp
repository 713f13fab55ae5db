// Verification of the transmural Laplace solve and the fibre rule on a block, against the
// analytic solution phi(x) = x / L of Laplace's equation with phi = 0 at x = 0 and phi = 1
// at x = L (P1 reproduces linear functions exactly), and the analytic helix angle.
#include "anatomy/fibres.h"
#include "anatomy/transmural.h"
#include "core/errors.h"
#include "geometry/make_block.h"

#include <gtest/gtest.h>
#include <cmath>

using namespace ecgtwin;
using namespace ecgtwin::anatomy;

namespace {
struct Block {
  TetMesh m;
  std::vector<bool> wall, endo, epi;
};
Block make() {
  BlockOptions bo;
  bo.nx = 8; bo.ny = 5; bo.nz = 6;
  bo.size = {10, 20, 30};
  Block b{make_block(bo), {}, {}, {}};
  b.wall.assign(static_cast<size_t>(b.m.T.rows()), true);
  b.endo.assign(static_cast<size_t>(b.m.V.rows()), false);
  b.epi = b.endo;
  for (Eigen::Index v = 0; v < b.m.V.rows(); ++v) {
    b.endo[static_cast<size_t>(v)] = b.m.V(v, 0) < 1e-9;
    b.epi[static_cast<size_t>(v)] = b.m.V(v, 0) > 10 - 1e-9;
  }
  return b;
}
} // namespace

TEST(Transmural, LinearSolutionOnBlockIsExact) {
  const Block b = make();
  const Eigen::VectorXd phi = transmural_coordinate(b.m, b.wall, b.endo, b.epi);
  for (Eigen::Index v = 0; v < b.m.V.rows(); ++v) EXPECT_NEAR(phi(v), b.m.V(v, 0) / 10.0, 1e-9);
}

TEST(Transmural, RefusesWallWithoutEpicardium) {
  Block b = make();
  b.epi.assign(b.epi.size(), false);
  EXPECT_THROW(transmural_coordinate(b.m, b.wall, b.endo, b.epi), AlgorithmError);
}

TEST(Fibres, HelixAngleFollowsTheRuleOnBlock) {
  Block b = make();
  const Eigen::VectorXd phi = transmural_coordinate(b.m, b.wall, b.endo, b.epi);
  // Transmural direction +x, long axis (base -> apex) -z: l = +z, c = l × t = +y.
  rule_based_fibres(b.m, b.wall, phi, Eigen::Vector3d(0, 0, -1));
  for (Eigen::Index t = 0; t < b.m.T.rows(); ++t) {
    double pt = 0;
    for (int k = 0; k < 4; ++k) pt += phi(b.m.T(t, k)) / 4.0;
    const double alpha = (60.0 - 120.0 * pt) * M_PI / 180.0;
    const Eigen::Vector3d f = b.m.fibre.row(t), s = b.m.sheet.row(t);
    EXPECT_NEAR(f.norm(), 1.0, 1e-12);
    EXPECT_NEAR(f.dot(s), 0.0, 1e-12);
    EXPECT_NEAR(s.x(), 1.0, 1e-9);
    EXPECT_NEAR(f.y(), std::cos(alpha), 1e-9);
    EXPECT_NEAR(f.z(), std::sin(alpha), 1e-9);
  }
}
