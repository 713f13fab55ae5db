#include "core/parse_number.h"

#include <cerrno>
#include <climits>
#include <cmath>
#include <cstdlib>

namespace ecgtwin {

std::optional<double> parse_double(const std::string& text) {
  const char* begin = text.c_str();
  char* end = nullptr;
  errno = 0;
  const double v = std::strtod(begin, &end);
  if (end == begin || end != begin + text.size()) return std::nullopt;
  if (errno == ERANGE && std::abs(v) == HUGE_VAL) return std::nullopt; // overflow; underflow rounds
  return v;
}

std::optional<long> parse_long(const std::string& text) {
  const char* begin = text.c_str();
  char* end = nullptr;
  errno = 0;
  const long v = std::strtol(begin, &end, 10);
  if (end == begin || end != begin + text.size() || errno == ERANGE) return std::nullopt;
  return v;
}

std::optional<int> parse_int(const std::string& text) {
  const std::optional<long> v = parse_long(text);
  if (!v || *v < INT_MIN || *v > INT_MAX) return std::nullopt;
  return static_cast<int>(*v);
}

} // namespace ecgtwin
