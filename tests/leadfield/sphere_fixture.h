#pragma once
// Small helpers shared by the sphere verifications (sphere_dipole_test, amg_solver_test,
// concentric_shells_test):
// the nodes on the surface of a ball of radius R centred at the origin, and a constant
// isotropic conductivity.
#include "forward/stiffness.h"
#include "core/mesh.h"
#include "sphere_dipole.h"

#include <cmath>
#include <vector>

/// Ids of the nodes at distance R (within 1e-9 R) from the origin.
inline std::vector<int> sphere_surface_nodes(const ecgtwin::TetMesh& m, double R) {
  std::vector<int> s;
  for (Eigen::Index i = 0; i < m.V.rows(); ++i)
    if (std::abs(m.V.row(i).norm() - R) < 1e-9 * R) s.push_back(int(i));
  return s;
}

/// #T by 9 row-major tensors s·I (S/m).
inline ecgtwin::forward::Tensors isotropic(const ecgtwin::TetMesh& m, double s) {
  ecgtwin::forward::Tensors S = ecgtwin::forward::Tensors::Zero(m.T.rows(), 9);
  S.col(0).setConstant(s); S.col(4).setConstant(s); S.col(8).setConstant(s);
  return S;
}

/// Relative L2 error of the FEM potential phi on the surface nodes against an analytic
/// potential (a function of the node position), both sides mean-free.
template <class Analytic>
double surface_error(const ecgtwin::TetMesh& m, const std::vector<int>& surf, const Eigen::VectorXd& phi,
                     const Analytic& analytic) {
  Eigen::VectorXd a(surf.size()), h(surf.size());
  for (size_t i = 0; i < surf.size(); ++i) {
    a[i] = analytic(Eigen::Vector3d(m.V.row(surf[i]).transpose()));
    h[i] = phi[surf[i]];
  }
  a.array() -= a.mean();
  h.array() -= h.mean();
  return (h - a).norm() / a.norm();
}

/// surface_error against the dipole p at `where` in a homogeneous sphere
/// (sphere_dipole_potential).
inline double sphere_surface_error(const ecgtwin::TetMesh& m, const std::vector<int>& surf,
                                   const Eigen::VectorXd& phi, const Eigen::Vector3d& where,
                                   const Eigen::Vector3d& p, double R, double sigma) {
  return surface_error(m, surf, phi, [&](const Eigen::Vector3d& x) {
    return sphere_dipole_potential(x, where, p, R, sigma);
  });
}
