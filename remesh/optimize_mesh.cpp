// The optimiser's mutable mesh and its topological moves: 2-3 flips, 3-2 flips and edge
// removal with Klincsek's dynamic programme over the ring's triangulations.
#include "remesh/optimize_mesh.h"

#include "geometry/mesh_quality.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <limits>

namespace ecgtwin::remesh::opt {

const int kOutward[4][3] = {{1, 2, 3}, {0, 3, 2}, {0, 1, 3}, {0, 2, 1}};

DynMesh::DynMesh(const Points& V, const Tets& TT, int nf) : n_frozen(nf) {
  P.resize(size_t(V.rows()));
  for (long v = 0; v < V.rows(); ++v) P[size_t(v)] = V.row(v).transpose();
  inc.resize(P.size());
  // As add() for each tet in order; the qualities in parallel (each tet's own).
  const size_t n = size_t(TT.rows());
  T.reserve(2 * n), q.reserve(2 * n), alive.reserve(2 * n);
  T.resize(n), q.resize(n), alive.assign(n, 1);
  tbb::parallel_for(tbb::blocked_range<size_t>(0, n, 4096), [&](const tbb::blocked_range<size_t>& range) {
    for (size_t t = range.begin(); t < range.end(); ++t) {
      T[t] = {TT(long(t), 0), TT(long(t), 1), TT(long(t), 2), TT(long(t), 3)};
      q[t] = quality(T[t]);
    }
  });
  for (size_t t = 0; t < n; ++t)
    for (int v : T[t]) inc[size_t(v)].push_back(int(t));
}

double DynMesh::quality(const Tet& t) const {
  return tet_min_dihedral(P[size_t(t[0])], P[size_t(t[1])], P[size_t(t[2])], P[size_t(t[3])]);
}

double DynMesh::quality_at(const Tet& t, int v, const Eigen::Vector3d& x) const {
  auto p = [&](int k) -> const Eigen::Vector3d& { return t[size_t(k)] == v ? x : P[size_t(t[size_t(k)])]; };
  return tet_min_dihedral(p(0), p(1), p(2), p(3));
}

int DynMesh::add(const Tet& t) {
  const int id = int(T.size());
  T.push_back(t);
  q.push_back(quality(t));
  alive.push_back(1);
  for (int v : t) inc[size_t(v)].push_back(id);
  return id;
}

void DynMesh::kill(int t) {
  alive[size_t(t)] = 0;
  for (int v : T[size_t(t)]) {
    auto& l = inc[size_t(v)];
    const auto it = std::find(l.begin(), l.end(), t);
    l.erase(it);
  }
}

void DynMesh::revive(int t) {
  alive[size_t(t)] = 1;
  for (int v : T[size_t(t)]) inc[size_t(v)].push_back(t);
}

bool DynMesh::has_edge(int a, int b) const {
  for (int t : inc[size_t(a)])
    for (int v : T[size_t(t)])
      if (v == b) return true;
  return false;
}

std::vector<int> DynMesh::tets_with(int a, int b) const {
  std::vector<int> r;
  for (int t : inc[size_t(a)])
    if (std::find(T[size_t(t)].begin(), T[size_t(t)].end(), b) != T[size_t(t)].end()) r.push_back(t);
  std::sort(r.begin(), r.end());
  return r;
}

int DynMesh::across(int t, int face) const {
  const Tet& a = T[size_t(t)];
  const int x = a[size_t(kOutward[face][0])], y = a[size_t(kOutward[face][1])], z = a[size_t(kOutward[face][2])];
  for (int u : inc[size_t(x)]) {
    if (u == t) continue;
    const Tet& b = T[size_t(u)];
    const bool hy = std::find(b.begin(), b.end(), y) != b.end(), hz = std::find(b.begin(), b.end(), z) != b.end();
    if (hy && hz) return u;
  }
  return -1;
}

void Journal::undo(DynMesh& m) {
  for (auto it = added.rbegin(); it != added.rend(); ++it)
    if (m.alive[size_t(*it)]) m.kill(*it);
  std::vector<int> a = added;
  std::sort(a.begin(), a.end());
  for (auto it = killed.rbegin(); it != killed.rend(); ++it)  // the tets that were there before
    if (!m.alive[size_t(*it)] && !std::binary_search(a.begin(), a.end(), *it)) m.revive(*it);
  if (point >= 0) {
    if (new_point) {
      m.P.pop_back(), m.inc.pop_back();
    } else {
      m.P[size_t(point)] = old_position;
      for (int t : m.inc[size_t(point)]) m.q[size_t(t)] = m.quality(m.T[size_t(t)]);
    }
  }
  added.clear(), killed.clear(), point = -1, new_point = false;
}

namespace {
struct Move {
  double new_min = -std::numeric_limits<double>::infinity();
  std::vector<int> remove;
  std::vector<Tet> create;
  int kind = 0;  // 23, 32, or ring size
};

// The ring of tets around edge (a, b) as vertices r0..r(k-1) with vol(a, b, ri, ri+1) > 0;
// empty if the ring is open (a boundary edge) or not one cycle.
std::vector<int> edge_ring(const DynMesh& m, int a, int b, const std::vector<int>& ring) {
  std::vector<std::array<int, 3>> other;  // tet, x, y
  for (int t : ring) {
    std::array<int, 3> o{t, -1, -1};
    for (int v : m.T[size_t(t)])
      if (v != a && v != b) (o[1] < 0 ? o[1] : o[2]) = v;
    other.push_back(o);
  }
  std::vector<int> r{other[0][1], other[0][2]};
  std::vector<char> used(other.size(), 0);
  used[0] = 1;
  for (size_t step = 1; step < other.size(); ++step) {
    const int last = r.back();
    size_t next = other.size();
    for (size_t i = 0; i < other.size(); ++i)
      if (!used[i] && (other[i][1] == last || other[i][2] == last)) { next = i; break; }
    if (next == other.size()) return {};
    used[next] = 1;
    const int v = other[next][1] == last ? other[next][2] : other[next][1];
    if (step + 1 == other.size()) {
      if (v != r[0]) return {};
    } else {
      if (std::find(r.begin(), r.end(), v) != r.end()) return {};
      r.push_back(v);
    }
  }
  if (r.size() != other.size()) return {};
  const auto& P = m.P;
  if (tet_signed_volume(P[size_t(a)], P[size_t(b)], P[size_t(r[0])], P[size_t(r[1])]) < 0) std::reverse(r.begin(), r.end());
  return r;
}

// Klincsek: the triangulation of the ring polygon maximising the worst of its 2(k-2) tets.
void best_ring_triangulation(const DynMesh& m, int a, int b, const std::vector<int>& r, Move& mv) {
  const int k = int(r.size());
  const double none = -std::numeric_limits<double>::infinity();
  std::vector<double> best(size_t(k * k), none);
  std::vector<int> choice(size_t(k * k), -1);
  for (int i = 0; i + 1 < k; ++i) best[size_t(i * k + i + 1)] = std::numeric_limits<double>::infinity();
  for (int len = 2; len < k; ++len)
    for (int i = 0; i + len < k; ++i) {
      const int j = i + len;
      if (!(i == 0 && j == k - 1) && m.has_edge(r[size_t(i)], r[size_t(j)])) continue;  // the diagonal exists
      for (int s = i + 1; s < j; ++s) {
        double v = std::min(best[size_t(i * k + s)], best[size_t(s * k + j)]);
        if (v <= best[size_t(i * k + j)]) continue;
        v = std::min(v, m.quality({r[size_t(i)], r[size_t(s)], r[size_t(j)], b}));
        if (v <= best[size_t(i * k + j)]) continue;
        v = std::min(v, m.quality({r[size_t(i)], r[size_t(j)], r[size_t(s)], a}));
        if (v > best[size_t(i * k + j)]) best[size_t(i * k + j)] = v, choice[size_t(i * k + j)] = s;
      }
    }
  mv.new_min = best[size_t(k - 1)];
  if (!(mv.new_min > 0)) return;
  std::vector<std::pair<int, int>> stack{{0, k - 1}};
  while (!stack.empty()) {
    const auto [i, j] = stack.back();
    stack.pop_back();
    if (j - i < 2) continue;
    const int s = choice[size_t(i * k + j)];
    mv.create.push_back({r[size_t(i)], r[size_t(s)], r[size_t(j)], b});
    mv.create.push_back({r[size_t(i)], r[size_t(j)], r[size_t(s)], a});
    stack.push_back({i, s}), stack.push_back({s, j});
  }
}

void apply(DynMesh& m, const Move& mv, Journal* j) {
  for (int t : mv.remove) {
    m.kill(t);
    if (j) j->killed.push_back(t);
  }
  for (const Tet& t : mv.create) {
    const int id = m.add(t);
    if (j) j->added.push_back(id);
  }
}
} // namespace

bool improve_topology(DynMesh& m, int t, int max_ring, OptimizeReport& r, Journal* j) {
  Move best;
  const Tet tet = m.T[size_t(t)];
  static const int ek[6][2] = {{0, 1}, {0, 2}, {0, 3}, {1, 2}, {1, 3}, {2, 3}};
  for (const auto& e : ek) {
    const int a = tet[size_t(e[0])], b = tet[size_t(e[1])];
    const std::vector<int> ring = m.tets_with(a, b);
    if (ring.size() < 3 || int(ring.size()) > max_ring) continue;
    const std::vector<int> rv = edge_ring(m, a, b, ring);
    if (rv.empty()) continue;
    double old_min = std::numeric_limits<double>::infinity();
    for (int u : ring) old_min = std::min(old_min, m.q[size_t(u)]);
    Move mv;
    best_ring_triangulation(m, a, b, rv, mv);
    if (mv.new_min > old_min + 1e-9 && mv.new_min > best.new_min) mv.remove = ring, mv.kind = int(ring.size()), best = std::move(mv);
  }
  for (int f = 0; f < 4; ++f) {
    const int u = m.across(t, f);
    if (u < 0) continue;
    const int d = tet[size_t(f)];
    int e = -1;
    for (int v : m.T[size_t(u)])
      if (std::find(tet.begin(), tet.end(), v) == tet.end()) e = v;
    if (e < 0 || m.has_edge(d, e)) continue;
    // Outward face (x, y, z) of t: vol(x, y, z, d) < 0, e beyond it; new tets (x, y, d, e)...
    const int x = tet[size_t(kOutward[f][0])], y = tet[size_t(kOutward[f][1])], z = tet[size_t(kOutward[f][2])];
    Move mv;
    mv.create = {{x, y, d, e}, {y, z, d, e}, {z, x, d, e}};
    mv.new_min = std::numeric_limits<double>::infinity();
    for (const Tet& c : mv.create) mv.new_min = std::min(mv.new_min, m.quality(c));
    const double old_min = std::min(m.q[size_t(t)], m.q[size_t(u)]);
    if (mv.new_min > old_min + 1e-9 && mv.new_min > best.new_min) mv.remove = {t, u}, mv.kind = 23, best = std::move(mv);
  }
  if (best.remove.empty()) return false;
  apply(m, best, j);
  (best.kind == 23 ? r.flips23 : best.kind == 3 ? r.flips32 : r.edge_removals) += 1;
  return true;
}

} // namespace ecgtwin::remesh::opt
