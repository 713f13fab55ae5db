// compute_lead_weights end to end on a two-tissue ball, its files, and its refusals.
#include "forward/lead_weights.h"
#include "forward/leadfield.h"
#include "geometry/errors.h"
#include "geometry/make_block.h"
#include "ball_fixture.h"

#include <cstdio>
#include <fstream>
#include <gtest/gtest.h>

using namespace ecgtwin;

namespace {

TetMesh heart_in_ball() { return test::heart_in_ball(20, Eigen::RowVector3d(1, 1, 0)); }

std::vector<ElectrodeSite> sites_on(const TetMesh& m) {
  std::vector<ElectrodeSite> s;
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
  const LeadWeights lw = compute_lead_weights(m, tags, conductivity_table("study-a"), sites_on(m), {});
  ASSERT_EQ(lw.W.rows(), 3);
  EXPECT_EQ(lw.reference, "R");
  EXPECT_DOUBLE_EQ(lw.W.row(0).cwiseAbs().maxCoeff(), 0.0); // the grounded electrode
  EXPECT_GT(lw.W.row(1).cwiseAbs().maxCoeff(), 0.0);
  // A V_m that is constant over the heart produces no potential (K_i 1 = 0).
  const Eigen::VectorXd ones = Eigen::VectorXd::Ones(lw.W.cols());
  EXPECT_LT((lw.W * ones).cwiseAbs().maxCoeff(), 1e-9 * lw.W.cwiseAbs().sum());
  write_lead_weights("lw_test.json", lw);
  const LeadWeights back = read_lead_weights("lw_test.json");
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
    compute_lead_weights(m, default_tag_table(), conductivity_table("study-a"), s, {});
    FAIL() << "no error";
  } catch (const AlgorithmError& e) {
    EXPECT_NE(std::string(e.what()).find("electrode F is off the model"), std::string::npos) << e.what();
  }
}

TEST(LeadWeights, RefusesTissueWithoutConductivity) {
  TetMesh m = heart_in_ball();
  m.tag[0] = 8; // liver, removed from the table below
  Conductivities c = conductivity_table("study-a");
  c.tissue.erase("liver");
  EXPECT_THROW(compute_lead_weights(m, default_tag_table(), c, sites_on(m), {}), AlgorithmError);
}

TEST(LeadWeights, RemovedTissueTakesTorsoConductivity) {
  Conductivities c = conductivity_table("study-b");
  remove_tissues(c, {"lungs", "lv_blood"});
  EXPECT_DOUBLE_EQ(c.tissue["lungs"], 0.22);
  EXPECT_DOUBLE_EQ(c.tissue["lv_blood"], 0.22);
  EXPECT_THROW(remove_tissues(c, {"myocardium"}), UsageError);
  EXPECT_THROW(conductivity_table("nonsense"), UsageError);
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
