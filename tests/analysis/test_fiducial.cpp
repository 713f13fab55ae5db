// The fiducial of each lead's QRS (RPeakOptions::fiducial). Analytic case: synthetic.h's
// 12 leads with lead III replaced by an rS complex, a Gaussian r (0.15 mV, sigma 4 ms) 12 ms
// before the QRS centre and a Gaussian S (-0.8 mV, sigma 5 ms) 8 ms after it (20 ms apart,
// so each apex is that of its Gaussian to < 0.1 ms). r_wave must put lead III's R on the r
// apex, dominant on the S nadir; on the upright leads, and for the beat times (reference
// lead V4), both rules agree with the QRS centre.
#include "analysis/beats.h"
#include "synthetic.h"

#include <gtest/gtest.h>

using namespace ecgtwin::analysis;

namespace {

synth::SyntheticEcg with_rs_lead_iii(double fs) {
  auto s = synth::make_synthetic(fs, 10.0, 900.0);
  auto& x = s.ecg.mv;
  std::mt19937 rng(5);
  std::normal_distribution<double> g(0.0, 0.005);
  for (long i = 0; i < x.rows(); ++i) {
    const double t = i * 1000.0 / fs;
    double v = 0.05 * std::sin(2 * M_PI * 50 * i / fs) + g(rng);
    for (long k : s.r_samples) {
      const double c = k * 1000.0 / fs, dr = t - (c - 12.0), ds = t - (c + 8.0);
      v += 0.15 * std::exp(-0.5 * dr * dr / 16.0) - 0.8 * std::exp(-0.5 * ds * ds / 25.0);
    }
    x(i, 2) = v;
  }
  return s;
}

} // namespace

TEST(AnalysisFiducial, RWaveOnTheRApexDominantOnTheSNadir) {
  for (double fs : {500.0, 1000.0}) {
    const auto s = with_rs_lead_iii(fs);
    const long r_shift = std::lround(12.0 * fs / 1000.0), s_shift = std::lround(8.0 * fs / 1000.0);
    for (RFiducial f : {RFiducial::r_wave, RFiducial::dominant}) {
      BeatOptions o;
      o.peaks.fiducial = f;
      const BeatAnalysis a = analyse_beats(s.ecg, o);
      ASSERT_EQ(a.peaks.beats.size(), s.r_samples.size()) << "fs " << fs;
      EXPECT_EQ(a.peaks.fiducial, f);
      EXPECT_EQ(a.filtered.leads[a.peaks.reference_lead], "V4");
      for (size_t b = 0; b < s.r_samples.size(); ++b) {
        const long k = s.r_samples[b];
        EXPECT_LE(std::abs(a.peaks.beats[b] - k), 1) << "beat " << b;
        EXPECT_LE(std::abs(a.peaks.lead_r(b, 1) - k), 1) << "lead II, beat " << b;
        const long want = f == RFiducial::r_wave ? k - r_shift : k + s_shift;
        EXPECT_LE(std::abs(a.peaks.lead_r(b, 2) - want), 1)
            << (f == RFiducial::r_wave ? "r_wave" : "dominant") << ", lead III, beat " << b << ", fs " << fs;
      }
    }
  }
}
