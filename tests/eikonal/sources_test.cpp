// Transmembrane sources: the AP template (rest before activation, 50 % repolarisation at
// the APD), the APD rule APD = APD0 - k (T - Tmin) (early sites repolarise last for
// k > 1), refusal of non-positive APDs and bad ap.json, and the .igb layout.
#include "forward/sources.h"
#include "geometry/atomic_file.h"
#include "geometry/errors.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <fstream>
#include <limits>

namespace ecgtwin {
namespace {

TEST(Sources, TemplateAndApdRule) {
  const ApTemplate ap;
  EXPECT_EQ(ap.value(-1, 280), ap.rest);
  EXPECT_NEAR(ap.value(5, 280), ap.peak, 0.5);
  EXPECT_NEAR(ap.value(280, 280), (ap.rest + ap.peak) / 2, 1e-6);
  EXPECT_NEAR(ap.value(400, 280), ap.rest, 0.01);
  // Two nodes activated at 0 and 40 ms: with k = 1.5 the early one repolarises last.
  const double rt_early = 0 + ap.apd(0, 0), rt_late = 40 + ap.apd(40, 0);
  EXPECT_GT(rt_early, rt_late);
  Eigen::VectorXd act(3);
  act << 0, 40, std::numeric_limits<double>::quiet_NaN();
  SourceTimes t;
  const Eigen::MatrixXf vm = transmembrane_sources(act, ap, t);
  ASSERT_EQ(vm.cols(), 3);
  EXPECT_GE(double(t.count), rt_early + 5 * ap.tau_rep);
  EXPECT_FLOAT_EQ(vm(20, 2), float(ap.rest)); // passive node stays at rest
  EXPECT_LT(vm(20, 1), -80);                  // not yet activated at 20 ms
  EXPECT_GT(vm(60, 1), 0);
}

TEST(Sources, NonPositiveApdAndBadFilesAreRefused) {
  ApTemplate ap;
  ap.apd0 = 50;
  ap.k = 2;
  Eigen::VectorXd act(2);
  act << 0, 30; // APD = 50 - 60 < 0
  SourceTimes t;
  EXPECT_THROW(transmembrane_sources(act, ap, t), AlgorithmError);
  write_atomically("bad_ap.json", [](std::ostream& os) { os << R"({"units": {}, "tau_rep": 0})"; });
  EXPECT_THROW(read_ap_template("bad_ap.json"), FormatError);
  write_atomically("ok_ap.json", [](std::ostream& os) { os << R"({"apd0": 250, "k": 1.2})"; });
  const ApTemplate r = read_ap_template("ok_ap.json");
  EXPECT_EQ(r.apd0, 250);
  EXPECT_EQ(r.k, 1.2);
  EXPECT_EQ(r.rest, ApTemplate{}.rest);
}

TEST(Sources, IgbLayout) {
  Eigen::VectorXd act(4);
  act << 0, 1, 2, 3;
  SourceTimes t;
  t.count = 7;
  const Eigen::MatrixXf vm = transmembrane_sources(act, ApTemplate{}, t);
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
  const Eigen::MatrixXf vm = transmembrane_sources(act, ApTemplate{}, t);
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
