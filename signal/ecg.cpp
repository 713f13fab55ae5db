#include "signal/ecg.h"

#include "core/errors.h"

#include <cctype>

namespace ecgtwin {

const std::vector<std::string>& standard_leads() {
  static const std::vector<std::string> names{"I",  "II", "III", "aVR", "aVL", "aVF",
                                              "V1", "V2", "V3",  "V4",  "V5",  "V6"};
  return names;
}

std::string canonical_lead_name(const std::string& name) {
  std::string lower;
  for (char ch : name) lower += static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
  for (const auto& s : standard_leads()) {
    std::string sl;
    for (char ch : s) sl += static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
    if (sl == lower) return s;
  }
  return name;
}

int Ecg::lead_index(const std::string& name) const {
  const std::string c = canonical_lead_name(name);
  for (size_t i = 0; i < leads.size(); ++i)
    if (leads[i] == c) return static_cast<int>(i);
  return -1;
}

Ecg standard_12_leads(const Ecg& ecg) {
  Ecg out;
  out.fs_hz = ecg.fs_hz;
  out.t0_ms = ecg.t0_ms;
  out.source = ecg.source;
  out.leads = standard_leads();
  out.mv.resize(ecg.mv.rows(), 12);
  for (int j = 0; j < 12; ++j) {
    const int k = ecg.lead_index(out.leads[j]);
    if (k < 0) throw FormatError(ecg.source, "lead " + out.leads[j] + " is missing");
    out.mv.col(j) = ecg.mv.col(k);
  }
  return out;
}

} // namespace ecgtwin
