// compute_lead_weights end to end on a two-tissue ball, its files, and its refusals.
#include "forward/lead_weights.h"
#include "forward/leadfield.h"
#include "forward/linear_solver.h"
#include "core/errors.h"
#include "geometry/boundary.h"
#include "geometry/make_block.h"
#include "ball_fixture.h"

#include <cstdio>
#include <fstream>
#include <random>
#include <gtest/gtest.h>

using namespace ecgtwin;

namespace {

TetMesh heart_in_ball() { return test::heart_in_ball(20, Eigen::RowVector3d(1, 1, 0)); }

std::vector<forward::ElectrodeSite> sites_on(const TetMesh& m) {
  std::vector<forward::ElectrodeSite> s;
  const char* names[] = {"R", "L", "F"};
  const Eigen::Vector3d dirs[] = {{-1, 0, 0.3}, {1, 0, 0.3}, {0, 0.2, -1}};
  for (int e = 0; e < 3; ++e) s.push_back({names[e], dirs[e].normalized() * 50.0, -1});
  (void)m;
  return s;
}

} // namespace

TEST(LeadWeights, RoundTripAndReciprocity) {
  const TetMesh m = heart_in_ball();
  const TagTable tags = default_tag_table();
  const forward::LeadWeights lw = forward::compute_lead_weights(m, tags, forward::conductivity_table("study-a"), sites_on(m), {});
  ASSERT_EQ(lw.W.rows(), 3);
  EXPECT_EQ(lw.reference, "R");
  EXPECT_DOUBLE_EQ(lw.W.row(0).cwiseAbs().maxCoeff(), 0.0); // the grounded electrode
  EXPECT_GT(lw.W.row(1).cwiseAbs().maxCoeff(), 0.0);
  // A V_m that is constant over the heart produces no potential (K_i 1 = 0).
  const Eigen::VectorXd ones = Eigen::VectorXd::Ones(lw.W.cols());
  EXPECT_LT((lw.W * ones).cwiseAbs().maxCoeff(), 1e-9 * lw.W.cwiseAbs().sum());
  forward::write_lead_weights("lw_test.json", lw);
  const forward::LeadWeights back = forward::read_lead_weights("lw_test.json");
  EXPECT_EQ(back.electrodes, lw.electrodes);
  EXPECT_EQ(back.heart_nodes, lw.heart_nodes);
  EXPECT_EQ(back.mesh_hash, lw.mesh_hash);
  EXPECT_TRUE(back.W == lw.W); // bit-identical through .npy
  std::remove("lw_test.json");
  std::remove("lw_test.npy");
}

TEST(LeadWeights, RefusesElectrodeOffTheModel) {
  const TetMesh m = heart_in_ball();
  auto s = sites_on(m);
  s[2].xyz = Eigen::Vector3d(0, 0, -80); // 30 mm outside the ball
  try {
    forward::compute_lead_weights(m, default_tag_table(), forward::conductivity_table("study-a"), s, {});
    FAIL() << "no error";
  } catch (const AlgorithmError& e) {
    EXPECT_NE(std::string(e.what()).find("electrode F is off the model"), std::string::npos) << e.what();
  }
}

TEST(LeadWeights, RefusesTissueWithoutConductivity) {
  TetMesh m = heart_in_ball();
  m.tag[0] = 8; // liver, removed from the table below
  forward::Conductivities c = forward::conductivity_table("study-a");
  c.tissue.erase("liver");
  EXPECT_THROW(forward::compute_lead_weights(m, default_tag_table(), c, sites_on(m), {}), AlgorithmError);
}

TEST(LeadWeights, RemovedTissueTakesTorsoConductivity) {
  forward::Conductivities c = forward::conductivity_table("study-b");
  forward::remove_tissues(c, {"lungs", "lv_blood"});
  EXPECT_DOUBLE_EQ(c.tissue["lungs"], 0.22);
  EXPECT_DOUBLE_EQ(c.tissue["lv_blood"], 0.22);
  EXPECT_THROW(forward::remove_tissues(c, {"myocardium"}), UsageError);
  EXPECT_THROW(forward::remove_tissues(c, {"blood"}), UsageError); // a group name, not a tissue: removes nothing
  EXPECT_THROW(forward::conductivity_table("nonsense"), UsageError);
}

TEST(LeadWeights, NpyRejectsTruncatedData) {
  {
    std::ofstream f("bad.npy", std::ios::binary);
    RowMatrix a = RowMatrix::Ones(3, 4);
    write_npy(f, a);
  }
  // Truncate by 8 bytes.
  std::ifstream in("bad.npy", std::ios::binary);
  std::string s((std::istreambuf_iterator<char>(in)), {});
  in.close();
  std::ofstream("bad.npy", std::ios::binary).write(s.data(), std::streamsize(s.size() - 8));
  EXPECT_THROW(read_npy("bad.npy"), FormatError);
  std::remove("bad.npy");
}

// Several electrode sets in one call: the first set's W is the single call's, byte for
// byte; a set with another reference (random positions on the ball) equals its own call
// to rounding (CHOLMOD) or the tolerance (AMG).
TEST(LeadWeights, SetsShareOneSolverAndEqualSeparateCalls) {
  const TetMesh m = heart_in_ball();
  const TagTable tags = default_tag_table();
  const forward::Conductivities c = forward::conductivity_table("study-a");
  std::mt19937 rng(11);
  std::normal_distribution<double> g(0, 1);
  std::vector<std::vector<forward::ElectrodeSite>> sets = {sites_on(m)};
  for (int s = 0; s < 3; ++s) {
    auto moved = sites_on(m);
    for (auto& e : moved)
      if (s == 0 ? e.name != "R" : true) e.xyz = Eigen::Vector3d(g(rng), g(rng), g(rng)).normalized() * 50.0;
    sets.push_back(moved);
  }
  for (const forward::SolverKind kind : {forward::SolverKind::cholmod, forward::SolverKind::amg}) {
    if (kind == forward::SolverKind::amg && !forward::amg_solver_built()) continue; // ECGTWIN_WITH_AMG=OFF
    forward::LeadFieldOptions o;
    o.solver.kind = kind;
    o.solver.rel_tol = 1e-10; // sets against own calls to 1e-8 (the default 1e-8 is the ECG's)
    const std::vector<forward::LeadWeights> all = forward::compute_lead_weight_sets(m, tags, c, sets, o);
    ASSERT_EQ(all.size(), sets.size());
    for (size_t s = 0; s < sets.size(); ++s) {
      const forward::LeadWeights one = forward::compute_lead_weights(m, tags, c, sets[s], o);
      EXPECT_EQ(all[s].electrode_nodes, one.electrode_nodes);
      EXPECT_EQ(all[s].heart_nodes, one.heart_nodes);
      EXPECT_EQ(all[s].reference, one.reference);
      const double scale = one.W.cwiseAbs().maxCoeff();
      ASSERT_GT(scale, 0);
      const double tol = kind == forward::SolverKind::cholmod ? 1e-10 : 1e-8;
      // The first set: the same solves in the same batch. AMG solves column by column, so
      // a later set with the same ground is byte-identical too; CHOLMOD's blocked
      // triangular solves round differently in another batch.
      const bool same_ground = all[s].electrode_nodes[0] == all[0].electrode_nodes[0];
      if (s == 0 || (same_ground && kind == forward::SolverKind::amg))
        EXPECT_TRUE(all[s].W == one.W) << "set " << s;
      else
        EXPECT_LT((all[s].W - one.W).cwiseAbs().maxCoeff(), tol * scale) << "set " << s;
    }
  }
  forward::LeadFieldOptions bad;
  bad.reference = "V9";
  EXPECT_THROW(forward::compute_lead_weight_sets(m, tags, c, sets, bad), UsageError);
  EXPECT_THROW(forward::compute_lead_weight_sets(m, tags, c, {}, {}), UsageError);
}

namespace {
/// The rule of the placement, the slow way: the node of the faces used by one tet nearest
/// to xyz, the lowest id among equally near ones.
long nearest_boundary_node_brute(const TetMesh& m, const Eigen::Vector3d& xyz) {
  std::vector<char> on(size_t(m.V.rows()), 0);
  for (const std::uint32_t code : single_face_codes(m.T))
    for (int a = 0; a < 3; ++a) on[size_t(m.T(code >> 2, kTetFaces[code & 3][a]))] = 1;
  long best = -1;
  for (Eigen::Index i = 0; i < m.V.rows(); ++i)
    if (on[size_t(i)] && (best < 0 || (m.V.row(i).transpose() - xyz).squaredNorm() <
                                          (m.V.row(best).transpose() - xyz).squaredNorm()))
      best = long(i);
  return best;
}
} // namespace

// Electrodes on, above and below the surface of generated balls and blocks (random size,
// resolution, frame), and deep inside (where the nearest nodes are all interior and the
// whole boundary must be searched): each lands on the brute-force nearest boundary node.
TEST(LeadWeights, ElectrodesLandOnTheNearestBoundaryNode) {
  std::mt19937 rng(2025);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int k = 0; k < 6; ++k) {
    const bool ball = k % 2 == 0;
    TetMesh m = ball ? make_ball(4 + k, 30 + 5 * k) : make_block({5 + k, 4 + k, 6, {0, 0, 0}, {40, 30, 50}, 12});
    const Eigen::Vector3d shift(10 * u(rng), 10 * u(rng), 10 * u(rng));
    m.V.rowwise() += shift.transpose();
    const Eigen::Vector3d centre = 0.5 * (m.V.colwise().minCoeff() + m.V.colwise().maxCoeff()).transpose();
    for (Eigen::Index t = 0; t < m.T.rows(); ++t) {
      Eigen::Vector3d c = Eigen::Vector3d::Zero();
      for (int a = 0; a < 4; ++a) c += m.V.row(m.T(t, a)).transpose() / 4;
      m.tag[t] = (c - centre).norm() < 12 ? 1 : 12;
    }
    m.fibre = Eigen::MatrixX3d::Constant(m.T.rows(), 3, 1 / std::sqrt(3.0));
    std::vector<forward::ElectrodeSite> sites;
    for (int e = 0; e < 12; ++e) {
      const Eigen::Vector3d dir = Eigen::Vector3d(u(rng), u(rng), u(rng)).normalized();
      Eigen::Vector3d x = centre;
      while (x == centre || (m.V.rowwise() - x.transpose()).rowwise().norm().minCoeff() < 3) x += 0.5 * dir;
      const double depth = e < 10 ? 2 * u(rng) : -1e9; // 2 mm out or in; the last two at the centre
      sites.push_back({"E" + std::to_string(e), depth < -1e8 ? centre : Eigen::Vector3d(x - (3 + depth) * dir), -1});
    }
    forward::LeadFieldOptions o;
    o.max_offset_mm = 1e9;
    o.solver.kind = forward::SolverKind::cholmod;
    const forward::LeadWeights lw = forward::compute_lead_weights(m, default_tag_table(), forward::conductivity_table("study-a"), sites, o);
    for (size_t e = 0; e < sites.size(); ++e)
      EXPECT_EQ(lw.electrode_nodes[e], nearest_boundary_node_brute(m, sites[e].xyz)) << "case " << k << " " << e;
  }
}
