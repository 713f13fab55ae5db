#pragma once
/// From a recording to its beats: lead checks, the study filter, R peaks, then the beat
/// matrix (a window around every beat's R, all leads), mean and median beat, the envelope
/// (min, 5/25/75/95th percentiles, max across beats) and per-lead variability.
#include "analysis/ecg.h"
#include "analysis/ecg_filter.h"
#include "analysis/lead_checks.h"
#include "analysis/r_peaks.h"
#include "core/errors.h"

#include <Eigen/Core>
#include <string>
#include <vector>

namespace ecgtwin::analysis {

struct BeatOptions {
  StudyFilterOptions filter;
  LeadCheckOptions checks;
  RPeakOptions peaks;
  double before_ms = 300.0; ///< window start before the R
  double after_ms = 600.0;  ///< window end after the R (beats whose window leaves the record are not used)
  std::string reference_lead; ///< lead whose R times the beats ("": the most prominent R)
  /// Per-beat baseline correction: in every beat, the isoelectric level of each lead (its
  /// mean over the flattest `iso_width_ms` of the PR segment, searched in
  /// [R - iso_from_ms, R - iso_to_ms]; flattest = least summed range over the usable leads)
  /// is subtracted from the whole beat window of the beat matrix.
  bool baseline = true;
  double iso_from_ms = 120.0, iso_to_ms = 30.0, iso_width_ms = 20.0;
};

/// Per-lead variability of the beats against their mean beat.
struct LeadVariability {
  double rms_deviation_uv = 0;      ///< sqrt(mean over beats and window of (beat - mean)^2), µV
  double mean_cc = 0;               ///< mean Pearson correlation of each beat with the mean beat
  double envelope_width_mean_uv = 0; ///< mean over the window of (max - min) across beats, µV
  double envelope_width_max_uv = 0;  ///< its maximum over the window, µV
  double p5_p95_width_mean_uv = 0;   ///< mean over the window of (p95 - p5), µV
};

struct BeatAnalysis {
  Ecg filtered;                     ///< the filtered recording (its leads are the analysed ones)
  std::vector<std::string> notes;   ///< e.g. a skipped filter stage
  std::vector<std::string> warnings; ///< one per excluded lead, naming it
  std::vector<bool> usable;         ///< per lead
  RPeaks peaks;                     ///< every detected beat
  std::vector<long> used_beats;     ///< indices into peaks.beats whose window fits the record
  long before = 0, after = 0;       ///< window in samples: [R - before, R + after]
  /// Beat matrix: one #window-samples by #leads block per used beat (mV), baseline
  /// corrected when BeatOptions::baseline.
  std::vector<Eigen::MatrixXd> matrix;
  /// Per used beat: the isoelectric level subtracted from each lead (mV, #used by #leads;
  /// zeros without correction) and the start of its window relative to the R (ms).
  Eigen::MatrixXd baseline_mv;
  std::vector<double> iso_start_ms;
  Ecg mean, median;                 ///< time_ms relative to the R (t0_ms = -before_ms)
  /// Envelope: 7 matrices #window by #leads: min, p5, p25, p75, p95, max (and the median is `median`).
  Eigen::MatrixXd env_min, env_p5, env_p25, env_p75, env_p95, env_max;
  std::vector<LeadVariability> variability; ///< per lead (zeros for unusable leads)
};

/// The isoelectric (baseline) window does not fit the beat window: a longer window before
/// the R, or no baseline subtraction, would do.
struct BaselineWindowError : UsageError {
  using UsageError::UsageError;
};

/// Runs the whole analysis. Uses the 12 standard leads when all are present (in the
/// standard order), otherwise every lead. Throws AlgorithmError (exit 1) naming the record
/// when no lead is usable, no beat is detected or no beat window fits the record; excluded
/// leads only produce warnings. Throws UsageError if reference_lead names no usable lead,
/// BaselineWindowError if the baseline window does not fit the beat window.
BeatAnalysis analyse_beats(const Ecg& raw, const BeatOptions& opt = {});

} // namespace ecgtwin::analysis
