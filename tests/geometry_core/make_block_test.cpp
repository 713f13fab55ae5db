#include "geometry/make_block.h"
#include "core/errors.h"

#include <gtest/gtest.h>

using namespace ecgtwin;

TEST(MakeBlock, CountsAndVolume) {
  BlockOptions o;
  o.nx = 3; o.ny = 4; o.nz = 5;
  o.size = {3, 8, 15};
  const TetMesh m = make_block(o);
  EXPECT_EQ(m.V.rows(), 4 * 5 * 6);
  EXPECT_EQ(m.T.rows(), 6 * 3 * 4 * 5);
  double total = 0;
  for (Eigen::Index t = 0; t < m.T.rows(); ++t) {
    const Eigen::Vector3d a = m.V.row(m.T(t, 1)) - m.V.row(m.T(t, 0));
    const Eigen::Vector3d b = m.V.row(m.T(t, 2)) - m.V.row(m.T(t, 0));
    const Eigen::Vector3d c = m.V.row(m.T(t, 3)) - m.V.row(m.T(t, 0));
    const double v = a.dot(b.cross(c)) / 6;
    EXPECT_GT(v, 0) << "tet " << t;
    total += v;
  }
  EXPECT_NEAR(total, 3.0 * 8 * 15, 1e-9);
}

TEST(MakeBlock, RejectsBadCounts) {
  BlockOptions o;
  o.nx = 0;
  EXPECT_THROW(make_block(o), UsageError);
}
