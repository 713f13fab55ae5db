#include "forward/eikonal_breakthrough.h"

#include "geometry/boundary.h"
#include "core/errors.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <unordered_map>

namespace ecgtwin::forward {

std::vector<BreakthroughSite> breakthrough_sites(const TetMesh& mesh, const TagTable& tags,
                                                 const Eigen::VectorXd& act, const BreakthroughOptions& o) {
  if (act.size() != mesh.V.rows())
    throw UsageError("breakthrough: " + std::to_string(act.size()) + " activation times for " +
                     std::to_string(mesh.V.rows()) + " nodes");
  const std::vector<int> muscle = tags.of(std::vector<std::string>{"myocardium", "endocardium"});
  const std::vector<int> myo = tags.of(std::vector<std::string>{"myocardium"});
  const std::vector<int> blood = tags.of(std::vector<std::string>{"lv_blood", "rv_blood", "la_blood", "ra_blood"});
  const Boundary b = boundary_of(mesh, muscle);
  std::vector<char> epi(size_t(mesh.V.rows()), 0);
  for (Eigen::Index f = 0; f < b.F.rows(); ++f) {
    if (!std::binary_search(myo.begin(), myo.end(), mesh.tag[b.tet[f]])) continue;
    if (b.neighbour[f] >= 0 && std::binary_search(blood.begin(), blood.end(), mesh.tag[b.neighbour[f]])) continue;
    for (int k = 0; k < 3; ++k) epi[size_t(b.F(f, k))] = 1;
  }
  std::vector<long> nodes;
  for (Eigen::Index i = 0; i < mesh.V.rows(); ++i)
    if (epi[size_t(i)] && std::isfinite(act[i])) nodes.push_back(long(i));
  // Uniform grid of cell size radius: a node's competitors lie in the 27 cells around it.
  const double r = o.radius_mm, r2 = r * r;
  auto cell = [&](long i) {
    const Eigen::Array3d q = (mesh.V.row(i).transpose().array() / r).floor();
    return Eigen::Array3i(int(q[0]), int(q[1]), int(q[2]));
  };
  auto key = [](const Eigen::Array3i& c) {
    return (std::int64_t(c[0]) * 73856093) ^ (std::int64_t(c[1]) * 19349663) ^ (std::int64_t(c[2]) * 83492791);
  };
  std::unordered_map<std::int64_t, std::vector<long>> grid;
  for (long i : nodes) grid[key(cell(i))].push_back(i);
  auto earlier = [&](long a, long b2) { return act[a] < act[b2] || (act[a] == act[b2] && a < b2); };
  std::vector<BreakthroughSite> out;
  for (long i : nodes) {
    const Eigen::Array3i c = cell(i);
    bool best = true;
    for (int dx = -1; dx <= 1 && best; ++dx)
      for (int dy = -1; dy <= 1 && best; ++dy)
        for (int dz = -1; dz <= 1 && best; ++dz) {
          const auto it = grid.find(key(c + Eigen::Array3i(dx, dy, dz)));
          if (it == grid.end()) continue;
          for (long j : it->second)
            if (j != i && earlier(j, i) && (mesh.V.row(j) - mesh.V.row(i)).squaredNorm() <= r2) {
              best = false;
              break;
            }
        }
    if (best) out.push_back({i, act[i], mesh.V.row(i).transpose()});
  }
  std::sort(out.begin(), out.end(), [&](const BreakthroughSite& a, const BreakthroughSite& s) {
    return earlier(a.node, s.node);
  });
  if (int(out.size()) > o.max_sites) out.resize(size_t(o.max_sites));
  return out;
}

} // namespace ecgtwin::forward
