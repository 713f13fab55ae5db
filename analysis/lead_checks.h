#pragma once
/// Per-lead sanity checks on a raw recording: a flat lead (no signal) or a saturated one
/// (clipped at the converter's range) is excluded from detection and averaging, with a
/// warning that names it. Clipping is recognised by repeated runs of samples at the same
/// extreme inside the record (a waveform cut flat at the converter's limit, beat after
/// beat); a constant stretch at the very start or end (padding, a lead coming off) is
/// not clipping. A lead whose robust peak-to-peak amplitude exceeds `implausible_mv`
/// (5 mV: no surface ECG lead swings more) is kept but flagged by name.
#include "analysis/ecg.h"

#include <string>
#include <vector>

namespace ecgtwin::analysis {

struct LeadCheckOptions {
  double flat_range_mv = 0.02;      ///< robust range (99.9th - 0.1th percentile) below this: flat
  double saturated_run_ms = 10.0;   ///< runs of the lead's extreme value at least this long ...
  double saturated_fraction = 0.005; ///< ... covering at least this fraction of samples: saturated
  int saturated_min_runs = 2;        ///< ... in at least this many separate runs
  double implausible_mv = 5.0;       ///< peak-to-peak (0.1th to 99.9th percentile) above this: flagged
};

struct LeadStatus {
  bool usable = true;
  std::string problem; ///< "" or e.g. "flat (range 0.000 mV)", "saturated (3.1% of samples at 5.12 mV)"
  std::string warning; ///< "" or e.g. "implausible amplitude (11.7 mV peak to peak)"; the lead stays usable
};

/// One status per column of `ecg`.
std::vector<LeadStatus> check_leads(const Ecg& ecg, const LeadCheckOptions& opt = {});

} // namespace ecgtwin::analysis
