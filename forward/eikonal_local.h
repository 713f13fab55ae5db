#pragma once
/// Internal to forward/eikonal*.cpp: the exact local solver of the tetrahedral Hopf-Lax
/// update (minimum over the opposite face of the linearly interpolated T plus the metric
/// distance to the vertex, in closed form), returning the minimiser's barycentric weights
/// too (the factored scheme evaluates its correction there).
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

namespace ecgtwin::eikonal_detail {

constexpr double kInf = std::numeric_limits<double>::infinity();

/// A candidate: time and barycentric weights of the minimiser on the face (a, b, c).
struct LocalMin {
  double t = kInf;
  double w[3] = {0, 0, 0};
};

/// Interior stationary point of T(p) + |x − p|_M over the edge p = x_k + μ (x_j − x_k),
/// μ ∈ (0, 1), given Pjj = y_jᵀMy_j, Pjk, Pkk with y = x − x_node; t = +inf when there is
/// none (the function is convex in μ: then the minimum is at an end point, a vertex
/// candidate that the caller takes separately). w[0] = μ (weight of j), w[1] = 1 − μ.
inline LocalMin edge_interior(double Tj, double Tk, double Pjj, double Pjk, double Pkk) {
  LocalMin r;
  const double G = Pjj - 2 * Pjk + Pkk, g = Pjk - Pkk, dT = Tj - Tk;
  if (!(G > 0)) return r;
  const double s = 1 - dT * dT / G;
  if (!(s > 0)) return r;
  const double h = std::max(Pkk - g * g / G, 0.0);
  const double n = std::sqrt(h / s);
  const double mu = (-g - n * dT) / G;
  if (mu > 0 && mu < 1) r.t = Tk + mu * dT + n, r.w[0] = mu, r.w[1] = 1 - mu;
  return r;
}

struct LocalGram {
  double Paa, Pbb, Pcc, Pab, Pac, Pbc;
  int a, b, c;
};

/// P(j, k) = (x_l − x_j)ᵀ M (x_l − x_k) for the three other vertices of local vertex l,
/// from the tet's edge Gram matrix K = (k11, k12, k13, k22, k23, k33) of e_k = x_k − x_0.
inline LocalGram local_gram(const std::array<double, 6>& K, int l) {
  const double g4[4][4] = {{0, 0, 0, 0},
                           {0, K[0], K[1], K[2]},
                           {0, K[1], K[3], K[4]},
                           {0, K[2], K[4], K[5]}};
  static const int others[4][3] = {{1, 2, 3}, {0, 2, 3}, {0, 1, 3}, {0, 1, 2}};
  const int a = others[l][0], b = others[l][1], c = others[l][2];
  auto P = [&](int j, int k) { return g4[l][l] - g4[l][k] - g4[j][l] + g4[j][k]; };
  return {P(a, a), P(b, b), P(c, c), P(a, b), P(a, c), P(b, c), a, b, c};
}

inline void take(LocalMin& best, const LocalMin& c, int i, int j) {
  if (c.t < best.t) best = LocalMin{}, best.t = c.t, best.w[i] = c.w[0], best.w[j] = c.w[1];
}

/// The exact Hopf-Lax update of local vertex `l` of a tet from the opposite face
/// (a, b, c) = the other local vertices in increasing order. Infinite vertex times
/// restrict the minimum to the finite edge or vertex. T4: the times of the 4 vertices.
inline LocalMin tet_update(const std::array<double, 6>& K, int l, const double* T4) {
  const LocalGram q = local_gram(K, l);
  const double Ta = T4[q.a], Tb = T4[q.b], Tc = T4[q.c];
  const double Paa = q.Paa, Pbb = q.Pbb, Pcc = q.Pcc, Pab = q.Pab, Pac = q.Pac, Pbc = q.Pbc;
  const bool fa = Ta < kInf, fb = Tb < kInf, fc = Tc < kInf;
  LocalMin best;
  if (fa && fb && fc) {
    // q(λ) = y_c + λ1 (y_a − y_c) + λ2 (y_b − y_c); G = EᵀME, g = EᵀM y_c.
    const double G11 = Paa - 2 * Pac + Pcc, G22 = Pbb - 2 * Pbc + Pcc;
    const double G12 = Pab - Pac - Pbc + Pcc;
    const double g1 = Pac - Pcc, g2 = Pbc - Pcc;
    const double det = G11 * G22 - G12 * G12;
    if (det > 1e-14 * G11 * G22) {
      const double i11 = G22 / det, i22 = G11 / det, i12 = -G12 / det;
      const double d1 = Ta - Tc, d2 = Tb - Tc;
      const double w1 = i11 * d1 + i12 * d2, w2 = i12 * d1 + i22 * d2;
      const double s = 1 - (d1 * w1 + d2 * w2);
      if (s > 0) {
        const double l01 = -(i11 * g1 + i12 * g2), l02 = -(i12 * g1 + i22 * g2);
        const double h = std::max(Pcc + g1 * l01 + g2 * l02, 0.0);
        const double n = std::sqrt(h / s);
        const double l1 = l01 - n * w1, l2 = l02 - n * w2;
        if (l1 >= 0 && l2 >= 0 && l1 + l2 <= 1) {
          best.t = Tc + l1 * d1 + l2 * d2 + n;
          best.w[0] = l1, best.w[1] = l2, best.w[2] = 1 - l1 - l2;
          return best;
        }
      }
    }
  }
  // The minimum lies on the boundary of the finite part of the face: vertex candidates
  // (one square root each), then the edges' interior stationary points.
  const double va = fa ? Ta + std::sqrt(Paa) : kInf, vb = fb ? Tb + std::sqrt(Pbb) : kInf;
  const double vc = fc ? Tc + std::sqrt(Pcc) : kInf;
  if (va < best.t) best = LocalMin{}, best.t = va, best.w[0] = 1;
  if (vb < best.t) best = LocalMin{}, best.t = vb, best.w[1] = 1;
  if (vc < best.t) best = LocalMin{}, best.t = vc, best.w[2] = 1;
  if (fa && fb) take(best, edge_interior(Ta, Tb, Paa, Pab, Pbb), 0, 1);
  if (fa && fc) take(best, edge_interior(Ta, Tc, Paa, Pac, Pcc), 0, 2);
  if (fb && fc) take(best, edge_interior(Tb, Tc, Pbb, Pbc, Pcc), 1, 2);
  return best;
}

} // namespace ecgtwin::eikonal_detail
