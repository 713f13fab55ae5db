// Butterworth SOS design and zero-phase filtering. Analytic checks: |H| = 1/sqrt(2) at
// the cut-off, 1 in the pass band far from it, 0 at a band-stop centre; poles inside the
// unit circle; forward-backward filtering leaves a pass-band sinusoid unchanged and
// undelayed; sosfilt_zi is the steady state of a step.
#include "analysis/ecg_filter.h"
#include "analysis/sos_filter.h"
#include "core/errors.h"

#include <gtest/gtest.h>

#include <complex>

using namespace ecgtwin::analysis;

namespace {

double gain(const Sos& s, double f, double fs) {
  const std::complex<double> z = std::polar(1.0, 2 * M_PI * f / fs), zi = 1.0 / z;
  std::complex<double> h = 1.0;
  for (long k = 0; k < s.rows(); ++k)
    h *= (s(k, 0) + s(k, 1) * zi + s(k, 2) * zi * zi) / (1.0 + s(k, 4) * zi + s(k, 5) * zi * zi);
  return std::abs(h);
}

double max_pole_radius(const Sos& s) {
  double r = 0;
  for (long k = 0; k < s.rows(); ++k) {
    const std::complex<double> d = std::sqrt(std::complex<double>(s(k, 4) * s(k, 4) - 4 * s(k, 5)));
    r = std::max({r, std::abs((-s(k, 4) + d) / 2.0), std::abs((-s(k, 4) - d) / 2.0)});
  }
  return r;
}

} // namespace

TEST(AnalysisFilters, ButterworthCutoffGains) {
  for (double fs : {500.0, 1000.0}) {
    const Sos hp = butter_highpass(2, 0.05, fs), lp = butter_lowpass(4, 150, fs), bs = butter_bandstop(2, 49, 51, fs);
    EXPECT_NEAR(gain(hp, 0.05, fs), std::sqrt(0.5), 1e-9);
    EXPECT_NEAR(gain(hp, 10, fs), 1.0, 1e-6);
    EXPECT_NEAR(gain(lp, 150, fs), std::sqrt(0.5), 1e-9);
    EXPECT_NEAR(gain(lp, 0.0, fs), 1.0, 1e-12);
    EXPECT_NEAR(gain(bs, 50.0, fs), 0.0, 1e-2);
    EXPECT_NEAR(gain(bs, 49, fs), std::sqrt(0.5), 1e-6);
    EXPECT_NEAR(gain(bs, 10, fs), 1.0, 1e-3);
    EXPECT_LT(max_pole_radius(hp), 1.0);
    EXPECT_LT(max_pole_radius(lp), 1.0);
    EXPECT_LT(max_pole_radius(bs), 1.0);
    const Sos bp = butter_bandpass(2, 5, 15, fs);
    EXPECT_NEAR(gain(bp, 5, fs), std::sqrt(0.5), 1e-9);
    EXPECT_NEAR(gain(bp, 15, fs), std::sqrt(0.5), 1e-9);
  }
}

TEST(AnalysisFilters, ZeroPhasePassBandSinusoidUnchanged) {
  const double fs = 1000;
  std::vector<std::string> notes;
  const Sos s = design_study_filter(fs, {}, notes);
  EXPECT_TRUE(notes.empty());
  // A 10 Hz sine under a Tukey window (1 s cosine ramps), so that the ends excite no
  // transient of the 0.05 Hz high-pass; its spectrum lies where |H|^2 = 1 within 1e-4.
  Eigen::VectorXd x(10000);
  for (long i = 0; i < x.size(); ++i) {
    const double t = i / fs, w = t < 1 ? 0.5 - 0.5 * std::cos(M_PI * t) : t > 9 ? 0.5 - 0.5 * std::cos(M_PI * (10 - t)) : 1;
    x(i) = w * std::sin(2 * M_PI * 10 * t);
  }
  const Eigen::VectorXd y = sosfiltfilt(s, x);
  // No delay: a pointwise match (a delay of one sample would leave 2*pi*10/1000 = 0.063;
  // what remains, < 0.5%, is the high-pass's answer to the ramps' small mean).
  EXPECT_LT((y - x).cwiseAbs().maxCoeff(), 5e-3);
  Eigen::MatrixXd m(x.size(), 2);
  m << x, -2 * x;
  const Eigen::MatrixXd ym = sosfiltfilt_columns(s, m);
  EXPECT_LT((ym.col(0) - y).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_LT((ym.col(1) + 2 * y).cwiseAbs().maxCoeff(), 1e-12);
}

TEST(AnalysisFilters, StepSteadyStateInitialConditions) {
  const Sos s = butter_lowpass(4, 40, 500);
  Eigen::MatrixX2d zi = sosfilt_zi(s) * 3.0;
  Eigen::VectorXd x = Eigen::VectorXd::Constant(200, 3.0);
  sosfilt(s, x, zi);
  EXPECT_LT((x.array() - 3.0).abs().maxCoeff(), 1e-12);
}

TEST(AnalysisFilters, LowPassSkippedBelowNyquistWithNote) {
  std::vector<std::string> notes;
  const Sos s = design_study_filter(250, {}, notes);
  ASSERT_EQ(notes.size(), 1u);
  EXPECT_NE(notes[0].find("low-pass 150 Hz skipped"), std::string::npos);
  EXPECT_EQ(s.rows(), 1 + 2); // high-pass + band-stop
}

TEST(AnalysisFilters, BadDesignIsUsageError) {
  EXPECT_THROW(butter_lowpass(4, 300, 500), ecgtwin::UsageError);
  EXPECT_THROW(butter_highpass(0, 1, 500), ecgtwin::UsageError);
  EXPECT_THROW(sosfiltfilt(butter_lowpass(4, 40, 500), Eigen::VectorXd::Zero(10)), ecgtwin::UsageError);
}
