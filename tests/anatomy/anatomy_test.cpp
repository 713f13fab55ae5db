// The tiny preset generated in memory (once for the suite): validity, quality, volumes
// against the analytic model's, fibres, stimuli and landmarks; and the refusals.
#include "anatomy/generate_anatomy.h"
#include "anatomy/mesh_statistics.h"
#include "anatomy/transmural.h"
#include "core/errors.h"

#include <gtest/gtest.h>
#include <cmath>

using namespace ecgtwin;
using namespace ecgtwin::anatomy;

class TinyAnatomy : public ::testing::Test {
protected:
  static void SetUpTestSuite() {
    AnatomyOptions o;
    o.preset = preset_by_name("tiny");
    o.seed = 0; // the committed meshes/tiny seed; bone by centroid on tiny varies with the seed (see docs)
    a_ = new Anatomy(generate_anatomy(o));
  }
  static void TearDownTestSuite() { delete a_; }
  static Anatomy* a_;
};
Anatomy* TinyAnatomy::a_ = nullptr;

TEST_F(TinyAnatomy, ValidAndWithinTetBudget) {
  const TetMesh& m = a_->mesh;
  EXPECT_LE(m.T.rows(), 30000);
  const MeshStatistics s = mesh_statistics(m);
  EXPECT_EQ(s.inverted_or_degenerate, 0);
  EXPECT_GT(s.min_volume, 0);
  EXPECT_GE(s.min_dihedral_deg, 10.0);
  for (int tag : {1, 2, 3, 7, 8, 9, 10, 11, 12, 14}) EXPECT_GT(s.tets.count(tag), 0u) << "tag " << tag;
}

TEST_F(TinyAnatomy, VolumesMatchTheAnalyticModelWithin10Percent) {
  // Expected: the analytic model's volumes (with tiny's skin thickness, 5 mm of the 17 mm
  // skin + fat) on an independent 1 mm grid.
  const TorsoDims d = preset_dims(preset_by_name("tiny"), TorsoDims{});
  ASSERT_DOUBLE_EQ(d.skin, 5.0);
  ASSERT_DOUBLE_EQ(d.skin + d.fat, 17.0);
  const auto expected = analytic_volumes(d, 1.0);
  const MeshStatistics s = mesh_statistics(a_->mesh);
  auto vol = [](const std::map<int, double>& v, const std::vector<int>& tags) {
    double x = 0;
    for (int t : tags) x += v.count(t) ? v.at(t) : 0.0;
    return x;
  };
  const std::vector<std::pair<std::vector<int>, std::vector<int>>> groups = {
      {{1, 14}, {1}}, {{2}, {2}}, {{3}, {3}}, {{7}, {7}}, {{8}, {8}}, {{9}, {9}},
      {{10, 11}, {10, 11}}, {{10}, {10}}, {{11}, {11}}, {{12}, {12}}};
  for (const auto& [measured_tags, expected_tags] : groups) {
    const double me = vol(s.volume, measured_tags), ex = vol(expected, expected_tags);
    EXPECT_NEAR(me / ex, 1.0, 0.10) << "tag " << measured_tags.front() << ": " << me / 1000
                                    << " ml vs " << ex / 1000 << " ml";
  }
  // The skin is a true layer: its volume is the outer surface area times its thickness.
  const double area = a_->sidecar["skin_layer"]["outer_area_mm2"];
  EXPECT_NEAR(area, 5.1e5, 0.3e5); // the torso's outer surface, ~0.51 m^2
  EXPECT_NEAR(s.volume.at(11) / (area * d.skin), 1.0, 0.10);
}

TEST_F(TinyAnatomy, FibresUnitOrthogonalAndHelixAngleFollowsTheRule) {
  const TetMesh& m = a_->mesh;
  const Eigen::VectorXd phi = m.point_data.at("transmural");
  const auto& ax = a_->sidecar["heart"]["long_axis"];
  const Eigen::Vector3d a(ax[0].get<double>(), ax[1].get<double>(), ax[2].get<double>());
  double sum[3] = {0, 0, 0}, phis[3] = {0, 0, 0};
  int n[3] = {0, 0, 0};
  for (Eigen::Index t = 0; t < m.T.rows(); ++t) {
    const Eigen::Vector3d f = m.fibre.row(t), s = m.sheet.row(t);
    if (m.tag(t) != 1 && m.tag(t) != 14) {
      EXPECT_EQ(f.norm(), 0.0);
      continue;
    }
    ASSERT_NEAR(f.norm(), 1.0, 1e-9);
    ASSERT_NEAR(s.norm(), 1.0, 1e-9);
    ASSERT_NEAR(f.dot(s), 0.0, 1e-9);
    // Independent frame: transmural t from the P1 gradient, l = -a projected, c = l × t.
    const Eigen::Vector3d g = tet_gradient(m, t, phi);
    if (g.norm() < 1e-9) continue;
    const Eigen::Vector3d tr = g.normalized();
    const Eigen::Vector3d l = (-a + a.dot(tr) * tr).normalized(), c = l.cross(tr);
    double alpha = std::atan2(f.dot(l), f.dot(c)) * 180 / M_PI;
    if (alpha > 90) alpha -= 180;
    if (alpha <= -90) alpha += 180;
    double pt = 0;
    for (int k = 0; k < 4; ++k) pt += phi(m.T(t, k)) / 4;
    const int bin = pt < 0.25 ? 0 : (pt > 0.4 && pt < 0.6 ? 1 : (pt > 0.75 ? 2 : -1));
    if (bin < 0) continue;
    sum[bin] += alpha;
    phis[bin] += pt;
    n[bin] += 1;
  }
  for (int b = 0; b < 3; ++b) {
    ASSERT_GT(n[b], 10) << "bin " << b;
    const double rule = 60.0 - 120.0 * phis[b] / n[b];
    EXPECT_NEAR(sum[b] / n[b], rule, 10.0) << "bin " << b << " (endo/mid/epi)";
  }
}

TEST_F(TinyAnatomy, FiveStimulusSitesOnTheHeartWall) {
  const auto& sites = a_->stimuli["sites"];
  ASSERT_EQ(sites.size(), 5u);
  const TetMesh& m = a_->mesh;
  std::vector<bool> wall(static_cast<size_t>(m.V.rows()));
  for (Eigen::Index t = 0; t < m.T.rows(); ++t)
    if (m.tag(t) == 1 || m.tag(t) == 14)
      for (int k = 0; k < 4; ++k) wall[static_cast<size_t>(m.T(t, k))] = true;
  int lv = 0;
  for (const auto& s : sites) {
    lv += s["name"].get<std::string>().rfind("lv_", 0) == 0;
    ASSERT_FALSE(s["nodes"].empty());
    const Eigen::Vector3d c(s["centre"][0].get<double>(), s["centre"][1].get<double>(),
                            s["centre"][2].get<double>());
    for (int v : s["nodes"]) {
      EXPECT_TRUE(wall[static_cast<size_t>(v)]);
      EXPECT_LT((m.V.row(v).transpose() - c).norm(), 10.0);
    }
  }
  EXPECT_EQ(lv, 3);
}

TEST_F(TinyAnatomy, ElectrodeTargetsLieOnTheSkinNearASkinNode) {
  const TetMesh& m = a_->mesh;
  const TorsoDims d;
  ASSERT_EQ(a_->landmarks["electrodes"].size(), 9u);
  for (const auto& e : a_->landmarks["electrodes"]) {
    const Eigen::Vector3d x(e["xyz"][0].get<double>(), e["xyz"][1].get<double>(), e["xyz"][2].get<double>());
    const double f = std::pow(x.x() / d.a, 2) + std::pow(x.y() / d.b, 2) + std::pow(x.z() / d.c, 12);
    EXPECT_NEAR(f, 1.0, 1e-9) << e["name"];
    const int node = e["skin_node"];
    EXPECT_LT((m.V.row(node).transpose() - x).norm(), 40.0) << e["name"]; // tiny: ~35 mm skin edges
  }
}

TEST(Anatomy, UnknownPresetIsAUsageError) { EXPECT_THROW(preset_by_name("huge"), UsageError); }

TEST(Anatomy, OversizedHeartDoesNotFit) {
  TorsoDims d;
  d.heart_scale = 2.0;
  EXPECT_THROW(check_heart_fits(d, 2.0), AlgorithmError);
  EXPECT_NO_THROW(check_heart_fits(TorsoDims{}, 2.0));
}
