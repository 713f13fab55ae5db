#include "anatomy/improve_slivers.h"

#include "anatomy/mesh_statistics.h"

#include <algorithm>
#include <vector>

namespace ecgtwin::anatomy {
namespace {

/// Minimum dihedral angle of tet t, or -1 if it is inverted or flat.
double quality(const TetMesh& m, Eigen::Index t) {
  const Eigen::Vector3d a = m.V.row(m.T(t, 0)), b = m.V.row(m.T(t, 1)), c = m.V.row(m.T(t, 2)),
                        d = m.V.row(m.T(t, 3));
  if ((b - a).dot((c - a).cross(d - a)) <= 0) return -1;
  const auto ang = dihedral_angles(m, t);
  return *std::min_element(ang.begin(), ang.end());
}

std::vector<Eigen::Vector3d> candidate_directions() {
  std::vector<Eigen::Vector3d> dirs;
  for (int i = -1; i <= 1; ++i)
    for (int j = -1; j <= 1; ++j)
      for (int k = -1; k <= 1; ++k)
        if (i || j || k) dirs.push_back(Eigen::Vector3d(i, j, k).normalized());
  return dirs;
}

} // namespace

SliverReport improve_slivers(TetMesh& m, const SliverOptions& o) {
  const Eigen::Index nv = m.V.rows(), nt = m.T.rows();
  std::vector<std::vector<int>> star(static_cast<size_t>(nv));
  for (Eigen::Index t = 0; t < nt; ++t)
    for (int k = 0; k < 4; ++k) star[static_cast<size_t>(m.T(t, k))].push_back(static_cast<int>(t));
  std::vector<double> q(static_cast<size_t>(nt));
  for (Eigen::Index t = 0; t < nt; ++t) q[static_cast<size_t>(t)] = quality(m, t);
  SliverReport r;
  r.min_before_deg = nt ? *std::min_element(q.begin(), q.end()) : 0;
  r.bad_before = std::count_if(q.begin(), q.end(), [&](double x) { return x < o.target_deg; });
  const Points start = m.V;
  std::vector<double> budget(static_cast<size_t>(nv), -1.0);
  const auto dirs = candidate_directions();
  const double steps[] = {0.3, 0.15, 0.07, 0.03};

  auto local_min = [&](int v) {
    double lo = 180;
    for (int t : star[static_cast<size_t>(v)]) lo = std::min(lo, quality(m, t));
    return lo;
  };
  for (int pass = 0; pass < o.passes; ++pass) {
    bool moved = false;
    for (Eigen::Index t = 0; t < nt; ++t) {
      if (q[static_cast<size_t>(t)] >= o.target_deg) continue;
      for (int k = 0; k < 4; ++k) {
        const int v = m.T(t, k);
        if (!o.fixed.empty() && o.fixed[static_cast<size_t>(v)]) continue;
        auto& bud = budget[static_cast<size_t>(v)];
        if (bud < 0) { // shortest incident edge, computed once on the original mesh
          double e = 1e300;
          for (int s : star[static_cast<size_t>(v)])
            for (int j = 0; j < 4; ++j)
              if (m.T(s, j) != v) e = std::min(e, (start.row(m.T(s, j)) - start.row(v)).norm());
          bud = o.max_move * e;
        }
        const Eigen::Vector3d home = start.row(v), orig = m.V.row(v);
        double best = local_min(v);
        Eigen::Vector3d best_pos = orig;
        for (double s : steps)
          for (const auto& d : dirs) {
            const Eigen::Vector3d cand = orig + s * bud * d;
            if ((cand - home).norm() > bud) continue;
            m.V.row(v) = cand;
            const double val = local_min(v);
            if (val > best + 1e-9) { best = val; best_pos = cand; }
          }
        m.V.row(v) = best_pos;
        if (best_pos != orig) {
          moved = true;
          for (int s : star[static_cast<size_t>(v)]) q[static_cast<size_t>(s)] = quality(m, s);
        }
      }
    }
    if (!moved) break;
  }
  r.min_after_deg = nt ? *std::min_element(q.begin(), q.end()) : 0;
  r.bad_after = std::count_if(q.begin(), q.end(), [&](double x) { return x < o.target_deg; });
  for (Eigen::Index v = 0; v < nv; ++v)
    r.max_displacement = std::max(r.max_displacement, (m.V.row(v) - start.row(v)).norm());
  return r;
}

} // namespace ecgtwin::anatomy
