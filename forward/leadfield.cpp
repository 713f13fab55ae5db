#include "forward/leadfield.h"

#include "core/parse_number.h"
#include "core/errors.h"

#include <cholmod.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>

namespace ecgtwin::forward {

namespace {

double read_number_after(const std::string& path, const std::string& key) {
  std::ifstream in(path);
  std::string word;
  while (in >> word)
    if (key.empty() || word == key) {
      if (!key.empty() && !(in >> word)) break;
      return parse_double(word).value_or(-1);
    }
  return -1;
}

std::string gib(double bytes) {
  char buf[32];
  if (bytes >= 1073741824.0) std::snprintf(buf, sizeof buf, "%.2f GiB", bytes / 1073741824.0);
  else std::snprintf(buf, sizeof buf, "%.1f MiB", bytes / 1048576.0);
  return buf;
}

} // namespace

double available_memory_bytes() {
  const double avail_kib = read_number_after("/proc/meminfo", "MemAvailable:");
  double avail = avail_kib > 0 ? avail_kib * 1024 : 0;
  // cgroup v2: memory.max is "max" (no limit, not a number) or bytes.
  const double cg_max = read_number_after("/sys/fs/cgroup/memory.max", "");
  const double cg_used = read_number_after("/sys/fs/cgroup/memory.current", "");
  if (cg_max > 0) {
    const double room = std::max(0.0, cg_max - std::max(0.0, cg_used));
    avail = avail > 0 ? std::min(avail, room) : room;
  }
  return avail;
}

void check_memory_estimate(const std::string& solver, double estimate, double limit, const std::string& advice) {
  const bool configured = limit > 0;
  if (!configured) limit = available_memory_bytes();
  if (!(limit > 0) || estimate <= limit) return;
  throw AlgorithmError(solver + " needs an estimated " + gib(estimate) + ", more than the " + gib(limit) +
                       (configured ? " of the memory limit" : " of memory available") +
                       (advice.empty() ? "" : "; " + advice));
}

// CHOLMOD's 64-bit interface (cholmod_l_*): its indices do not overflow at 2^31 entries.
// Its messages are silenced (print = 0): every failure is read from the status instead.
struct GroundedCholesky::Impl {
  cholmod_common cm;
  cholmod_factor* L = nullptr;
  Impl() {
    cholmod_l_start(&cm);
    cm.print = 0;
    cm.error_handler = nullptr;
    cm.final_asis = 1;
    cm.supernodal = CHOLMOD_SUPERNODAL;
  }
  ~Impl() {
    if (L) cholmod_l_free_factor(&L, &cm);
    cholmod_l_finish(&cm);
  }
  std::string status() const {
    switch (cm.status) {
    case CHOLMOD_OUT_OF_MEMORY: return "out of memory";
    case CHOLMOD_TOO_LARGE: return "problem too large";
    case CHOLMOD_NOT_POSDEF: return "not positive definite";
    default: return "status " + std::to_string(cm.status);
    }
  }
};

GroundedCholesky::GroundedCholesky(const SparseMatrix& K, int ground, double memory_limit_bytes)
    : GroundedSolver(ground, K.rows()), impl_(std::make_unique<Impl>()) {
  const SparseMatrix G = grounded_matrix(K, ground, true);
  std::vector<SuiteSparse_long> colptr(G.outerIndexPtr(), G.outerIndexPtr() + G.cols() + 1);
  std::vector<SuiteSparse_long> rowind(G.innerIndexPtr(), G.innerIndexPtr() + G.nonZeros());
  cholmod_sparse A{};
  A.nrow = A.ncol = size_t(G.rows());
  A.nzmax = size_t(G.nonZeros());
  A.p = colptr.data();
  A.i = rowind.data();
  A.x = const_cast<double*>(G.valuePtr());
  A.stype = -1; // lower triangle stored
  A.itype = CHOLMOD_LONG;
  A.xtype = CHOLMOD_REAL;
  A.dtype = CHOLMOD_DOUBLE;
  A.sorted = 1;
  A.packed = 1;
  Impl& m = *impl_;
  m.L = cholmod_l_analyze(&A, &m.cm);
  if (!m.L || m.cm.status < CHOLMOD_OK)
    throw AlgorithmError("CHOLMOD could not analyse the " + std::to_string(G.rows()) + "-node system (" +
                         m.status() + "); use the AMG solver");
  // The numeric factor (values and row indices of the supernodes), the largest update
  // matrix, CHOLMOD's permuted copy of A and its per-node workspace.
  const double n = double(G.rows()), nnz = double(G.nonZeros());
  factor_bytes_ = m.L->is_super ? 8.0 * (double(m.L->xsize) + double(m.L->ssize) + double(m.L->maxcsize))
                                : 16.0 * m.cm.lnz;
  factor_bytes_ += 16.0 * nnz + 96.0 * n;
  check_memory_estimate("CHOLMOD (Cholesky factor of " + std::to_string(G.rows()) + " nodes)", factor_bytes_,
                        memory_limit_bytes, "use the AMG solver");
  cholmod_l_factorize(&A, m.L, &m.cm);
  if (m.cm.status == CHOLMOD_NOT_POSDEF || (m.cm.status == CHOLMOD_OK && m.L->minor < m.L->n))
    throw AlgorithmError("stiffness matrix is not positive definite once grounded: is every part of the "
                         "mesh connected and every conductivity positive?");
  if (m.cm.status < CHOLMOD_OK)
    throw AlgorithmError("CHOLMOD could not factorise the " + std::to_string(G.rows()) + "-node system (" +
                         m.status() + "); use the AMG solver");
}

GroundedCholesky::~GroundedCholesky() = default;

Eigen::MatrixXd GroundedCholesky::solve(const Eigen::MatrixXd& rhs) const {
  if (rhs.rows() != size())
    throw UsageError("CHOLMOD solve: right-hand side has " + std::to_string(rhs.rows()) + " rows, the system " +
                     std::to_string(size()));
  if (rhs.cols() == 0) return Eigen::MatrixXd(rhs.rows(), 0);
  Eigen::MatrixXd b = rhs;
  b.row(ground()).setZero();
  Impl& m = *impl_;
  cholmod_dense B{};
  B.nrow = size_t(b.rows());
  B.ncol = size_t(b.cols());
  B.d = size_t(b.rows());
  B.nzmax = B.d * B.ncol;
  B.x = b.data();
  B.xtype = CHOLMOD_REAL;
  B.dtype = CHOLMOD_DOUBLE;
  cholmod_dense* X = cholmod_l_solve(CHOLMOD_A, m.L, &B, &m.cm);
  if (!X || m.cm.status < CHOLMOD_OK) {
    if (X) cholmod_l_free_dense(&X, &m.cm);
    throw AlgorithmError("CHOLMOD solve failed (" + m.status() + ")");
  }
  Eigen::MatrixXd x = Eigen::Map<const Eigen::MatrixXd, 0, Eigen::OuterStride<>>(
      static_cast<const double*>(X->x), b.rows(), b.cols(), Eigen::OuterStride<>(Eigen::Index(X->d)));
  cholmod_l_free_dense(&X, &m.cm);
  x.row(ground()).setZero();
  return x;
}

Eigen::MatrixXd lead_fields(const GroundedSolver& solver, const std::vector<int>& electrodes) {
  Eigen::MatrixXd rhs = Eigen::MatrixXd::Zero(solver.size(), Eigen::Index(electrodes.size()));
  for (size_t e = 0; e < electrodes.size(); ++e) {
    const int node = electrodes[e];
    if (node < 0 || node >= solver.size())
      throw UsageError("electrode node " + std::to_string(node) + " is out of range");
    rhs(node, Eigen::Index(e)) = 1.0;
  }
  return solver.solve(rhs);
}

Eigen::MatrixXd lead_weights(const Eigen::MatrixXd& Z, const SparseMatrix& Ki,
                             const std::vector<int>& heart_nodes) {
  // (Zᵀ K_i)ᵀ = K_i Z as K_i is symmetric.
  const Eigen::MatrixXd KZ = Ki * Z;
  Eigen::MatrixXd W(Z.cols(), Eigen::Index(heart_nodes.size()));
  for (size_t h = 0; h < heart_nodes.size(); ++h) W.col(Eigen::Index(h)) = -KZ.row(heart_nodes[h]).transpose();
  return W;
}

Eigen::VectorXd dipole_rhs(const Points& V, const Tets& T, Eigen::Index t, const Eigen::Vector3d& p) {
  Eigen::Matrix<double, 4, 3> G;
  double vol;
  tet_gradients(V.row(T(t, 0)).transpose(), V.row(T(t, 1)).transpose(), V.row(T(t, 2)).transpose(),
                V.row(T(t, 3)).transpose(), G, vol);
  Eigen::VectorXd b = Eigen::VectorXd::Zero(V.rows());
  for (int a = 0; a < 4; ++a) b[T(t, a)] += G.row(a).dot(p);
  return b;
}

Eigen::Index find_tet(const Points& V, const Tets& T, const Eigen::Vector3d& x) {
  for (Eigen::Index t = 0; t < T.rows(); ++t) {
    Eigen::Matrix<double, 4, 3> G;
    double vol;
    const Eigen::Vector3d x0 = V.row(T(t, 0)).transpose();
    tet_gradients(x0, V.row(T(t, 1)).transpose(), V.row(T(t, 2)).transpose(), V.row(T(t, 3)).transpose(), G,
                  vol);
    // Barycentric coordinates: λ_a = δ_a0 + ∇λ_a · (x - x0).
    bool inside = true;
    for (int a = 0; a < 4 && inside; ++a) {
      const double l = (a == 0 ? 1.0 : 0.0) + G.row(a).dot(x - x0);
      inside = l >= -1e-12;
    }
    if (inside) return t;
  }
  return -1;
}

} // namespace ecgtwin::forward
