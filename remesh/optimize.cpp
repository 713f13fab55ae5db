// The optimiser's driver: passes of flips, smoothing and insertion over the tets below the
// target, worst first (remesh/optimize.h).
#include "remesh/optimize.h"

#include "core/errors.h"
#include "geometry/mesh_quality.h"
#include "remesh/optimize_mesh.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstring>
#include <limits>

namespace ecgtwin::remesh {

double tet_min_dihedral(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c,
                        const Eigen::Vector3d& d) {
  if (!(tet_signed_volume(a, b, c, d) > 0)) return -1;
  // tet_min_dihedral_angle (geometry/mesh_quality.cpp) bit for bit, so that the optimiser's
  // minimum is the one quality.json reports, with one atan2 instead of six: the same face
  // normals, sine-like s = |u x v| and cosine-like c = u . v per edge; the edge angle is
  // 180 - atan2(s, c) in degrees, so the smallest angle is at the largest atan2, found with
  // p = 1 - c / (|c| + s), which rises with atan2(s, c) on [0, 180] deg (slope >= 1/2 per
  // radian). atan2 is then evaluated, by the library's formula, for every edge whose p is
  // within 1e-9 of the largest (far above p's rounding), and the least of those is returned.
  constexpr double kPi = 3.14159265358979323846;
  const std::array<Eigen::Vector3d, 4> n = {(c - b).cross(d - b), (d - a).cross(c - a), (b - a).cross(d - a), (c - a).cross(b - a)};
  static const int opp[6][2] = {{2, 3}, {1, 3}, {1, 2}, {0, 3}, {0, 2}, {0, 1}};
  double sn[6], cs[6], p[6], p_max = -1;
  for (int e = 0; e < 6; ++e) {
    const Eigen::Vector3d& u = n[size_t(opp[e][0])];
    const Eigen::Vector3d& v = n[size_t(opp[e][1])];
    p[e] = -2;  // an edge without an angle (a zero normal: NaN in the library, skipped)
    if (u.squaredNorm() == 0 || v.squaredNorm() == 0) continue;
    sn[e] = u.cross(v).norm(), cs[e] = u.dot(v);
    const double den = std::abs(cs[e]) + sn[e];
    p[e] = den > 0 ? 1 - cs[e] / den : 0;
    p_max = std::max(p_max, p[e]);
  }
  double lo = std::numeric_limits<double>::quiet_NaN();
  for (int e = 0; e < 6; ++e)
    if (p[e] > -2 && p[e] >= p_max - 1e-9) {
      const double x = (kPi - std::atan2(sn[e], cs[e])) * 180.0 / kPi;
      lo = std::isnan(lo) ? x : std::min(lo, x);
    }
  return lo;
}

namespace {
using opt::DynMesh;

// Alive tets below `below`, worst first, ties by sorted ids.
std::vector<int> bad_tets(const DynMesh& m, double below) {
  std::vector<std::pair<double, std::array<int, 5>>> b;
  for (size_t t = 0; t < m.T.size(); ++t)
    if (m.alive[t] && m.q[t] < below) {
      opt::Tet s = m.T[t];
      std::sort(s.begin(), s.end());
      b.push_back({m.q[t], {s[0], s[1], s[2], s[3], int(t)}});
    }
  std::sort(b.begin(), b.end());
  std::vector<int> r;
  for (const auto& x : b) r.push_back(x.second[4]);
  return r;
}

double min_quality(const DynMesh& m, long* below = nullptr, double target = 0) {
  double q = std::numeric_limits<double>::infinity();
  long n = 0;
  for (size_t t = 0; t < m.T.size(); ++t)
    if (m.alive[t]) q = std::min(q, m.q[t]), n += m.q[t] < target;
  if (below) *below = n;
  return q;
}
} // namespace

RegionMesh optimize_tets(const Points& V, const Tets& T, int n_frozen, const OptimizeOptions& o, OptimizeReport& r) {
  const auto t0 = std::chrono::steady_clock::now();
  auto elapsed = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(); };
  DynMesh m(V, T, n_frozen);
  r = OptimizeReport{};
  r.before_min_deg = min_quality(m, &r.below_target_before, o.target_deg);
  auto topology = [&] {
    long n = 0;
    if (!o.flips) return n;
    for (int t : bad_tets(m, o.target_deg))
      if (m.alive[size_t(t)] && m.q[size_t(t)] < o.target_deg) n += opt::improve_topology(m, t, o.max_ring, r);
    return n;
  };
  for (int pass = 0; pass < o.max_passes; ++pass) {
    if (o.seconds > 0 && elapsed() > o.seconds) break;
    ++r.passes;
    const double before = min_quality(m);
    long changed = topology();
    if (o.smooth) {
      // Free points of the bad tets, those of the worst tets first.
      std::vector<std::pair<double, int>> pts;
      for (int t : bad_tets(m, o.target_deg))
        for (int v : m.T[size_t(t)])
          if (v >= n_frozen) pts.push_back({m.q[size_t(t)], v});
      std::stable_sort(pts.begin(), pts.end());
      std::vector<char> done(m.P.size(), 0);
      for (const auto& [q, v] : pts)
        if (!done[size_t(v)]) {
          done[size_t(v)] = 1;
          if (opt::smooth_point(m, v)) ++r.smooths, ++changed;
        }
      changed += topology();
    }
    if (o.insert)
      for (int t : bad_tets(m, o.target_deg))
        if (m.alive[size_t(t)] && m.q[size_t(t)] < o.target_deg) changed += opt::insert_point(m, t, o.max_ring, r);
    if (changed == 0 || (pass > 2 && !(min_quality(m) > before) && changed < 4)) break;
  }
  r.after_min_deg = min_quality(m, &r.below_target_after, o.target_deg);
  RegionMesh out;
  out.V.resize(long(m.P.size()), 3);
  for (size_t v = 0; v < m.P.size(); ++v) out.V.row(long(v)) = m.P[v].transpose();
  out.V.topRows(n_frozen) = V.topRows(n_frozen);
  long nt = 0;
  for (size_t t = 0; t < m.T.size(); ++t) nt += m.alive[t];
  out.T.resize(nt, 4);
  nt = 0;
  for (size_t t = 0; t < m.T.size(); ++t)
    if (m.alive[t]) {
      for (int k = 0; k < 4; ++k) out.T(nt, k) = m.T[t][size_t(k)];
      ++nt;
    }
  r.seconds = elapsed();
  return out;
}

RegionMesh optimize_halo(const RegionMesh& halo, int n_frozen, const Tris& boundary, const OptimizeOptions& o,
                         double bound_seconds, OptimizeReport& report, bool check) {
  // In this process (no fork, no packing of the mesh through a pipe): the optimiser is our
  // own code and stops starting passes after its cooperative bound.
  OptimizeOptions bounded = o;
  if (bound_seconds > 0) bounded.seconds = o.seconds > 0 ? std::min(o.seconds, bound_seconds) : bound_seconds;
  RegionMesh m = optimize_tets(halo.V, halo.T, n_frozen, bounded, report);
  canonicalize(m, n_frozen);
  if (check) {
    const std::string bad = check_region(m, boundary, halo.V.topRows(n_frozen));
    if (!bad.empty()) throw AlgorithmError("optimizer result does not conform to the boundary: " + bad);
  }
  return m;
}

} // namespace ecgtwin::remesh
