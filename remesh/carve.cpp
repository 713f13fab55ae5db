#include "remesh/carve.h"

#include "geometry/boundary.h"
#include "core/errors.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <numeric>

namespace ecgtwin::remesh {

namespace {
using Edge = std::uint64_t;
Edge edge_key(int a, int b) { return a < b ? (Edge(std::uint32_t(a)) << 32) | std::uint32_t(b) : (Edge(std::uint32_t(b)) << 32) | std::uint32_t(a); }

// The dihedral angle (rad) at edge (a, b) of the tet whose other points are c and d.
double dihedral_at(const Points& V, int a, int b, int c, int d) {
  const Eigen::Vector3d pa = V.row(a).transpose(), e = (V.row(b).transpose() - pa).normalized();
  Eigen::Vector3d u = V.row(c).transpose() - pa, w = V.row(d).transpose() - pa;
  u -= e * e.dot(u), w -= e * e.dot(w);
  return std::acos(std::clamp(u.dot(w) / (u.norm() * w.norm()), -1.0, 1.0));
}

int find(std::vector<int>& parent, int i) {
  while (parent[size_t(i)] != i) i = parent[size_t(i)] = parent[size_t(parent[size_t(i)])];
  return i;
}
} // namespace

CarveNotCleanError::CarveNotCleanError(int n)
    : AlgorithmError("halo: the carved region is not clean after " + std::to_string(n) + " rounds"), rounds(n) {}

std::vector<int> face_neighbours(const Tets& T) {
  std::vector<int> nbr(size_t(4 * T.rows()), -1);
  const std::vector<TetFace> faces = sorted_tet_faces(T);
  for (size_t i = 0; i + 1 < faces.size(); ++i)
    if (std::equal(faces[i].v, faces[i].v + 3, faces[i + 1].v)) {
      nbr[faces[i].code] = int(faces[i + 1].code >> 2), nbr[faces[i + 1].code] = int(faces[i].code >> 2);
      ++i;
    }
  return nbr;
}

ManifoldDefects manifold_defects(const std::vector<std::array<int, 3>>& bf, long nv) {
  ManifoldDefects d;
  std::vector<Edge> edges;
  for (const auto& f : bf)
    for (int k = 0; k < 3; ++k) edges.push_back(edge_key(f[size_t(k)], f[size_t((k + 1) % 3)]));
  std::sort(edges.begin(), edges.end());
  for (size_t i = 0; i < edges.size();) {
    size_t j = i;
    while (j < edges.size() && edges[j] == edges[i]) ++j;
    if (j - i != 2) d.edges.emplace_back(int(edges[i] >> 32), int(edges[i] & 0xffffffffu));
    i = j;
  }
  std::vector<int> fstart(size_t(nv) + 1, 0), fcells(3 * bf.size());
  for (const auto& f : bf)
    for (int v : f) ++fstart[size_t(v) + 1];
  std::partial_sum(fstart.begin(), fstart.end(), fstart.begin());
  {
    std::vector<int> at(fstart.begin(), fstart.end() - 1);
    for (size_t f = 0; f < bf.size(); ++f)
      for (int v : bf[f]) fcells[size_t(at[size_t(v)]++)] = int(f);
  }
  std::vector<int> parent;
  for (long v = 0; v < nv; ++v) {
    const int s0 = fstart[size_t(v)], s1 = fstart[size_t(v) + 1];
    if (s0 == s1) continue;
    parent.resize(size_t(s1 - s0));
    std::iota(parent.begin(), parent.end(), 0);
    for (int x = s0; x < s1; ++x)
      for (int y = x + 1; y < s1; ++y) {
        const auto &f = bf[size_t(fcells[size_t(x)])], &g = bf[size_t(fcells[size_t(y)])];
        int common = 0;
        for (int p : f) common += p == g[0] || p == g[1] || p == g[2];
        if (common >= 2) parent[size_t(find(parent, x - s0))] = find(parent, y - s0);
      }
    int roots = 0;
    for (int x = 0; x < s1 - s0; ++x) roots += find(parent, x) == x;
    if (roots > 1) d.points.push_back(int(v));
  }
  return d;
}

namespace {
// The state of one cleaning: the mesh's face neighbours and point -> tets map, the region
// flags (changed in place) and the cells that have left it. Each rule returns whether it
// changed the region.
struct Carver {
  const TetMesh& m;
  std::vector<char>& region;
  const std::vector<char>& fixed;
  const std::vector<char>& addable;
  const CarveOptions& o;
  const long nt, nv;
  std::vector<int> nbr, start, cells;  // face neighbours; point -> tets (CSR)
  std::vector<char> left;
  CarveStats st;

  Carver(const TetMesh& mesh, std::vector<char>& r, const std::vector<char>& f, const std::vector<char>& a, const CarveOptions& options)
      : m(mesh), region(r), fixed(f), addable(a), o(options), nt(mesh.T.rows()), nv(mesh.V.rows()),
        nbr(face_neighbours(mesh.T)), left(size_t(nt), 0) {
    start.assign(size_t(nv) + 1, 0), cells.resize(size_t(4 * nt));
    for (long t = 0; t < nt; ++t)
      for (int k = 0; k < 4; ++k) ++start[size_t(m.T(t, k)) + 1];
    std::partial_sum(start.begin(), start.end(), start.begin());
    std::vector<int> at(start.begin(), start.end() - 1);
    for (long t = 0; t < nt; ++t)
      for (int k = 0; k < 4; ++k) cells[size_t(at[size_t(m.T(t, k))]++)] = int(t);
  }

  bool has(long t, int v) const { return m.T(t, 0) == v || m.T(t, 1) == v || m.T(t, 2) == v || m.T(t, 3) == v; }

  void leave(long t, const char* why) {
    if (fixed[size_t(t)]) throw AlgorithmError(std::string("halo: a heart cell (") + std::to_string(t) + ") would have to leave the halo: " + why + "; the ball is too small or the heart touches a kept tissue");
    if (region[size_t(t)]) region[size_t(t)] = 0, left[size_t(t)] = 1, ++st.removed;
  }

  // Flags the cells reached from `stack` through faces to cells with region == `in_region`.
  std::vector<char> flood(std::vector<int> stack, std::vector<char> seen, bool in_region) const {
    while (!stack.empty()) {
      const int t = stack.back();
      stack.pop_back();
      for (int k = 0; k < 4; ++k) {
        const int n = nbr[size_t(4 * t + k)];
        if (n >= 0 && (region[size_t(n)] != 0) == in_region && !seen[size_t(n)]) seen[size_t(n)] = 1, stack.push_back(n);
      }
    }
    return seen;
  }

  // 1. No region cell on the mesh's outer boundary.
  bool leave_outer_boundary() {
    bool changed = false;
    for (long t = 0; t < nt; ++t)
      if (region[size_t(t)])
        for (int k = 0; k < 4; ++k)
          if (nbr[size_t(4 * t + k)] < 0) leave(t, "it is on the model's outer boundary"), changed = true;
    return changed;
  }

  // 2. Only what is face-connected to the fixed cells.
  bool drop_detached() {
    std::vector<char> seen(size_t(nt), 0);
    std::vector<int> stack;
    for (long t = 0; t < nt; ++t)
      if (fixed[size_t(t)]) seen[size_t(t)] = 1, stack.push_back(int(t));
    seen = flood(std::move(stack), std::move(seen), true);
    bool changed = false;
    for (long t = 0; t < nt; ++t)
      if (region[size_t(t)] && !seen[size_t(t)]) region[size_t(t)] = 0, ++st.detached, changed = true;
    return changed;
  }

  // 3. Non-region cells not connected to the outer boundary join (or the carve fails).
  bool join_enclosed() {
    std::vector<char> seen(size_t(nt), 0);
    std::vector<int> stack;
    for (long t = 0; t < nt; ++t)
      if (!region[size_t(t)])
        for (int k = 0; k < 4; ++k)
          if (nbr[size_t(4 * t + k)] < 0 && !seen[size_t(t)]) seen[size_t(t)] = 1, stack.push_back(int(t));
    seen = flood(std::move(stack), std::move(seen), false);
    bool changed = false;
    for (long t = 0; t < nt; ++t)
      if (!region[size_t(t)] && !seen[size_t(t)]) {
        if (!addable[size_t(t)]) throw AlgorithmError("halo: cell " + std::to_string(t) + " (tag " + std::to_string(m.tag(t)) + ", a kept tissue) would be enclosed by the halo");
        region[size_t(t)] = 1, ++st.enclosed, changed = true;
      }
    return changed;
  }

  // 4. Fill: addable cells with three or four faces on the region.
  bool fill() {
    bool changed = false;
    for (long t = 0; t < nt; ++t) {
      if (region[size_t(t)] || !addable[size_t(t)] || left[size_t(t)]) continue;
      int on = 0;
      for (int k = 0; k < 4; ++k) on += nbr[size_t(4 * t + k)] >= 0 && region[size_t(nbr[size_t(4 * t + k)])];
      if (on >= 3) region[size_t(t)] = 1, ++st.added, changed = true;
    }
    return changed;
  }

  std::vector<std::array<int, 3>> boundary_faces() const {
    std::vector<std::array<int, 3>> bf;
    for (long t = 0; t < nt; ++t)
      if (region[size_t(t)])
        for (int k = 0; k < 4; ++k) {
          const int n = nbr[size_t(4 * t + k)];
          if (n >= 0 && !region[size_t(n)]) bf.push_back({m.T(t, kTetFaces[k][0]), m.T(t, kTetFaces[k][1]), m.T(t, kTetFaces[k][2])});
        }
    return bf;
  }

  // The region-side angle at boundary edge (a, b), deg.
  double wedge(int a, int b) const {
    double w = 0;
    for (int s = start[size_t(a)]; s < start[size_t(a) + 1]; ++s) {
      const int t = cells[size_t(s)];
      if (!region[size_t(t)] || !has(t, b)) continue;
      int cd[2], n = 0;
      for (int k = 0; k < 4; ++k)
        if (m.T(t, k) != a && m.T(t, k) != b) cd[n++] = m.T(t, k);
      w += dihedral_at(m.V, a, b, cd[0], cd[1]);
    }
    return w * (180 / M_PI);  // as w *= 180 / M_PI: the same bits
  }

  // 5. The non-fixed region cells at non-manifold or thin boundary edges and at
  // non-manifold boundary points leave.
  bool cut_defects(const std::vector<std::array<int, 3>>& bf) {
    const ManifoldDefects md = manifold_defects(bf, nv);
    std::vector<std::pair<int, int>> bad_edges = md.edges;
    std::vector<Edge> edges;
    for (const auto& f : bf)
      for (int k = 0; k < 3; ++k) edges.push_back(edge_key(f[size_t(k)], f[size_t((k + 1) % 3)]));
    std::sort(edges.begin(), edges.end());
    edges.erase(std::unique(edges.begin(), edges.end()), edges.end());
    st.min_wedge = 360;
    for (const Edge e : edges) {
      const int a = int(e >> 32), b = int(e & 0xffffffffu);
      const double w = wedge(a, b);
      st.min_wedge = std::min(st.min_wedge, w);
      if (w < o.min_wedge) bad_edges.emplace_back(a, b);
    }
    bool changed = false;
    for (const auto& [a, b] : bad_edges)
      for (int s = start[size_t(a)]; s < start[size_t(a) + 1]; ++s) {
        const int t = cells[size_t(s)];
        if (region[size_t(t)] && has(t, b)) leave(t, "a thin or non-manifold edge of the boundary"), changed = true;
      }
    for (int v : md.points)
      for (int s = start[size_t(v)]; s < start[size_t(v) + 1]; ++s)
        if (region[size_t(cells[size_t(s)])]) leave(cells[size_t(s)], "a non-manifold point of the boundary"), changed = true;
    return changed;
  }

  // Done: the fixed cells must keep off the boundary.
  void require_fixed_inside(const std::vector<std::array<int, 3>>& bf) const {
    std::vector<char> on(size_t(nv), 0);
    for (const auto& f : bf)
      for (int v : f) on[size_t(v)] = 1;
    for (long t = 0; t < nt; ++t)
      if (fixed[size_t(t)])
        for (int k = 0; k < 4; ++k)
          if (on[size_t(m.T(t, k))])
            throw AlgorithmError("halo: the heart (cell " + std::to_string(t) + ") touches the halo boundary; the ball is too small or the heart touches a kept tissue");
  }
};
} // namespace

CarveStats clean_region(const TetMesh& m, std::vector<char>& region, const std::vector<char>& fixed,
                        const std::vector<char>& addable, const CarveOptions& o) {
  Carver c(m, region, fixed, addable, o);
  for (c.st.rounds = 1;; ++c.st.rounds) {
    if (c.st.rounds > o.max_rounds) throw CarveNotCleanError(o.max_rounds);
    bool changed = c.leave_outer_boundary();
    changed = c.drop_detached() || changed;
    changed = c.join_enclosed() || changed;
    if (c.st.rounds <= o.fill_rounds) changed = c.fill() || changed;
    if (changed) continue;
    const std::vector<std::array<int, 3>> bf = c.boundary_faces();
    c.st.boundary_faces = long(bf.size());
    if (c.cut_defects(bf)) continue;
    c.require_fixed_inside(bf);
    return c.st;
  }
}

} // namespace ecgtwin::remesh
