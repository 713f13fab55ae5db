// Myocardium pieces cut off from the wall are given to the tissue around them; the wall
// itself and every other tag stay as they are.
#include "anatomy/wall_islands.h"
#include "geometry/make_block.h"

#include <gtest/gtest.h>

using namespace ecgtwin;
using namespace ecgtwin::anatomy;

namespace {
// 20 x 4 x 4 unit cubes of blood (tag 2); myocardium (1) where x < 8 (the wall) and in the
// one cube [14,15] x [1,2] x [1,2] (an island: no node shared with the wall); the cubes with
// y < 1 and x > 10 are fat (10).
TetMesh model() {
  BlockOptions b;
  b.nx = 20, b.ny = 4, b.nz = 4, b.size = {20, 4, 4}, b.tag = 2;
  TetMesh m = make_block(b);
  for (Eigen::Index t = 0; t < m.T.rows(); ++t) {
    Eigen::Vector3d c = Eigen::Vector3d::Zero();
    for (int k = 0; k < 4; ++k) c += m.V.row(m.T(t, k)).transpose() / 4;
    if (c.x() < 8) m.tag(t) = 1;
    else if (c.x() > 14 && c.x() < 15 && c.y() > 1 && c.y() < 2 && c.z() > 1 && c.z() < 2) m.tag(t) = 1;
    else if (c.y() < 1 && c.x() > 10) m.tag(t) = 10;
  }
  return m;
}
long count(const TetMesh& m, int tag) { return long((m.tag.array() == tag).count()); }
} // namespace

TEST(WallIslands, SmallPieceGoesToTheTissueAroundIt) {
  TetMesh m = model();
  const Eigen::VectorXi before = m.tag;
  const long myo = count(m, 1);
  const IslandReport r = remove_wall_islands(m, 1, 2);
  EXPECT_EQ(r.components, 2);
  EXPECT_EQ(r.removed_tets, 6);  // one cube = 6 tets
  EXPECT_EQ(r.kept_large, 0);
  EXPECT_EQ(count(m, 1), myo - 6);
  for (Eigen::Index t = 0; t < m.T.rows(); ++t) {
    if (before(t) != 1) {
      EXPECT_EQ(m.tag(t), before(t)) << "cell " << t;  // other tissues untouched
    } else if (m.tag(t) != 1) {
      EXPECT_EQ(m.tag(t), 2) << "cell " << t;  // the blood around it
    }
  }
}

TEST(WallIslands, OneComponentIsLeftAlone) {
  TetMesh m = model();
  for (Eigen::Index t = 0; t < m.T.rows(); ++t)
    if (m.tag(t) == 1 && m.V(m.T(t, 0), 0) > 10) m.tag(t) = 2;  // no island
  const Eigen::VectorXi before = m.tag;
  const IslandReport r = remove_wall_islands(m, 1, 2);
  EXPECT_EQ(r.components, 1);
  EXPECT_EQ(r.removed_tets, 0);
  EXPECT_TRUE((m.tag.array() == before.array()).all());
}

TEST(WallIslands, PieceAboveTheFractionIsKept) {
  TetMesh m = model();
  const IslandReport r = remove_wall_islands(m, 1, 2, 0.001);  // 6 of 774 tets > 0.1 %
  EXPECT_EQ(r.removed_tets, 0);
  EXPECT_EQ(r.kept_large, 1);
}
