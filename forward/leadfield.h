#pragma once
/// Lead fields by reciprocity (docs/forward_leadfield.md). For electrode e, Z_e solves
/// -∇·(σ∇Z_e) = δ_e - δ_ref with insulated boundary, i.e. 1 µA in at e and out at the
/// reference node, where Z = 0 (grounding removes the pure-Neumann null space
/// explicitly). Then for any impressed current J_i: φ_e - φ_ref = ∫ ∇Z_e · J_i, and for
/// the bidomain source J_i = -σ_i ∇V_m: φ_e = -Z_eᵀ K_i V_m = W V_m.
#include "forward/linear_solver.h"

#include <Eigen/CholmodSupport>
#include <memory>
#include <vector>

namespace ecgtwin {

/// One sparse Cholesky factorisation (CHOLMOD supernodal, CHOLMOD's default ordering:
/// it picks METIS nested dissection on 3-D meshes) of K with node `ground` held at 0,
/// shared by every right-hand side of the model.
class GroundedCholesky final : public GroundedSolver {
public:
  /// Throws AlgorithmError if K is not positive definite once grounded (e.g. the mesh has
  /// a part not connected to the ground node, or a tissue with zero conductivity).
  GroundedCholesky(const SparseMatrix& K, int ground);
  /// Solves for #V by k right-hand sides (µA per node; the ground row is ignored).
  /// Returns potentials in mV, 0 at the ground node.
  Eigen::MatrixXd solve(const Eigen::MatrixXd& rhs) const override;
  std::string name() const override { return "cholmod"; }

private:
  std::unique_ptr<Eigen::CholmodSupernodalLLT<SparseMatrix>> llt_;
};

/// #V by #E lead fields, column e for electrode node electrodes[e] (mV per µA). The
/// ground node's column is 0. Throws UsageError on an out-of-range node.
Eigen::MatrixXd lead_fields(const GroundedSolver& solver, const std::vector<int>& electrodes);

/// Lead weights W (#E by #H) with φ = W V_m, V_m given on `heart_nodes` (mV in, mV out):
/// W = -Zᵀ K_i restricted to the heart nodes' columns. K_i is the intracellular
/// stiffness (zero outside the heart).
Eigen::MatrixXd lead_weights(const Eigen::MatrixXd& Z, const SparseMatrix& Ki,
                             const std::vector<int>& heart_nodes);

/// Right-hand side of a current dipole p (µA·mm) at point r0 inside tet `t`:
/// b_j = p · ∇φ_j (the weak form of ∇·(σ∇φ) = ∇·J_i with J_i = p δ(x - r0)).
Eigen::VectorXd dipole_rhs(const Points& V, const Tets& T, Eigen::Index t, const Eigen::Vector3d& p);

/// The tet containing point x (brute force, for tests and single queries), or -1.
Eigen::Index find_tet(const Points& V, const Tets& T, const Eigen::Vector3d& x);

} // namespace ecgtwin
