#include "forward/ventricle_coordinate.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <queue>
#include <utility>
#include <vector>

namespace ecgtwin::forward {
namespace {

bool has(const std::vector<int>& tags, int t) { return std::find(tags.begin(), tags.end(), t) != tags.end(); }

/// Edges of the selected cells in compressed rows (node i's neighbours are
/// to[start[i] .. start[i+1]), with their lengths); an edge shared by several cells is
/// listed once per cell, which Dijkstra does not mind.
struct Adjacency {
  std::vector<long> start;
  std::vector<int> to;
  std::vector<double> length;
  bool has_edges(Eigen::Index i) const { return start[size_t(i) + 1] > start[size_t(i)]; }
};

Adjacency cell_edges(const TetMesh& m, const std::vector<char>& selected) {
  Adjacency adj;
  adj.start.assign(size_t(m.V.rows()) + 1, 0);
  for (Eigen::Index c = 0; c < m.T.rows(); ++c)
    if (selected[size_t(c)])
      for (int a = 0; a < 4; ++a) adj.start[size_t(m.T(c, a)) + 1] += 3;
  for (size_t i = 1; i < adj.start.size(); ++i) adj.start[i] += adj.start[i - 1];
  std::vector<long> fill(adj.start.begin(), adj.start.end() - 1);
  adj.to.resize(size_t(adj.start.back()));
  adj.length.resize(adj.to.size());
  for (Eigen::Index c = 0; c < m.T.rows(); ++c) {
    if (!selected[size_t(c)]) continue;
    for (int a = 0; a < 4; ++a)
      for (int b = 0; b < 4; ++b) {
        if (a == b) continue;
        const int i = m.T(c, a), j = m.T(c, b);
        const long k = fill[size_t(i)]++;
        adj.to[size_t(k)] = j, adj.length[size_t(k)] = (m.V.row(i) - m.V.row(j)).norm();
      }
  }
  return adj;
}

/// Shortest edge-path length from the nodes of the cells in `pool` (multi-source Dijkstra).
Eigen::VectorXd distance_from(const TetMesh& m, const Adjacency& adj, const std::vector<char>& pool) {
  Eigen::VectorXd d = Eigen::VectorXd::Constant(m.V.rows(), INFINITY);
  using Item = std::pair<double, int>;
  std::priority_queue<Item, std::vector<Item>, std::greater<Item>> q;
  for (Eigen::Index c = 0; c < m.T.rows(); ++c)
    if (pool[size_t(c)])
      for (int a = 0; a < 4; ++a)
        if (d[m.T(c, a)] != 0) d[m.T(c, a)] = 0, q.push({0.0, m.T(c, a)});
  while (!q.empty()) {
    const auto [di, i] = q.top();
    q.pop();
    if (di > d[i]) continue;
    for (long k = adj.start[size_t(i)]; k < adj.start[size_t(i) + 1]; ++k) {
      const int j = adj.to[size_t(k)];
      if (di + adj.length[size_t(k)] < d[j]) d[j] = di + adj.length[size_t(k)], q.push({d[j], j});
    }
  }
  return d;
}

/// Per cell: is its tag one of `tags`.
std::vector<char> cells_of(const TetMesh& m, const std::vector<int>& tags) {
  std::vector<char> in(size_t(m.T.rows()), 0);
  for (Eigen::Index c = 0; c < m.T.rows(); ++c) in[size_t(c)] = has(tags, m.tag[c]);
  return in;
}

} // namespace

Eigen::VectorXd ventricle_coordinate(const TetMesh& m, const TagTable& tags) {
  const std::vector<int> lv_tags = tags.of("lv_blood"), rv_tags = tags.of("rv_blood");
  if (lv_tags.empty() || rv_tags.empty()) return {};
  const std::vector<char> lv = cells_of(m, lv_tags), rv = cells_of(m, rv_tags);
  auto any = [](const std::vector<char>& v) { return std::find(v.begin(), v.end(), 1) != v.end(); };
  if (!any(lv) || !any(rv)) return {};
  const Adjacency adj = cell_edges(m, cells_of(m, tags.of({"myocardium", "endocardium", "lv_blood", "rv_blood"})));
  const Eigen::VectorXd dl = distance_from(m, adj, lv), dr = distance_from(m, adj, rv);
  Eigen::VectorXd v(m.V.rows());
  for (Eigen::Index i = 0; i < v.size(); ++i) {
    const double sum = dl[i] + dr[i];
    v[i] = std::isfinite(sum) && adj.has_edges(i) ? (sum > 0 ? dl[i] / sum : 0.5) : NAN;
  }
  return v;
}

} // namespace ecgtwin::forward
