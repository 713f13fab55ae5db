#include "analysis/ecg_csv.h"

#include "core/parse_number.h"
#include "core/atomic_file.h"
#include "core/errors.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <sstream>

namespace ecgtwin::analysis {
namespace {

std::vector<std::string> split(const std::string& s) {
  std::vector<std::string> f;
  std::string cur;
  for (char ch : s) {
    if (ch == ',') { f.push_back(cur); cur.clear(); }
    else if (ch != ' ' && ch != '\t' && ch != '\r') cur += ch;
  }
  f.push_back(cur);
  return f;
}

} // namespace

Ecg read_ecg_csv(const std::string& path) {
  std::istringstream in(read_file(path));
  std::string text;
  long line = 0;
  Ecg ecg;
  ecg.source = path;
  std::vector<std::string> head;
  while (std::getline(in, text)) {
    ++line;
    if (text.find_first_not_of(" \t\r") == std::string::npos) continue;
    head = split(text);
    break;
  }
  if (head.empty()) throw FormatError(path, "empty file");
  if (head[0] != "time_ms") throw FormatError(path, line, "first column must be time_ms, got '" + head[0] + "'");
  if (head.size() < 2) throw FormatError(path, line, "no lead columns");
  for (size_t k = 1; k < head.size(); ++k) ecg.leads.push_back(canonical_lead_name(head[k]));
  const size_t ncol = head.size();
  std::vector<double> values, times;
  while (std::getline(in, text)) {
    ++line;
    if (text.find_first_not_of(" \t\r") == std::string::npos) continue;
    const auto f = split(text);
    if (f.size() != ncol)
      throw FormatError(path, line, "expected " + std::to_string(ncol) + " columns, got " + std::to_string(f.size()));
    for (size_t k = 0; k < ncol; ++k) {
      const std::optional<double> v = parse_double(f[k]);
      if (!v || !std::isfinite(*v))
        throw FormatError(path, line, "column " + head[k] + ": not a number '" + f[k] + "'");
      (k == 0 ? times : values).push_back(*v);
    }
    if (times.size() >= 3) {
      const size_t m = times.size();
      const double step = times[1] - times[0];
      if (std::abs((times[m - 1] - times[m - 2]) - step) > 1e-6 * std::abs(step))
        throw FormatError(path, line, "time_ms is not uniformly spaced");
    }
  }
  if (times.size() < 2) throw FormatError(path, "needs at least two samples");
  const double step = times[1] - times[0];
  if (!(step > 0)) throw FormatError(path, "time_ms must increase");
  ecg.fs_hz = 1000.0 / ((times.back() - times.front()) / static_cast<double>(times.size() - 1));
  ecg.t0_ms = times.front();
  const long nl = static_cast<long>(ncol - 1);
  ecg.mv = Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(
      values.data(), static_cast<long>(times.size()), nl);
  return ecg;
}

void write_ecg_csv(std::ostream& out, const Ecg& ecg) {
  out << "time_ms";
  for (const auto& l : ecg.leads) out << ',' << l;
  out << '\n';
  char buf[64];
  for (long t = 0; t < ecg.mv.rows(); ++t) {
    std::snprintf(buf, sizeof buf, "%.10g", ecg.t0_ms + t * 1000.0 / ecg.fs_hz);
    out << buf;
    for (long j = 0; j < ecg.mv.cols(); ++j) {
      std::snprintf(buf, sizeof buf, ",%.10g", ecg.mv(t, j));
      out << buf;
    }
    out << '\n';
  }
}

} // namespace ecgtwin::analysis
