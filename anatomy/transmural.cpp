#include "anatomy/transmural.h"

#include "core/errors.h"

#include <cholmod.h>
#include <Eigen/Dense>
#include <memory>

namespace ecgtwin::anatomy {
namespace {

/// Gradients of the four P1 basis functions of tet t (rows), and the volume.
Eigen::Matrix<double, 4, 3> basis_gradients(const TetMesh& m, Eigen::Index t, double& vol) {
  Eigen::Matrix3d J;
  const Eigen::Vector3d p0 = m.V.row(m.T(t, 0));
  for (int k = 0; k < 3; ++k) J.col(k) = m.V.row(m.T(t, k + 1)).transpose() - p0;
  vol = std::abs(J.determinant()) / 6.0;
  const Eigen::Matrix3d Jit = J.inverse().transpose();
  Eigen::Matrix<double, 4, 3> G;
  G.row(1) = Jit.col(0).transpose();
  G.row(2) = Jit.col(1).transpose();
  G.row(3) = Jit.col(2).transpose();
  G.row(0) = -(G.row(1) + G.row(2) + G.row(3));
  return G;
}

struct Cholmod {
  cholmod_common c;
  Cholmod() { cholmod_l_start(&c); c.supernodal = CHOLMOD_SIMPLICIAL; c.print = 0; }
  ~Cholmod() { cholmod_l_finish(&c); }
};

} // namespace

Eigen::Vector3d tet_gradient(const TetMesh& m, Eigen::Index t, const Eigen::VectorXd& u) {
  double vol = 0;
  const auto G = basis_gradients(m, t, vol);
  Eigen::Vector3d g = Eigen::Vector3d::Zero();
  for (int k = 0; k < 4; ++k) g += u(m.T(t, k)) * G.row(k).transpose();
  return g;
}

Eigen::VectorXd transmural_coordinate(const TetMesh& m, const std::vector<bool>& wall,
                                      const std::vector<bool>& endo, const std::vector<bool>& epi) {
  const Eigen::Index nv = m.V.rows();
  Eigen::VectorXd phi = Eigen::VectorXd::Constant(nv, -1.0);
  std::vector<int> in_wall(static_cast<size_t>(nv), 0);
  for (Eigen::Index t = 0; t < m.T.rows(); ++t)
    if (wall[static_cast<size_t>(t)])
      for (int k = 0; k < 4; ++k) in_wall[static_cast<size_t>(m.T(t, k))] = 1;
  // Unknowns: wall nodes that are not Dirichlet nodes.
  std::vector<int> free_id(static_cast<size_t>(nv), -1);
  int nfree = 0;
  bool has_endo = false, has_epi = false;
  for (Eigen::Index v = 0; v < nv; ++v) {
    const auto i = static_cast<size_t>(v);
    if (!in_wall[i]) continue;
    if (endo[i]) { phi(v) = 0; has_endo = true; }
    else if (epi[i]) { phi(v) = 1; has_epi = true; }
    else free_id[i] = nfree++;
  }
  if (!has_endo || !has_epi)
    throw AlgorithmError("transmural coordinate: the heart wall has no endocardial or no epicardial node");
  if (nfree == 0) return phi;

  Cholmod cm;
  std::vector<long> ri, ci; // upper triangle triplets (row <= col)
  std::vector<double> vals;
  Eigen::VectorXd rhs = Eigen::VectorXd::Zero(nfree);
  for (Eigen::Index t = 0; t < m.T.rows(); ++t) {
    if (!wall[static_cast<size_t>(t)]) continue;
    double vol = 0;
    const auto G = basis_gradients(m, t, vol);
    const Eigen::Matrix4d Ke = vol * G * G.transpose();
    for (int a = 0; a < 4; ++a) {
      const int ia = free_id[static_cast<size_t>(m.T(t, a))];
      if (ia < 0) continue;
      for (int b = 0; b < 4; ++b) {
        const int ib = free_id[static_cast<size_t>(m.T(t, b))];
        if (ib < 0) rhs(ia) -= Ke(a, b) * phi(m.T(t, b));
        else if (ia <= ib) { ri.push_back(ia); ci.push_back(ib); vals.push_back(Ke(a, b)); }
      }
    }
  }
  cholmod_triplet* T = cholmod_l_allocate_triplet(static_cast<size_t>(nfree), static_cast<size_t>(nfree),
                                                   vals.size(), 1, CHOLMOD_REAL, &cm.c);
  std::copy(ri.begin(), ri.end(), static_cast<long*>(T->i));
  std::copy(ci.begin(), ci.end(), static_cast<long*>(T->j));
  std::copy(vals.begin(), vals.end(), static_cast<double*>(T->x));
  T->nnz = vals.size();
  cholmod_sparse* A = cholmod_l_triplet_to_sparse(T, vals.size(), &cm.c);
  cholmod_l_free_triplet(&T, &cm.c);
  cholmod_factor* L = cholmod_l_analyze(A, &cm.c);
  cholmod_l_factorize(A, L, &cm.c);
  const bool ok = cm.c.status == CHOLMOD_OK && L->minor == L->n;
  cholmod_dense* b = cholmod_l_zeros(static_cast<size_t>(nfree), 1, CHOLMOD_REAL, &cm.c);
  std::copy(rhs.data(), rhs.data() + nfree, static_cast<double*>(b->x));
  cholmod_dense* x = ok ? cholmod_l_solve(CHOLMOD_A, L, b, &cm.c) : nullptr;
  if (x) {
    const double* xv = static_cast<const double*>(x->x);
    for (Eigen::Index v = 0; v < nv; ++v)
      if (free_id[static_cast<size_t>(v)] >= 0)
        phi(v) = std::clamp(xv[free_id[static_cast<size_t>(v)]], 0.0, 1.0);
  }
  cholmod_l_free_dense(&x, &cm.c);
  cholmod_l_free_dense(&b, &cm.c);
  cholmod_l_free_factor(&L, &cm.c);
  cholmod_l_free_sparse(&A, &cm.c);
  if (!ok) throw AlgorithmError("transmural coordinate: CHOLMOD factorisation failed (is the wall connected to both surfaces?)");
  return phi;
}

} // namespace ecgtwin::anatomy
