// Behaviour of the Eikonal solver and of compute_activation: determinism across thread
// counts, several sources as the minimum of single-source solutions, passive tissue,
// unreached regions, bad stimuli, missing fibres.
#include "forward/eikonal_activation.h"
#include "forward/eikonal_verification.h"
#include "core/errors.h"
#include "geometry/make_block.h"

#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <cmath>
#include <cstring>
#include <fstream>
#include <limits>
#include <random>

namespace ecgtwin {
namespace {

TetMesh block(int n, double size) {
  BlockOptions o;
  o.nx = o.ny = o.nz = n;
  o.size = Eigen::Vector3d::Constant(size);
  return make_block(o);
}

/// A block with a smoothly varying fibre field (rotating with x) and sheets.
TetMesh fibred_block(int n, double size) {
  TetMesh m = block(n, size);
  m.fibre.resize(m.T.rows(), 3);
  m.sheet.resize(m.T.rows(), 3);
  for (long t = 0; t < m.T.rows(); ++t) {
    Eigen::Vector3d c = Eigen::Vector3d::Zero();
    for (int k = 0; k < 4; ++k) c += m.V.row(m.T(t, k)).transpose() / 4;
    const double a = 1.2 * c.x() / size;
    m.fibre.row(t) << std::cos(a), std::sin(a), 0.2;
    m.sheet.row(t) << 0, 0.2, 1;
  }
  return m;
}

forward::StimulusSite site(const std::string& name, double onset, std::vector<long> nodes) {
  forward::StimulusSite s;
  s.name = name;
  s.onset_ms = onset;
  s.nodes = std::move(nodes);
  return s;
}

TEST(Eikonal, ByteIdenticalAtAnyThreadCount) {
  const TetMesh m = fibred_block(14, 14);
  const std::vector<forward::StimulusSite> sites = {site("a", 0, {0, 1, 15}), site("b", 7.5, {3000})};
  for (bool factored : {true, false}) {
    forward::ActivationOptions o;
    o.factored = factored;
    Eigen::VectorXd t1, t2;
    {
      tbb::global_control gc(tbb::global_control::max_allowed_parallelism, 1);
      t1 = forward::compute_activation(m, default_tag_table(), forward::default_cv_table(), sites, o).time;
    }
    {
      tbb::global_control gc(tbb::global_control::max_allowed_parallelism, 2);
      t2 = forward::compute_activation(m, default_tag_table(), forward::default_cv_table(), sites, o).time;
    }
    ASSERT_EQ(t1.size(), t2.size());
    EXPECT_EQ(std::memcmp(t1.data(), t2.data(), sizeof(double) * t1.size()), 0) << "factored " << factored;
    EXPECT_TRUE(t1.allFinite());
  }
}

TEST(Eikonal, FactoredSchemeOnVaryingFibresConvergesFasterToTheSameSolution) {
  // Fibres rotating by 69 degrees across the block: the factor (the source's metric) is
  // only a helper there, used where the tet's metric is within 10 % of the source's and the
  // characteristic follows the source's ray; the local solver uses each tet's own metric.
  // Both schemes on n = 16 are compared with the factored solution on n = 32 at the coarse
  // nodes (no exact solution here). Measured: factored max 7.5 %, mean 1.0 %; plain max
  // 17 %, mean 1.9 %.
  const double size = 16;
  Eigen::VectorXd t[2][2]; // [level][factored]
  for (int level = 0; level < 2; ++level) {
    const int n = 16 << level, r = 1 << level;
    const TetMesh m = fibred_block(n, size);
    const std::vector<forward::StimulusSite> sites = {site("a", 0, {2 * r + (n + 1) * (3 * r + (n + 1) * 4 * r)})};
    for (int f = 0; f < 2; ++f) {
      forward::ActivationOptions o;
      o.factored = f == 1;
      const Eigen::VectorXd full = forward::compute_activation(m, default_tag_table(), forward::default_cv_table(), sites, o).time;
      t[level][f].resize(17 * 17 * 17);
      for (int k = 0; k <= 16; ++k)
        for (int j = 0; j <= 16; ++j)
          for (int i = 0; i <= 16; ++i) t[level][f][i + 17 * (j + 17 * k)] = full[r * (i + (n + 1) * (j + (n + 1) * k))];
    }
  }
  const Eigen::VectorXd& ref = t[1][1];
  double max_rel[2] = {0, 0}, mean_rel[2] = {0, 0};
  long count = 0;
  for (long i = 0; i < ref.size(); ++i) {
    if (ref[i] < 2) continue; // the source's neighbourhood
    ++count;
    for (int f = 0; f < 2; ++f) {
      const double e = std::abs(t[0][f][i] - ref[i]) / ref[i];
      max_rel[f] = std::max(max_rel[f], e), mean_rel[f] += e;
    }
  }
  ASSERT_GT(count, 4000);
  for (double& x : mean_rel) x /= double(count);
  EXPECT_LT(max_rel[1], 0.1);
  EXPECT_LT(mean_rel[1], 0.015);
  EXPECT_GT(max_rel[0], 1.5 * max_rel[1]);
  EXPECT_GT(mean_rel[0], 1.5 * mean_rel[1]);
  // The total activation time agrees between the schemes within the discretisation error.
  EXPECT_NEAR(t[0][1].maxCoeff(), t[0][0].maxCoeff(), 0.015 * t[0][0].maxCoeff());
  EXPECT_NEAR(t[0][1].maxCoeff(), ref.maxCoeff(), 0.015 * ref.maxCoeff());
}

TEST(Eikonal, SeveralSourcesAreTheMinimumOfSingleSources) {
  const TetMesh m = fibred_block(16, 16);
  const TagTable tags = default_tag_table();
  const forward::CvTable cv = forward::default_cv_table();
  // Each front keeps to its own vertices (EikonalOptions::sources), then is solved again
  // alone near the meeting lines (meeting_rings): T is the minimum of the single-source
  // solutions at every node, to a few times the acceptance tolerance (1e-9·T + 1e-9 ms).
  // Mixing the fronts in one interpolation made it up to 0.3 % earlier here; keeping them
  // apart without the second solve, up to 1.9 % later near the meeting line. Four pairs
  // of stimulus nodes (i, j, k grid indices): with the release window of 2 median heights
  // (before) pairs 2 and 3 were later than the minimum by 7e-4 and 1e-3 relative.
  auto node = [](long i, long j, long k) { return i + 17 * (j + 17 * k); };
  const long pairs[4][2] = {{node(2, 3, 4), node(13, 12, 11)}, {node(1, 8, 2), node(15, 5, 14)},
                            {node(8, 1, 8), node(8, 15, 8)}, {node(4, 4, 4), node(12, 10, 6)}};
  for (const auto& p : pairs) {
    const long a = p[0], b = p[1];
    const Eigen::VectorXd ta = forward::compute_activation(m, tags, cv, {site("a", 0, {a})}).time;
    const Eigen::VectorXd tb = forward::compute_activation(m, tags, cv, {site("b", 4, {b})}).time;
    const Eigen::VectorXd tab = forward::compute_activation(m, tags, cv, {site("a", 0, {a}), site("b", 4, {b})}).time;
    double worst = 0;
    long worst_node = -1;
    for (long i = 0; i < m.V.rows(); ++i) {
      const double mn = std::min(ta[i], tb[i]);
      const double d = std::abs(tab[i] - mn) / (mn + 1);
      if (d > worst) worst = d, worst_node = i;
    }
    EXPECT_LT(worst, 1e-8) << "stimuli at nodes " << a << ", " << b << ": node " << worst_node << ": "
                           << tab[worst_node] << " ms, single-source minimum "
                           << std::min(ta[worst_node], tb[worst_node]) << " ms";
  }
}

TEST(Eikonal, PassiveTissueAndUnreachedRegions) {
  // Two slabs of myocardium (tag 1) separated by a blood slab (tag 2, passive).
  TetMesh m = block(12, 12);
  for (long t = 0; t < m.T.rows(); ++t) {
    double x = 0;
    for (int k = 0; k < 4; ++k) x += m.V(m.T(t, k), 0) / 4;
    m.tag[t] = (x > 5 && x < 7) ? 2 : 1;
  }
  forward::CvTable iso;
  iso.tissues["myocardium"] = {0.5, 0.5, 0.5};
  const std::vector<forward::StimulusSite> left = {site("left", 0, {0})};
  try {
    forward::compute_activation(m, default_tag_table(), iso, left);
    FAIL() << "an unreached region must be an error";
  } catch (const AlgorithmError& e) {
    EXPECT_NE(std::string(e.what()).find("no stimulus reaches"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("myocardium"), std::string::npos) << e.what();
  }
  forward::ActivationOptions o;
  o.allow_unreached = true;
  const forward::Activation a = forward::compute_activation(m, default_tag_table(), iso, left, o);
  long nan_left = 0, nan_right = 0, middle = 0;
  for (long i = 0; i < m.V.rows(); ++i) {
    const double x = m.V(i, 0);
    if (x <= 5) nan_left += std::isnan(a.time[i]);
    if (x >= 7) nan_right += std::isnan(a.time[i]);
    if (x == 6) middle += std::isnan(a.time[i]);
  }
  EXPECT_EQ(nan_left, 0);
  EXPECT_EQ(nan_right, 6 * 13 * 13); // x = 7..12, all unreached
  EXPECT_EQ(middle, 13 * 13);        // inside the blood slab: passive
  EXPECT_EQ(a.passive_nodes, 13 * 13);
  EXPECT_EQ(a.unreached_nodes, 6 * 13 * 13);
  EXPECT_EQ(a.last_region, "myocardium");
  EXPECT_NEAR(a.last, (m.V.row(a.last_node)).norm() / 0.5, 0.15 * a.last);
}

TEST(Eikonal, BadInputIsRefusedWithTheEntityNamed) {
  const TetMesh m = block(4, 4);
  forward::CvTable iso;
  iso.tissues["myocardium"] = {0.5, 0.5, 0.5};
  try {
    forward::compute_activation(m, default_tag_table(), iso, {site("apex", 0, {125})});
    FAIL();
  } catch (const FormatError& e) {
    EXPECT_NE(std::string(e.what()).find("node 125 out of range"), std::string::npos) << e.what();
  }
  // Anisotropic velocities need fibres.
  forward::ActivationOptions o;
  o.mesh_name = "heart.vtu";
  try {
    forward::compute_activation(m, default_tag_table(), forward::default_cv_table(), {site("apex", 0, {0})}, o);
    FAIL();
  } catch (const FormatError& e) {
    EXPECT_NE(std::string(e.what()).find("heart.vtu"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("no fibres"), std::string::npos) << e.what();
  }
  // Several bad fibres on a mesh large enough to be checked in parallel: the first tet
  // in tet order is named, at any thread count.
  TetMesh big = fibred_block(40, 10);
  for (Eigen::Index t = big.T.rows() - 1; t >= 1000; t -= 997) big.fibre.row(t).setZero();
  big.fibre.row(1000).setZero();
  big.fibre(1003, 1) = std::numeric_limits<double>::quiet_NaN();
  for (const int threads : {1, 2}) {
    const tbb::global_control limit(tbb::global_control::max_allowed_parallelism, std::size_t(threads));
    try {
      forward::compute_activation(big, default_tag_table(), forward::default_cv_table(), {site("apex", 0, {0})}, o);
      FAIL();
    } catch (const FormatError& e) {
      EXPECT_NE(std::string(e.what()).find("tet 1000: fibre is zero or not finite"), std::string::npos) << e.what();
    }
  }
  // A ball holding no node.
  forward::StimulusSite ball;
  ball.name = "far";
  ball.ball = true;
  ball.centre = {100, 100, 100};
  ball.radius = 1;
  EXPECT_THROW(forward::compute_activation(m, default_tag_table(), iso, {ball}), AlgorithmError);
  // No active tissue at all.
  forward::CvTable none;
  none.tissues["lungs"] = {0.5, 0.5, 0.5};
  EXPECT_THROW(forward::compute_activation(m, default_tag_table(), none, {site("a", 0, {0})}), AlgorithmError);
}

TEST(Eikonal, StimuliJsonRefusesUnknownKeysWithTheirPath) {
  const std::string dir = ::testing::TempDir();
  auto refused = [&](const std::string& text) -> std::string {
    const std::string path = dir + "/stim_keys.json";
    std::ofstream(path) << text;
    try {
      forward::read_stimuli(path);
    } catch (const FormatError& e) {
      return e.what();
    }
    return "accepted";
  };
  EXPECT_NE(refused(R"({"sites": [{"onset_ms": 0, "nodes": [1], "onset": 3}]})").find("stim_keys.json: sites[0].onset: unknown key"),
            std::string::npos);
  EXPECT_NE(refused(R"({"sites": [{"onset_ms": 0, "nodes": [1]}], "unit": {}})").find("unit: unknown key"), std::string::npos);
  EXPECT_NE(refused(R"({"units": {"onset": "ms"}, "sites": [{"onset_ms": 0, "nodes": [1]}]})").find("units.onset: unknown key"),
            std::string::npos);
  // What the anatomy generator writes is accepted.
  EXPECT_EQ(refused(R"({"units": {"onset_ms": "ms", "centre": "mm", "radius": "mm"}, "nodes_refer_to": "model.vtu",
                        "sites": [{"name": "a", "onset_ms": 0, "centre": [0, 0, 0], "radius": 1, "nodes": [1]}]})"),
            "accepted");
}

TEST(Eikonal, BallSiteAndLaterStimulusReachedEarlier) {
  const TetMesh m = block(8, 8);
  forward::CvTable iso;
  iso.tissues["myocardium"] = {1.0, 1.0, 1.0};
  forward::StimulusSite ball;
  ball.name = "corner";
  ball.ball = true;
  ball.centre = {0, 0, 0};
  ball.radius = 1.01;
  // A site at the far corner with a late onset fires when the first front arrives.
  const long far = 8 + 9 * (8 + 9 * 8);
  const forward::Activation a = forward::compute_activation(m, default_tag_table(), iso, {ball, site("late", 1000, {far})});
  // Inside the ball the exact times from its centre (isotropic 1 mm/ms: the distance).
  EXPECT_EQ(a.time[0], 0.0);
  EXPECT_NEAR(a.time[1], 1.0, 1e-12);
  EXPECT_NEAR(a.time[1 + 9], std::sqrt(2.0), 1e-9); // outside the ball: from the front
  EXPECT_LT(a.time[far], 20);
  EXPECT_GT(a.time[far], std::sqrt(3.0) * 8 - 1.5);
}

} // namespace
} // namespace ecgtwin
