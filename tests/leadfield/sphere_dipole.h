#pragma once
// Analytic potential on the surface of a homogeneous insulated sphere (radius R,
// conductivity sigma) from a current dipole p at r0 inside it. From the Neumann
// function of the sphere evaluated on its surface,
//   G(r, r0) = 1/(4π σ R) Σ_{n≥1} (2n+1)/n (ρ/R)^n P_n(u),  ρ = |r0|, u = r̂·r̂0,
// the dipole potential is V(r) = p · ∇_{r0} G(r, r0) (up to a constant). Check: a
// dipole at the centre gives 3 p·r̂ / (4π σ R²), three times the infinite-medium value.
#include <Eigen/Core>
#include <cmath>

inline double sphere_dipole_potential(const Eigen::Vector3d& r, const Eigen::Vector3d& r0,
                                      const Eigen::Vector3d& p, double R, double sigma,
                                      int terms = 400) {
  const Eigen::Vector3d rh = r.normalized();
  const double rho = r0.norm();
  if (rho < 1e-12 * R) return 3.0 * p.dot(rh) / (4 * M_PI * sigma * R * R);
  const Eigen::Vector3d r0h = r0 / rho;
  const double u = std::max(-1.0, std::min(1.0, rh.dot(r0h)));
  const Eigen::Vector3d du = (rh - u * r0h) / rho; // ∇_{r0} u
  // Legendre P_n(u) and P_n'(u) by recurrence.
  double Pm1 = 1.0, P = u, dPm1 = 0.0, dP = 1.0;
  double d_rho = 0.0, d_u = 0.0;
  const double f = rho / R;
  double fn1 = 1.0; // f^(n-1)
  for (int n = 1; n <= terms; ++n) {
    d_rho += (2 * n + 1) * fn1 / R * P;          // d/dρ of (2n+1)/n (ρ/R)^n
    d_u += (2.0 * n + 1) / n * fn1 * f * dP;
    const double Pn1 = ((2 * n + 1) * u * P - n * Pm1) / (n + 1);
    const double dPn1 = dPm1 + (2 * n + 1) * P;
    Pm1 = P; P = Pn1; dPm1 = dP; dP = dPn1;
    fn1 *= f;
  }
  const Eigen::Vector3d grad = d_rho * r0h + d_u * du;
  return p.dot(grad) / (4 * M_PI * sigma * R);
}

#include <vector>

// Concentric shells (de Munck 1988; Zhang 1995): layers 1..K with outer radii
// radii[0] < ... < radii[K-1] and conductivities sigmas[k], dipole p at r0 in the
// innermost layer (|r0| < radii[0]), insulated outer surface. Potential at r on the outer
// surface (up to a constant). Derived per Legendre order n: in layer 1 the potential of
// a unit monopole at r0 is (ρ^n/(4πσ1)) (r^-(n+1) + c r^n) P_n(u); in layer k,
// a_k r^n + b_k r^-(n+1); value and normal current continuous at each interface, zero
// normal current at the outer surface. Propagating from the outside in gives the outer
// value g_n per unit r^-(n+1) coefficient in layer 1, so
//   G(r, r0) = Σ_n ρ^n g_n P_n(u) / (4πσ1),  V = p · ∇_{r0} G.
// With one layer g_n = (2n+1)/(n R^(n+1)): sphere_dipole_potential.
inline double shells_dipole_potential(const Eigen::Vector3d& r, const Eigen::Vector3d& r0,
                                      const Eigen::Vector3d& p, const std::vector<double>& radii,
                                      const std::vector<double>& sigmas, int terms = 200) {
  const size_t K = radii.size();
  const double RK = radii.back();
  const Eigen::Vector3d rh = r.normalized();
  double rho = r0.norm();
  Eigen::Vector3d r0h = rho > 1e-12 * RK ? Eigen::Vector3d(r0 / rho) : Eigen::Vector3d(p.normalized());
  if (rho <= 1e-12 * RK) rho = 0;
  const double u = std::max(-1.0, std::min(1.0, rh.dot(r0h)));
  double Pm1 = 1.0, P = u, dPm1 = 0.0, dP = 1.0, d_rho = 0.0, d_u = 0.0;
  for (int n = 1; n <= terms; ++n) {
    // Lengths in units of RK. Outer layer: a = 1, b = n/(n+1) (zero radial derivative at 1).
    double a = 1.0, b = double(n) / (n + 1), value = 1.0 + b;
    for (size_t k = K - 1; k >= 1; --k) {
      const double s = radii[k - 1] / RK, q = sigmas[k] / sigmas[k - 1];
      // Match f = a s^n + b s^-(n+1) and q·f' to a' s^n + b' s^-(n+1) and its derivative.
      const double f = a * std::pow(s, n) + b * std::pow(s, -(n + 1));
      const double df = q * (n * a * std::pow(s, n - 1) - (n + 1) * b * std::pow(s, -(n + 2)));
      // a' s^n + b' s^-(n+1) = f ; n a' s^(n-1) - (n+1) b' s^-(n+2) = df.
      const double an = ((n + 1) * f / s + df) / ((2 * n + 1) * std::pow(s, n - 1));
      const double bn = (n * f / s - df) / ((2 * n + 1) * std::pow(s, -(n + 2)));
      const double scale = std::max(std::abs(an) * std::pow(s, n), std::abs(bn) * std::pow(s, -(n + 1)));
      a = an / scale; b = bn / scale; value /= scale;
    }
    // Layer 1 is b·(r^-(n+1) + (a/b) r^n): per unit r^-(n+1) coefficient the outer value
    // is value/b, in units RK^-(n+1) (ρ^n then in units RK^n).
    const double g = value / b / RK;
    const double fn1 = std::pow(rho / RK, n - 1);
    d_rho += g * n * fn1 / RK * P;
    d_u += g * fn1 * (rho / RK) * dP;
    const double Pn1 = ((2 * n + 1) * u * P - n * Pm1) / (n + 1);
    const double dPn1 = dPm1 + (2 * n + 1) * P;
    Pm1 = P; P = Pn1; dPm1 = dP; dP = dPn1;
  }
  const Eigen::Vector3d du = rho > 0 ? Eigen::Vector3d((rh - u * r0h) / rho) : Eigen::Vector3d::Zero();
  const Eigen::Vector3d grad = d_rho * r0h + d_u * du;
  return p.dot(grad) / (4 * M_PI * sigmas[0]);
}

#include "forward/stiffness.h"

// A smooth current dipole: uniform impressed current density over the tets whose
// centroid lies within `radius` of `centre`, scaled so that its moment is p. Outside a
// uniformly polarised ball the potential is exactly that of a point dipole at the ball's
// centre; with the discrete ball we use its volume centroid, which cancels the
// quadrupole term. Returns the rhs b_j = ∫ J·∇φ_j and sets `where` to that centroid.
inline Eigen::VectorXd ball_dipole_rhs(const ecgtwin::TetMesh& m, const Eigen::Vector3d& centre, double radius,
                                const Eigen::Vector3d& moment, Eigen::Vector3d& where) {
  std::vector<Eigen::Index> in;
  double vol_sum = 0;
  Eigen::Vector3d c_sum = Eigen::Vector3d::Zero();
  for (Eigen::Index t = 0; t < m.T.rows(); ++t) {
    Eigen::Vector3d c = Eigen::Vector3d::Zero();
    for (int a = 0; a < 4; ++a) c += m.V.row(m.T(t, a)).transpose() / 4;
    if ((c - centre).norm() > radius) continue;
    Eigen::Matrix<double, 4, 3> G;
    double vol;
    ecgtwin::tet_gradients(m.V.row(m.T(t, 0)).transpose(), m.V.row(m.T(t, 1)).transpose(),
                  m.V.row(m.T(t, 2)).transpose(), m.V.row(m.T(t, 3)).transpose(), G, vol);
    in.push_back(t);
    vol_sum += vol;
    c_sum += vol * c;
  }
  where = c_sum / vol_sum;
  const Eigen::Vector3d J = moment / vol_sum;
  Eigen::VectorXd b = Eigen::VectorXd::Zero(m.V.rows());
  for (const Eigen::Index t : in) {
    Eigen::Matrix<double, 4, 3> G;
    double vol;
    ecgtwin::tet_gradients(m.V.row(m.T(t, 0)).transpose(), m.V.row(m.T(t, 1)).transpose(),
                  m.V.row(m.T(t, 2)).transpose(), m.V.row(m.T(t, 3)).transpose(), G, vol);
    for (int a = 0; a < 4; ++a) b[m.T(t, a)] += vol * J.dot(G.row(a));
  }
  return b;
}

