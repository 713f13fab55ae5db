#include "forward/leadfield.h"

#include "geometry/errors.h"

namespace ecgtwin {

GroundedCholesky::GroundedCholesky(const SparseMatrix& K, int ground) : GroundedSolver(ground, K.rows()) {
  const SparseMatrix L = grounded_matrix(K, ground, true);
  llt_ = std::make_unique<Eigen::CholmodSupernodalLLT<SparseMatrix>>();
  llt_->compute(L.selfadjointView<Eigen::Lower>());
  if (llt_->info() != Eigen::Success)
    throw AlgorithmError("stiffness matrix is not positive definite once grounded: is every part of the "
                         "mesh connected and every conductivity positive?");
}

Eigen::MatrixXd GroundedCholesky::solve(const Eigen::MatrixXd& rhs) const {
  Eigen::MatrixXd b = rhs;
  b.row(ground()).setZero();
  Eigen::MatrixXd x = llt_->solve(b);
  if (llt_->info() != Eigen::Success) throw AlgorithmError("CHOLMOD solve failed");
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

} // namespace ecgtwin
