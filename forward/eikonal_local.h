#pragma once
/// Internal to forward/eikonal*.cpp: the exact local solver of the tetrahedral Hopf-Lax
/// update (minimum over the opposite face of the linearly interpolated T plus the metric
/// distance to the vertex, in closed form), returning the minimiser's barycentric weights
/// too (the factored scheme evaluates its correction there).
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

namespace ecgtwin::forward::detail {

constexpr double kInf = std::numeric_limits<double>::infinity();

/// A candidate: time, barycentric weights of the minimiser p on the face (a, b, c) and
/// the metric distance |x − p| of the vertex to it (t = Σ wⱼ Tⱼ + dist).
struct LocalMin {
  double t = kInf;
  double w[3] = {0, 0, 0};
  double dist = 0;
};

/// Interior stationary point of T(p) + |x − p|_M over the edge p = x_k + μ (x_j − x_k),
/// μ ∈ (0, 1), given Pjj = y_jᵀMy_j, Pjk, Pkk with y = x − x_node; t = +inf when there is
/// none (the function is convex in μ: then the minimum is at an end point, a vertex
/// candidate that the caller takes separately). w[0] = μ (weight of j), w[1] = 1 − μ.
/// t = +inf too when the point cannot be below `cap` (t ≥ min(Tj, Tk) + the distance
/// to the edge's line, compared on squares).
inline LocalMin edge_interior(double Tj, double Tk, double Pjj, double Pjk, double Pkk, double cap = kInf) {
  LocalMin r;
  const double G = Pjj - 2 * Pjk + Pkk, g = Pjk - Pkk, dT = Tj - Tk;
  const double lo = std::min(Tj, Tk);
  if (!(G > 0) || !(lo < cap)) return r;
  const double iG = 1 / G;
  const double s = 1 - dT * dT * iG;
  if (!(s > 0)) return r;
  const double h = std::max(Pkk - g * g * iG, 0.0);
  const double m = cap - lo;
  if (!(h < s * m * m)) return r;
  const double n = std::sqrt(h / s);
  const double mu = (-g - n * dT) * iG;
  if (mu > 0 && mu < 1) r.t = Tk + mu * dT + n, r.w[0] = mu, r.w[1] = 1 - mu, r.dist = n;
  return r;
}

/// The metric products P(j, k) = (x_l − x_j)ᵀ M (x_l − x_k) of the three other vertices
/// (a, b, c, increasing) of local vertex l.
struct LocalGram {
  double Paa, Pbb, Pcc, Pab, Pac, Pbc;
};

/// A tet's edge Gram matrix K = EᵀME of e_k = x_k − x_0 in the metric (k11, k12, k13, k22,
/// k23, k33), ms². Double: float storage (tried) breaks the scheme's one-sided error (the
/// point-source test's T >= exact) at the 4e-8 level.
using TetGram = std::array<double, 6>;

template <int L>
inline LocalGram local_gram_l(const TetGram& K) {
  // g4[i][j] = e_iᵀ M e_j with e_0 = 0, e_k = x_k − x_0; constant-folded for fixed L.
  const double k0 = K[0], k1 = K[1], k2 = K[2], k3 = K[3], k4 = K[4], k5 = K[5];
  const double g4[4][4] = {{0, 0, 0, 0},
                           {0, k0, k1, k2},
                           {0, k1, k3, k4},
                           {0, k2, k4, k5}};
  constexpr int a = L == 0 ? 1 : 0, b = L <= 1 ? 2 : 1, c = L <= 2 ? 3 : 2;
  auto P = [&](int j, int k) { return g4[L][L] - g4[L][k] - g4[j][L] + g4[j][k]; };
  return {P(a, a), P(b, b), P(c, c), P(a, b), P(a, c), P(b, c)};
}

/// P(j, k) for local vertex l from the tet's edge Gram matrix K = (k11, k12, k13, k22,
/// k23, k33) of e_k = x_k − x_0.
inline LocalGram local_gram(const TetGram& K, int l) {
  switch (l) {
  case 0: return local_gram_l<0>(K);
  case 1: return local_gram_l<1>(K);
  case 2: return local_gram_l<2>(K);
  default: return local_gram_l<3>(K);
  }
}

inline void take(LocalMin& best, const LocalMin& c, int i, int j) {
  if (c.t < best.t) best = LocalMin{}, best.t = c.t, best.w[i] = c.w[0], best.w[j] = c.w[1], best.dist = c.dist;
}

/// The exact Hopf-Lax update of a vertex from the opposite face (a, b, c) with metric
/// products q and face times Ta, Tb, Tc. Infinite times restrict the minimum to the
/// finite edge or vertex. When the minimum lies on the face's boundary, candidates that
/// cannot be below `cap` are not evaluated: t = +inf if the minimum is not below it.
/// `changed` (bits 1, 2, 4 for a, b, c) names the vertices whose time changed since the
/// face was last solved: a boundary point with no weight on them was offered then (same
/// times), so only the vertices in it and the edges touching it are searched.
inline LocalMin tet_update(const LocalGram& q, double Ta, double Tb, double Tc, double cap = kInf, int changed = 7) {
  const double Paa = q.Paa, Pbb = q.Pbb, Pcc = q.Pcc, Pab = q.Pab, Pac = q.Pac, Pbc = q.Pbc;
  const bool fa = Ta < kInf, fb = Tb < kInf, fc = Tc < kInf;
  LocalMin best;
  // The edges to search if the minimum is on the boundary: bit 0 ab, bit 1 ac, bit 2 bc.
  int edges = 7;
  if (fa && fb && fc) {
    // q(λ) = y_c + λ1 (y_a − y_c) + λ2 (y_b − y_c); G = EᵀME, g = EᵀM y_c.
    const double G11 = Paa - 2 * Pac + Pcc, G22 = Pbb - 2 * Pbc + Pcc;
    const double G12 = Pab - Pac - Pbc + Pcc;
    const double g1 = Pac - Pcc, g2 = Pbc - Pcc;
    const double det = G11 * G22 - G12 * G12;
    if (det > 1e-14 * G11 * G22) {
      const double id = 1 / det;
      const double d1 = Ta - Tc, d2 = Tb - Tc;
      // w = G⁻¹ d·det, l0 = −G⁻¹ g·det (scaled by det until needed).
      const double w1 = G22 * d1 - G12 * d2, w2 = G11 * d2 - G12 * d1;
      const double s = 1 - (d1 * w1 + d2 * w2) * id;
      if (s > 0) {
        const double l01 = (G12 * g2 - G22 * g1) * id, l02 = (G12 * g1 - G11 * g2) * id;
        const double h = std::max(Pcc + g1 * l01 + g2 * l02, 0.0);
        const double n = std::sqrt(h / s), nd = n * id;
        const double l1 = l01 - nd * w1, l2 = l02 - nd * w2;
        if (l1 >= 0 && l2 >= 0 && l1 + l2 <= 1) {
          best.t = Tc + l1 * d1 + l2 * d2 + n;
          best.w[0] = l1, best.w[1] = l2, best.w[2] = 1 - l1 - l2, best.dist = n;
          return best;
        }
        // The plane's minimiser (l1, l2) is outside: the function is convex, so the
        // face's minimum lies on an edge whose constraint that point violates (a point in
        // the relative interior of any other edge, or at a vertex off those edges, could be
        // improved towards it inside the face).
        edges = (l1 + l2 > 1 ? 1 : 0) | (l2 < 0 ? 2 : 0) | (l1 < 0 ? 4 : 0);
      }
    }
  }
  // The minimum lies on the boundary of the finite part of the face: vertex candidates
  // (a square root each, taken only if its square can beat the best so far), then the
  // edges' interior stationary points.
  auto vertex = [&](double Tj, double Pjj, int j) {
    const double m = std::min(cap, best.t) - Tj;
    if (!(m > 0) || !(Pjj < m * m)) return;
    const double r = std::sqrt(Pjj);
    if (Tj + r < best.t) best = LocalMin{}, best.t = Tj + r, best.w[j] = 1, best.dist = r;
  };
  edges &= (changed & 3 ? 1 : 0) | (changed & 5 ? 2 : 0) | (changed & 6 ? 4 : 0);
  if ((edges & 3) && (changed & 1)) vertex(Ta, Paa, 0);
  if ((edges & 5) && (changed & 2)) vertex(Tb, Pbb, 1);
  if ((edges & 6) && (changed & 4)) vertex(Tc, Pcc, 2);
  if ((edges & 1) && fa && fb) take(best, edge_interior(Ta, Tb, Paa, Pab, Pbb, std::min(cap, best.t)), 0, 1);
  if ((edges & 2) && fa && fc) take(best, edge_interior(Ta, Tc, Paa, Pac, Pcc, std::min(cap, best.t)), 0, 2);
  if ((edges & 4) && fb && fc) take(best, edge_interior(Tb, Tc, Pbb, Pbc, Pcc, std::min(cap, best.t)), 1, 2);
  return best;
}

/// |p − x_j|² in the tet's metric for the minimiser p = Σ wₖ xₖ of the face and each face
/// vertex j: P_jj − 2 Σₖ wₖ P_jk + Σₖₘ wₖ wₘ P_km (no coordinates needed).
inline void face_distances2(const LocalGram& q, const double* w, double* out) {
  const double sa = w[0] * q.Paa + w[1] * q.Pab + w[2] * q.Pac;
  const double sb = w[0] * q.Pab + w[1] * q.Pbb + w[2] * q.Pbc;
  const double sc = w[0] * q.Pac + w[1] * q.Pbc + w[2] * q.Pcc;
  const double Q = w[0] * sa + w[1] * sb + w[2] * sc;
  out[0] = std::max(q.Paa - 2 * sa + Q, 0.0);
  out[1] = std::max(q.Pbb - 2 * sb + Q, 0.0);
  out[2] = std::max(q.Pcc - 2 * sc + Q, 0.0);
}

} // namespace ecgtwin::forward::detail
