#include "core/errors.h"

#include <algorithm>
#include <cctype>

namespace ecgtwin {

FormatError::FormatError(const std::string& file, long line, const std::string& message)
    : IoError(line > 0 ? file + ":" + std::to_string(line) + ": " + message
                       : file + ": " + message) {}

FormatError::FormatError(const std::string& file, const std::string& message)
    : IoError(file + ": " + message) {}

namespace {

size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<size_t> row(b.size() + 1);
  for (size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (size_t i = 1; i <= a.size(); ++i) {
    size_t diagonal = row[0];
    row[0] = i;
    for (size_t j = 1; j <= b.size(); ++j) {
      const size_t up = row[j];
      const bool same = std::tolower((unsigned char)a[i - 1]) == std::tolower((unsigned char)b[j - 1]);
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (same ? 0 : 1)});
      diagonal = up;
    }
  }
  return row[b.size()];
}

} // namespace

std::string nearest_name(const std::string& name, const std::vector<std::string>& valid) {
  std::string best;
  size_t best_distance = std::string::npos;
  for (const auto& v : valid) {
    const size_t d = edit_distance(name, v);
    if (d < best_distance) best_distance = d, best = v;
  }
  // A typo changes a few letters; beyond half of the longer name it is another word.
  if (best.empty() || 2 * best_distance > std::max(name.size(), best.size())) return "";
  return best;
}

std::string suggest(const std::string& name, const std::vector<std::string>& valid) {
  const std::string near = nearest_name(name, valid);
  if (!near.empty()) return "; nearest valid name: '" + near + "'";
  std::string list;
  for (size_t i = 0; i < valid.size() && i < 8; ++i) list += (i ? ", " : "") + valid[i];
  if (valid.size() > 8) list += ", ...";
  return valid.empty() ? "" : "; valid: " + list;
}

} // namespace ecgtwin
