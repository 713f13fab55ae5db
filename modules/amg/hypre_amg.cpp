// The AMG module (forward/amg_module.h): CG preconditioned by one BoomerAMG V-cycle on one
// process, with hypre and Open MPI linked here and nowhere else. forward/linear_solver.cpp
// opens this module on the first AMG set-up, so processes that never use AMG do not load
// hypre, MPI and their dependencies.
#include "forward/amg_module.h"

// The C API of MPI only (no C++ bindings, hence no libmpi_cxx to link).
#define OMPI_SKIP_MPICXX 1
#define MPICH_SKIP_MPICXX 1
#include <HYPRE.h>
#include <HYPRE_krylov.h>
#include <HYPRE_parcsr_ls.h>
#include <_hypre_parcsr_mv.h>
#include <mpi.h>

#include <cstdio>
#include <vector>

namespace {

bool started_here = false; // MPI and hypre were initialised by create()

struct Solver {
  HYPRE_IJMatrix A = nullptr;
  HYPRE_IJVector b = nullptr, x = nullptr;
  HYPRE_ParCSRMatrix parA = nullptr;
  HYPRE_ParVector parb = nullptr, parx = nullptr;
  HYPRE_Solver amg = nullptr, pcg = nullptr;
  HYPRE_BigInt rows = 0;
  ~Solver() {
    if (pcg) HYPRE_ParCSRPCGDestroy(pcg);
    if (amg) HYPRE_BoomerAMGDestroy(amg);
    if (x) HYPRE_IJVectorDestroy(x);
    if (b) HYPRE_IJVectorDestroy(b);
    if (A) HYPRE_IJMatrixDestroy(A);
  }
};

// hypre is built on MPI. One process needs no mpirun: MPI_Init starts a singleton (the
// Open MPI defaults that keep it to the self transport and quiet are set at process
// start-up, core/process.h).
const char* start_mpi() {
  int initialised = 0, finalised = 0;
  MPI_Initialized(&initialised);
  if (initialised) return nullptr;
  MPI_Finalized(&finalised);
  if (finalised) return "MPI was already finalised in this process";
  if (MPI_Init(nullptr, nullptr) != MPI_SUCCESS) return "MPI_Init failed (hypre needs MPI)";
  HYPRE_Init();
  started_here = true;
  return nullptr;
}

void set_matrix(Solver& s, const EcgtwinAmgMatrix& m) {
  const HYPRE_BigInt n = HYPRE_BigInt(m.rows);
  std::vector<HYPRE_Int> ncols(static_cast<size_t>(n));
  std::vector<HYPRE_BigInt> rows(static_cast<size_t>(n)), cols(m.columns, m.columns + m.row_starts[n]);
  for (HYPRE_BigInt r = 0; r < n; ++r) {
    rows[size_t(r)] = r;
    ncols[size_t(r)] = HYPRE_Int(m.row_starts[r + 1] - m.row_starts[r]);
  }
  HYPRE_IJMatrixCreate(MPI_COMM_WORLD, 0, n - 1, 0, n - 1, &s.A);
  HYPRE_IJMatrixSetObjectType(s.A, HYPRE_PARCSR);
  HYPRE_IJMatrixSetRowSizes(s.A, ncols.data());
  HYPRE_IJMatrixInitialize(s.A);
  HYPRE_IJMatrixSetValues(s.A, HYPRE_Int(n), ncols.data(), rows.data(), cols.data(), m.values);
  HYPRE_IJMatrixAssemble(s.A);
  HYPRE_IJMatrixGetObject(s.A, reinterpret_cast<void**>(&s.parA));
  for (HYPRE_IJVector* v : {&s.b, &s.x}) {
    HYPRE_IJVectorCreate(MPI_COMM_WORLD, 0, n - 1, v);
    HYPRE_IJVectorSetObjectType(*v, HYPRE_PARCSR);
    HYPRE_IJVectorInitialize(*v);
    HYPRE_IJVectorAssemble(*v);
  }
  HYPRE_IJVectorGetObject(s.b, reinterpret_cast<void**>(&s.parb));
  HYPRE_IJVectorGetObject(s.x, reinterpret_cast<void**>(&s.parx));
  s.rows = n;
}

// HMIS coarsening, strength threshold 0.25, extended+i interpolation truncated to 4,
// symmetric Gauss-Seidel: the settings measured best on 3-D P1 (docs/forward_leadfield.md).
bool set_up_solver(Solver& s, const EcgtwinAmgSettings& o) {
  HYPRE_BoomerAMGCreate(&s.amg);
  HYPRE_BoomerAMGSetCoarsenType(s.amg, 10);    // HMIS
  HYPRE_BoomerAMGSetInterpType(s.amg, 6);      // extended+i
  HYPRE_BoomerAMGSetPMaxElmts(s.amg, 4);       // interpolation truncation
  HYPRE_BoomerAMGSetStrongThreshold(s.amg, 0.25);
  HYPRE_BoomerAMGSetRelaxType(s.amg, 6);       // symmetric Gauss-Seidel (one process)
  HYPRE_BoomerAMGSetNumSweeps(s.amg, 1);
  HYPRE_BoomerAMGSetAggNumLevels(s.amg, o.aggressive_levels);
  HYPRE_BoomerAMGSetMaxIter(s.amg, 1);         // one V-cycle per CG step
  HYPRE_BoomerAMGSetTol(s.amg, 0.0);
  HYPRE_BoomerAMGSetPrintLevel(s.amg, 0);
  HYPRE_ParCSRPCGCreate(MPI_COMM_WORLD, &s.pcg);
  HYPRE_PCGSetTol(s.pcg, o.rel_tol);
  HYPRE_PCGSetAbsoluteTol(s.pcg, 0.0);
  HYPRE_PCGSetTwoNorm(s.pcg, 1);
  HYPRE_PCGSetMaxIter(s.pcg, o.max_iterations);
  HYPRE_PCGSetPrintLevel(s.pcg, 0);
  HYPRE_PCGSetLogging(s.pcg, 1);
  HYPRE_PCGSetPrecond(s.pcg, reinterpret_cast<HYPRE_PtrToSolverFcn>(HYPRE_BoomerAMGSolve),
                      reinterpret_cast<HYPRE_PtrToSolverFcn>(HYPRE_BoomerAMGSetup), s.amg);
  if (HYPRE_ParCSRPCGSetup(s.pcg, s.parA, s.parb, s.parx) != 0) {
    HYPRE_ClearAllErrors();
    return false;
  }
  return true;
}

void* create(const EcgtwinAmgMatrix* m, const EcgtwinAmgSettings* o, char* error, std::size_t size) {
  if (const char* why = start_mpi()) {
    std::snprintf(error, size, "%s", why);
    return nullptr;
  }
  auto* s = new Solver;
  set_matrix(*s, *m);
  if (!set_up_solver(*s, *o)) {
    delete s;
    std::snprintf(error, size, "BoomerAMG set-up failed");
    return nullptr;
  }
  return s;
}

void solve(void* solver, const double* b, double* x, int* iterations, double* relative_residual) {
  Solver& s = *static_cast<Solver*>(solver);
  double* bd = hypre_VectorData(hypre_ParVectorLocalVector(reinterpret_cast<hypre_ParVector*>(s.parb)));
  double* xd = hypre_VectorData(hypre_ParVectorLocalVector(reinterpret_cast<hypre_ParVector*>(s.parx)));
  for (HYPRE_BigInt i = 0; i < s.rows; ++i) {
    bd[i] = b[i];
    xd[i] = x[i];
  }
  HYPRE_ParCSRPCGSolve(s.pcg, s.parA, s.parb, s.parx);
  HYPRE_ClearAllErrors();
  HYPRE_Int it = 0;
  HYPRE_PCGGetNumIterations(s.pcg, &it);
  HYPRE_PCGGetFinalRelativeResidualNorm(s.pcg, relative_residual);
  *iterations = int(it);
  for (HYPRE_BigInt i = 0; i < s.rows; ++i) x[i] = xd[i];
}

void destroy(void* solver) { delete static_cast<Solver*>(solver); }

void shutdown() {
  int done = 0;
  MPI_Finalized(&done);
  if (!started_here || done) return;
  HYPRE_Finalize();
  MPI_Finalize();
}

const EcgtwinAmgModule module = {ecgtwin_amg_abi_version, create, solve, destroy, shutdown};

} // namespace

extern "C" __attribute__((visibility("default"))) const EcgtwinAmgModule* ecgtwin_amg_module() { return &module; }
