#include "forward/linear_solver.h"

#include "forward/leadfield.h"
#include "geometry/errors.h"

// The C API of MPI only (no C++ bindings, hence no libmpi_cxx to link).
#define OMPI_SKIP_MPICXX 1
#define MPICH_SKIP_MPICXX 1
#include <HYPRE.h>
#include <HYPRE_krylov.h>
#include <HYPRE_parcsr_ls.h>
#include <_hypre_parcsr_mv.h>
#include <mpi.h>

#include <cmath>
#include <cstdlib>
#include <sstream>
#include <vector>

namespace ecgtwin {
namespace {

// Memory of the AMG set-up and CG per non-zero of the stiffness matrix (the hypre copy
// of the grounded matrix, the hierarchy at operator complexity ~1.2 with one aggressive
// level, interpolation, CG vectors). The 1M-node block benchmark peaks at 3.98 GiB for
// 15M non-zeros, 285 bytes each including the assembly's triplets and K_i
// (docs/forward_leadfield.md); the solver's own share is about half. Used only to
// refuse, up front, a set-up that cannot fit.
constexpr double amg_bytes_per_nonzero = 150;

// hypre is built on MPI. One process needs no mpirun: MPI_Init starts a singleton. The
// OpenMPI defaults below (only if the user has not set them) keep it to the self
// transport and quiet. MPI and hypre are finalised at exit, once.
void ensure_mpi() {
  int initialised = 0, finalised = 0;
  MPI_Initialized(&initialised);
  if (initialised) return;
  MPI_Finalized(&finalised);
  if (finalised) throw AlgorithmError("AMG solver: MPI was already finalised in this process");
  setenv("OMPI_MCA_btl", "self", 0);
  setenv("OMPI_MCA_btl_base_warn_component_unused", "0", 0);
  setenv("OMPI_MCA_mpi_warn_on_fork", "0", 0);
  // Open MPI's hwloc prints "[hwloc/linux] failed to find sysfs cpu topology" on stderr
  // where /sys is not mounted (containers, chroots); the topology is not used here.
  setenv("HWLOC_HIDE_ERRORS", "2", 0);
  if (MPI_Init(nullptr, nullptr) != MPI_SUCCESS) throw AlgorithmError("AMG solver: MPI_Init failed (hypre needs MPI)");
  HYPRE_Init();
  std::atexit([] {
    int done = 0;
    MPI_Finalized(&done);
    if (done) return;
    HYPRE_Finalize();
    MPI_Finalize();
  });
}

// Nodes not reached from `ground` through non-zero off-diagonal entries of K.
Eigen::Index unreached_nodes(const SparseMatrix& K, int ground) {
  std::vector<char> seen(size_t(K.rows()), 0);
  std::vector<int> stack = {ground};
  seen[size_t(ground)] = 1;
  Eigen::Index count = 1;
  while (!stack.empty()) {
    const int c = stack.back();
    stack.pop_back();
    for (SparseMatrix::InnerIterator it(K, c); it; ++it)
      if (it.value() != 0 && !seen[size_t(it.row())]) {
        seen[size_t(it.row())] = 1;
        ++count;
        stack.push_back(int(it.row()));
      }
  }
  return K.rows() - count;
}

} // namespace

SolverKind parse_solver_kind(const std::string& name) {
  if (name == "auto") return SolverKind::automatic;
  if (name == "cholmod") return SolverKind::cholmod;
  if (name == "amg") return SolverKind::amg;
  throw UsageError("unknown solver '" + name + "' (expected auto, cholmod or amg)");
}

std::string solver_kind_name(SolverKind kind) {
  return kind == SolverKind::cholmod ? "cholmod" : kind == SolverKind::amg ? "amg" : "auto";
}

SparseMatrix grounded_matrix(const SparseMatrix& K, int ground, bool lower_only) {
  if (ground < 0 || ground >= K.rows())
    throw UsageError("ground node " + std::to_string(ground) + " is out of range");
  std::vector<Eigen::Triplet<double>> trip;
  trip.reserve(static_cast<size_t>(K.nonZeros()));
  for (Eigen::Index c = 0; c < K.outerSize(); ++c)
    for (SparseMatrix::InnerIterator it(K, c); it; ++it)
      if (it.row() != ground && it.col() != ground && (!lower_only || it.row() >= it.col()))
        trip.emplace_back(int(it.row()), int(it.col()), it.value());
  trip.emplace_back(ground, ground, 1.0);
  SparseMatrix G(K.rows(), K.cols());
  G.setFromTriplets(trip.begin(), trip.end());
  return G;
}

struct GroundedAmg::Impl {
  HYPRE_IJMatrix A = nullptr;
  HYPRE_IJVector b = nullptr, x = nullptr;
  HYPRE_ParCSRMatrix parA = nullptr;
  HYPRE_ParVector parb = nullptr, parx = nullptr;
  HYPRE_Solver amg = nullptr, pcg = nullptr;
  SolverOptions options;
  ~Impl() {
    if (pcg) HYPRE_ParCSRPCGDestroy(pcg);
    if (amg) HYPRE_BoomerAMGDestroy(amg);
    if (x) HYPRE_IJVectorDestroy(x);
    if (b) HYPRE_IJVectorDestroy(b);
    if (A) HYPRE_IJMatrixDestroy(A);
  }
};

GroundedAmg::GroundedAmg(const SparseMatrix& K, int ground, const SolverOptions& o)
    : GroundedSolver(ground, K.rows()), impl_(std::make_unique<Impl>()) {
  SparseMatrix G = grounded_matrix(K, ground, false); // symmetric: column c is row c
  G.makeCompressed();
  if (const Eigen::Index lost = unreached_nodes(K, ground))
    throw AlgorithmError("stiffness matrix is not positive definite once grounded: " + std::to_string(lost) +
                         " nodes are not connected to the ground node (is every part of the mesh connected "
                         "and every conductivity positive?)");
  check_memory_estimate("AMG (BoomerAMG set-up of " + std::to_string(K.rows()) + " nodes)",
                        amg_bytes_per_nonzero * double(K.nonZeros()), o.memory_limit_bytes, "");
  ensure_mpi();
  Impl& m = *impl_;
  m.options = o;
  const HYPRE_BigInt n = HYPRE_BigInt(G.rows());
  std::vector<HYPRE_Int> ncols(static_cast<size_t>(n));
  std::vector<HYPRE_BigInt> rows(static_cast<size_t>(n)), cols(G.innerIndexPtr(), G.innerIndexPtr() + G.nonZeros());
  for (HYPRE_BigInt r = 0; r < n; ++r) {
    rows[size_t(r)] = r;
    ncols[size_t(r)] = HYPRE_Int(G.outerIndexPtr()[r + 1] - G.outerIndexPtr()[r]);
  }
  HYPRE_IJMatrixCreate(MPI_COMM_WORLD, 0, n - 1, 0, n - 1, &m.A);
  HYPRE_IJMatrixSetObjectType(m.A, HYPRE_PARCSR);
  HYPRE_IJMatrixSetRowSizes(m.A, ncols.data());
  HYPRE_IJMatrixInitialize(m.A);
  HYPRE_IJMatrixSetValues(m.A, HYPRE_Int(n), ncols.data(), rows.data(), cols.data(), G.valuePtr());
  HYPRE_IJMatrixAssemble(m.A);
  HYPRE_IJMatrixGetObject(m.A, reinterpret_cast<void**>(&m.parA));
  for (HYPRE_IJVector* v : {&m.b, &m.x}) {
    HYPRE_IJVectorCreate(MPI_COMM_WORLD, 0, n - 1, v);
    HYPRE_IJVectorSetObjectType(*v, HYPRE_PARCSR);
    HYPRE_IJVectorInitialize(*v);
    HYPRE_IJVectorAssemble(*v);
  }
  HYPRE_IJVectorGetObject(m.b, reinterpret_cast<void**>(&m.parb));
  HYPRE_IJVectorGetObject(m.x, reinterpret_cast<void**>(&m.parx));

  HYPRE_BoomerAMGCreate(&m.amg);
  HYPRE_BoomerAMGSetCoarsenType(m.amg, 10);    // HMIS
  HYPRE_BoomerAMGSetInterpType(m.amg, 6);      // extended+i
  HYPRE_BoomerAMGSetPMaxElmts(m.amg, 4);       // interpolation truncation
  HYPRE_BoomerAMGSetStrongThreshold(m.amg, 0.25); // measured best on 3-D P1 (docs)
  HYPRE_BoomerAMGSetRelaxType(m.amg, 6);       // symmetric Gauss-Seidel (one process)
  HYPRE_BoomerAMGSetNumSweeps(m.amg, 1);
  HYPRE_BoomerAMGSetAggNumLevels(m.amg, o.aggressive_levels);
  HYPRE_BoomerAMGSetMaxIter(m.amg, 1);         // one V-cycle per CG step
  HYPRE_BoomerAMGSetTol(m.amg, 0.0);
  HYPRE_BoomerAMGSetPrintLevel(m.amg, 0);
  HYPRE_ParCSRPCGCreate(MPI_COMM_WORLD, &m.pcg);
  HYPRE_PCGSetTol(m.pcg, o.rel_tol);
  HYPRE_PCGSetAbsoluteTol(m.pcg, 0.0);
  HYPRE_PCGSetTwoNorm(m.pcg, 1);
  HYPRE_PCGSetMaxIter(m.pcg, o.max_iterations);
  HYPRE_PCGSetPrintLevel(m.pcg, 0);
  HYPRE_PCGSetLogging(m.pcg, 1);
  HYPRE_PCGSetPrecond(m.pcg, reinterpret_cast<HYPRE_PtrToSolverFcn>(HYPRE_BoomerAMGSolve),
                      reinterpret_cast<HYPRE_PtrToSolverFcn>(HYPRE_BoomerAMGSetup), m.amg);
  if (HYPRE_ParCSRPCGSetup(m.pcg, m.parA, m.parb, m.parx) != 0) {
    HYPRE_ClearAllErrors();
    throw AlgorithmError("AMG solver: BoomerAMG set-up failed");
  }
}

GroundedAmg::~GroundedAmg() = default;

Eigen::MatrixXd GroundedAmg::solve(const Eigen::MatrixXd& rhs) const {
  Impl& m = *impl_;
  if (rhs.rows() != size()) throw UsageError("AMG solve: right-hand side has " + std::to_string(rhs.rows()) +
                                             " rows, the system " + std::to_string(size()));
  double* bd = hypre_VectorData(hypre_ParVectorLocalVector(reinterpret_cast<hypre_ParVector*>(m.parb)));
  double* xd = hypre_VectorData(hypre_ParVectorLocalVector(reinterpret_cast<hypre_ParVector*>(m.parx)));
  Eigen::Map<Eigen::VectorXd> b(bd, size()), x(xd, size());
  Eigen::MatrixXd out(rhs.rows(), rhs.cols());
  last_iterations_ = 0;
  for (Eigen::Index k = 0; k < rhs.cols(); ++k) {
    b = rhs.col(k);
    b[ground()] = 0;
    x.setZero();
    if (b.squaredNorm() == 0) {
      out.col(k).setZero();
      continue;
    }
    HYPRE_ParCSRPCGSolve(m.pcg, m.parA, m.parb, m.parx);
    HYPRE_ClearAllErrors();
    HYPRE_Int it = 0;
    double rel = 0;
    HYPRE_PCGGetNumIterations(m.pcg, &it);
    HYPRE_PCGGetFinalRelativeResidualNorm(m.pcg, &rel);
    last_iterations_ = std::max(last_iterations_, int(it));
    if (!(rel <= m.options.rel_tol) || !x.allFinite()) {
      std::ostringstream s;
      s << "AMG solver: CG did not converge on right-hand side " << k << " (relative residual " << rel
        << " after " << it << " iterations, tolerance " << m.options.rel_tol << ")";
      throw AlgorithmError(s.str());
    }
    out.col(k) = x;
    out(ground(), k) = 0;
  }
  return out;
}

std::unique_ptr<GroundedSolver> make_grounded_solver(const SparseMatrix& K, int ground, const SolverOptions& o) {
  const bool amg = o.kind == SolverKind::amg || (o.kind == SolverKind::automatic && K.rows() >= o.amg_from_nodes);
  if (amg) return std::make_unique<GroundedAmg>(K, ground, o);
  return std::make_unique<GroundedCholesky>(K, ground, o.memory_limit_bytes);
}

} // namespace ecgtwin
