// Reading the signal files of a WFDB record (formats 16 and 212, with byte offsets).
#include "analysis/wfdb.h"

#include "core/atomic_file.h"
#include "core/errors.h"

#include <cstdint>
#include <cstring>
#include <map>

namespace ecgtwin::analysis {
namespace {

std::string folder_of(const std::string& path) {
  const auto slash = path.find_last_of('/');
  return slash == std::string::npos ? std::string() : path.substr(0, slash + 1);
}

// Decodes `count` samples of one format from `data` (after the offset) into adu values.
std::vector<long> decode(const std::string& data, size_t offset, int format, long count) {
  std::vector<long> v(static_cast<size_t>(count));
  const auto* b = reinterpret_cast<const unsigned char*>(data.data()) + offset;
  if (format == 16) {
    for (long i = 0; i < count; ++i)
      v[i] = static_cast<int16_t>(static_cast<uint16_t>(b[2 * i] | (b[2 * i + 1] << 8)));
  } else { // 212: per pair, byte0 = low 8 of s0, byte1 = high 4 of s1 | high 4 of s0, byte2 = low 8 of s1
    for (long i = 0; i < count; ++i) {
      const unsigned char* p = b + 3 * (i / 2);
      int x = (i % 2 == 0) ? (p[0] | ((p[1] & 0x0f) << 8)) : (p[2] | ((p[1] & 0xf0) << 4));
      if (x & 0x800) x -= 0x1000;
      v[i] = x;
    }
  }
  return v;
}

// Byte size of `count` samples in a format.
size_t bytes_for(int format, long count) {
  return format == 16 ? static_cast<size_t>(2 * count) : static_cast<size_t>((3 * count + 1) / 2);
}

// A CinC 2021 ".mat" signal file starts with a 24-byte MAT v4 header: type, rows, cols,
// imagf, name length, name. Checks that it describes an int16 #signals x #samples matrix.
void check_mat_v4(const std::string& data, const std::string& file, long nsig, long nsamp) {
  if (data.size() < 20) throw FormatError(file, "shorter than a MAT v4 header");
  int32_t h[5];
  std::memcpy(h, data.data(), sizeof h);
  if (h[0] != 30) throw FormatError(file, "MAT v4 header: type " + std::to_string(h[0]) + ", expected 30 (int16)");
  if (h[1] != nsig || h[2] != nsamp)
    throw FormatError(file, "MAT v4 header: matrix " + std::to_string(h[1]) + "x" + std::to_string(h[2]) +
                                ", the WFDB header says " + std::to_string(nsig) + "x" + std::to_string(nsamp));
}

} // namespace

Ecg read_wfdb_record(const std::string& hea_path) {
  const WfdbHeader h = read_wfdb_header(hea_path);
  const std::string dir = folder_of(hea_path);
  // Group signals by file, in header order (signals of one file are frame-interleaved).
  std::vector<std::string> files;
  std::map<std::string, std::vector<int>> members;
  for (size_t i = 0; i < h.signals.size(); ++i) {
    const WfdbSignal& s = h.signals[i];
    if (s.format != 16 && s.format != 212)
      throw FormatError(hea_path, "signal " + std::to_string(i + 1) + " (" + s.description + "): unknown format " +
                                      std::to_string(s.format) + " (supported: 16, 212)");
    if (s.samples_per_frame != 1)
      throw FormatError(hea_path, "signal " + std::to_string(i + 1) + ": " + std::to_string(s.samples_per_frame) +
                                      " samples per frame are not supported");
    if (!members.count(s.file)) files.push_back(s.file);
    auto& m = members[s.file];
    if (!m.empty() && (h.signals[m[0]].format != s.format || h.signals[m[0]].byte_offset != s.byte_offset))
      throw FormatError(hea_path, s.file + ": signals of one file must share format and offset");
    m.push_back(static_cast<int>(i));
  }
  Ecg ecg;
  ecg.fs_hz = h.fs_hz;
  ecg.source = hea_path;
  long nsamp = h.samples;
  std::vector<std::vector<long>> adu(h.signals.size());
  for (const std::string& name : files) {
    const std::vector<int>& m = members[name];
    const WfdbSignal& s0 = h.signals[m[0]];
    const std::string path = dir + name;
    const std::string data = read_file(path);
    const long nsig = static_cast<long>(m.size());
    if (static_cast<long>(data.size()) < s0.byte_offset) throw FormatError(path, "shorter than its byte offset");
    const size_t payload = data.size() - static_cast<size_t>(s0.byte_offset);
    if (nsamp == 0) { // not in the header: from the file size
      nsamp = s0.format == 16 ? static_cast<long>(payload / 2 / nsig) : static_cast<long>(payload * 2 / 3 / nsig);
    }
    const size_t need = bytes_for(s0.format, nsamp * nsig);
    if (payload != need) {
      const double held = s0.format == 16 ? payload / 2.0 / nsig : payload * 2.0 / 3.0 / nsig;
      throw FormatError(path, "the header says " + std::to_string(nsamp) + " samples per signal, the file holds " +
                                  std::to_string(held) + " (" + std::to_string(payload) + " bytes of data)");
    }
    if (s0.byte_offset == 24 && name.size() > 4 && name.substr(name.size() - 4) == ".mat")
      check_mat_v4(data, path, nsig, nsamp);
    const std::vector<long> all = decode(data, static_cast<size_t>(s0.byte_offset), s0.format, nsamp * nsig);
    for (long k = 0; k < nsig; ++k) {
      std::vector<long>& v = adu[m[k]];
      v.resize(static_cast<size_t>(nsamp));
      for (long t = 0; t < nsamp; ++t) v[t] = all[t * nsig + k];
    }
  }
  ecg.mv.resize(nsamp, static_cast<long>(h.signals.size()));
  for (size_t i = 0; i < h.signals.size(); ++i) {
    const WfdbSignal& s = h.signals[i];
    const std::vector<long>& v = adu[i];
    const std::string who = "signal " + std::to_string(i + 1) + " (" + s.description + ")";
    if (s.has_initial && nsamp > 0 && v[0] != s.initial)
      throw FormatError(hea_path, who + ": first sample " + std::to_string(v[0]) + " in the data, " +
                                      std::to_string(s.initial) + " in the header");
    if (s.has_checksum) {
      long sum = 0;
      for (long x : v) sum += x;
      const auto c16 = static_cast<int16_t>(static_cast<uint16_t>(sum & 0xffff));
      if (c16 != static_cast<int16_t>(static_cast<uint16_t>(s.checksum & 0xffff)))
        throw FormatError(hea_path, who + ": checksum " + std::to_string(c16) + " of the data, " +
                                        std::to_string(s.checksum) + " in the header");
    }
    const double scale = s.unit_to_mv / s.gain;
    for (long t = 0; t < nsamp; ++t) ecg.mv(t, static_cast<long>(i)) = (v[t] - s.baseline) * scale;
    ecg.leads.push_back(canonical_lead_name(s.description.empty() ? "signal" + std::to_string(i + 1) : s.description));
  }
  return ecg;
}

} // namespace ecgtwin::analysis
