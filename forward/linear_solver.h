#pragma once
/// Solvers of the grounded stiffness system behind one interface: a sparse direct
/// Cholesky (CHOLMOD, leadfield.h) for small and medium models, and conjugate gradients
/// preconditioned by algebraic multigrid (hypre BoomerAMG) for large ones, where the
/// Cholesky factor of a 3-D mesh grows as N^(4/3) in memory and N² in work.
/// Both hold node `ground` at 0 and take the same right-hand sides (µA per node, the
/// ground row ignored); potentials come back in mV. See docs/forward_leadfield.md.
#include "forward/stiffness.h"

#include <memory>
#include <string>

namespace ecgtwin::forward {

enum class SolverKind { automatic, cholmod, amg };

struct SolverOptions {
  SolverKind kind = SolverKind::automatic;
  /// automatic: AMG from this many nodes on, CHOLMOD below (the measured crossover, in
  /// CPU time, of set-up + 9 solves on block models: docs/forward_leadfield.md).
  Eigen::Index amg_from_nodes = 100000;
  /// AMG: each right-hand side stops at ‖r‖₂ ≤ rel_tol ‖b‖₂. Chosen from the ECG: at
  /// 1e-8 every lead of the 12-lead ECG is within 2e-7 (relative L2) of the direct
  /// solve's, 4 decades below the discretisation error, for 18 % fewer CG iterations than
  /// 1e-10 (docs/forward_leadfield.md, *Shortcuts*). Verifications against CHOLMOD to
  /// 1e-8 relative on W pass 1e-10.
  double rel_tol = 1e-8;
  int max_iterations = 300; ///< AMG: CG iterations per right-hand side before AlgorithmError
  /// AMG: levels of aggressive coarsening. 1 halves set-up time and memory; CG needs
  /// about twice the iterations but each is half as costly (docs/forward_leadfield.md).
  int aggressive_levels = 1;
  /// Refuse (AlgorithmError, before allocating) a set-up whose estimated peak exceeds
  /// this many bytes; 0: the memory available (available_memory_bytes(), leadfield.h).
  double memory_limit_bytes = 0;
};

/// "auto", "cholmod" or "amg"; throws UsageError otherwise.
SolverKind parse_solver_kind(const std::string& name);
std::string solver_kind_name(SolverKind kind);

/// A solver of K x = b with x[ground] = 0, set up once for many right-hand sides.
class GroundedSolver {
public:
  virtual ~GroundedSolver() = default;
  /// #V by k right-hand sides (µA per node; the ground row is ignored) to #V by k
  /// potentials (mV, 0 at the ground node). Deterministic: columns are solved one by one
  /// in order, the same on any thread count.
  virtual Eigen::MatrixXd solve(const Eigen::MatrixXd& rhs) const = 0;
  virtual std::string name() const = 0; ///< "cholmod" or "amg"
  int ground() const { return ground_; }
  Eigen::Index size() const { return n_; }

protected:
  GroundedSolver(int ground, Eigen::Index n) : ground_(ground), n_(n) {}

private:
  int ground_;
  Eigen::Index n_;
};

/// K with the ground node's row and column dropped and a 1 on its diagonal; full
/// (both triangles) or lower triangle only. Throws UsageError if ground is out of range.
SparseMatrix grounded_matrix(const SparseMatrix& K, int ground, bool lower_only);

/// CG with one BoomerAMG V-cycle as preconditioner (HMIS coarsening, strength threshold
/// 0.25, extended+i interpolation truncated to 4, symmetric Gauss-Seidel), one process.
/// hypre and MPI live in a module opened on the first set-up (forward/amg_module.h); it
/// starts MPI itself (MPI_Init if not yet initialised, finalised at exit through
/// core/process.h), so no mpirun is needed. Throws UsageError if this build has no
/// AMG solver (ECGTWIN_WITH_AMG=OFF), AlgorithmError if its module cannot be opened.
class GroundedAmg final : public GroundedSolver {
public:
  /// Throws AlgorithmError if a node is not connected to the ground node through
  /// non-zero conductances (K would be singular once grounded).
  GroundedAmg(const SparseMatrix& K, int ground, const SolverOptions& options = {});
  ~GroundedAmg() override;
  /// Throws AlgorithmError naming the column if CG does not reach rel_tol.
  Eigen::MatrixXd solve(const Eigen::MatrixXd& rhs) const override;
  /// As solve(), each column started from the same column of `guess` (#V by k; its
  /// ground row is ignored) instead of 0: a warm start from a nearby system's solution.
  /// CG stops at the same ‖r‖₂ ≤ rel_tol ‖b‖₂, so the result's accuracy does not depend
  /// on the guess, only the iterations do (docs/forward_leadfield.md, *Shortcuts*).
  Eigen::MatrixXd solve_from(const Eigen::MatrixXd& rhs, const Eigen::MatrixXd& guess) const;
  std::string name() const override { return "amg"; }
  int last_iterations() const { return last_iterations_; } ///< most CG iterations of a column of the last solve
  long last_total_iterations() const { return last_total_; } ///< CG iterations over all columns of the last solve

private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  mutable int last_iterations_ = 0;
  mutable long last_total_ = 0;
};

/// Whether this build has the AMG solver (CMake option ECGTWIN_WITH_AMG, default ON).
bool amg_solver_built();

/// CHOLMOD or AMG by options.kind (automatic: by #V against amg_from_nodes; always
/// CHOLMOD in a build without AMG).
std::unique_ptr<GroundedSolver> make_grounded_solver(const SparseMatrix& K, int ground,
                                                     const SolverOptions& options = {});

} // namespace ecgtwin::forward
