#pragma once
/// Internal to forward/eikonal.cpp: the factored correction of a local update
/// (EikonalOptions::sources; docs/forward_eikonal.md, Method).
#include "forward/eikonal.h"
#include "forward/eikonal_local.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

namespace ecgtwin::eikonal_detail {

/// The factor source of a node's value and the metric distance r = T0 − t to it (ms).
struct NodeFactor {
  double r = 0;
  int s = -1;
};

/// sqrt((x − x0)ᵀ M (x − x0)) of a factor source (ms).
inline double source_distance(const FactorSource& f, double x, double y, double z) {
  const double dx = x - f.x0.x(), dy = y - f.x0.y(), dz = z - f.x0.z();
  const auto& m = f.metric;
  const double q = m[0] * dx * dx + m[3] * dy * dy + m[5] * dz * dz +
                   2 * (m[1] * dx * dy + m[2] * dx * dz + m[4] * dy * dz);
  return std::sqrt(std::max(q, 0.0));
}

inline double quad(const double* m, double dx, double dy, double dz) {
  return m[0] * dx * dx + m[3] * dy * dy + m[5] * dz * dz + 2 * (m[1] * dx * dy + m[2] * dx * dz + m[4] * dy * dz);
}

/// The factored correction of candidate c (node at x, face vertices f[3] with times Tf[3],
/// a tet with edge Gram matrix K and metric mt): for a source s of the vertices with a
/// positive weight, adds T0_s(p*) − Σ wⱼ T0_s(xⱼ) (≤ 0: T0 is convex), i.e. interpolates
/// u = T − T0_s linearly instead of T; with several such sources (where fronts meet) the
/// smallest result. A source is used only where its factor describes the local front: the
/// tet's metric within `metric_tol` of the source's (Frobenius, relative), and the
/// characteristic x − p* within acos(min_cos) of the ray from the source (both in the
/// source's metric); the corrected face value never goes below max_j (Tⱼ − |p* − xⱼ|) in
/// the tet's metric (T is 1-Lipschitz there). Returns the source used (that of the
/// heaviest vertex when none is). Skipped when it cannot make c beat `best`: |correction|
/// ≤ d²/(2ρ) for a face of diameter d at distance ρ ≥ min rⱼ − d from the source (the
/// Hessian of a norm is ≤ M/|y|), taken 4 times larger, d from the tet's metric.
inline int factor_correct(LocalMin& c, double best, const std::array<double, 6>& K, const double* mt,
                          const double* x, const int* f, const double* Tf, const Points& V,
                          const std::vector<NodeFactor>& nf, const std::vector<FactorSource>& sources,
                          double metric_tol, double min_cos) {
  int cand[3], nc = 0, heavy = 0;
  double rmin = kInf;
  for (int j = 0; j < 3; ++j) {
    if (c.w[j] > c.w[heavy]) heavy = j;
    if (!(c.w[j] > 0)) continue;
    const NodeFactor& n = nf[f[j]];
    rmin = std::min(rmin, n.r);
    if (n.s >= 0 && std::find(cand, cand + nc, n.s) == cand + nc) cand[nc++] = n.s;
  }
  const int fallback = nf[f[heavy]].s;
  if (nc == 0) return fallback;
  const double d2 = std::max({K[0], K[3], K[5], K[0] - 2 * K[1] + K[3], K[0] - 2 * K[2] + K[5],
                              K[3] - 2 * K[4] + K[5]});
  const double d = std::sqrt(d2);
  if (rmin > 2 * d && c.t - 2 * d2 / (rmin - d) >= best) return fallback;
  double p[3] = {0, 0, 0};
  for (int j = 0; j < 3; ++j)
    if (c.w[j] > 0)
      for (int k = 0; k < 3; ++k) p[k] += c.w[j] * V(f[j], k);
  const double a[3] = {x[0] - p[0], x[1] - p[1], x[2] - p[2]};
  double corr = 0;
  int used = fallback;
  for (int q = 0; q < nc; ++q) {
    const FactorSource& src = sources[cand[q]];
    const double* ms = src.metric.data();
    double diff = 0, norm = 0;
    for (int k = 0; k < 6; ++k) {
      const double wk = (k == 1 || k == 2 || k == 4) ? 2 : 1;
      diff += wk * (mt[k] - ms[k]) * (mt[k] - ms[k]), norm += wk * ms[k] * ms[k];
    }
    if (!(diff <= metric_tol * metric_tol * norm)) continue;
    const double b[3] = {x[0] - src.x0.x(), x[1] - src.x0.y(), x[2] - src.x0.z()};
    const double aa = quad(ms, a[0], a[1], a[2]), bb = quad(ms, b[0], b[1], b[2]);
    const double ab = 0.5 * (quad(ms, a[0] + b[0], a[1] + b[1], a[2] + b[2]) - aa - bb);
    if (!(ab >= min_cos * std::sqrt(aa * bb))) continue;
    double lin = 0;
    for (int j = 0; j < 3; ++j)
      if (c.w[j] > 0) {
        const NodeFactor& n = nf[f[j]];
        lin += c.w[j] * (n.s == cand[q] ? n.r : source_distance(src, V(f[j], 0), V(f[j], 1), V(f[j], 2)));
      }
    const double e = std::min(source_distance(src, p[0], p[1], p[2]) - lin, 0.0);
    if (e < corr) corr = e, used = cand[q];
  }
  if (corr < 0) {
    // T is 1-Lipschitz in the tet's metric: T(p*) >= Tj - |p* - xj|.
    const double face = c.t - std::sqrt(std::max(quad(mt, a[0], a[1], a[2]), 0.0));
    double floor = -kInf;
    for (int j = 0; j < 3; ++j)
      if (c.w[j] > 0)
        floor = std::max(floor, Tf[j] - std::sqrt(std::max(quad(mt, p[0] - V(f[j], 0), p[1] - V(f[j], 1), p[2] - V(f[j], 2)), 0.0)));
    c.t += std::max(corr, std::min(floor - face, 0.0));
  }
  return used;
}

} // namespace ecgtwin::eikonal_detail
