#pragma once
/// The ECG CSV format (docs/analysis.md): a header `time_ms,I,II,III,aVR,aVL,aVF,V1,…,V6` (other
/// lead names are allowed; the first column must be time_ms), then one row per sample,
/// values in mV, times in ms, uniformly spaced.
#include "analysis/ecg.h"

#include <ostream>
#include <string>

namespace ecgtwin::analysis {

/// Reads an ECG CSV. fs_hz comes from the time step, t0_ms from the first row. Throws
/// FormatError "file:line: ..." on a bad header, a ragged row, a non-number, or times that
/// are not uniformly spaced (relative tolerance 1e-6 of the step).
Ecg read_ecg_csv(const std::string& path);

/// Writes an ECG CSV (times and values with 10 significant digits).
void write_ecg_csv(std::ostream& out, const Ecg& ecg);

} // namespace ecgtwin::analysis
