#include "analysis/wfdb.h"

#include "core/atomic_file.h"
#include "core/parse_number.h"
#include "core/errors.h"

#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <map>
#include <sstream>

namespace ecgtwin::analysis {
namespace {


double to_double(const std::string& s, const std::string& file, long line, const char* what) {
  if (const std::optional<double> v = parse_double(s)) return *v;
  throw FormatError(file, line, std::string("bad ") + what + " '" + s + "'");
}

long to_long(const std::string& s, const std::string& file, long line, const char* what) {
  if (const std::optional<long> v = parse_long(s)) return *v;
  throw FormatError(file, line, std::string("bad ") + what + " '" + s + "'");
}

// "16x1+24" -> format, samples per frame, byte offset (skew ":n" is accepted and ignored).
void parse_format(const std::string& f, WfdbSignal& s, const std::string& file, long line) {
  size_t i = 0;
  while (i < f.size() && std::isdigit(static_cast<unsigned char>(f[i]))) ++i;
  if (i == 0) throw FormatError(file, line, "bad signal format '" + f + "'");
  s.format = static_cast<int>(to_long(f.substr(0, i), file, line, "signal format"));
  while (i < f.size()) {
    const char tag = f[i++];
    size_t j = i;
    while (j < f.size() && std::isdigit(static_cast<unsigned char>(f[j]))) ++j;
    if (j == i) throw FormatError(file, line, "bad signal format '" + f + "'");
    const long v = to_long(f.substr(i, j - i), file, line, "signal format");
    if (tag == 'x') s.samples_per_frame = static_cast<int>(v);
    else if (tag == '+') s.byte_offset = v;
    else if (tag != ':') throw FormatError(file, line, "bad signal format '" + f + "'");
    i = j;
  }
}

// "1206(2)/mV" -> gain, baseline, unit.
void parse_gain(const std::string& g, WfdbSignal& s, bool& has_baseline, const std::string& file,
                long line) {
  std::string rest = g, unit;
  const auto slash = rest.find('/');
  if (slash != std::string::npos) {
    unit = rest.substr(slash + 1);
    rest = rest.substr(0, slash);
  }
  const auto paren = rest.find('(');
  if (paren != std::string::npos) {
    const auto close = rest.find(')', paren);
    if (close == std::string::npos) throw FormatError(file, line, "bad gain '" + g + "'");
    s.baseline = to_double(rest.substr(paren + 1, close - paren - 1), file, line, "baseline");
    has_baseline = true;
    rest = rest.substr(0, paren);
  }
  s.gain = to_double(rest, file, line, "gain");
  if (s.gain == 0) s.gain = 200.0; // WFDB: gain 0 means the default
  // A NaN gain turns every sample into NaN ("no detectable beat"), a negative one flips
  // the lead: both are header errors, not recordings.
  if (!std::isfinite(s.gain) || s.gain < 0)
    throw FormatError(file, line, "gain '" + rest + "' must be a positive finite number (ADC units per " +
                                      (unit.empty() ? std::string("mV") : unit) + ")");
  if (!std::isfinite(s.baseline)) throw FormatError(file, line, "baseline must be finite");
  std::string u; // units are matched case-insensitively ("mv" in some CinC 2021 headers)
  for (char ch : unit) u += static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
  if (u.empty() || u == "mv") s.unit_to_mv = 1.0;
  else if (u == "uv" || u == "\xc2\xb5v" || u == "microvolt") s.unit_to_mv = 1e-3;
  else if (u == "v") s.unit_to_mv = 1e3;
  else throw FormatError(file, line, "unsupported physical unit '" + unit + "' (mV, uV or V)");
}

} // namespace

WfdbHeader read_wfdb_header(const std::string& hea_path) {
  std::istringstream in(read_file(hea_path));
  WfdbHeader h;
  std::string text;
  long line = 0;
  bool have_record = false;
  long declared = 0;
  while (std::getline(in, text)) {
    ++line;
    if (!text.empty() && text.back() == '\r') text.pop_back();
    const auto first = text.find_first_not_of(" \t");
    if (first == std::string::npos || text[first] == '#') continue;
    std::istringstream ls(text);
    std::vector<std::string> f;
    for (std::string w; ls >> w;) f.push_back(w);
    if (!have_record) {
      if (f.size() < 2) throw FormatError(hea_path, line, "record line needs a name and a signal count");
      h.record = f[0];
      if (h.record.find('/') != std::string::npos)
        throw FormatError(hea_path, line, "multi-segment records are not supported");
      const long n = to_long(f[1], hea_path, line, "signal count");
      if (n <= 0) throw FormatError(hea_path, line, "record has no signals");
      if (f.size() > 2) {
        std::string fs = f[2].substr(0, f[2].find_first_of("/("));
        h.fs_hz = to_double(fs, hea_path, line, "sampling frequency");
        if (!(h.fs_hz > 0)) throw FormatError(hea_path, line, "sampling frequency must be > 0");
      }
      if (f.size() > 3) h.samples = to_long(f[3], hea_path, line, "sample count");
      if (h.samples < 0) throw FormatError(hea_path, line, "negative sample count");
      declared = n;
      have_record = true;
      continue;
    }
    if (f.size() < 2) throw FormatError(hea_path, line, "signal line needs a file name and a format");
    WfdbSignal s;
    s.file = f[0];
    if (s.file == "~" || s.file == "-")
      throw FormatError(hea_path, line, "signal file '" + s.file + "' is not supported");
    parse_format(f[1], s, hea_path, line);
    bool has_baseline = false;
    if (f.size() > 2) parse_gain(f[2], s, has_baseline, hea_path, line);
    if (f.size() > 3) s.adc_resolution = static_cast<int>(to_long(f[3], hea_path, line, "ADC resolution"));
    if (f.size() > 4) {
      const double zero = to_double(f[4], hea_path, line, "ADC zero");
      if (!has_baseline) s.baseline = zero; // WFDB: baseline defaults to the ADC zero
    }
    if (f.size() > 5) { s.initial = to_long(f[5], hea_path, line, "initial value"); s.has_initial = true; }
    if (f.size() > 6) { s.checksum = to_long(f[6], hea_path, line, "checksum"); s.has_checksum = true; }
    for (size_t k = 8; k < f.size(); ++k) s.description += (k > 8 ? " " : "") + f[k];
    h.signals.push_back(s);
  }
  if (!have_record) throw FormatError(hea_path, "no record line");
  if (static_cast<long>(h.signals.size()) != declared)
    throw FormatError(hea_path, "record line declares " + std::to_string(declared) +
                                    " signals, the header has " + std::to_string(h.signals.size()));
  return h;
}

} // namespace ecgtwin::analysis
