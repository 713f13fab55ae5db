// Rigid perturbations. Verification: a rotation is an isometry (every edge length and tet
// volume kept to 1e-12 relative), a scaling by s multiplies volumes by s³, composition with
// the inverse is the identity, and fibre angles to the (moved) AB axis are unchanged.
#include "heart_fixture.h"

#include "geometry/axes.h"
#include "core/errors.h"
#include "core/json_file.h"
#include "geometry/transform.h"

#include <fstream>
#include <functional>
#include <gtest/gtest.h>
#include <tuple>
#include <vector>

using namespace ecgtwin;

namespace {

struct Fixture : ::testing::Test {
  Eigen::Matrix3d R = Eigen::AngleAxisd(0.4, Eigen::Vector3d(3, -1, 2).normalized()).toRotationMatrix();
  TetMesh heart = test::make_ellipsoid_heart(50, 30, 20, R, {100, 80, 60}, 12);
  CardiacAxes axes = compute_axes(heart, default_tag_table());
};

double volume(const TetMesh& m, Eigen::Index t) {
  const Eigen::Vector3d a = m.V.row(m.T(t, 0)), b = m.V.row(m.T(t, 1)), c = m.V.row(m.T(t, 2)),
                        d = m.V.row(m.T(t, 3));
  return (b - a).dot((c - a).cross(d - a)) / 6.0;
}

const int kEdges[6][2] = {{0, 1}, {0, 2}, {0, 3}, {1, 2}, {1, 3}, {2, 3}};

} // namespace

TEST_F(Fixture, RotationKeepsEdgeLengthsAndVolumes) {
  for (const char* axis : {"ab", "rl", "pa"}) {
    TetMesh moved = heart;
    const Transform t = compose({parse_step(StepOp::rotate, std::string(axis) + "=10")}, axes);
    transform_mesh(moved, t.matrix);
    ASSERT_EQ(moved.T, heart.T);  // connectivity and node order never change
    ASSERT_EQ(moved.tag, heart.tag);
    double worst_edge = 0, worst_vol = 0;
    for (Eigen::Index e = 0; e < heart.T.rows(); ++e) {
      for (const auto& k : kEdges) {
        const double l0 = (heart.V.row(heart.T(e, k[0])) - heart.V.row(heart.T(e, k[1]))).norm();
        const double l1 = (moved.V.row(moved.T(e, k[0])) - moved.V.row(moved.T(e, k[1]))).norm();
        worst_edge = std::max(worst_edge, std::abs(l1 - l0) / l0);
      }
      worst_vol = std::max(worst_vol, std::abs(volume(moved, e) - volume(heart, e)) / volume(heart, e));
    }
    EXPECT_LT(worst_edge, 1e-12) << axis;
    EXPECT_LT(worst_vol, 1e-12) << axis;
    EXPECT_LT((t.matrix * axes.origin.homogeneous()).head<3>().eval().cwiseAbs().maxCoeff() -
                  axes.origin.cwiseAbs().maxCoeff(), 1e-9);
    EXPECT_LT(((t.matrix * axes.origin.homogeneous()).head<3>() - axes.origin).norm(), 1e-10)
        << "the rotation centre (LV centroid) is fixed";
  }
}

TEST_F(Fixture, RotationAngleAndSense) {
  // +90° about PA (right hand) takes AB onto RL? ab × rl = pa, so rotating ab by +90°
  // about pa gives rl.
  const Transform t = compose({parse_step(StepOp::rotate, "pa=90")}, axes);
  const Eigen::Vector3d moved = t.matrix.topLeftCorner<3, 3>() * axes.ab;
  EXPECT_LT((moved - axes.rl).norm(), 1e-12);
}

TEST_F(Fixture, CompositionWithInverseIsIdentity) {
  const std::vector<TransformStep> steps = {
      parse_step(StepOp::translate, "rl=30"), parse_step(StepOp::rotate, "pa=10"),
      parse_step(StepOp::scale, "1.1"), parse_step(StepOp::rotate, "ab=-7.5"),
      parse_step(StepOp::translate, "si=-12")};
  const Transform t = compose(steps, axes);
  const Transform ti = inverse(t);
  EXPECT_TRUE(ti.inverse);
  EXPECT_LT((ti.matrix * t.matrix - Eigen::Matrix4d::Identity()).cwiseAbs().maxCoeff(), 1e-13);
  TetMesh m = heart;
  transform_mesh(m, t.matrix);
  EXPECT_GT((m.V - heart.V).cwiseAbs().maxCoeff(), 1.0);
  transform_mesh(m, ti.matrix);
  EXPECT_LT((m.V - heart.V).cwiseAbs().maxCoeff(), 1e-10);
  EXPECT_LT((m.fibre - heart.fibre).cwiseAbs().maxCoeff(), 1e-13);
  // A step and its opposite cancel.
  const Transform back = compose({parse_step(StepOp::rotate, "rl=10"), parse_step(StepOp::rotate, "rl=-10")}, axes);
  EXPECT_LT((back.matrix - Eigen::Matrix4d::Identity()).cwiseAbs().maxCoeff(), 1e-13);
}

TEST_F(Fixture, StepsUseTheMovedAxes) {
  // After +90° about PA, AB has moved onto RL; a rotation about the (moved) AB keeps it.
  const Transform t = compose({parse_step(StepOp::rotate, "pa=90"), parse_step(StepOp::rotate, "ab=37")}, axes);
  const Eigen::Vector3d tip = (t.matrix * (axes.origin + axes.ab).homogeneous()).head<3>();
  EXPECT_LT((tip - (axes.origin + axes.rl)).norm(), 1e-12);
  // A translation then a scaling: scaling is about the moved centre of mass.
  const Transform s = compose({parse_step(StepOp::translate, "pa=10"), parse_step(StepOp::scale, "0.9")}, axes);
  const Eigen::Vector3d com = (s.matrix * axes.centre_of_mass.homogeneous()).head<3>();
  EXPECT_LT((com - (axes.centre_of_mass + 10 * axes.torso_pa)).norm(), 1e-12);
}

TEST_F(Fixture, FibreAnglesToAbArePreserved) {
  for (const auto& steps : std::vector<std::vector<TransformStep>>{
           {parse_step(StepOp::rotate, "rl=10"), parse_step(StepOp::rotate, "ab=25")},
           {parse_step(StepOp::scale, "1.1"), parse_step(StepOp::rotate, "pa=-10")}}) {
    const Transform t = compose(steps, axes);
    TetMesh m = heart;
    transform_mesh(m, t.matrix);
    const CardiacAxes moved = transform_axes(axes, t.matrix);
    double worst = 0, norm_err = 0;
    for (Eigen::Index e = 0; e < m.fibre.rows(); ++e) {
      const double before = heart.fibre.row(e).dot(axes.ab.transpose());
      const double after = m.fibre.row(e).dot(moved.ab.transpose());
      worst = std::max(worst, std::abs(after - before));
      norm_err = std::max(norm_err, std::abs(m.fibre.row(e).norm() - 1.0));
      worst = std::max(worst, std::abs(m.sheet.row(e).dot(m.fibre.row(e))));
    }
    EXPECT_LT(worst, 1e-13);
    EXPECT_LT(norm_err, 1e-13) << "fibres are rotated, never scaled";
  }
}

TEST_F(Fixture, ScalingAboutCentreOfMass) {
  TetMesh m = heart;
  const Transform t = compose({parse_step(StepOp::scale, "1.1")}, axes);
  transform_mesh(m, t.matrix);
  const CardiacAxes b = compute_axes(m, default_tag_table());
  EXPECT_LT((b.centre_of_mass - axes.centre_of_mass).norm(), 1e-9);
  EXPECT_NEAR(b.heart_volume, axes.heart_volume * 1.331, 1e-9 * axes.heart_volume);
  EXPECT_LT((m.fibre - heart.fibre).cwiseAbs().maxCoeff(), 1e-15);
}

TEST_F(Fixture, TranslationAlongTorsoAxis) {
  TetMesh m = heart;
  transform_mesh(m, compose({parse_step(StepOp::translate, "si=-30")}, axes).matrix);
  const Eigen::RowVector3d d = (m.V - heart.V).colwise().mean();
  EXPECT_LT((d - Eigen::RowVector3d(0, 0, -30)).norm(), 1e-12);
  CardiacAxes no_torso = axes;
  no_torso.has_torso = false;
  EXPECT_THROW(compose({parse_step(StepOp::translate, "rl=1")}, no_torso), UsageError);
}

// Each bad step is a UsageError whose message starts with the step's name and names no
// command-line flag (the transform verb adds the "--").
TEST(TransformParse, BadStepsAreUsageErrors) {
  const std::vector<std::tuple<StepOp, std::string, std::string>> bad = {
      {StepOp::rotate, "xx=10", "rotate: "},
      {StepOp::translate, "ab=30", "translate: "}, // not a torso axis
      {StepOp::rotate, "si=10", "rotate: "},       // not a cardiac axis
      {StepOp::translate, "rl=nan", "translate: "},
      {StepOp::translate, "rl=inf", "translate: "},
      {StepOp::translate, "rl=3mm", "translate: "},
      {StepOp::translate, "rl", "translate: "},
      {StepOp::scale, "0", "scale: "},
      {StepOp::scale, "nan", "scale: "}};
  for (const auto& [op, text, start] : bad) {
    try {
      parse_step(op, text);
      ADD_FAILURE() << text << " was accepted";
    } catch (const UsageError& e) {
      const std::string m = e.what();
      EXPECT_EQ(m.rfind(start, 0), 0u) << m;
      EXPECT_EQ(m.find("--"), std::string::npos) << m;
    }
  }
  const TransformStep s = parse_step(StepOp::rotate, "pa=-10");
  EXPECT_EQ(s.axis, "pa");
  EXPECT_EQ(s.value, -10);
  EXPECT_EQ(short_name(s), "rot-pa-10");
  EXPECT_EQ(short_name(parse_step(StepOp::scale, "0.9")), "sca-10");
  EXPECT_EQ(short_name(parse_step(StepOp::translate, "rl=30")), "tra-rl+30");
}

TEST(TransformCheck, NonSimilaritiesAreRefused) {
  Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
  m(0, 0) = 2;  // anisotropic scale: fibres could not follow
  EXPECT_THROW(check_similarity(m, "x"), UsageError);
  m(0, 0) = -1;  // reflection: inverts every tet
  EXPECT_THROW(check_similarity(m, "x"), UsageError);
  m(0, 0) = NAN;
  EXPECT_THROW(check_similarity(m, "x"), UsageError);
}

TEST_F(Fixture, HeartOnlyAndJsonRoundTrip) {
  EXPECT_NO_THROW(require_heart_only(heart, default_tag_table()));
  TetMesh model = heart;
  model.tag[0] = 7;
  try {
    require_heart_only(model, default_tag_table());
    FAIL();
  } catch (const UsageError& e) {
    EXPECT_NE(std::string(e.what()).find("'lungs' (tag 7)"), std::string::npos) << e.what();
    EXPECT_EQ(std::string(e.what()).find("--"), std::string::npos) << e.what();
  }
  const Transform t = compose({parse_step(StepOp::rotate, "pa=10"), parse_step(StepOp::scale, "1.1"),
                               parse_step(StepOp::translate, "rl=30")}, axes);
  write_transform("transform_rt.json", t);
  const Transform r = read_transform("transform_rt.json");
  EXPECT_EQ(r.matrix, t.matrix);  // 17 significant digits round-trip exactly
  ASSERT_EQ(r.steps.size(), 3u);
  EXPECT_EQ(r.steps[0].axis, "pa");
  EXPECT_EQ(r.steps[1].op, StepOp::scale);
  EXPECT_EQ(r.steps[2].value, 30);
  EXPECT_EQ(r.origin, t.origin);
  EXPECT_LT((compose(r.steps, axes).matrix - r.matrix).cwiseAbs().maxCoeff(), 1e-15);
  // A malformed transform.json is refused naming the file and the key path.
  const nlohmann::json good = read_json("transform_rt.json");
  const std::vector<std::pair<std::string, std::function<void(nlohmann::json&)>>> bad = {
      {"matrix[2]", [](nlohmann::json& j) { j["matrix"][2] = {0, 0, 1}; }},
      {"matrix[1][3]", [](nlohmann::json& j) { j["matrix"][1][3] = "x"; }},
      {"matrix", [](nlohmann::json& j) { j.erase("matrix"); }},
      {"steps[0].op", [](nlohmann::json& j) { j["steps"][0]["op"] = "shear"; }},
      {"steps[0]", [](nlohmann::json& j) { j["steps"][0]["axis"] = "zz"; }},
      {"steps[1].factor", [](nlohmann::json& j) { j["steps"][1].erase("factor"); }},
      {"steps[2].degrees", [](nlohmann::json& j) { j["steps"][2]["degrees"] = 3; }},
      {"inverse", [](nlohmann::json& j) { j["inverse"] = "yes"; }}};
  for (const auto& [key, edit] : bad) {
    nlohmann::json j = good;
    edit(j);
    std::ofstream("transform_bad.json") << j.dump();
    try {
      read_transform("transform_bad.json");
      ADD_FAILURE() << key << " was accepted";
    } catch (const FormatError& e) {
      EXPECT_EQ(std::string(e.what()).rfind("transform_bad.json: " + key + ":", 0), 0u) << e.what();
    }
  }
}
