#include "io/pts.h"

#include "core/atomic_file.h"
#include "io/formats_text.h"

#include <climits>

namespace ecgtwin {

Points read_pts(const std::string& path) {
  const std::string data = read_file(path);
  io::TextScanner s(path, data);
  const long long n = s.integer("point count", 0, INT_MAX);
  s.check_count(n, 6, "point");
  Points V(n, 3);
  for (long long i = 0; i < n; ++i)
    for (int k = 0; k < 3; ++k) V(i, k) = s.real("coordinate");
  if (!s.at_end()) s.fail("data after the " + std::to_string(n) + " points of the count line");
  return V;
}

} // namespace ecgtwin
