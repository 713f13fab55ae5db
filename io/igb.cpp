#include "io/igb.h"

#include "core/atomic_file.h"
#include "core/errors.h"
#include "core/parse_number.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <map>
#include <sstream>
#include <vector>

namespace ecgtwin {
namespace {

// The header's key:value words, with typed look-ups that name the file and key on error.
struct IgbHeader {
  std::string path;
  std::map<std::string, std::string> kv;

  std::string text(const char* key, const std::string& fallback) const {
    const auto it = kv.find(key);
    return it == kv.end() ? fallback : it->second;
  }
  long count(const char* key, bool required) const {
    const auto it = kv.find(key);
    if (it == kv.end()) {
      if (required) throw FormatError(path, std::string("header has no '") + key + ":'");
      return 1;
    }
    const std::optional<long> v = parse_long(it->second);
    if (!v || *v < 1 || *v > (1L << 40))
      throw FormatError(path, std::string("header '") + key + ":" + it->second + "' is not a positive count");
    return *v;
  }
  double number(const char* key, double fallback) const {
    const auto it = kv.find(key);
    if (it == kv.end()) return fallback;
    const std::optional<double> v = parse_double(it->second);
    if (!v || !std::isfinite(*v))
      throw FormatError(path, std::string("header '") + key + ":" + it->second + "' is not a number");
    return *v;
  }
};

IgbHeader read_header(std::istream& in, const std::string& path) {
  std::string header(1024, '\0');
  in.read(&header[0], 1024);
  if (in.gcount() != 1024) throw FormatError(path, "shorter than the 1024-byte .igb header");
  IgbHeader h{path, {}};
  std::istringstream words(header.substr(0, header.find_first_of(std::string("\f\0", 2))));
  for (std::string w; words >> w;) {
    const auto c = w.find(':');
    if (c == std::string::npos || c == 0) continue; // tolerate comments / free text
    h.kv[w.substr(0, c)] = w.substr(c + 1);
  }
  return h;
}

// One stored value (already in host byte order) as float.
float value_of(const unsigned char* b, const std::string& type) {
  float v;
  if (type == "float") std::memcpy(&v, b, 4);
  else if (type == "double") { double d; std::memcpy(&d, b, 8); v = float(d); }
  else if (type == "int") { std::int32_t k; std::memcpy(&k, b, 4); v = float(k); }
  else { std::int16_t k; std::memcpy(&k, b, 2); v = float(k); }
  return v;
}

void read_body(std::istream& in, const std::string& path, const std::string& type, int size, bool big_endian,
               long x, long t, Eigen::MatrixXf& data) {
  std::vector<unsigned char> buf(size_t(x) * size_t(size));
  data.resize(t, x);
  for (long s = 0; s < t; ++s) {
    in.read(reinterpret_cast<char*>(buf.data()), std::streamsize(buf.size()));
    if (size_t(in.gcount()) != buf.size())
      throw FormatError(path, "body ends in sample " + std::to_string(s) + " of " + std::to_string(t));
    for (long i = 0; i < x; ++i) {
      unsigned char* b = buf.data() + size_t(i) * size_t(size);
      if (big_endian) std::reverse(b, b + size);
      data(s, i) = value_of(b, type);
    }
  }
  if (in.peek() != std::char_traits<char>::eof())
    throw FormatError(path, "has more data than the header's " + std::to_string(t) + " samples of " +
                                std::to_string(x) + " values");
}

} // namespace

void write_igb(const std::string& path, const Eigen::MatrixXf& values, const TimeAxis& times) {
  std::ostringstream h;
  h << "x:" << values.cols() << " y:1 z:1 t:" << values.rows() << " type:float systeme:little_endian org_t:"
    << times.start << " dim_t:" << double(values.rows() - 1) * times.step << " inc_t:" << times.step
    << " unites_t:ms unites:mV";
  // Header lines of at most 79 characters, padded with spaces, 1024 bytes in all.
  std::string header, line;
  std::istringstream words(h.str());
  for (std::string w; words >> w;) {
    if (!line.empty() && line.size() + 1 + w.size() > 79) header += line + std::string(79 - line.size(), ' ') + '\n', line.clear();
    line += (line.empty() ? "" : " ") + w;
  }
  header += line;
  header += std::string(1022 - header.size(), ' ');
  header += "\n\f";
  write_atomically(path, [&](std::ostream& os) {
    os.write(header.data(), std::streamsize(header.size()));
    std::vector<float> row(values.cols());
    for (long s = 0; s < values.rows(); ++s) {
      for (long i = 0; i < values.cols(); ++i) row[i] = values(s, i); // little-endian host (x86-64)
      os.write(reinterpret_cast<const char*>(row.data()), std::streamsize(row.size() * sizeof(float)));
    }
  });
}

IgbSeries read_igb(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw IoError(path + ": cannot open");
  const IgbHeader h = read_header(in, path);
  const long x = h.count("x", true) * h.count("y", false) * h.count("z", false), t = h.count("t", true);
  if (!h.kv.count("type")) throw FormatError(path, "header has no 'type:'");
  const std::string type = h.text("type", ""), sys = h.text("systeme", "little_endian");
  const int size = type == "float" ? 4 : type == "double" ? 8 : type == "int" ? 4 : type == "short" ? 2 : 0;
  if (!size) throw FormatError(path, "unsupported type:" + type + " (float, double, int, short)");
  if (sys != "little_endian" && sys != "big_endian") throw FormatError(path, "unknown systeme:" + sys);
  IgbSeries out;
  out.times.count = t;
  out.times.start = h.number("org_t", 0);
  out.times.step = h.number("inc_t", t > 1 ? h.number("dim_t", double(t - 1)) / double(t - 1) : 1);
  out.units = h.text("unites", "");
  out.time_units = h.text("unites_t", "");
  read_body(in, path, type, size, sys == "big_endian", x, t, out.data);
  return out;
}

} // namespace ecgtwin
