// Body-surface potential maps against the lead weights (reciprocity): at the electrode
// nodes, the skin potentials from direct forward solves equal W V_m(t) (ground
// reference) and the 12 leads of the ECG (WCT reference, lead extrema) to 1e-8 relative.
#include "forward/bspm.h"
#include "forward/ecg_simulation.h"
#include "forward/linear_solver.h"
#include "core/errors.h"
#include "geometry/make_block.h"
#include "ball_fixture.h"

#include <gtest/gtest.h>

using namespace ecgtwin;
using namespace ecgtwin::forward;

namespace {

// The AP template without the transmural and apico-basal gradients (the ball has no
// ventricular coordinates).
forward::ApTemplate flat_ap() {
  forward::ApTemplate ap;
  ap.transmural_ms = ap.apicobasal_ms = 0;
  return ap;
}

TetMesh heart_in_ball() { return test::heart_in_ball(22, Eigen::RowVector3d(1, 1, 0.5), 25); }

std::vector<forward::ElectrodeSite> nine_sites() {
  const char* names[] = {"R", "L", "F", "V1", "V2", "V3", "V4", "V5", "V6"};
  std::vector<forward::ElectrodeSite> s;
  for (int e = 0; e < 9; ++e) {
    const double a = e < 3 ? 2.1 * e : 0.4 * (e - 3) - 1.0;
    const Eigen::Vector3d d(std::cos(a), std::sin(a), e < 3 ? -0.4 : 0.1);
    s.push_back({names[e], d.normalized() * 50.0, -1});
  }
  return s;
}

struct Fixture {
  TetMesh m = heart_in_ball();
  forward::LeadWeights lw = forward::compute_lead_weights(m, default_tag_table(), forward::conductivity_table("study-a"), nine_sites(), {});
  Eigen::VectorXd act;
  Fixture() {
    act = Eigen::VectorXd::Constant(m.V.rows(), NAN);
    for (int n : lw.heart_nodes) act[n] = 5 + (m.V.row(n) - Eigen::RowVector3d(-20, 0, 0)).norm() / 0.5;
  }
  /// Skin point index of model node `node` (-1 if not on the skin).
  static long skin_index(const BodySurfacePotentials& b, long node) {
    const auto& p = b.skin.point_data.at("parent_id");
    for (Eigen::Index i = 0; i < p.rows(); ++i)
      if (long(p(i, 0)) == node) return long(i);
    return -1;
  }
};

} // namespace

TEST(Bspm, GroundReferenceEqualsLeadWeights) {
  Fixture f;
  BspmOptions o;
  o.reference = "ground";
  o.times_ms = {30, 60, 260};
  const BodySurfacePotentials b = body_surface_potentials(f.m, default_tag_table(), f.lw, f.act, flat_ap(), o);
  ASSERT_EQ(b.maps.rows(), 3);
  ASSERT_EQ(b.maps.cols(), b.skin.V.rows());
  EXPECT_NEAR(b.skin.V.rowwise().norm().minCoeff(), 50.0, 1e-9); // the skin is the ball's sphere
  const forward::ApTemplate ap = flat_ap();
  const double tmin = f.act.array().isNaN().select(1e30, f.act.array()).minCoeff();
  for (Eigen::Index i = 0; i < 3; ++i) {
    Eigen::VectorXd vm(f.lw.heart_nodes.size());
    for (size_t h = 0; h < f.lw.heart_nodes.size(); ++h) {
      const double T = f.act[f.lw.heart_nodes[h]];
      vm[Eigen::Index(h)] = ap.value(o.times_ms[size_t(i)] - T, ap.apd(T, tmin));
    }
    const Eigen::VectorXd phi = f.lw.W * vm;
    ASSERT_GT(phi.cwiseAbs().maxCoeff(), 1e-4);
    for (size_t e = 0; e < f.lw.electrodes.size(); ++e) {
      const long s = Fixture::skin_index(b, f.lw.electrode_nodes[e]);
      ASSERT_GE(s, 0) << f.lw.electrodes[e];
      EXPECT_NEAR(b.maps(i, s), phi[Eigen::Index(e)], 1e-8 * phi.cwiseAbs().maxCoeff()) << f.lw.electrodes[e];
    }
    EXPECT_DOUBLE_EQ(b.skin.point_data.at(b.instants[size_t(i)].name)(0, 0), b.maps(i, 0));
  }
}

TEST(Bspm, ExtremaAndWctMatchTheTwelveLeads) {
  Fixture f;
  BspmOptions o;
  o.extrema = {parse_lead_extremum("II:max"), parse_lead_extremum("V4:min"), parse_lead_extremum("aVR:min:0-600")};
  o.series_dt_ms = 5;
  o.ecg_duration_ms = 400;
  const BodySurfacePotentials b = body_surface_potentials(f.m, default_tag_table(), f.lw, f.act, flat_ap(), o);
  forward::EcgOptions eo;
  eo.duration_ms = 400;
  const Ecg ecg = forward::simulate_ecg(f.lw, f.act, flat_ap(), eo);
  ASSERT_EQ(b.instants.size(), 3u);
  EXPECT_EQ(b.instants[0].name, "phi_II_max");
  const double tmax = f.act.array().isNaN().select(-1e30, f.act.array()).maxCoeff();
  auto node = [&](const char* e) {
    return Fixture::skin_index(b, f.lw.electrode_nodes[size_t(
                                      std::find(f.lw.electrodes.begin(), f.lw.electrodes.end(), e) -
                                      f.lw.electrodes.begin())]);
  };
  const double scale = ecg.mv.cwiseAbs().maxCoeff();
  // II = F - R at the R peak of II; V4 = φ(V4) - WCT at its S peak.
  const int ii = ecg.lead_index("II"), v4 = ecg.lead_index("V4");
  long k = long(std::lround(b.instants[0].time_ms));
  EXPECT_LE(b.instants[0].time_ms, tmax + 10);
  EXPECT_DOUBLE_EQ(ecg.mv(k, ii), b.instants[0].lead_mv);
  for (long j = 0; j <= long(tmax) + 10; ++j) EXPECT_LE(ecg.mv(j, ii), ecg.mv(k, ii));
  EXPECT_NEAR(b.maps(0, node("F")) - b.maps(0, node("R")), ecg.mv(k, ii), 1e-8 * scale);
  k = long(std::lround(b.instants[1].time_ms));
  EXPECT_NEAR(b.maps(1, node("V4")), ecg.mv(k, v4), 1e-8 * scale);
  EXPECT_DOUBLE_EQ(b.instants[1].lead_mv, ecg.mv(k, v4));
  // The series (float) at every 5 ms: V4 against the ECG.
  ASSERT_EQ(b.series.rows(), 81);
  for (long s = 0; s < 81; ++s)
    EXPECT_NEAR(b.series(s, node("V4")), ecg.mv(5 * s, v4), 1e-5 * scale + 1e-6 * std::abs(ecg.mv(5 * s, v4)));
}

TEST(Bspm, Refusals) {
  Fixture f;
  BspmOptions o;
  EXPECT_THROW(body_surface_potentials(f.m, default_tag_table(), f.lw, f.act, flat_ap(), o), UsageError);
  o.times_ms = {10};
  TetMesh moved = f.m;
  moved.V(0, 0) += 1e-3;
  try {
    body_surface_potentials(moved, default_tag_table(), f.lw, f.act, flat_ap(), o);
    FAIL() << "no error";
  } catch (const AlgorithmError& e) {
    EXPECT_NE(std::string(e.what()).find("hash mismatch"), std::string::npos) << e.what();
  }
  o.extrema = {parse_lead_extremum("V7:max")};
  EXPECT_THROW(body_surface_potentials(f.m, default_tag_table(), f.lw, f.act, flat_ap(), o), AlgorithmError);
  EXPECT_THROW(parse_lead_extremum("II"), UsageError);
  EXPECT_THROW(parse_lead_extremum("II:peak"), UsageError);
  EXPECT_THROW(parse_lead_extremum("II:max:80-20"), UsageError);
  const LeadExtremum x = parse_lead_extremum("V4:min:20.5-80");
  EXPECT_EQ(x.lead, "V4");
  EXPECT_FALSE(x.max);
  EXPECT_DOUBLE_EQ(x.from_ms, 20.5);
  EXPECT_DOUBLE_EQ(x.to_ms, 80);
}

// Maps without a factorisation of the whole model: AMG-preconditioned CG gives the
// CHOLMOD maps to its tolerance, with the same instants and skin.
TEST(Bspm, AmgMapsEqualCholmodMaps) {
  if (!forward::amg_solver_built()) GTEST_SKIP() << "built without the AMG solver (ECGTWIN_WITH_AMG=OFF)";
  Fixture f;
  BspmOptions o;
  o.times_ms = {12, 35, 70, 250};
  o.extrema = {parse_lead_extremum("II:max")};
  o.solver.kind = forward::SolverKind::cholmod;
  const BodySurfacePotentials direct = body_surface_potentials(f.m, default_tag_table(), f.lw, f.act, flat_ap(), o);
  o.solver.kind = forward::SolverKind::amg;
  o.solver.rel_tol = 1e-10;
  const BodySurfacePotentials amg = body_surface_potentials(f.m, default_tag_table(), f.lw, f.act, flat_ap(), o);
  EXPECT_EQ(direct.solver, "cholmod");
  EXPECT_EQ(amg.solver, "amg");
  ASSERT_EQ(amg.maps.rows(), direct.maps.rows());
  ASSERT_EQ(amg.maps.cols(), direct.maps.cols());
  const double scale = direct.maps.cwiseAbs().maxCoeff();
  ASSERT_GT(scale, 1e-3);
  EXPECT_LT((amg.maps - direct.maps).cwiseAbs().maxCoeff(), 1e-7 * scale);
  EXPECT_FALSE(amg.maps == direct.maps); // two solvers really ran
  // A memory limit below the factor's size refuses the direct solver up front.
  o.solver.kind = forward::SolverKind::cholmod;
  o.solver.memory_limit_bytes = 1e3;
  EXPECT_THROW(body_surface_potentials(f.m, default_tag_table(), f.lw, f.act, flat_ap(), o), AlgorithmError);
}
