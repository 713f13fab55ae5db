#pragma once
/// Internal to forward/eikonal.cpp: the factored correction of a local update
/// (EikonalOptions::sources; docs/forward_eikonal.md, Method).
#include "forward/eikonal.h"
#include "forward/eikonal_local.h"
#include "geometry/huge_pages.h"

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

/// What the factored correction reads besides the candidate: the coordinates, each node's
/// factor, the sources, per source tol²·|M_s|²_F, and the guards' options.
struct FactorContext {
  const Points& V;
  const HugeVector<NodeFactor>& nf;
  const std::vector<FactorSource>& sources;
  std::vector<double> tol_norm2; ///< metric_tol² · |M_s|²_F per source
  double min_cos;

  FactorContext(const Points& V_, const HugeVector<NodeFactor>& nf_, const std::vector<FactorSource>& s,
                double metric_tol, double min_cos_)
      : V(V_), nf(nf_), sources(s), min_cos(min_cos_) {
    for (const FactorSource& f : s) {
      const auto& m = f.metric;
      const double n2 = m[0] * m[0] + m[3] * m[3] + m[5] * m[5] + 2 * (m[1] * m[1] + m[2] * m[2] + m[4] * m[4]);
      tol_norm2.push_back(metric_tol * metric_tol * n2);
    }
  }
};

/// The factored correction of candidate c (node at x, face vertices f[3] with times Tf[3]
/// and metric products lg, a tet with edge Gram matrix K and metric mt): when every vertex
/// with a positive weight carries the same source s, adds T0_s(p*) − Σ wⱼ T0_s(xⱼ) (≤ 0:
/// T0 is convex), i.e. interpolates u = T − T0_s linearly instead of T. Where vertices of
/// several sources meet (fronts meeting, the neighbouring nodes of a stimulated region)
/// the update stays plain: mixing sources there made a stimulated face's plane wave
/// 1.3 ms early (session 6). A source is used only where its factor describes the
/// local front: the tet's metric within `metric_tol` of the source's (Frobenius,
/// relative), and the characteristic x − p* within acos(min_cos) of the ray from the
/// source (both in the source's metric); the corrected face value never goes below
/// max_j (Tⱼ − |p* − xⱼ|) in the tet's metric (T is 1-Lipschitz there). Returns the source
/// used (that of the heaviest vertex when none is). Skipped when it cannot make c beat
/// `best`: |correction| ≤ Σ wⱼ |xⱼ − p*|² / (2ρ) at distance ρ ≥ min rⱼ − d from the source
/// (the Hessian of a norm is ≤ M/|y|; d the tet's diameter), taken 4 times larger, the
/// lengths in the tet's metric; and when p* is a vertex (the correction is 0). Square
/// roots are taken only where a comparison cannot be made on squares.
inline int factor_correct(LocalMin& c, double best, const TetGram& K, const LocalGram& lg,
                          const double* mt, const double* x, const int* f, const double* Tf,
                          const FactorContext& fc) {
  int heavy = 0, npos = 0;
  for (int j = 0; j < 3; ++j) {
    if (c.w[j] > c.w[heavy]) heavy = j;
    npos += c.w[j] > 0;
  }
  const int fallback = fc.nf[f[heavy]].s;
  if (npos < 2) return fallback; // a vertex minimiser: no correction (and no other factor read)
  // One source s for every vertex with a positive weight, or no correction.
  const int s = fallback;
  double rmin = kInf;
  for (int j = 0; j < 3; ++j)
    if (c.w[j] > 0) {
      const NodeFactor& n = fc.nf[f[j]];
      if (n.s != s || s < 0) return fallback;
      rmin = std::min(rmin, n.r);
    }
  // Skip when rmin > 2d and c.t − 4·Σ wⱼ|xⱼ − p*|²/(2(rmin − d)) >= best, i.e.
  // δ(rmin − d) >= 2·D2 with δ = c.t − best > 0, D2 = Σ wⱼ Pⱼⱼ − |x − p*|² (tet metric),
  // on squares: A = δ·rmin − 2·D2 >= δ·d.
  const double delta = c.t - best;
  if (delta > 0) {
    const double k0 = K[0], k1 = K[1], k2 = K[2], k3 = K[3], k4 = K[4], k5 = K[5];
    const double d2 = std::max({k0, k3, k5, k0 - 2 * k1 + k3, k0 - 2 * k2 + k5, k3 - 2 * k4 + k5});
    if (rmin * rmin > 4 * d2) {
      const double D2 = std::max(c.w[0] * lg.Paa + c.w[1] * lg.Pbb + c.w[2] * lg.Pcc - c.dist * c.dist, 0.0);
      const double A = delta * rmin - 2 * D2;
      if (A >= 0 && A * A >= delta * delta * d2) return fallback;
    }
  }
  const FactorSource& src = fc.sources[s];
  const double* ms = src.metric.data();
  const double e0 = mt[0] - ms[0], e1 = mt[1] - ms[1], e2 = mt[2] - ms[2], e3 = mt[3] - ms[3],
               e4 = mt[4] - ms[4], e5 = mt[5] - ms[5];
  const double diff = e0 * e0 + e3 * e3 + e5 * e5 + 2 * (e1 * e1 + e2 * e2 + e4 * e4);
  if (!(diff <= fc.tol_norm2[s])) return fallback;
  const Points& V = fc.V;
  double p[3] = {0, 0, 0}, lin = 0;
  for (int j = 0; j < 3; ++j)
    if (c.w[j] > 0) {
      for (int k = 0; k < 3; ++k) p[k] += c.w[j] * V(f[j], k);
      lin += c.w[j] * fc.nf[f[j]].r;
    }
  const double a[3] = {x[0] - p[0], x[1] - p[1], x[2] - p[2]};
  const double b[3] = {x[0] - src.x0.x(), x[1] - src.x0.y(), x[2] - src.x0.z()};
  const double aa = quad(ms, a[0], a[1], a[2]), bb = quad(ms, b[0], b[1], b[2]);
  const double ab = ms[0] * a[0] * b[0] + ms[3] * a[1] * b[1] + ms[5] * a[2] * b[2] +
                    ms[1] * (a[0] * b[1] + a[1] * b[0]) + ms[2] * (a[0] * b[2] + a[2] * b[0]) +
                    ms[4] * (a[1] * b[2] + a[2] * b[1]);
  // ab >= min_cos·sqrt(aa·bb), on squares when min_cos >= 0.
  const double min_cos = fc.min_cos;
  if (min_cos >= 0 ? !(ab >= 0 && ab * ab >= min_cos * min_cos * aa * bb) : !(ab >= min_cos * std::sqrt(aa * bb)))
    return fallback;
  const double corr = std::min(source_distance(src, p[0], p[1], p[2]) - lin, 0.0);
  if (corr < 0) {
    // T is 1-Lipschitz in the tet's metric: T(p*) >= Tj − |p* − xj|. The corrected face
    // value face + corr is raised to that floor only where Tj − face − corr > |p* − xj|.
    const double face = c.t - c.dist;
    double dist2[3];
    face_distances2(lg, c.w, dist2);
    double floor = -kInf;
    for (int j = 0; j < 3; ++j) {
      if (!(c.w[j] > 0)) continue;
      const double g = Tf[j] - face - corr;
      if (g > 0 && g * g > dist2[j]) floor = std::max(floor, Tf[j] - std::sqrt(dist2[j]));
    }
    c.t += std::max(corr, std::min(floor - face, 0.0));
  }
  return s;
}

} // namespace ecgtwin::eikonal_detail
