// The 12 leads from electrode potentials, checked against hand-computed values, and the
// W·V_m product against a direct loop.
#include "forward/ecg_leads.h"
#include "forward/ecg_simulation.h"
#include "core/errors.h"

#include <gtest/gtest.h>

using namespace ecgtwin;

TEST(TwelveLeads, EinthovenGoldbergerWilson) {
  const std::vector<std::string> names = {"V6", "R", "L", "F", "V1", "V2", "V3", "V4", "V5"};
  Eigen::MatrixXd phi(1, 9);
  phi << 6, 1, 2, 4, 10, 20, 30, 40, 50; // V6=6, R=1, L=2, F=4, V1..V5
  const Ecg e = forward::twelve_leads(names, phi, 1.0);
  const double wct = (1 + 2 + 4) / 3.0;
  const double expected[12] = {2 - 1, 4 - 1, 4 - 2, 1 - 3.0, 2 - 2.5, 4 - 1.5,
                               10 - wct, 20 - wct, 30 - wct, 40 - wct, 50 - wct, 6 - wct};
  for (int l = 0; l < 12; ++l) EXPECT_DOUBLE_EQ(e.mv(0, l), expected[l]) << e.leads[l];
  // Einthoven: I + III = II; Goldberger: aVR + aVL + aVF = 0.
  EXPECT_DOUBLE_EQ(e.mv(0, 0) + e.mv(0, 2), e.mv(0, 1));
  EXPECT_NEAR(e.mv(0, 3) + e.mv(0, 4) + e.mv(0, 5), 0.0, 1e-12);
  EXPECT_EQ(e.fs_hz, 1000.0);
}

TEST(TwelveLeads, MissingElectrodeIsNamed) {
  Eigen::MatrixXd phi = Eigen::MatrixXd::Zero(2, 3);
  try {
    forward::twelve_leads({"R", "L", "V1"}, phi, 1.0);
    FAIL();
  } catch (const AlgorithmError& e) {
    EXPECT_NE(std::string(e.what()).find("electrode F"), std::string::npos);
  }
}

TEST(ElectrodePotentials, MatrixProductPerInstant) {
  RowMatrix W(2, 3);
  W << 1, -1, 0.5, 0, 2, -3;
  const forward::VmAt vm = [](double t, Eigen::VectorXd& v) { v << t, 2 * t, -t * t; };
  const Eigen::MatrixXd phi = forward::electrode_potentials(W, vm, 4.0, 2.0);
  ASSERT_EQ(phi.rows(), 3); // t = 0, 2, 4
  for (int k = 0; k < 3; ++k) {
    const double t = 2.0 * k;
    EXPECT_DOUBLE_EQ(phi(k, 0), t - 2 * t - 0.5 * t * t);
    EXPECT_DOUBLE_EQ(phi(k, 1), 4 * t + 3 * t * t);
  }
  EXPECT_THROW(forward::electrode_potentials(W, vm, 4.0, 0.0), UsageError);
}

TEST(SimulateEcg, BlockedProductEqualsPerInstantLoop) {
  // simulate_ecg (node blocks, vectorised AP) against electrode_potentials with the
  // scalar ApTemplate::value, on random weights over 1000 heart nodes (several blocks).
  forward::LeadWeights lw;
  lw.electrodes = {"R", "L", "F", "V1", "V2", "V3", "V4", "V5", "V6"};
  const int H = 1000;
  for (int h = 0; h < H; ++h) lw.heart_nodes.push_back(2 * h + 1);
  lw.W = RowMatrix::Random(9, H);
  Eigen::VectorXd act = Eigen::VectorXd::Constant(2 * H + 1, NAN);
  for (int h = 0; h < H; ++h) act[2 * h + 1] = 3.0 + 70.0 * double((h * 7919) % H) / H;
  const forward::ApTemplate ap; // with the transmural and apico-basal gradients, on random coordinates
  forward::ApdCoordinates coords;
  coords.transmural = (Eigen::VectorXd::Random(2 * H + 1).array() + 1) / 2;
  coords.apicobasal = (Eigen::VectorXd::Random(2 * H + 1).array() + 1) / 2;
  forward::EcgOptions o;
  o.duration_ms = 450;
  o.dt_ms = 0.5;
  const Ecg e = forward::simulate_ecg(lw, act, ap, o, coords);
  const forward::VmAt vm = [&](double t, Eigen::VectorXd& v) {
    for (int h = 0; h < H; ++h) {
      const int i = 2 * h + 1;
      v[h] = ap.value(t - act[i], ap.apd(act[i], 3.0, coords.transmural[i], coords.apicobasal[i]));
    }
  };
  const Ecg ref = forward::twelve_leads(lw.electrodes, forward::electrode_potentials(lw.W, vm, 450, 0.5), 0.5);
  ASSERT_EQ(e.mv.rows(), 901);
  EXPECT_LT((e.mv - ref.mv).cwiseAbs().maxCoeff(), 1e-10 * ref.mv.cwiseAbs().maxCoeff());
  EXPECT_GT(ref.mv.cwiseAbs().maxCoeff(), 1.0);
}
