#include "io/npy.h"

#include "core/atomic_file.h"
#include "core/errors.h"
#include "core/parse_number.h"

#include <cstring>
#include <regex>

namespace ecgtwin {

void write_npy(std::ostream& os, const RowMatrix& a) {
  std::string header = "{'descr': '<f8', 'fortran_order': False, 'shape': (" + std::to_string(a.rows()) + ", " +
                       std::to_string(a.cols()) + "), }";
  // Magic (6) + version (2) + length (2) + header + '\n' padded to a multiple of 64.
  const size_t total = 10 + header.size() + 1;
  header.append((64 - total % 64) % 64, ' ');
  header.push_back('\n');
  os.write("\x93NUMPY\x01\x00", 8);
  const std::uint16_t len = static_cast<std::uint16_t>(header.size());
  const char lb[2] = {char(len & 0xff), char(len >> 8)};
  os.write(lb, 2);
  os.write(header.data(), std::streamsize(header.size()));
  os.write(reinterpret_cast<const char*>(a.data()), std::streamsize(sizeof(double) * size_t(a.size())));
}

RowMatrix read_npy(const std::string& path) {
  const std::string data = read_file(path);
  if (data.size() < 10 || std::memcmp(data.data(), "\x93NUMPY", 6) != 0)
    throw FormatError(path, "not a .npy file (bad magic)");
  const int major = static_cast<unsigned char>(data[6]);
  size_t hlen, start;
  if (major == 1) {
    hlen = size_t(static_cast<unsigned char>(data[8])) | size_t(static_cast<unsigned char>(data[9])) << 8;
    start = 10;
  } else if (major == 2 || major == 3) {
    if (data.size() < 12) throw FormatError(path, "truncated .npy header");
    hlen = 0;
    for (int i = 0; i < 4; ++i) hlen |= size_t(static_cast<unsigned char>(data[8 + i])) << (8 * i);
    start = 12;
  } else {
    throw FormatError(path, "unsupported .npy version " + std::to_string(major));
  }
  if (start + hlen > data.size()) throw FormatError(path, "truncated .npy header");
  const std::string header = data.substr(start, hlen);
  if (header.find("'descr': '<f8'") == std::string::npos)
    throw FormatError(path, "only little-endian float64 ('<f8') arrays are read");
  if (header.find("'fortran_order': False") == std::string::npos)
    throw FormatError(path, "only C-order arrays are read");
  std::smatch m;
  std::string rows_text, cols_text = "1";
  if (std::regex_search(header, m, std::regex(R"('shape': \((\d+), (\d+)\))")))
    rows_text = m[1], cols_text = m[2];
  else if (std::regex_search(header, m, std::regex(R"('shape': \((\d+),\))")))
    rows_text = m[1];
  else
    throw FormatError(path, "only 1-D and 2-D arrays are read");
  // Beyond 2^60 bytes no file can hold the array; refusing it keeps the byte count below exact.
  const std::optional<long> rows = parse_long(rows_text), cols = parse_long(cols_text);
  if (!rows || !cols || (*rows > 0 && *cols > (1L << 57) / *rows))
    throw FormatError(path, "shape (" + rows_text + ", " + cols_text + ") is too large");
  const size_t body = start + hlen;
  const size_t bytes = sizeof(double) * size_t(*rows) * size_t(*cols);
  if (data.size() - body != bytes)
    throw FormatError(path, "data has " + std::to_string(data.size() - body) + " bytes, the header says " +
                                std::to_string(bytes));
  RowMatrix a(*rows, *cols);
  std::memcpy(a.data(), data.data() + body, bytes);
  return a;
}

} // namespace ecgtwin
