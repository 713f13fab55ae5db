// R peaks and beats on synthetic 12-lead ECGs with known QRS centres (synthetic.h), at
// 500 Hz and 1 kHz with baseline wander, 50 Hz hum and noise: every beat found at its
// exact sample; flat and saturated leads excluded with a warning naming them; no beat ->
// AlgorithmError; variability of identical beats is zero.
#include "analysis/beats.h"
#include "core/errors.h"
#include "synthetic.h"

#include <gtest/gtest.h>

#include <random>

using namespace ecgtwin::analysis;

TEST(AnalysisBeats, SyntheticEveryBeatAtItsSample) {
  for (double fs : {500.0, 1000.0})
    for (double rr : {450.0, 1000.0, 1400.0}) {
      const auto s = synth::make_synthetic(fs, 10.0, rr);
      const BeatAnalysis a = analyse_beats(s.ecg);
      ASSERT_EQ(a.peaks.beats.size(), s.r_samples.size()) << "fs " << fs << " rr " << rr;
      for (size_t b = 0; b < s.r_samples.size(); ++b) EXPECT_LE(std::abs(a.peaks.beats[b] - s.r_samples[b]), 1);
      EXPECT_TRUE(a.warnings.empty());
      EXPECT_EQ(a.filtered.leads[a.peaks.reference_lead], "V4"); // the largest R of synthetic.h
    }
}

TEST(AnalysisBeats, IdenticalBeatsHaveNoVariability) {
  auto s = synth::make_synthetic(500, 10.0, 1000, 0.0, 0.0, 0.0); // windows miss the neighbours
  // Without the 0.05 Hz high-pass, whose 4.5 s time constant makes a 10 s record drift
  // towards its mean, every beat is the same up to rounding and edge effects of the others.
  BeatOptions o;
  o.filter.highpass_hz = 0;
  const BeatAnalysis a = analyse_beats(s.ecg, o);
  ASSERT_GE(a.matrix.size(), 5u);
  for (long j = 0; j < 12; ++j) {
    EXPECT_LT(a.variability[j].rms_deviation_uv, 0.5);
    EXPECT_NEAR(a.variability[j].mean_cc, 1.0, 1e-6);
    EXPECT_LT(a.variability[j].envelope_width_max_uv, 5.0);
  }
  // The mean beat's R sits at t = 0 on the reference lead.
  const long r = a.before;
  Eigen::Index k;
  a.mean.mv.col(a.peaks.reference_lead).maxCoeff(&k);
  EXPECT_EQ(k, r);
  EXPECT_DOUBLE_EQ(a.mean.t0_ms, -300.0);
}

TEST(AnalysisBeats, FlatAndSaturatedLeadsAreWarnedAndExcluded) {
  auto s = synth::make_synthetic(500, 10.0, 900);
  s.ecg.mv.col(8).setConstant(0.3);                                 // V3 flat
  s.ecg.mv.col(1) = s.ecg.mv.col(1).cwiseMin(0.6).cwiseMax(-0.6);   // II clipped at +-0.6 mV
  const BeatAnalysis a = analyse_beats(s.ecg);
  ASSERT_EQ(a.warnings.size(), 2u);
  EXPECT_NE(a.warnings[0].find("lead II saturated"), std::string::npos) << a.warnings[0];
  EXPECT_NE(a.warnings[1].find("lead V3 flat"), std::string::npos) << a.warnings[1];
  EXPECT_FALSE(a.usable[1]);
  EXPECT_FALSE(a.usable[8]);
  EXPECT_EQ(a.peaks.beats.size(), s.r_samples.size());
  EXPECT_EQ(a.peaks.lead_r(0, 8), -1);
}

TEST(AnalysisBeats, NothingUsableOrNoBeatIsAlgorithmError) {
  auto s = synth::make_synthetic(500, 10.0, 900);
  Ecg flat = s.ecg;
  flat.mv.setZero();
  EXPECT_THROW(analyse_beats(flat), ecgtwin::AlgorithmError);
  Ecg noise = s.ecg; // white noise, 0.05 mV, no QRS at all
  std::mt19937 rng(7);
  std::normal_distribution<double> g(0.0, 0.05);
  for (long i = 0; i < noise.mv.size(); ++i) noise.mv.data()[i] = g(rng);
  try {
    analyse_beats(noise);
    FAIL() << "white noise gave beats";
  } catch (const ecgtwin::AlgorithmError& e) {
    EXPECT_NE(std::string(e.what()).find("no detectable beat"), std::string::npos) << e.what();
  }
}

// Per-beat baseline correction. Analytic case: identical synthetic beats, each shifted by
// its own constant offset (steps between the beat windows); the synthetic beat is ~0
// (< 1e-5 mV) in its PR segment, so the corrected beats must equal the unshifted beats
// and the subtracted levels must equal the offsets. Without correction the offsets show
// up as beat-to-beat variability.
TEST(AnalysisBeats, BaselineCorrectionRemovesPerBeatOffsets) {
  auto s = synth::make_synthetic(500, 10.0, 1000, 0.0, 0.0, 0.0);
  const std::vector<double> offset = {0.0, 0.12, -0.08, 0.2, 0.05, -0.15, 0.1, -0.02, 0.07, 0.0};
  const long n = s.ecg.samples();
  for (size_t b = 0; b < s.r_samples.size(); ++b) {
    const long from = b == 0 ? 0 : s.r_samples[b] - 225, to = b + 1 < s.r_samples.size() ? s.r_samples[b + 1] - 225 : n;
    s.ecg.mv.middleRows(from, to - from).array() += offset[b];
  }
  BeatOptions o;
  o.filter.highpass_hz = 0; // a step would make the 0.05 Hz high-pass drift for seconds
  o.filter.mains_hz = 0;    // and the notch ring
  o.after_ms = 400;         // windows end before the next step
  o.checks.saturated_fraction = 2.0; // noise-free flat stretches are not clipping here
  const BeatAnalysis a = analyse_beats(s.ecg, o);
  ASSERT_GE(a.matrix.size(), 8u);
  ASSERT_EQ(a.iso_start_ms.size(), a.matrix.size());
  for (size_t k = 0; k < a.matrix.size(); ++k) {
    const long b = a.used_beats[k];
    EXPECT_GE(a.iso_start_ms[k], -120.0);
    EXPECT_LE(a.iso_start_ms[k], -50.0);
    for (long j = 0; j < 12; ++j) EXPECT_NEAR(a.baseline_mv(static_cast<long>(k), j), offset[b], 1e-4) << "beat " << b;
  }
  for (long j = 0; j < 12; ++j) EXPECT_LT(a.variability[j].rms_deviation_uv, 0.5) << "lead " << j;
  // A baseline window reaching before the beat window is a BaselineWindowError (a usage
  // error) whose message names no command-line flag.
  BeatOptions short_window = o;
  short_window.before_ms = 10;
  try {
    analyse_beats(s.ecg, short_window);
    ADD_FAILURE() << "a 10 ms window before the R held the baseline window";
  } catch (const BaselineWindowError& e) {
    EXPECT_NE(std::string(e.what()).find("does not fit the beat window"), std::string::npos) << e.what();
    EXPECT_EQ(std::string(e.what()).find("--"), std::string::npos) << e.what();
  }
  o.baseline = false;
  const BeatAnalysis raw = analyse_beats(s.ecg, o);
  EXPECT_EQ(raw.baseline_mv.cwiseAbs().maxCoeff(), 0.0);
  for (long j = 0; j < 12; ++j) EXPECT_GT(raw.variability[j].rms_deviation_uv, 50.0) << "lead " << j;
}
