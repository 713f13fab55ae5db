// Comparison metrics against values worked out by hand on 300-sample signals at 1 kHz with
// three non-zero samples: R 1.0 mV at 50 ms, S -0.5 at 70 ms, T 0.4 at 250 ms (lead I) and
// the negated signal (lead II); variant 1 has R 1.2, S -0.4, T 0.2; variant 2 is 2x ref.
#include "analysis/compare.h"
#include "core/errors.h"

#include <gtest/gtest.h>

#include <cmath>

using namespace ecgtwin::analysis;

namespace {

Ecg spikes(double r, double s, double t) {
  Ecg e;
  e.fs_hz = 1000;
  e.leads = {"I", "II"};
  e.mv = Eigen::MatrixXd::Zero(300, 2);
  e.mv(50, 0) = r;
  e.mv(70, 0) = s;
  e.mv(250, 0) = t;
  e.mv.col(1) = -e.mv.col(0);
  return e;
}

} // namespace

TEST(AnalysisMetrics, HandComputedValues) {
  const Ecg ref = spikes(1.0, -0.5, 0.4);
  Ecg v1 = spikes(1.2, -0.4, 0.2), v2 = ref;
  v2.mv *= 2.0;
  v1.source = "v1";
  v2.source = "v2";
  const Comparison c = compare_ecgs(ref, {v1, v2});
  ASSERT_EQ(c.variants.size(), 2u);
  const LeadMetrics& m = c.variants[0].leads[0];
  EXPECT_DOUBLE_EQ(m.ref.r, 1.0);
  EXPECT_DOUBLE_EQ(m.ref.r_ms, 50);
  EXPECT_DOUBLE_EQ(m.ref.s, -0.5);
  EXPECT_DOUBLE_EQ(m.ref.s_ms, 70);
  EXPECT_DOUBLE_EQ(m.ref.t, 0.4);
  EXPECT_DOUBLE_EQ(m.ref.t_ms, 250);
  EXPECT_NEAR(m.absvar[0], 0.2, 1e-12);
  EXPECT_NEAR(m.relvar[0], 0.2, 1e-12);
  EXPECT_NEAR(m.absvar[1], 0.1, 1e-12);
  EXPECT_NEAR(m.relvar[1], 0.2, 1e-12);
  EXPECT_NEAR(m.absvar[2], 0.2, 1e-12);
  EXPECT_NEAR(m.relvar[2], 0.5, 1e-12);
  // |r|^2 = 1 + 0.25 + 0.16 = 1.41, |r - v|^2 = 0.04 + 0.01 + 0.04 = 0.09.
  EXPECT_NEAR(m.rmse, 0.3 / std::sqrt(1.41), 1e-12);
  EXPECT_NEAR(m.l2, std::sqrt(0.09 / 300), 1e-12);
  // Pearson: sum rv = 1.48, means 0.9/300 and 1.0/300, sum r^2 = 1.41, sum v^2 = 1.64.
  const double cov = 1.48 - 0.9 * 1.0 / 300, vr = 1.41 - 0.81 / 300, vv = 1.64 - 1.0 / 300;
  EXPECT_NEAR(m.cc, cov / std::sqrt(vr * vv), 1e-12);
  // Lead II = -lead I: R 0.5 (70 ms), S 0 right after it, T -0.4; variant R 0.4, T -0.2.
  const LeadMetrics& m2 = c.variants[0].leads[1];
  EXPECT_DOUBLE_EQ(m2.ref.r, 0.5);
  EXPECT_DOUBLE_EQ(m2.ref.s, 0.0);
  EXPECT_DOUBLE_EQ(m2.ref.t, -0.4);
  EXPECT_NEAR(m2.relvar[0], 0.2, 1e-12);
  EXPECT_TRUE(std::isnan(m2.relvar[1])); // S_ref = 0
  EXPECT_NEAR(m2.relvar[2], 0.5, 1e-12);
  // Mean over leads skips the NaN.
  const LeadMetrics& mean = c.variants[0].mean;
  EXPECT_NEAR(mean.relvar[1], 0.2, 1e-12);
  EXPECT_NEAR(mean.relvar[0], 0.2, 1e-12);
  EXPECT_NEAR(mean.absvar[0], (0.2 + 0.1) / 2, 1e-12);
  // Variant 2 = 2 ref: rmse 1, CC 1, l2 = sqrt(1.41/300), the largest: l2_norm 1 and 0.3/sqrt(1.41).
  const LeadMetrics& w = c.variants[1].leads[0];
  EXPECT_NEAR(w.rmse, 1.0, 1e-12);
  EXPECT_NEAR(w.cc, 1.0, 1e-12);
  EXPECT_NEAR(w.l2_norm, 1.0, 1e-12);
  EXPECT_NEAR(m.l2_norm, 0.3 / std::sqrt(1.41), 1e-12);
  EXPECT_NEAR(c.variants[0].mean.l2_norm, 0.3 / std::sqrt(1.41), 1e-12);
  EXPECT_NEAR(c.variants[1].mean.l2_norm, 1.0, 1e-12);
}

TEST(AnalysisMetrics, WindowsAreHonoured) {
  Eigen::VectorXd x = Eigen::VectorXd::Zero(400);
  x(20) = 3.0;  // before the QRS window [40, 150] ms of the options below
  x(100) = 1.0;
  x(120) = -2.0;
  x(300) = -0.7;
  CompareOptions o;
  o.qrs_from_ms = 40;
  o.t_from_ms = 200;
  o.t_to_ms = 350;
  const WavePeaks p = wave_peaks(x, 1000, 0, o);
  EXPECT_DOUBLE_EQ(p.r, 1.0);
  EXPECT_DOUBLE_EQ(p.s, -2.0);
  EXPECT_DOUBLE_EQ(p.s_ms, 120);
  EXPECT_DOUBLE_EQ(p.t, -0.7);
  o.t_from_ms = 500;
  o.t_to_ms = 600;
  EXPECT_THROW(wave_peaks(x, 1000, 0, o), ecgtwin::UsageError);
}

TEST(AnalysisMetrics, MismatchedGridIsFormatError) {
  const Ecg ref = spikes(1, -0.5, 0.4);
  Ecg v = ref;
  v.fs_hz = 500;
  EXPECT_THROW(compare_ecgs(ref, {v}), ecgtwin::FormatError);
  Ecg w = ref;
  w.leads = {"I", "V1"};
  EXPECT_THROW(compare_ecgs(ref, {w}), ecgtwin::FormatError);
}
