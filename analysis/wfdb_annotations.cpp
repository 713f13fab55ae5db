// WFDB annotation files in MIT format.
#include "analysis/wfdb.h"

#include "core/atomic_file.h"
#include "core/errors.h"

namespace ecgtwin::analysis {
namespace {

// Mnemonics of the standard WFDB annotation codes 0..41 (ecgcodes.h).
const char* symbol_of(int code) {
  static const char* table[] = {" ", "N", "L", "R", "a", "V", "F", "J", "A", "S", "E", "j", "/", "Q",
                                "~", "",  "|", "",  "s", "T", "*", "D", "\"", "=", "p", "B", "^", "t",
                                "+", "u", "?", "!", "[", "]", "e", "n", "@", "x", "f", "(", ")", "r"};
  return code >= 0 && code < 42 ? table[code] : "";
}

} // namespace

std::vector<WfdbAnnotation> read_wfdb_annotations(const std::string& path) {
  const std::string data = read_file(path);
  const auto* b = reinterpret_cast<const unsigned char*>(data.data());
  const size_t n = data.size();
  std::vector<WfdbAnnotation> out;
  long time = 0;
  size_t i = 0;
  auto word = [&](size_t at) -> unsigned {
    if (at + 2 > n) throw FormatError(path, "truncated at byte " + std::to_string(at));
    return b[at] | (b[at + 1] << 8);
  };
  while (i + 1 < n) {
    const unsigned w = word(i);
    i += 2;
    const int a = static_cast<int>(w >> 10), len = static_cast<int>(w & 0x3ff);
    if (a == 0 && len == 0) break; // end of file
    if (a == 59) {                 // SKIP: a 32-bit interval, high word first
      const long hi = word(i), lo = word(i + 2);
      i += 4;
      long skip = (hi << 16) | lo;
      if (skip & 0x80000000L) skip -= 0x100000000L;
      time += skip;
    } else if (a == 60 || a == 61 || a == 62) {
      if (out.empty()) throw FormatError(path, "modifier before the first annotation at byte " + std::to_string(i - 2));
      (a == 60 ? out.back().num : a == 61 ? out.back().sub : out.back().chan) = len;
    } else if (a == 63) { // AUX: len bytes, padded to an even count
      if (i + static_cast<size_t>(len) > n) throw FormatError(path, "truncated aux string at byte " + std::to_string(i));
      if (!out.empty()) out.back().aux.assign(data, i, static_cast<size_t>(len));
      i += static_cast<size_t>(len + (len & 1));
    } else {
      time += len;
      WfdbAnnotation an;
      an.sample = time;
      an.code = a;
      an.symbol = symbol_of(a);
      if (!out.empty()) { an.chan = out.back().chan; an.num = out.back().num; }
      out.push_back(an);
    }
  }
  return out;
}

} // namespace ecgtwin::analysis
