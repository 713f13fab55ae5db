// UTC on synthetic torsos (tests/utc/synthetic_torso.h). Analytic expectations: on a
// torso whose rims are flat, z = h / height exactly; on a left/right symmetric section
// the centroid lies on the midline, so the anterior midline has phi = 0, the posterior
// one phi = -1 and the left side phi > 0; UTC do not depend on where the torso is or
// how it is tilted.
#include "coords/sections.h"
#include "coords/skin.h"
#include "geometry/make_block.h"
#include "coords/utc.h"
#include "core/errors.h"
#include "synthetic_torso.h"

#include <gtest/gtest.h>

using namespace ecgtwin;
using namespace ecgtwin::coords;
using ecgtwin::test::TorsoSpec;

namespace {

Eigen::Matrix3d tilt() {
  return (Eigen::AngleAxisd(0.45, Eigen::Vector3d(1, 2, 0.5).normalized()) *
          Eigen::AngleAxisd(-0.3, Eigen::Vector3d::UnitZ())).toRotationMatrix();
}

UtcOptions options_for(const TorsoSpec& s) {
  UtcOptions o;
  o.si = s.R * Eigen::Vector3d::UnitZ();
  o.anterior = s.R * Eigen::Vector3d::UnitY();
  return o;
}

} // namespace

TEST(Utc, FlatRimsGiveZZeroAndOneAndLinearHeight) {
  TorsoSpec s;
  s.dent = 0.3;
  const auto m = test::make_torso(s);
  const Utc u = compute_utc(m, options_for(s));
  EXPECT_NEAR(u.frame.h0, 0, 1e-9);
  EXPECT_NEAR(u.frame.h1, s.height, 1e-9);
  for (Eigen::Index i = 0; i < m.V.rows(); ++i) {
    const int ring = int(i) / s.seg;
    EXPECT_NEAR(u.z[i], double(ring) / (s.rings - 1), 1e-12) << "point " << i;
    if (ring == 0) {
      EXPECT_EQ(u.z[i], 0.0);
    }
    if (ring == s.rings - 1) {
      EXPECT_NEAR(u.z[i], 1.0, 1e-15);
    }
  }
  // Monotonic: along every column of the mesh z strictly increases upwards.
  for (int j = 0; j < s.seg; ++j)
    for (int i = 1; i < s.rings; ++i) EXPECT_GT(u.z[i * s.seg + j], u.z[(i - 1) * s.seg + j]);
}

TEST(Utc, PhiZeroOnAnteriorMidlinePositiveLeftMinusOnePosterior) {
  TorsoSpec s;
  s.dent = 0.35; // non-convex posterior groove: the centroid moves forward, not sideways
  const auto m = test::make_torso(s);
  const Utc u = compute_utc(m, options_for(s));
  for (int i = 0; i < s.rings; ++i) {
    const int row = i * s.seg;
    EXPECT_NEAR(u.phi[row], 0, 1e-9) << "anterior midline, ring " << i;
    EXPECT_NEAR(u.phi[row + s.seg / 2], -1, 1e-9) << "posterior midline, ring " << i;
    EXPECT_GT(u.phi[row + s.seg / 4], 0) << "subject's left";
    EXPECT_LT(u.phi[row + 3 * s.seg / 4], 0) << "subject's right";
    for (int j = 1; j < s.seg / 2; ++j) // mirror symmetry
      EXPECT_NEAR(u.phi[row + j], -u.phi[row + s.seg - j], 1e-9);
  }
  for (Eigen::Index i = 0; i < m.V.rows(); ++i) {
    EXPECT_GE(u.phi[i], -1);
    EXPECT_LT(u.phi[i], 1);
  }
}

TEST(Utc, IndependentOfTiltAndPosition) {
  TorsoSpec s;
  s.dent = 0.3;
  s.rim_slant = 25;
  const Utc ref = compute_utc(test::make_torso(s), options_for(s));
  s.R = tilt();
  s.shift = Eigen::Vector3d(-310, 45, 1200);
  const auto m = test::make_torso(s);
  const Utc u = compute_utc(m, options_for(s));
  EXPECT_GT(std::abs(u.frame.si.z() - 1), 0.05) << "the SI axis is not a coordinate axis";
  for (Eigen::Index i = 0; i < m.V.rows(); ++i) {
    EXPECT_NEAR(u.z[i], ref.z[i], 1e-9);
    EXPECT_NEAR(std::remainder(u.phi[i] - ref.phi[i], 2.0), 0, 1e-9);
  }
}

TEST(Utc, SlantedOpenRimsBoundTheBand) {
  TorsoSpec s;
  s.rim_slant = 30; // rims: top from 390 to 450 mm, bottom from -30 to 30 mm
  const auto m = test::make_torso(s);
  const Utc u = compute_utc(m, options_for(s));
  EXPECT_NEAR(u.frame.h0, 30, 1e-9) << "lowest closed section: the top of the bottom rim";
  EXPECT_NEAR(u.frame.h1, s.height - 30, 1e-9) << "highest: the bottom of the top rim";
  // The anterior rim points reach z = 0 below and z = 1 above; the rest lie outside.
  EXPECT_NEAR(u.z[0], 0, 1e-12);
  EXPECT_NEAR(u.z[(s.rings - 1) * s.seg + s.seg / 2], 1, 1e-12);
  EXPECT_GT(u.z[(s.rings - 1) * s.seg], 1);
  EXPECT_LT(u.z[s.seg / 2], 0);
}

TEST(Utc, CapsCloseTheSurface) {
  TorsoSpec s;
  s.caps = true;
  const auto m = test::make_torso(s);
  const Utc u = compute_utc(m, options_for(s));
  EXPECT_NEAR(u.frame.h0, 0, 1e-9);
  EXPECT_NEAR(u.frame.h1, s.height, 1e-9);
  EXPECT_EQ(u.z[m.V.rows() - 2], 0.0);
  EXPECT_NEAR(u.z[m.V.rows() - 1], 1.0, 1e-15);
}

TEST(Utc, ArmOpeningIsAnEndAndShortensTheBand) {
  TorsoSpec s;
  const auto full = test::make_torso(s);
  // Cut a 90 × ~120 mm opening on the left side between 320 and 410 mm (an arm).
  const auto m = test::remove_faces(full, [](const Eigen::Vector3d& c) {
    return c.z() > 320 && c.z() < 410 && c.x() > 130;
  });
  const Utc u = compute_utc(m, options_for(s));
  EXPECT_NEAR(u.frame.h0, 0, 1e-9);
  EXPECT_NEAR(u.frame.h1, 320, 1e-9) << "the lowest ring the opening touches (rings every 10 mm)";
}

TEST(Utc, HoleInTheBandIsRefusedAndNamed) {
  TorsoSpec s;
  const auto m = test::remove_faces(test::make_torso(s), [](const Eigen::Vector3d& c) {
    return c.z() > 200 && c.z() < 215 && c.y() > 100 && std::abs(c.x()) < 12;
  });
  try {
    compute_utc(m, options_for(s));
    FAIL() << "a hole in the band must be refused";
  } catch (const AlgorithmError& e) {
    EXPECT_NE(std::string(e.what()).find("hole"), std::string::npos) << e.what();
    const std::string w = e.what();
    const auto at = w.find("z = ");
    ASSERT_NE(at, std::string::npos) << w;
    EXPECT_NEAR(std::stod(w.substr(at + 4)), 210.0 / 420, 0.03) << w;
  }
}

TEST(Utc, SectionsOfANonConvexLoop) {
  TorsoSpec s;
  s.dent = 0.4;
  const auto m = test::make_torso(s);
  const Eigen::VectorXd h = m.V.col(2);
  const Section sec = slice_surface(m.V, m.F, h, Eigen::Vector3d::UnitY(), Eigen::Vector3d::UnitX(), 123.4);
  ASSERT_EQ(sec.loops.size(), 1u);
  ASSERT_TRUE(sec.closed());
  // Area of the dented polygon, computed independently from the ring points.
  double area = 0;
  for (int j = 0; j < s.seg; ++j) {
    const Eigen::Vector3d p = m.V.row(j), q = m.V.row((j + 1) % s.seg);
    area += 0.5 * (p.x() * q.y() - q.x() * p.y());
  }
  EXPECT_NEAR(sec.loops[0].area, std::abs(area), 1e-6 * std::abs(area));
  EXPECT_NEAR(sec.loops[0].centroid.y(), 0, 1e-9) << "left/right symmetric";
  EXPECT_GT(sec.loops[0].centroid.x(), 1) << "the posterior groove moves the centroid forward";
}

TEST(Utc, BadAxesAreUsageErrors) {
  TorsoSpec s;
  const auto m = test::make_torso(s);
  UtcOptions o;
  o.anterior = Eigen::Vector3d(0, 0, 2);
  EXPECT_THROW(compute_utc(m, o), UsageError);
  o = UtcOptions{};
  o.si = Eigen::Vector3d::Zero();
  EXPECT_THROW(compute_utc(m, o), UsageError);
}

TEST(Utc, SkinOfABlockModel) {
  // A closed box 100 × 60 × 200 mm: band = its full height; the front face (y = 60) is
  // anterior, its vertical midline x = 50 has phi = 0, the left face x = 100 phi = 0.5
  // at the section centroid's depth y = 30.
  BlockOptions b;
  b.nx = 4;
  b.ny = 2;
  b.nz = 8;
  b.size = Eigen::Vector3d(100, 60, 200);
  const TetMesh m = make_block(b);
  const SurfaceMesh skin = skin_of(m, default_tag_table());
  ASSERT_EQ(skin.F.rows(), 2 * (2 * 4 * 2 + 2 * 4 * 8 + 2 * 2 * 8));
  const Utc u = compute_utc(skin, UtcOptions{});
  EXPECT_NEAR(u.frame.h0, 0, 1e-12);
  EXPECT_NEAR(u.frame.h1, 200, 1e-12);
  const auto& pid = skin.point_data.at("parent_id");
  int checked = 0;
  for (Eigen::Index i = 0; i < skin.V.rows(); ++i) {
    const Eigen::Vector3d p = skin.V.row(i);
    EXPECT_EQ((m.V.row(long(pid(i, 0))) - skin.V.row(i)).norm(), 0.0);
    if (p.z() > 0 && p.z() < 200 && p.y() == 60 && p.x() == 50) {
      EXPECT_NEAR(u.phi[i], 0, 1e-12);
      ++checked;
    }
    if (p.z() > 0 && p.z() < 200 && p.x() == 100 && p.y() == 30) {
      EXPECT_NEAR(u.phi[i], 0.5, 1e-12);
      ++checked;
    }
  }
  EXPECT_EQ(checked, 14);
}
