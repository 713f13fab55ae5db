// Cardiac eigenaxes on analytic meshes. Verification: the solid ellipsoid with semi-axes
// a > b > c has covariance diag(a², b², c²)/5 in its own frame, so its eigenaxes are its
// semi-axes (checked within 0.5°) and its eigenvalues a²/5, b²/5, c²/5 (within the
// stair-step discretisation error, 3%).
#include "heart_fixture.h"

#include "core/atomic_file.h"
#include "geometry/axes.h"
#include "core/errors.h"

#include <gtest/gtest.h>

using namespace ecgtwin;

namespace {

double angle_deg(const Eigen::Vector3d& u, const Eigen::Vector3d& v) {
  return std::atan2(u.cross(v).norm(), u.dot(v)) * 180.0 / M_PI;
}

Eigen::Matrix3d some_rotation() {
  return Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
}

} // namespace

TEST(Axes, EllipsoidSemiAxesWithinHalfDegree) {
  const Eigen::Matrix3d R = some_rotation();
  const Eigen::Vector3d centre(10, -20, 30);
  const TetMesh m = test::make_ellipsoid_heart(50, 30, 20, R, centre);
  const CardiacAxes a = compute_axes(m, default_tag_table());
  EXPECT_LT(angle_deg(a.ab, R.col(0)), 0.5);  // base -> apex is +x of the ellipsoid
  EXPECT_LT(angle_deg(a.rl, R.col(1)), 0.5);  // LV -> RV is +y
  EXPECT_LT(angle_deg(a.pa, R.col(2)), 0.5);  // ab × rl = +z
  EXPECT_NEAR(a.eigenvalues[0], 50.0 * 50 / 5, 0.03 * 50 * 50 / 5);
  EXPECT_NEAR(a.eigenvalues[1], 30.0 * 30 / 5, 0.03 * 30 * 30 / 5);
  EXPECT_NEAR(a.eigenvalues[2], 20.0 * 20 / 5, 0.03 * 20 * 20 / 5);
  EXPECT_LT((a.centre_of_mass - centre).norm(), 0.3);
  EXPECT_NEAR(a.heart_volume, 4.0 / 3 * M_PI * 50 * 30 * 20, 0.03 * 4.0 / 3 * M_PI * 50 * 30 * 20);
  // Origin = LV blood centroid = centre + R·(-0.3a, 0, 0).
  EXPECT_LT((a.origin - (centre + R * Eigen::Vector3d(-15, 0, 0))).norm(), 0.5);
  EXPECT_NEAR(a.ab.cross(a.rl).dot(a.pa), 1.0, 1e-12);
  EXPECT_NEAR(a.ab.dot(a.rl), 0.0, 1e-12);
}

TEST(Axes, SolidMomentsOfOneTetAreExact) {
  // Unit right tet: volume 1/6, centroid (1/4,1/4,1/4), covariance (1/80)(I + ... ):
  // ∫x² = 1/60, ∫xy = 1/120 over the tet; cov_xx = (1/60)/(1/6) - 1/16 = 3/80,
  // cov_xy = (1/120)/(1/6) - 1/16 = -1/80.
  TetMesh m;
  m.V.resize(4, 3);
  m.V << 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1;
  m.T.resize(1, 4);
  m.T << 0, 1, 2, 3;
  m.tag = Eigen::VectorXi::Constant(1, 1);
  const SolidMoments s = solid_moments(m, {});
  EXPECT_NEAR(s.volume, 1.0 / 6, 1e-15);
  EXPECT_NEAR(s.centroid.x(), 0.25, 1e-15);
  EXPECT_NEAR(s.covariance(0, 0), 3.0 / 80, 1e-15);
  EXPECT_NEAR(s.covariance(0, 1), -1.0 / 80, 1e-15);
}

TEST(Axes, NearEqualEigenvaluesAreRefused) {
  const TetMesh m = test::make_ellipsoid_heart(30, 30, 30, Eigen::Matrix3d::Identity(), {0, 0, 0}, 16);
  try {
    compute_axes(m, default_tag_table());
    FAIL() << "a ball has no long axis";
  } catch (const AlgorithmError& e) {
    EXPECT_NE(std::string(e.what()).find("ill-defined"), std::string::npos) << e.what();
  }
}

TEST(Axes, MissingBloodPoolIsRefused) {
  TetMesh m = test::make_ellipsoid_heart(50, 30, 20, Eigen::Matrix3d::Identity(), {0, 0, 0}, 16);
  for (Eigen::Index t = 0; t < m.tag.size(); ++t)
    if (m.tag[t] == 3) m.tag[t] = 1;
  EXPECT_THROW(compute_axes(m, default_tag_table()), AlgorithmError);
  TagTable no_rv = default_tag_table();
  no_rv.tags.erase("rv_blood");
  EXPECT_THROW(compute_axes(m, no_rv), UsageError);
}

TEST(Axes, AtrialBloodDecidesBaseToApex) {
  // Put "atrial blood" at the +x end: the apex must then be at -x.
  TetMesh m = test::make_ellipsoid_heart(50, 30, 20, Eigen::Matrix3d::Identity(), {0, 0, 0}, 16);
  for (Eigen::Index t = 0; t < m.T.rows(); ++t) {
    Eigen::Vector3d g = Eigen::Vector3d::Zero();
    for (int k = 0; k < 4; ++k) g += m.V.row(m.T(t, k)).transpose() / 4.0;
    if (g.x() > 35 && m.tag[t] == 1) m.tag[t] = 5;
  }
  const CardiacAxes a = compute_axes(m, default_tag_table());
  EXPECT_LT(a.ab.x(), -0.99);
  EXPECT_NE(a.ab_orientation.find("atrial"), std::string::npos);
}

TEST(Axes, TorsoPcaOfABoxAroundTheHeart) {
  // Heart ellipsoid inside a box 100 (x) × 60 (y) × 200 (z) of torso tissue (tag 12).
  BlockOptions o;
  o.nx = 10, o.ny = 6, o.nz = 20;
  o.origin = {-50, -30, -100};
  o.size = {100, 60, 200};
  o.tag = 12;
  TetMesh box = make_block(o);
  TetMesh heart = test::make_ellipsoid_heart(20, 12, 8, Eigen::Matrix3d::Identity(), {0, 0, 0}, 12);
  // Append the (overlapping, unconnected) heart: PCA only needs volumes.
  TetMesh m = box;
  const Eigen::Index nv = m.V.rows(), nt = m.T.rows();
  m.V.conservativeResize(nv + heart.V.rows(), 3);
  m.V.bottomRows(heart.V.rows()) = heart.V;
  m.T.conservativeResize(nt + heart.T.rows(), 4);
  m.T.bottomRows(heart.T.rows()) = heart.T.array() + int(nv);
  m.tag.conservativeResize(nt + heart.tag.size());
  m.tag.tail(heart.tag.size()) = heart.tag;
  AxesOptions ao;
  ao.torso = TorsoFrame::pca;
  const CardiacAxes a = compute_axes(m, default_tag_table(), ao);
  EXPECT_LT(angle_deg(a.torso_rl, Eigen::Vector3d::UnitX()), 0.1);
  EXPECT_LT(angle_deg(a.torso_pa, Eigen::Vector3d::UnitY()), 0.1);
  EXPECT_LT(angle_deg(a.torso_si, Eigen::Vector3d::UnitZ()), 0.1);
  const CardiacAxes b = compute_axes(m, default_tag_table());
  EXPECT_EQ(b.torso_frame, TorsoFrame::model);
  EXPECT_EQ(b.torso_si, Eigen::Vector3d::UnitZ());
}

TEST(Axes, JsonRoundTripAndValidation) {
  const TetMesh m = test::make_ellipsoid_heart(50, 30, 20, some_rotation(), {1, 2, 3}, 12);
  const CardiacAxes a = compute_axes(m, default_tag_table());
  write_axes("axes_roundtrip.json", a);
  const CardiacAxes b = read_axes("axes_roundtrip.json");
  EXPECT_LT((a.ab - b.ab).norm(), 1e-15);
  EXPECT_LT((a.origin - b.origin).norm(), 1e-12);
  EXPECT_LT((a.eigenvalues - b.eigenvalues).norm(), 1e-9);
  EXPECT_TRUE(b.has_torso);
  const std::string text = read_file("axes_roundtrip.json");
  EXPECT_NE(text.find("\"units\""), std::string::npos);
  write_atomically("axes_bad.json", [](std::ostream& os) {
    os << R"({"origin": [0,0,0], "ab": [1,0,0], "rl": [1,0,0], "pa": [0,0,1], "centre_of_mass": [0,0,0]})";
  });
  EXPECT_THROW(read_axes("axes_bad.json"), FormatError);
  write_atomically("axes_nokey.json", [](std::ostream& os) { os << R"({"origin": [0,0,0]})"; });
  try {
    read_axes("axes_nokey.json");
    FAIL();
  } catch (const FormatError& e) {
    EXPECT_NE(std::string(e.what()).find("'ab'"), std::string::npos) << e.what();
  }
}
