// The optimiser's point moves: smoothing of a free point (Freitag & Ollivier-Gooch style
// non-smooth steepest ascent of the smallest dihedral angle) and point insertion in a bad
// tet (a Bowyer-Watson cavity, then smoothing and flips, kept only if it helps).
#include "remesh/optimize_mesh.h"

#include "geometry/mesh_quality.h"

#include <Eigen/Dense>

#include <algorithm>
#include <limits>

namespace ecgtwin::remesh::opt {

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();

// The point of least norm in the convex hull of G (it is the steepest-ascent direction of
// min_i g_i·d): tried on every subset of up to three gradients, the smallest valid one.
Eigen::Vector3d min_norm_point(const std::vector<Eigen::Vector3d>& G) {
  const int n = int(G.size());
  Eigen::Vector3d best = Eigen::Vector3d::Zero();
  double best_norm = kInf;
  auto consider = [&](const Eigen::Vector3d& d) {
    const double dd = d.squaredNorm();
    if (dd >= best_norm) return;
    for (const auto& g : G)
      if (g.dot(d) < dd - 1e-9 * (1 + dd)) return;  // not the minimiser over the whole hull
    best = d, best_norm = dd;
  };
  for (int i = 0; i < n; ++i) {
    consider(G[size_t(i)]);
    for (int j = i + 1; j < n; ++j) {
      const Eigen::Vector3d e = G[size_t(j)] - G[size_t(i)];
      const double ee = e.squaredNorm();
      if (ee > 0) {
        const double mu = -G[size_t(i)].dot(e) / ee;
        if (mu > 0 && mu < 1) consider(G[size_t(i)] + mu * e);
      }
      for (int k = j + 1; k < n; ++k) {
        const Eigen::Vector3d f = G[size_t(k)] - G[size_t(i)];
        Eigen::Matrix2d A;
        A << e.dot(e), e.dot(f), e.dot(f), f.dot(f);
        const Eigen::Vector2d b(-G[size_t(i)].dot(e), -G[size_t(i)].dot(f));
        const double det = A.determinant();
        if (!(std::abs(det) > 1e-14 * (A(0, 0) * A(1, 1) + 1e-300))) continue;
        const Eigen::Vector2d mu = A.inverse() * b;
        if (mu(0) > 0 && mu(1) > 0 && mu(0) + mu(1) < 1) consider(G[size_t(i)] + mu(0) * e + mu(1) * f);
      }
    }
  }
  return best_norm < kInf ? best : Eigen::Vector3d::Zero();
}

std::array<double, 6> angles_at(const DynMesh& m, const Tet& t, int v, const Eigen::Vector3d& x) {
  auto p = [&](int k) -> const Eigen::Vector3d& { return t[size_t(k)] == v ? x : m.P[size_t(t[size_t(k)])]; };
  return tet_dihedral_angles(p(0), p(1), p(2), p(3));
}
} // namespace

bool smooth_point(DynMesh& m, int v, Journal* j) {
  if (v < m.n_frozen) return false;
  const std::vector<int> I = m.inc[size_t(v)];
  if (I.empty()) return false;
  auto f_at = [&](const Eigen::Vector3d& x) {
    double f = kInf;
    for (int t : I) f = std::min(f, m.quality_at(m.T[size_t(t)], v, x));
    return f;
  };
  const Eigen::Vector3d start = m.P[size_t(v)];
  Eigen::Vector3d x = start;
  double f = kInf, L = kInf;
  for (int t : I) {
    f = std::min(f, m.q[size_t(t)]);
    for (int u : m.T[size_t(t)])
      if (u != v) L = std::min(L, (m.P[size_t(u)] - x).norm());
  }
  const double f_start = f, h = 1e-6 * L;
  for (int it = 0; it < 12; ++it) {
    bool moved = false;
    for (const double delta : {0.3, 0.003}) {
      // Active dihedral angles (within delta of the minimum) and their gradients in x.
      std::vector<std::pair<double, std::pair<int, int>>> act;
      std::vector<std::array<double, 6>> base(I.size());
      for (size_t i = 0; i < I.size(); ++i) {
        base[i] = angles_at(m, m.T[size_t(I[i])], v, x);
        for (int k = 0; k < 6; ++k)
          if (base[i][size_t(k)] <= f + delta) act.push_back({base[i][size_t(k)], {int(i), k}});
      }
      std::sort(act.begin(), act.end());
      if (act.size() > 8) act.resize(8);
      std::vector<Eigen::Vector3d> G;
      for (const auto& [val, ik] : act) {
        Eigen::Vector3d g;
        for (int d = 0; d < 3; ++d) {
          Eigen::Vector3d xp = x, xm = x;
          xp(d) += h, xm(d) -= h;
          const Tet& t = m.T[size_t(I[size_t(ik.first)])];
          g(d) = (angles_at(m, t, v, xp)[size_t(ik.second)] - angles_at(m, t, v, xm)[size_t(ik.second)]) / (2 * h);
        }
        G.push_back(g);
      }
      const Eigen::Vector3d d = min_norm_point(G);
      const double dn = d.norm();
      if (!(dn > 1e-9)) continue;
      double s = std::min(0.3 * L, 10.0 / dn);
      for (int ls = 0; ls < 14; ++ls, s *= 0.5) {
        const Eigen::Vector3d y = x + (s / dn) * d;
        const double fy = f_at(y);
        if (fy > f + 1e-9) {
          x = y, f = fy, moved = true;
          break;
        }
      }
      if (moved) break;
    }
    if (!moved) break;
  }
  if (!(f > f_start + 1e-9)) return false;
  if (j && j->point < 0) j->point = v, j->old_position = start;
  m.P[size_t(v)] = x;
  for (int t : I) m.q[size_t(t)] = m.quality(m.T[size_t(t)]);
  return true;
}

namespace {
bool in_circumsphere(const DynMesh& m, const Tet& t, const Eigen::Vector3d& p) {
  const Eigen::Vector3d a = m.P[size_t(t[0])];
  Eigen::Matrix3d A;
  Eigen::Vector3d b;
  for (int k = 1; k < 4; ++k) {
    const Eigen::Vector3d e = m.P[size_t(t[size_t(k)])] - a;
    A.row(k - 1) = 2 * e.transpose();
    b(k - 1) = e.squaredNorm();
  }
  const Eigen::Vector3d c = A.partialPivLu().solve(b);  // centre - a
  return (p - a - c).squaredNorm() < c.squaredNorm() * (1 - 1e-12);
}
} // namespace

namespace {
// New tets joining point pid to the faces of the cavity `c` (tets) that are not shared
// with another cavity tet; positively oriented if pid sees each face from inside.
std::vector<Tet> cavity_tets(const DynMesh& m, const std::vector<int>& c, int pid) {
  std::vector<Tet> out;
  for (int x : c)
    for (int f = 0; f < 4; ++f) {
      const int u = m.across(x, f);
      if (u >= 0 && std::find(c.begin(), c.end(), u) != c.end()) continue;
      const Tet& a = m.T[size_t(x)];
      out.push_back({a[size_t(kOutward[f][0])], a[size_t(kOutward[f][2])], a[size_t(kOutward[f][1])], pid});
    }
  return out;
}

// A point deep inside the kernel of the cavity (the points that see every cavity face
// from inside): steepest ascent of the smallest distance to the faces' planes, started at
// `start`. Returns the distance reached (> 0: inside the kernel).
double kernel_point(const DynMesh& m, const std::vector<Tet>& star, Eigen::Vector3d& p) {
  std::vector<Eigen::Vector3d> n, x;
  double scale = 0;
  for (const Tet& t : star) {
    const Eigen::Vector3d a = m.P[size_t(t[0])], b = m.P[size_t(t[1])], c = m.P[size_t(t[2])];
    const Eigen::Vector3d nn = (b - a).cross(c - a);  // the new tet (a, b, c, p) is positive when (p - a)·nn > 0
    if (!(nn.norm() > 0)) return -kInf;
    n.push_back(nn.normalized()), x.push_back(a);
    scale = std::max(scale, (b - a).norm());
  }
  auto f_at = [&](const Eigen::Vector3d& y) {
    double f = kInf;
    for (size_t i = 0; i < n.size(); ++i) f = std::min(f, (y - x[i]).dot(n[i]));
    return f;
  };
  double f = f_at(p);
  for (int it = 0; it < 60; ++it) {
    std::vector<Eigen::Vector3d> G;
    for (size_t i = 0; i < n.size(); ++i)
      if ((p - x[i]).dot(n[i]) <= f + 1e-6 * scale) G.push_back(n[i]);
    const Eigen::Vector3d d = min_norm_point(G);
    if (!(d.norm() > 1e-12)) break;
    bool moved = false;
    for (double s = 0.5 * scale; s > 1e-9 * scale; s *= 0.5) {
      const Eigen::Vector3d y = p + s * d.normalized();
      const double fy = f_at(y);
      if (fy > f + 1e-12 * scale) {
        p = y, f = fy, moved = true;
        break;
      }
    }
    if (!moved) break;
  }
  return f;
}

// Replaces the cavity by the star of a new point at p, then smooths it and flips around it;
// keeps the result if the worst tet made is better than the worst one removed.
bool try_insertion(DynMesh& m, const std::vector<int>& cav, const Eigen::Vector3d& p, int max_ring, OptimizeReport& r) {
  const int pid = int(m.P.size());
  m.P.push_back(p), m.inc.emplace_back();
  const std::vector<Tet> create = cavity_tets(m, cav, pid);
  // The star must keep every vertex of the cavity: a vertex all of whose tets are in the
  // cavity would be left in no tet (an unreferenced point in the output).
  std::vector<int> kept, inside;
  for (const Tet& c : create) kept.insert(kept.end(), c.begin(), c.begin() + 3);
  for (int x : cav) inside.insert(inside.end(), m.T[size_t(x)].begin(), m.T[size_t(x)].end());
  std::sort(kept.begin(), kept.end());
  std::sort(inside.begin(), inside.end());
  const bool swallows = std::any_of(inside.begin(), inside.end(),
                                    [&](int v) { return !std::binary_search(kept.begin(), kept.end(), v); });
  const bool inverts = std::any_of(create.begin(), create.end(), [&](const Tet& c) { return !(m.quality(c) > 0); });
  if (swallows || inverts) {
    m.P.pop_back(), m.inc.pop_back();
    return false;
  }
  Journal j;
  j.point = pid, j.new_point = true;
  for (int x : cav) m.kill(x), j.killed.push_back(x);
  for (const Tet& c : create) j.added.push_back(m.add(c));
  OptimizeReport local;
  for (int round = 0; round < 4; ++round) {
    const bool moved = smooth_point(m, pid, nullptr);
    std::vector<std::pair<double, int>> around;
    for (int u : m.inc[size_t(pid)]) around.push_back({m.q[size_t(u)], u});
    std::sort(around.begin(), around.end());
    bool changed = false;
    for (const auto& [qq, u] : around)
      if (m.alive[size_t(u)]) changed = improve_topology(m, u, max_ring, local, &j) || changed;
    if (!changed && !moved) break;
  }
  double old_min = kInf, new_min = kInf;
  std::vector<int> added = j.added;
  std::sort(added.begin(), added.end());
  for (int x : j.killed)
    if (!std::binary_search(added.begin(), added.end(), x)) old_min = std::min(old_min, m.q[size_t(x)]);
  for (int x : j.added)
    if (m.alive[size_t(x)]) new_min = std::min(new_min, m.q[size_t(x)]);
  if (!(new_min > old_min + 1e-9)) {
    j.undo(m);
    return false;
  }
  r.flips23 += local.flips23, r.flips32 += local.flips32, r.edge_removals += local.edge_removals;
  ++r.insertions;
  return true;
}
} // namespace

bool insert_point(DynMesh& m, int t, int max_ring, OptimizeReport& r) {
  Eigen::Vector3d g = Eigen::Vector3d::Zero();
  for (int v : m.T[size_t(t)]) g += m.P[size_t(v)] / 4;
  // Cavities, tried in this order: the tets reached across interior faces whose circumsphere
  // contains the centroid (Bowyer-Watson), the tet and its face neighbours, two face rings,
  // the tet alone (a 1-4 split). Points: the bad tet's centroid, then the cavity's.
  std::vector<std::vector<int>> cavities;
  {
    std::vector<int> bw{t};
    for (size_t i = 0; i < bw.size() && bw.size() < 48; ++i)
      for (int f = 0; f < 4; ++f) {
        const int u = m.across(bw[i], f);
        if (u >= 0 && std::find(bw.begin(), bw.end(), u) == bw.end() && in_circumsphere(m, m.T[size_t(u)], g)) bw.push_back(u);
      }
    cavities.push_back(bw);
    std::vector<int> ring{t};
    for (int level = 0; level < 2; ++level) {
      const size_t n = ring.size();
      for (size_t i = 0; i < n; ++i)
        for (int f = 0; f < 4; ++f) {
          const int u = m.across(ring[i], f);
          if (u >= 0 && std::find(ring.begin(), ring.end(), u) == ring.end()) ring.push_back(u);
        }
      cavities.push_back(ring);
    }
    cavities.push_back({t});
  }
  for (size_t c = 0; c < cavities.size(); ++c) {
    if (c > 0 && cavities[c] == cavities[c - 1]) continue;
    if (try_insertion(m, cavities[c], g, max_ring, r)) return true;
    Eigen::Vector3d h = g;
    if (cavities[c].size() > 1 && kernel_point(m, cavity_tets(m, cavities[c], 0), h) > 0 && try_insertion(m, cavities[c], h, max_ring, r))
      return true;
  }
  return false;
}

} // namespace ecgtwin::remesh::opt
