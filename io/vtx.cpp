#include "io/vtx.h"

#include "core/atomic_file.h"
#include "core/errors.h"
#include "io/formats_text.h"

#include <climits>

namespace ecgtwin {

VertexList read_vtx(const std::string& path, long long num_points) {
  const std::string data = read_file(path);
  io::TextScanner s(path, data);
  const long long n = s.integer("vertex count", 0, INT_MAX);
  VertexList v;
  v.domain = std::string(s.token("domain (intra or extra)"));
  if (v.domain != "intra" && v.domain != "extra")
    s.fail("domain must be 'intra' or 'extra', got " + io::printable(v.domain));
  s.check_count(n, 2, "vertex");
  v.ids.resize(static_cast<size_t>(n));
  const long long hi = num_points >= 0 ? num_points - 1 : INT_MAX;
  for (auto& id : v.ids) id = static_cast<int>(s.integer("point id", 0, hi));
  if (!s.at_end()) s.fail("data after the " + std::to_string(n) + " ids of the count line");
  return v;
}

void write_vtx(const std::string& path, const VertexList& v, long long num_points) {
  if (v.domain != "intra" && v.domain != "extra")
    throw UsageError(path + ": vtx domain must be 'intra' or 'extra', got '" + v.domain + "'");
  for (int id : v.ids)
    if (id < 0 || (num_points >= 0 && id >= num_points))
      throw UsageError(path + ": point id " + std::to_string(id) + " out of range [0, " +
                       std::to_string(num_points) + ")");
  write_atomically(path, [&](std::ostream& os) {
    io::TextWriter w(os);
    w << static_cast<long long>(v.ids.size()) << '\n' << v.domain << '\n';
    for (int id : v.ids) w << id << '\n';
  });
}

} // namespace ecgtwin
