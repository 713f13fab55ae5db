#include "analysis/ecg.h"

#include "analysis/ecg_csv.h"
#include "analysis/wfdb.h"
#include "core/atomic_file.h"
#include "core/errors.h"

namespace ecgtwin::analysis {

Ecg read_ecg(const std::string& path) {
  const std::string ext = extension_of(path);
  if (ext == "hea") return read_wfdb_record(path);
  if (ext == "csv") return read_ecg_csv(path);
  throw FormatError(path, "unknown ECG file type '." + ext + "' (expected .hea or .csv)");
}

} // namespace ecgtwin::analysis
