#pragma once
/// Lead fields by reciprocity (docs/forward_leadfield.md). For electrode e, Z_e solves
/// -∇·(σ∇Z_e) = δ_e - δ_ref with insulated boundary, i.e. 1 µA in at e and out at the
/// reference node, where Z = 0 (grounding removes the pure-Neumann null space
/// explicitly). Then for any impressed current J_i: φ_e - φ_ref = ∫ ∇Z_e · J_i, and for
/// the bidomain source J_i = -σ_i ∇V_m: φ_e = -Z_eᵀ K_i V_m = W V_m.
#include "forward/linear_solver.h"

#include <cstdint>
#include <memory>
#include <vector>

namespace ecgtwin::forward {

/// Bytes of memory a solver may use when SolverOptions::memory_limit_bytes is 0: the
/// system's available memory (MemAvailable of /proc/meminfo), bounded by the cgroup's
/// memory.max when one is set; 0 if neither can be read (no limit is then applied).
double available_memory_bytes();

/// A solver's estimated peak (bytes) against `limit_bytes` (0: available_memory_bytes()).
/// Throws AlgorithmError with both figures and `advice` if the estimate exceeds it, so
/// that a model too large is refused before the allocation instead of being killed.
void check_memory_estimate(const std::string& solver, double estimate_bytes, double limit_bytes,
                           const std::string& advice);

/// One sparse Cholesky factorisation (CHOLMOD supernodal through its 64-bit interface,
/// CHOLMOD's default ordering: it picks METIS nested dissection on 3-D meshes) of K with
/// node `ground` held at 0, shared by every right-hand side of the model. The symbolic
/// analysis gives the factor's exact size before any numeric work: a factor that does
/// not fit the memory limit is refused then (AlgorithmError with the estimate).
class GroundedCholesky final : public GroundedSolver {
public:
  /// Throws AlgorithmError if K is not positive definite once grounded (e.g. the mesh has
  /// a part not connected to the ground node, or a tissue with zero conductivity), if the
  /// factor would exceed `memory_limit_bytes` (0: available_memory_bytes()) or if CHOLMOD
  /// runs out of memory or size.
  GroundedCholesky(const SparseMatrix& K, int ground, double memory_limit_bytes = 0);
  ~GroundedCholesky() override;
  /// Solves for #V by k right-hand sides (µA per node; the ground row is ignored).
  /// Returns potentials in mV, 0 at the ground node.
  Eigen::MatrixXd solve(const Eigen::MatrixXd& rhs) const override;
  std::string name() const override { return "cholmod"; }
  double factor_bytes() const { return factor_bytes_; } ///< the estimate checked against the limit

private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  double factor_bytes_ = 0;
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

} // namespace ecgtwin::forward
