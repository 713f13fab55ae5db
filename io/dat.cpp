#include "io/dat.h"

#include "core/atomic_file.h"
#include "core/errors.h"
#include "core/parse_number.h"

#include <cmath>
#include <cstdio>
#include <limits>
#include <sstream>
#include <vector>

namespace ecgtwin {

void write_dat(const std::string& path, const Eigen::VectorXd& values, double nan_value) {
  write_atomically(path, [&](std::ostream& os) {
    char buf[64];
    for (long i = 0; i < values.size(); ++i) {
      const double v = std::isnan(values[i]) ? nan_value : values[i];
      std::snprintf(buf, sizeof buf, "%.9g\n", v);
      os << buf;
    }
  });
}

Eigen::VectorXd read_dat(const std::string& path, double nan_value) {
  std::istringstream in(read_file(path));
  std::vector<double> v;
  std::string line;
  long lineno = 0;
  while (std::getline(in, line)) {
    ++lineno;
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    // Trailing blanks and a CR (files from Windows) are allowed after the number.
    const std::optional<double> x = parse_double(line.substr(0, line.find_last_not_of(" \t\r") + 1));
    if (!x || !std::isfinite(*x)) throw FormatError(path, lineno, "expected one finite number, got '" + line + "'");
    v.push_back(*x == nan_value ? std::numeric_limits<double>::quiet_NaN() : *x);
  }
  return Eigen::Map<Eigen::VectorXd>(v.data(), long(v.size()));
}

} // namespace ecgtwin
