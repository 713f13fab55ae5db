// The shared real recordings ($ECGTWIN_SHARED/data/ecg; skipped when absent): LUDB record 1
// against its manual per-lead QRS-peak annotations (Kalyakulina et al. 2020), the PTB
// record at 1 kHz (format 16, 15 signals) and a CinC 2021 record (16x1+24 MAT v4 layout).
#include "analysis/beats.h"
#include "analysis/wfdb.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <fstream>

using namespace ecgtwin::analysis;

namespace {

std::string ecg_dir() {
  const char* env = std::getenv("ECGTWIN_SHARED");
  return std::string(env ? env : ECGTWIN_SHARED_DEFAULT) + "/data/ecg/";
}

bool present(const std::string& path) { return std::ifstream(path).good(); }

// Detections matched to annotations within `tol` samples, inside the annotated span.
struct Score {
  int annotated = 0, detected = 0, matched = 0, within = 0;
};

Score score(const std::vector<long>& det, const std::vector<long>& ann, long tol, long within) {
  Score s;
  s.annotated = static_cast<int>(ann.size());
  std::vector<long> d;
  for (long x : det) if (x >= ann.front() - tol && x <= ann.back() + tol) d.push_back(x);
  s.detected = static_cast<int>(d.size());
  std::vector<bool> used(d.size(), false);
  for (long a : ann) {
    long best = -1;
    for (size_t k = 0; k < d.size(); ++k)
      if (!used[k] && std::abs(d[k] - a) <= tol && (best < 0 || std::abs(d[k] - a) < std::abs(d[best] - a))) best = static_cast<long>(k);
    if (best < 0) continue;
    used[best] = true;
    ++s.matched;
    s.within += std::abs(d[best] - a) <= within;
  }
  return s;
}

} // namespace

TEST(AnalysisRealRecords, LudbManualAnnotations) {
  const std::string dir = ecg_dir() + "ludb-1/";
  if (!present(dir + "ludb-ecg.hea")) GTEST_SKIP() << "no shared LUDB record";
  const Ecg e = read_wfdb_record(dir + "ludb-ecg.hea");
  ASSERT_EQ(e.samples(), 5000);
  ASSERT_DOUBLE_EQ(e.fs_hz, 500);
  const BeatAnalysis a = analyse_beats(e);
  EXPECT_TRUE(a.warnings.empty());
  const char* ext[12] = {"i", "ii", "iii", "avr", "avl", "avf", "v1", "v2", "v3", "v4", "v5", "v6"};
  Score total;
  int off = 0; // annotations with no detection within 10 ms
  for (int j = 0; j < 12; ++j) {
    std::vector<long> ann, det;
    for (const auto& an : read_wfdb_annotations(dir + "ludb-ecg." + ext[j]))
      if (an.symbol == "N") ann.push_back(an.sample);
    ASSERT_GE(ann.size(), 5u) << ext[j];
    for (long b = 0; b < a.peaks.lead_r.rows(); ++b) det.push_back(a.peaks.lead_r(b, j));
    const Score s = score(det, ann, 25 /* 50 ms */, 5 /* 10 ms */);
    // Each annotation farther than 10 ms from every detection: it must be the one known
    // inconsistency (docs/analysis.md): in lead III, annotated on the S nadir (filtered
    // signal below -0.5 mV) while our R is the positive r wave just before it.
    for (long t : ann) {
      long near = det.front();
      for (long d : det) if (std::abs(d - t) < std::abs(near - t)) near = d;
      if (std::abs(near - t) <= 5) continue;
      ++off;
      EXPECT_EQ(j, 2) << ext[j] << " annotation " << t << ": nearest R " << near;
      EXPECT_LT(a.filtered.mv(t, j), -0.5) << "annotation " << t << " is not on the S";
      EXPECT_GT(a.filtered.mv(near, j), 0.0) << "R " << near << " is not on the r wave";
      EXPECT_LT(t - near, 15) << "R " << near << " is not the r just before the S at " << t;
    }
    if (j == 1) {
      EXPECT_EQ(s.within, s.annotated) << "lead II: every beat within 10 ms";
    }
    total.annotated += s.annotated;
    total.detected += s.detected;
    total.matched += s.matched;
    total.within += s.within;
  }
  // Sensitivity and PPV >= 99.5% over the 12 leads' annotations (72 QRS peaks: all of them).
  EXPECT_GE(total.matched, 0.995 * total.annotated);
  EXPECT_GE(total.matched, 0.995 * total.detected);
  // Positions within 10 ms: all but the first beat of lead III, whose annotation marks the
  // negative deflection where the other five mark the positive r wave.
  EXPECT_GE(total.within, total.annotated - 1);
  EXPECT_LE(off, 1);
}

TEST(AnalysisRealRecords, Ptb1kHz) {
  const std::string hea = ecg_dir() + "ptb-s0010_re/s0010_re.hea";
  if (!present(hea)) GTEST_SKIP() << "no shared PTB record";
  const Ecg e = read_wfdb_record(hea); // checks every signal's first value and checksum
  ASSERT_EQ(e.leads.size(), 15u);
  ASSERT_DOUBLE_EQ(e.fs_hz, 1000);
  const BeatAnalysis a = analyse_beats(e);
  ASSERT_EQ(a.filtered.leads.size(), 12u);
  // Beat count consistent with the rhythm: the span of the beats over their median RR.
  std::vector<long> rr;
  for (size_t b = 1; b < a.peaks.beats.size(); ++b) rr.push_back(a.peaks.beats[b] - a.peaks.beats[b - 1]);
  std::vector<long> s = rr;
  std::nth_element(s.begin(), s.begin() + s.size() / 2, s.end());
  const double med = static_cast<double>(s[s.size() / 2]);
  for (long x : rr) {
    EXPECT_GT(x, 0.7 * med);
    EXPECT_LT(x, 1.3 * med);
  }
  EXPECT_LT(a.peaks.beats.front(), 1.3 * med);
  EXPECT_GT(a.peaks.beats.back(), e.samples() - 1.3 * med);
  EXPECT_GT(a.variability[1].mean_cc, 0.8);
}

TEST(AnalysisRealRecords, CinC2021MatV4) {
  const std::string hea = ecg_dir() + "cinc2021/E07500.hea";
  if (!present(hea)) GTEST_SKIP() << "no shared CinC 2021 record";
  const Ecg e = read_wfdb_record(hea);
  ASSERT_EQ(e.samples(), 5000);
  ASSERT_EQ(e.leads[3], "aVR");
  EXPECT_DOUBLE_EQ(e.mv(0, 0), -68 / 1000.0); // first value of the header, gain 1000/mV
  const BeatAnalysis a = analyse_beats(e);
  EXPECT_GE(a.used_beats.size(), 5u);
  // PTB-XL headers of the set write the unit as "mv".
  const std::string hr = ecg_dir() + "cinc2021/HR06000.hea";
  if (present(hr)) {
    EXPECT_DOUBLE_EQ(read_wfdb_record(hr).mv(0, 1), -20 / 1000.0);
  }
}
