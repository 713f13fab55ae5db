#include "anatomy/wall_islands.h"

#include <map>
#include <numeric>
#include <vector>

namespace ecgtwin::anatomy {
namespace {

struct UnionFind {
  std::vector<Eigen::Index> parent;
  explicit UnionFind(Eigen::Index n) : parent(static_cast<size_t>(n)) { std::iota(parent.begin(), parent.end(), 0); }
  Eigen::Index find(Eigen::Index x) {
    while (parent[static_cast<size_t>(x)] != x) {
      parent[static_cast<size_t>(x)] = parent[static_cast<size_t>(parent[static_cast<size_t>(x)])];
      x = parent[static_cast<size_t>(x)];
    }
    return x;
  }
  void unite(Eigen::Index a, Eigen::Index b) {
    a = find(a), b = find(b);
    if (a != b) parent[static_cast<size_t>(std::max(a, b))] = std::min(a, b);
  }
};

} // namespace

IslandReport remove_wall_islands(TetMesh& m, int active_tag, int fallback_tag, double max_fraction) {
  IslandReport r;
  const Eigen::Index nv = m.V.rows(), nt = m.T.rows();
  UnionFind uf(nv);
  long active = 0;
  for (Eigen::Index t = 0; t < nt; ++t)
    if (m.tag(t) == active_tag) {
      ++active;
      for (int k = 1; k < 4; ++k) uf.unite(m.T(t, 0), m.T(t, k));
    }
  std::map<Eigen::Index, long> size;  // component root -> cells
  for (Eigen::Index t = 0; t < nt; ++t)
    if (m.tag(t) == active_tag) ++size[uf.find(m.T(t, 0))];
  r.components = static_cast<long>(size.size());
  if (size.size() < 2) return r;
  Eigen::Index main_root = size.begin()->first;
  for (const auto& [root, n] : size)
    if (n > size[main_root]) main_root = root;
  // node -> cells, for the neighbours' tags
  std::vector<Eigen::Index> start(static_cast<size_t>(nv) + 1, 0), cells;
  for (Eigen::Index t = 0; t < nt; ++t)
    for (int k = 0; k < 4; ++k) ++start[static_cast<size_t>(m.T(t, k)) + 1];
  std::partial_sum(start.begin(), start.end(), start.begin());
  cells.resize(static_cast<size_t>(start.back()));
  std::vector<Eigen::Index> fill(start.begin(), start.end() - 1);
  for (Eigen::Index t = 0; t < nt; ++t)
    for (int k = 0; k < 4; ++k) cells[static_cast<size_t>(fill[static_cast<size_t>(m.T(t, k))]++)] = t;
  const Eigen::VectorXi before = m.tag;
  for (Eigen::Index t = 0; t < nt; ++t) {
    if (before(t) != active_tag) continue;
    const Eigen::Index root = uf.find(m.T(t, 0));
    if (root == main_root) continue;
    if (static_cast<double>(size[root]) > max_fraction * static_cast<double>(active)) continue;
    std::map<int, int> votes;
    for (int k = 0; k < 4; ++k) {
      const auto v = static_cast<size_t>(m.T(t, k));
      for (Eigen::Index i = start[v]; i < start[v + 1]; ++i) {
        const int tag = before(cells[static_cast<size_t>(i)]);
        if (tag != active_tag) ++votes[tag];
      }
    }
    int best = fallback_tag, best_n = 0;
    for (const auto& [tag, n] : votes)
      if (n > best_n) best = tag, best_n = n;
    m.tag(t) = best;
    ++r.removed_tets;
  }
  for (const auto& [root, n] : size)
    if (root != main_root && static_cast<double>(n) > max_fraction * static_cast<double>(active)) ++r.kept_large;
  return r;
}

} // namespace ecgtwin::anatomy
