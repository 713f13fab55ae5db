// The column-by-column assembly against Eigen's setFromTriplets on the same tets' triplets
// (the assembly it replaced), bit for bit, on generated meshes: random sizes, jittered
// points, tets in random order, random SPD tensors, tissues with zero tensors.
#include "forward/stiffness.h"
#include "core/errors.h"
#include "geometry/make_block.h"

#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <algorithm>
#include <cstring>
#include <numeric>
#include <random>

using namespace ecgtwin;

namespace {

forward::SparseMatrix triplet_assembly(const Points& V, const Tets& T, const forward::Tensors& S) {
  std::vector<Eigen::Triplet<double>> trip;
  for (Eigen::Index t = 0; t < T.rows(); ++t) {
    Eigen::Matrix<double, 4, 3> G;
    double vol;
    tet_gradients(V.row(T(t, 0)).transpose(), V.row(T(t, 1)).transpose(), V.row(T(t, 2)).transpose(),
                  V.row(T(t, 3)).transpose(), G, vol);
    Eigen::Matrix3d s;
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b) s(a, b) = S(t, 3 * a + b);
    const Eigen::Matrix4d Ke = std::abs(vol) * G * s * G.transpose();
    for (int a = 0; a < 4; ++a)
      for (int b = 0; b < 4; ++b) trip.emplace_back(T(t, a), T(t, b), Ke(a, b));
  }
  forward::SparseMatrix K(V.rows(), V.rows());
  K.setFromTriplets(trip.begin(), trip.end());
  return K;
}

bool bitwise_equal(const forward::SparseMatrix& a, const forward::SparseMatrix& b) {
  return a.rows() == b.rows() && a.cols() == b.cols() && a.nonZeros() == b.nonZeros() && a.isCompressed() &&
         b.isCompressed() &&
         std::memcmp(a.outerIndexPtr(), b.outerIndexPtr(), sizeof(int) * size_t(a.cols() + 1)) == 0 &&
         std::memcmp(a.innerIndexPtr(), b.innerIndexPtr(), sizeof(int) * size_t(a.nonZeros())) == 0 &&
         std::memcmp(a.valuePtr(), b.valuePtr(), sizeof(double) * size_t(a.nonZeros())) == 0;
}

struct Case {
  TetMesh m;
  forward::Tensors S;
};

/// A block of random size and spacing, points jittered by up to 15 % of a spacing, tets
/// shuffled, an anisotropic SPD tensor per tet, a zero tensor on a random `zero_share`.
Case random_case(std::mt19937& rng, double zero_share) {
  std::uniform_int_distribution<int> n(2, 9);
  std::uniform_real_distribution<double> u(0, 1);
  BlockOptions bo;
  bo.nx = n(rng), bo.ny = n(rng), bo.nz = n(rng);
  bo.size = Eigen::Vector3d(10 + 40 * u(rng), 10 + 40 * u(rng), 10 + 40 * u(rng));
  Case c{make_block(bo), {}};
  const double h = std::min({bo.size.x() / bo.nx, bo.size.y() / bo.ny, bo.size.z() / bo.nz});
  for (Eigen::Index i = 0; i < c.m.V.rows(); ++i)
    c.m.V.row(i) += 0.15 * h * Eigen::RowVector3d(u(rng) - 0.5, u(rng) - 0.5, u(rng) - 0.5);
  std::vector<Eigen::Index> order(size_t(c.m.T.rows()));
  std::iota(order.begin(), order.end(), 0);
  std::shuffle(order.begin(), order.end(), rng);
  const Tets T = c.m.T;
  for (size_t k = 0; k < order.size(); ++k) c.m.T.row(Eigen::Index(k)) = T.row(order[k]);
  c.S.resize(c.m.T.rows(), 9);
  for (Eigen::Index t = 0; t < c.m.T.rows(); ++t) {
    const Eigen::Vector3d f = Eigen::Vector3d(u(rng) - 0.5, u(rng) - 0.5, u(rng) - 0.5).normalized();
    Eigen::Matrix3d s = (0.01 + u(rng)) * Eigen::Matrix3d::Identity() + u(rng) * f * f.transpose();
    if (u(rng) < zero_share) s.setZero();
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b) c.S(t, 3 * a + b) = s(a, b);
  }
  return c;
}

} // namespace

TEST(Stiffness, BitForBitTheTripletAssembly) {
  std::mt19937 rng(25);
  for (int k = 0; k < 8; ++k) {
    const Case c = random_case(rng, 0.2);
    const forward::SparseMatrix ref = triplet_assembly(c.m.V, c.m.T, c.S);
    for (const int threads : {1, 2}) {
      tbb::global_control limit(tbb::global_control::max_allowed_parallelism, size_t(threads));
      const forward::SparseMatrix K = forward::assemble_stiffness(c.m.V, c.m.T, c.S);
      EXPECT_TRUE(bitwise_equal(K, ref)) << "case " << k << ", " << threads << " threads, " << c.m.T.rows() << " tets";
    }
    // The check can fail: the same tets summed in another order differ in some entry.
    Tets reversed = c.m.T.colwise().reverse();
    forward::Tensors Sr = c.S.colwise().reverse();
    EXPECT_FALSE(bitwise_equal(triplet_assembly(c.m.V, reversed, Sr), ref)) << "case " << k;
    EXPECT_LT((triplet_assembly(c.m.V, reversed, Sr) - ref).norm(), 1e-12 * ref.norm());
  }
}

TEST(Stiffness, NonzeroTetsOnlyGiveTheSameProducts) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int k = 0; k < 8; ++k) {
    const Case c = random_case(rng, 0.6);
    const forward::SparseMatrix full = forward::assemble_stiffness(c.m.V, c.m.T, c.S);
    const forward::SparseMatrix part = forward::assemble_stiffness_nonzero(c.m.V, c.m.T, c.S);
    EXPECT_LT(part.nonZeros(), full.nonZeros()) << "case " << k;
    Eigen::MatrixXd Z(c.m.V.rows(), 3);
    for (Eigen::Index i = 0; i < Z.size(); ++i) Z.data()[i] = u(rng);
    Z.col(2).setConstant(-85.0); // a resting potential: constant, negative (0 · it is -0.0)
    const Eigen::MatrixXd a = full * Z, b = part * Z;
    EXPECT_EQ(std::memcmp(a.data(), b.data(), sizeof(double) * size_t(a.size())), 0) << "case " << k;
    EXPECT_GT(a.col(0).norm(), 0);
  }
}

TEST(Stiffness, InvertedTetIsNamed) {
  BlockOptions bo;
  TetMesh m = make_block(bo);
  std::swap(m.T(5, 0), m.T(5, 1));
  const forward::Tensors S = forward::Tensors::Constant(m.T.rows(), 9, 0.0);
  try {
    forward::assemble_stiffness(m.V, m.T, S);
    FAIL() << "no error";
  } catch (const AlgorithmError& e) {
    EXPECT_NE(std::string(e.what()).find("tet 5 "), std::string::npos) << e.what();
  }
}
