// The long axis of biventricular hearts cut at the base (tests/axes/biventricular_fixture.h),
// in random frames: the known long axis is the base-plane normal of the generated shape.
// Verification: AB within 5 degrees of it on every shape, including a heart broader than
// long (whose first principal axis is its broad axis), and the RL check passes.
#include "biventricular_fixture.h"

#include "core/atomic_file.h"
#include "geometry/axes.h"
#include "core/errors.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <random>

using namespace ecgtwin;

namespace {

double angle_deg(const Eigen::Vector3d& u, const Eigen::Vector3d& v) {
  return std::atan2(u.cross(v).norm(), u.dot(v)) * 180.0 / M_PI;
}

Eigen::Matrix3d random_rotation(std::mt19937& rng) {
  std::normal_distribution<double> g;
  Eigen::Quaterniond q(g(rng), g(rng), g(rng), g(rng));
  return q.normalized().toRotationMatrix();
}

const AxisCandidate& find(const CardiacAxes& a, const std::string& name) {
  for (const auto& c : a.candidates)
    if (c.name == name) return c;
  throw std::runtime_error("no candidate " + name);
}

} // namespace

TEST(LongAxis, EveryShapeInRandomFramesWithinFiveDegrees) {
  std::mt19937 rng(21);
  std::uniform_real_distribution<double> shift(-80, 80);
  std::printf("shape frame torso chosen | angle to the known long axis (deg): pca base_normal lv_cavity apex_base | AB\n");
  for (const auto& shape : test::biventricular_shapes())
    for (int frame = 0; frame < 3; ++frame) {
      const Eigen::Matrix3d R = random_rotation(rng);
      const Eigen::Vector3d base(shift(rng), shift(rng), shift(rng));
      const bool torso = frame % 2 == 1;
      const TetMesh m = test::make_biventricular_heart(shape, R, base, 3.5, torso);
      const Eigen::Vector3d known = R.col(0);
      CardiacAxes a;
      ASSERT_NO_THROW(a = compute_axes(m, default_tag_table())) << shape.name << " frame " << frame;
      std::printf("%-12s %d %d %-11s |", shape.name.c_str(), frame, int(torso), a.long_axis.c_str());
      for (const char* n : {"pca", "base_normal", "lv_cavity", "apex_base"})
        std::printf(" %6.2f", find(a, n).valid ? angle_deg(find(a, n).axis, known) : -1.0);
      std::printf(" | %5.2f\n", angle_deg(a.ab, known));
      EXPECT_LT(angle_deg(a.ab, known), 5.0) << shape.name << " frame " << frame << ": " << a.long_axis_rule;
      // RL points from the LV towards the RV (+p of the shape), orthogonal to AB.
      EXPECT_LT(angle_deg(a.rl, R.col(1)), 10.0) << shape.name;
      EXPECT_TRUE(find(a, "base_normal").valid) << find(a, "base_normal").note;
    }
}

TEST(LongAxis, BroadHeartIsNotItsFirstPrincipalAxis) {
  // The geo1-like broad heart: pca is the broad (LV→RV) axis, so the rule must leave it.
  const auto shapes = test::biventricular_shapes();
  const Eigen::Matrix3d R = Eigen::AngleAxisd(0.9, Eigen::Vector3d(1, -2, 0.5).normalized()).toRotationMatrix();
  const TetMesh m = test::make_biventricular_heart(shapes[1], R, {5, -7, 100}, 3.5, true);
  const CardiacAxes a = compute_axes(m, default_tag_table());
  EXPECT_GT(angle_deg(find(a, "pca").axis, R.col(0)), 30.0);
  EXPECT_EQ(a.long_axis, "base_normal");
  EXPECT_NE(a.long_axis_rule.find("broader than long"), std::string::npos) << a.long_axis_rule;
  // Forcing the study's definition reproduces the issue: RL is then near AB, or AB is wrong.
  AxesOptions forced;
  forced.long_axis = "pca";
  try {
    const CardiacAxes b = compute_axes(m, default_tag_table(), forced);
    EXPECT_GT(angle_deg(b.ab, R.col(0)), 30.0);
  } catch (const AlgorithmError& e) {
    EXPECT_NE(std::string(e.what()).find("RL axis is ill-defined"), std::string::npos) << e.what();
  }
  // axes.json carries every candidate and the angles between them.
  write_axes("axes_broad.json", a);
  const std::string text = read_file("axes_broad.json");
  for (const char* key : {"\"long_axis\": \"base_normal\"", "\"long_axis_candidates\"", "\"candidate_angles_deg\"",
                          "\"pca/base_normal\"", "\"apex_base\""})
    EXPECT_NE(text.find(key), std::string::npos) << key;
  EXPECT_EQ(read_axes("axes_broad.json").long_axis, "base_normal");
}

TEST(LongAxis, LongHeartKeepsTheStudyDefinition) {
  // A long LV with a small RV: its first principal axis is within 4 deg of the base
  // normal, so the study's definition is kept (and is right).
  test::BiventricularShape s{"lv_dominant", 12, 140, 26, 8, 10, 16, 100, 20, 24, 3};
  const TetMesh m = test::make_biventricular_heart(s, Eigen::Matrix3d::Identity(), {0, 0, 0}, 3.5, false);
  const CardiacAxes a = compute_axes(m, default_tag_table());
  EXPECT_LT(angle_deg(find(a, "pca").axis, find(a, "base_normal").axis), 4.0);
  EXPECT_EQ(a.long_axis, "pca") << a.long_axis_rule;
  EXPECT_LT(angle_deg(a.ab, Eigen::Vector3d::UnitX()), 4.0);
  // A requested candidate is recorded as such, without a command-line flag's name.
  AxesOptions forced;
  forced.long_axis = "base_normal";
  const CardiacAxes b = compute_axes(m, default_tag_table(), forced);
  EXPECT_EQ(b.long_axis, "base_normal");
  EXPECT_EQ(b.long_axis_rule, "requested by the caller (base_normal)");
}

TEST(LongAxis, WallHolesJoinedToTheBaseDoNotTiltIt) {
  // An RV free wall thinner than a cell: the sampled RV blood touches the outside through
  // holes in it, in patches joined to the base cut down the free wall (as on the meshed
  // septal-strip test heart). A least-squares plane of every opening is pulled towards
  // them; the base normal must not be.
  std::mt19937 rng(2104);
  std::uniform_real_distribution<double> shift(-50, 50);
  for (int frame = 0; frame < 3; ++frame) {
    test::BiventricularShape s{"thin_rv_wall", 10, 70, 31, 7, 30, 8, 58, 36, 40, 0.6};
    const Eigen::Matrix3d R = random_rotation(rng);
    const TetMesh m = test::make_biventricular_heart(s, R, {shift(rng), shift(rng), shift(rng)}, 3.5, frame == 1);
    const CardiacAxes a = compute_axes(m, default_tag_table());
    std::printf("thin RV wall, frame %d: openings %.0f mm^2, base_normal %.2f deg, AB %.2f (%s)\n",
                frame, a.base_area, angle_deg(find(a, "base_normal").axis, R.col(0)), angle_deg(a.ab, R.col(0)),
                a.long_axis.c_str());
    EXPECT_LT(angle_deg(a.ab, R.col(0)), 5.0) << a.long_axis_rule;
    EXPECT_LT(angle_deg(find(a, "base_normal").axis, R.col(0)), 2.0);
  }
}

TEST(LongAxis, ClosedHeartWithoutBaseNormal) {
  // Blood pools closed by a lid of wall: no openings, so no base normal. The broad heart's
  // first principal axis is its broad axis, 85 deg from the long one, and the LV cavity's
  // axis takes over; the long heart keeps the study's definition.
  const Eigen::Matrix3d R = Eigen::AngleAxisd(2.1, Eigen::Vector3d(0.3, 1, -0.4).normalized()).toRotationMatrix();
  test::BiventricularShape broad = test::biventricular_shapes()[1];
  broad.lid = 7;
  const CardiacAxes a = compute_axes(test::make_biventricular_heart(broad, R, {-20, 5, 90}, 3.5, true), default_tag_table());
  EXPECT_FALSE(find(a, "base_normal").valid);
  EXPECT_EQ(a.base_area, 0.0);
  EXPECT_EQ(a.long_axis, "lv_cavity") << a.long_axis_rule;
  EXPECT_NE(a.long_axis_rule.find("broader than long"), std::string::npos) << a.long_axis_rule;
  EXPECT_LT(angle_deg(a.ab, R.col(0)), 5.0) << a.long_axis_rule;
  test::BiventricularShape lv_dominant{"lv_dominant", 12, 140, 26, 8, 10, 16, 100, 20, 24, 3, 7};
  const CardiacAxes b = compute_axes(test::make_biventricular_heart(lv_dominant, R, {0, 0, 0}, 3.5, false), default_tag_table());
  EXPECT_EQ(b.long_axis, "pca") << b.long_axis_rule;
  EXPECT_LT(angle_deg(b.ab, R.col(0)), 5.0) << b.long_axis_rule;
}

TEST(LongAxis, RandomShapesInRandomFrames) {
  // Random sizes and aspect ratios, from long (LV far longer than the pair is broad) to
  // broad, each in a random frame, with or without torso around.
  std::mt19937 rng(2105);
  auto U = [&](double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng); };
  std::printf("random shape: length / breadth | angle to the known long axis (deg): pca base_normal lv_cavity "
              "apex_base | chosen AB\n");
  int broad = 0, long_ = 0;
  for (int i = 0; i < 10; ++i) {
    test::BiventricularShape s;
    s.name = "random" + std::to_string(i);
    s.lv_radius = U(24, 38);
    s.lv_length = U(1.8, 4.2) * s.lv_radius;
    s.lv_wall = U(5, 11);
    s.lv_equator = U(6, 20);
    s.rv_shift = U(0.7, 1.1) * s.lv_radius;
    s.rv_equator = U(6, 24);
    s.rv_length = U(0.6, 0.9) * s.lv_length;
    s.rv_p = U(0.9, 1.4) * s.lv_radius;
    s.rv_q = U(1.0, 1.4) * s.lv_radius;
    s.rv_wall = U(2.5, 5);
    const double length = std::max(s.lv_equator + s.lv_length, s.rv_equator + s.rv_length + s.rv_wall);
    const double breadth = s.lv_radius + s.rv_shift + s.rv_p + s.rv_wall;
    (length > breadth ? long_ : broad) += 1;
    const Eigen::Matrix3d R = random_rotation(rng);
    const Eigen::Vector3d base(U(-80, 80), U(-80, 80), U(-80, 80));
    const TetMesh m = test::make_biventricular_heart(s, R, base, 3.5, i % 2 == 1);
    CardiacAxes a;
    ASSERT_NO_THROW(a = compute_axes(m, default_tag_table())) << s.name;
    std::printf("%-9s %5.2f |", s.name.c_str(), length / breadth);
    for (const char* n : {"pca", "base_normal", "lv_cavity", "apex_base"})
      if (find(a, n).valid) std::printf(" %6.2f", angle_deg(find(a, n).axis, R.col(0)));
      else std::printf("   (%s)", "-"); // not valid (e.g. near-equal eigenvalues)
    std::printf(" | %-11s %5.2f\n", a.long_axis.c_str(), angle_deg(a.ab, R.col(0)));
    EXPECT_LE(angle_deg(a.ab, R.col(0)), 5.0) << s.name << ": " << a.long_axis_rule;
    EXPECT_LT(angle_deg(a.rl, R.col(1)), 15.0) << s.name;
  }
  EXPECT_GE(broad, 2); // the draw covers both kinds (fixed seed)
  EXPECT_GE(long_, 2);
}
