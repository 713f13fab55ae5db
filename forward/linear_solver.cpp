#include "forward/linear_solver.h"

#include "forward/amg_module.h"
#include "forward/leadfield.h"
#include "core/errors.h"
#include "core/process.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <dlfcn.h>
#include <sstream>
#include <unistd.h>
#include <vector>

namespace ecgtwin::forward {
namespace {

// Memory of the AMG set-up and CG per non-zero of the stiffness matrix (the hypre copy
// of the grounded matrix, the hierarchy at operator complexity ~1.2 with one aggressive
// level, interpolation, CG vectors). The 1M-node block benchmark peaks at 3.98 GiB for
// 15M non-zeros, 285 bytes each including the assembly's triplets and K_i
// (docs/forward_leadfield.md); the solver's own share is about half. Used only to
// refuse, up front, a set-up that cannot fit.
constexpr double amg_bytes_per_nonzero = 150;

// The AMG module (forward/amg_module.h), opened once, on the first AMG set-up. Where it is
// looked for: $ECGTWIN_AMG_MODULE if set; beside the running program as installed
// (bin/../lib/ecgtwin/); the install prefix; the build tree. RTLD_GLOBAL because Open MPI
// opens its own components, which expect libmpi's symbols to be global.
#ifdef ECGTWIN_AMG_MODULE_FILE
std::vector<std::string> amg_module_candidates() {
  std::vector<std::string> paths;
  if (const char* given = std::getenv("ECGTWIN_AMG_MODULE")) return {given};
  char exe[4096];
  const ssize_t n = readlink("/proc/self/exe", exe, sizeof exe - 1);
  if (n > 0) {
    const std::string program(exe, size_t(n));
    paths.push_back(program.substr(0, program.rfind('/')) + "/" ECGTWIN_AMG_MODULE_FROM_BINDIR);
  }
  paths.push_back(ECGTWIN_AMG_MODULE_INSTALLED);
  paths.push_back(ECGTWIN_AMG_MODULE_BUILD_TREE);
  return paths;
}

const EcgtwinAmgModule& open_amg_module() {
  initialise_process(); // the MPI environment defaults and the exit handler
  static const EcgtwinAmgModule* module = [] {
    std::string tried;
    for (const std::string& path : amg_module_candidates()) {
      void* handle = dlopen(path.c_str(), RTLD_NOW | RTLD_GLOBAL);
      if (handle == nullptr) {
        const char* why = dlerror();
        tried += std::string(tried.empty() ? " " : "; ") + (why ? why : path + ": cannot open");
        continue;
      }
      auto entry = reinterpret_cast<EcgtwinAmgModuleEntry>(dlsym(handle, "ecgtwin_amg_module"));
      const EcgtwinAmgModule* m = entry ? entry() : nullptr;
      if (m == nullptr || m->abi_version != ecgtwin_amg_abi_version)
        throw AlgorithmError("AMG solver: " + path + " is not an AMG module of this ecgtwin version");
      at_process_exit(m->shutdown);
      return m;
    }
    throw AlgorithmError("AMG solver: cannot open the module " ECGTWIN_AMG_MODULE_FILE " (is ecgtwin fully "
                         "installed?):" + tried);
  }();
  return *module;
}
#else
const EcgtwinAmgModule& open_amg_module() {
  throw UsageError("the AMG solver is not available: ecgtwin was built without it (ECGTWIN_WITH_AMG=OFF); "
                   "use the CHOLMOD solver");
}
#endif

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
  const EcgtwinAmgModule* module = nullptr;
  void* solver = nullptr;
  SolverOptions options;
  ~Impl() {
    if (solver) module->destroy(solver);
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
  Impl& m = *impl_;
  m.module = &open_amg_module();
  m.options = o;
  const EcgtwinAmgMatrix matrix{G.rows(), G.outerIndexPtr(), G.innerIndexPtr(), G.valuePtr()};
  const EcgtwinAmgSettings settings{o.rel_tol, o.max_iterations, o.aggressive_levels};
  char error[256] = "";
  m.solver = m.module->create(&matrix, &settings, error, sizeof error);
  if (m.solver == nullptr) throw AlgorithmError(std::string("AMG solver: ") + error);
}

GroundedAmg::~GroundedAmg() = default;

Eigen::MatrixXd GroundedAmg::solve(const Eigen::MatrixXd& rhs) const {
  return solve_from(rhs, Eigen::MatrixXd::Zero(rhs.rows(), rhs.cols()));
}

Eigen::MatrixXd GroundedAmg::solve_from(const Eigen::MatrixXd& rhs, const Eigen::MatrixXd& guess) const {
  Impl& m = *impl_;
  if (rhs.rows() != size()) throw UsageError("AMG solve: right-hand side has " + std::to_string(rhs.rows()) +
                                             " rows, the system " + std::to_string(size()));
  if (guess.rows() != rhs.rows() || guess.cols() != rhs.cols())
    throw UsageError("AMG solve: the initial guess is not the right-hand side's shape");
  Eigen::VectorXd b(size()), x(size());
  Eigen::MatrixXd out(rhs.rows(), rhs.cols());
  last_iterations_ = 0;
  last_total_ = 0;
  for (Eigen::Index k = 0; k < rhs.cols(); ++k) {
    b = rhs.col(k);
    b[ground()] = 0;
    if (b.squaredNorm() == 0) {
      out.col(k).setZero();
      continue;
    }
    x = guess.col(k);
    x[ground()] = 0; // the grounded row is x = b = 0
    int it = 0;
    double rel = 0;
    m.module->solve(m.solver, b.data(), x.data(), &it, &rel);
    last_iterations_ = std::max(last_iterations_, it);
    last_total_ += it;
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

bool amg_solver_built() {
#ifdef ECGTWIN_AMG_MODULE_FILE
  return true;
#else
  return false;
#endif
}

std::unique_ptr<GroundedSolver> make_grounded_solver(const SparseMatrix& K, int ground, const SolverOptions& o) {
  const bool amg = o.kind == SolverKind::amg ||
                   (o.kind == SolverKind::automatic && amg_solver_built() && K.rows() >= o.amg_from_nodes);
  if (amg) return std::make_unique<GroundedAmg>(K, ground, o);
  return std::make_unique<GroundedCholesky>(K, ground, o.memory_limit_bytes);
}

} // namespace ecgtwin::forward
