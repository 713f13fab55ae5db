// Transmembrane sources: the AP template's shape (upstroke, plateau, phase 3), the APD rule
// with its transmural and apico-basal gradients, refusal of non-positive APDs and of bad
// ap.json (unknown keys and units included), and the .igb layout.
#include "forward/sources.h"
#include "core/atomic_file.h"
#include "core/errors.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <fstream>
#include <limits>
#include <random>

namespace ecgtwin {
using namespace forward;
namespace {

forward::ApTemplate flat_ap() { // without the gradients: these nodes have no ventricular coordinates
  forward::ApTemplate ap;
  ap.transmural_ms = ap.apicobasal_ms = 0;
  return ap;
}

// The template's shape against the human ventricular AP it stands for (docs/source_model.md):
// a fast upstroke, a declining plateau, phase 3 centred on the APD with a slope of the
// order of 1 mV/ms, rest again after it; for random parameter sets.
TEST(Sources, TemplateShape) {
  std::mt19937 rng(19);
  std::uniform_real_distribution<double> u(0, 1);
  for (int trial = 0; trial < 50; ++trial) {
    forward::ApTemplate ap;
    ap.rest = -90 + 10 * u(rng);
    ap.peak = 10 + 20 * u(rng);
    ap.tau_up = 0.3 + 0.7 * u(rng);
    ap.plateau_slope = 0.12 * u(rng);
    ap.tau_rep = 8 + 14 * u(rng);
    const double apd = 180 + 150 * u(rng);
    EXPECT_EQ(ap.value(-1, apd), ap.rest);
    // Upstroke: 90 % of the amplitude within 2.5 τ_up, at (A / τ_up) mV/ms at its start.
    const double amp = ap.peak - ap.rest;
    EXPECT_GT(ap.value(2.5 * ap.tau_up, apd) - ap.rest, 0.9 * (amp - 10 * ap.plateau_slope));
    EXPECT_GT((ap.value(0.01, apd) - ap.rest) / 0.01, 0.97 * amp / ap.tau_up);
    // Plateau: declines (phase 2) but stays above -30 mV until APD - 3 τ_rep.
    const double p1 = ap.value(30, apd), p2 = ap.value(apd - 3 * ap.tau_rep, apd);
    EXPECT_LE(p2, p1 + 1e-9);
    EXPECT_GT(p2, -30);
    // Phase 3: half the remaining plateau at the APD, rest within 8 τ_rep after it.
    const double plateau_at_apd = ap.peak - ap.rest - ap.plateau_slope * apd;
    EXPECT_NEAR(ap.value(apd, apd), ap.rest + plateau_at_apd / 2, 1e-6 * plateau_at_apd);
    EXPECT_NEAR(ap.value(apd + 8 * ap.tau_rep, apd), ap.rest, 0.05);
    const double rate = ap.max_repolarisation_rate(apd);
    const double at_apd = -plateau_at_apd / (4 * ap.tau_rep) - ap.plateau_slope / 2; // dV/dτ at τ = APD
    EXPECT_NEAR(rate, at_apd, 0.03 * std::abs(at_apd));
  }
  // The defaults: upstroke above 150 mV/ms, phase 3 at 0.5-3 mV/ms (docs/source_model.md).
  const forward::ApTemplate ap;
  EXPECT_GT((ap.value(0.01, ap.apd0) - ap.rest) / 0.01, 150);
  EXPECT_LT(ap.max_repolarisation_rate(ap.apd0), -0.5);
  EXPECT_GT(ap.max_repolarisation_rate(ap.apd0), -3);
}

// APD = APD0 - k (T - Tmin) - dtm e - dab (1 - z) on random nodes: node_apds agrees with
// the formula, the epicardium and the apex repolarise earlier than their neighbours.
TEST(Sources, ApdRuleAndGradients) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(0, 1);
  forward::ApTemplate ap;
  ap.k = 0.7, ap.transmural_ms = 30, ap.apicobasal_ms = 15;
  const int n = 200;
  Eigen::VectorXd T(n);
  forward::ApdCoordinates c;
  c.transmural.resize(n), c.apicobasal.resize(n);
  for (int i = 0; i < n; ++i) T[i] = 5 + 90 * u(rng), c.transmural[i] = u(rng), c.apicobasal[i] = u(rng);
  const Eigen::VectorXd apd = forward::node_apds(ap, T, c);
  const double tmin = T.minCoeff();
  for (int i = 0; i < n; ++i)
    EXPECT_NEAR(apd[i], ap.apd0 - ap.k * (T[i] - tmin) - 30 * c.transmural[i] - 15 * (1 - c.apicobasal[i]), 1e-9);
  EXPECT_GT(ap.apd(10, 0, 0, 0.5), ap.apd(10, 0, 1, 0.5)); // endocardium longer than epicardium
  EXPECT_GT(ap.apd(10, 0, 0.5, 1), ap.apd(10, 0, 0.5, 0)); // base longer than apex
  // Two nodes activated at 0 and 40 ms, with k = 1.5 the early one repolarises last.
  ap.k = 1.5;
  EXPECT_GT(0 + ap.apd(0, 0), 40 + ap.apd(40, 0));
  // A gradient without its coordinate is refused; with the gradient 0 the coordinate is not needed.
  EXPECT_THROW(forward::node_apds(ap, T, forward::ApdCoordinates{}), AlgorithmError);
  ap.transmural_ms = ap.apicobasal_ms = 0;
  EXPECT_NO_THROW(forward::node_apds(ap, T, forward::ApdCoordinates{}));
}

TEST(Sources, SourcesFollowTheTemplate) {
  forward::ApTemplate ap;
  ap.transmural_ms = ap.apicobasal_ms = 0;
  Eigen::VectorXd act(3);
  act << 0, 40, std::numeric_limits<double>::quiet_NaN();
  SourceTimes t;
  const Eigen::MatrixXf vm = transmembrane_sources(act, ap, t);
  ASSERT_EQ(vm.cols(), 3);
  EXPECT_GE(double(t.count), ap.apd(0, 0) + 5 * ap.tau_rep);
  EXPECT_FLOAT_EQ(vm(20, 2), float(ap.rest)); // passive node stays at rest
  EXPECT_LT(vm(20, 1), -80);                  // not yet activated at 20 ms
  EXPECT_GT(vm(60, 1), 0);
  for (long s = 0; s < t.count; s += 7)
    EXPECT_NEAR(vm(s, 1), ap.value(double(s) - 40, ap.apd(40, 0)), 1e-4);
}

TEST(Sources, NonPositiveApdAndBadFilesAreRefused) {
  forward::ApTemplate ap;
  ap.apd0 = 50;
  ap.k = 2;
  ap.transmural_ms = ap.apicobasal_ms = 0;
  Eigen::VectorXd act(2);
  act << 0, 30; // APD = 50 - 60 < 0
  SourceTimes t;
  EXPECT_THROW(transmembrane_sources(act, ap, t), AlgorithmError);
  auto refused = [](const std::string& text, const std::string& key) {
    write_atomically("bad_ap.json", [&](std::ostream& os) { os << text; });
    try {
      forward::read_ap_template("bad_ap.json");
    } catch (const FormatError& e) {
      const std::string what = e.what();
      return what.find("bad_ap.json") != std::string::npos && what.find(key) != std::string::npos;
    }
    return false;
  };
  EXPECT_TRUE(refused(R"({"units": {}, "tau_rep": 0})", "tau_rep"));
  EXPECT_TRUE(refused(R"({"apd0": 250, "tau_repol": 10})", "tau_repol"));      // unknown key
  EXPECT_TRUE(refused(R"({"units": {"apd0": "s"}})", "units.apd0"));           // wrong unit
  EXPECT_TRUE(refused(R"({"units": {"apd_0": "ms"}})", "units.apd_0"));        // unknown unit key
  EXPECT_TRUE(refused(R"({"plateau_slope": -1})", "plateau_slope"));
  EXPECT_TRUE(refused(R"({"peak": -90})", "peak"));
  EXPECT_TRUE(refused(R"({"k": "1"})", "k"));
  write_atomically("ok_ap.json", [](std::ostream& os) { os << R"({"apd0": 250, "k": 1.2})"; });
  const forward::ApTemplate r = forward::read_ap_template("ok_ap.json");
  EXPECT_EQ(r.apd0, 250);
  EXPECT_EQ(r.k, 1.2);
  EXPECT_EQ(r.rest, forward::ApTemplate{}.rest);
  // Written and read back: every parameter with its unit.
  forward::ApTemplate w;
  w.tau_rep = 17.5, w.plateau_slope = 0.03, w.transmural_ms = -4, w.apicobasal_ms = 11;
  forward::write_ap_template("rt_ap.json", w);
  const forward::ApTemplate b = forward::read_ap_template("rt_ap.json");
  EXPECT_EQ(b.tau_rep, 17.5);
  EXPECT_EQ(b.plateau_slope, 0.03);
  EXPECT_EQ(b.transmural_ms, -4);
  EXPECT_EQ(b.apicobasal_ms, 11);
  EXPECT_NE(read_file("rt_ap.json").find("\"plateau_slope\": \"mV/ms\""), std::string::npos);
}

TEST(Sources, IgbLayout) {
  Eigen::VectorXd act(4);
  act << 0, 1, 2, 3;
  SourceTimes t;
  t.count = 7;
  const Eigen::MatrixXf vm = transmembrane_sources(act, flat_ap(), t);
  write_igb("vm.igb", vm, t);
  const std::string s = read_file("vm.igb");
  ASSERT_EQ(s.size(), 1024u + 7 * 4 * sizeof(float));
  EXPECT_NE(s.find("x:4 y:1 z:1 t:7 type:float systeme:little_endian"), std::string::npos);
  EXPECT_EQ(s[1023], '\f');
  float v;
  std::memcpy(&v, s.data() + 1024 + (3 * 4 + 2) * sizeof(float), sizeof v);
  EXPECT_EQ(v, vm(3, 2));
}

TEST(Sources, IgbRoundTripAndRefusals) {
  Eigen::VectorXd act(5);
  act << 0, 1.5, 2, 3, 8;
  SourceTimes t;
  t.start = 2;
  t.step = 0.5;
  t.count = 9;
  const Eigen::MatrixXf vm = transmembrane_sources(act, flat_ap(), t);
  write_igb("rt.igb", vm, t);
  const IgbSeries r = read_igb("rt.igb");
  EXPECT_TRUE(r.data == vm); // bit-identical floats
  EXPECT_EQ(r.times.count, 9);
  EXPECT_DOUBLE_EQ(r.times.start, 2);
  EXPECT_DOUBLE_EQ(r.times.step, 0.5);
  EXPECT_EQ(r.units, "mV");
  EXPECT_EQ(r.time_units, "ms");
  // A big-endian double file written by hand (as openCARP may write it), 2 samples x 3.
  {
    std::string h = "x:3 y:1 z:1 t:2 type:double systeme:big_endian org_t:0 dim_t:4 unites:mV";
    h += std::string(1024 - h.size(), ' ');
    std::ofstream os("be.igb", std::ios::binary);
    os << h;
    for (int i = 0; i < 6; ++i) {
      const double d = -85.0 + 10 * i;
      unsigned char b[8];
      std::memcpy(b, &d, 8);
      for (int k = 7; k >= 0; --k) os.put(char(b[k]));
    }
  }
  const IgbSeries be = read_igb("be.igb");
  ASSERT_EQ(be.data.rows(), 2);
  ASSERT_EQ(be.data.cols(), 3);
  EXPECT_EQ(be.data(1, 2), -35.0f);
  EXPECT_DOUBLE_EQ(be.times.step, 4.0); // dim_t / (t - 1) without inc_t
  // Truncated body, missing type, longer body: FormatError naming the file.
  const std::string full = read_file("rt.igb");
  for (const std::string& bad : {full.substr(0, full.size() - 3), std::string(full).replace(full.find("type:float"), 10, "tipe:float"),
                                 full + "1234"}) {
    { std::ofstream os("bad.igb", std::ios::binary); os << bad; }
    try {
      read_igb("bad.igb");
      ADD_FAILURE() << "no error";
    } catch (const FormatError& e) {
      EXPECT_NE(std::string(e.what()).find("bad.igb"), std::string::npos) << e.what();
    }
  }
}

} // namespace
} // namespace ecgtwin
