// Solvers out of room: CHOLMOD (64-bit interface) and AMG estimate their memory before the
// numeric work and refuse, with the estimate, a set-up over the memory limit; under the
// limit they solve as before. Random grounds and limits around the estimate.
#include "forward/conductivity.h"
#include "forward/leadfield.h"
#include "forward/linear_solver.h"
#include "core/errors.h"
#include "ball_fixture.h"

#include <gtest/gtest.h>

#include <random>

using namespace ecgtwin;

namespace {

forward::SparseMatrix ball_stiffness(const TetMesh& m) {
  return forward::assemble_stiffness(m.V, m.T, conductivity_tensors(m, default_tag_table(), forward::conductivity_table("study-a"),
                                                           forward::HeartPart::bulk));
}

std::string refusal(const forward::SparseMatrix& K, int ground, const forward::SolverOptions& o) {
  try {
    forward::make_grounded_solver(K, ground, o);
  } catch (const AlgorithmError& e) {
    return e.what();
  }
  return "";
}

} // namespace

TEST(SolverRoom, CholmodRefusesAFactorOverTheLimitWithItsEstimate) {
  const TetMesh m = test::heart_in_ball(20, Eigen::RowVector3d(1, 0, 0));
  const forward::SparseMatrix K = ball_stiffness(m);
  std::mt19937 rng(7);
  const int ground = int(std::uniform_int_distribution<Eigen::Index>(0, K.rows() - 1)(rng));
  const forward::GroundedCholesky fits(K, ground, 1e12);
  const double need = fits.factor_bytes();
  // The factor holds at least the grounded matrix's lower triangle (8 bytes a value).
  EXPECT_GT(need, 8.0 * double(K.nonZeros() + K.rows()) / 2);
  forward::SolverOptions o;
  o.kind = forward::SolverKind::cholmod;
  o.memory_limit_bytes = need * 0.9;
  const std::string msg = refusal(K, ground, o);
  EXPECT_NE(msg.find("CHOLMOD"), std::string::npos) << msg;
  EXPECT_NE(msg.find("needs an estimated"), std::string::npos) << msg;
  EXPECT_NE(msg.find("memory limit"), std::string::npos) << msg;
  EXPECT_EQ(msg.find('\n'), std::string::npos) << msg;
  o.memory_limit_bytes = need * 1.1;
  EXPECT_EQ(refusal(K, ground, o), "");
  // The 64-bit factor solves the grounded system: K x = b off the ground row.
  Eigen::MatrixXd b = Eigen::MatrixXd::Zero(K.rows(), 2);
  b(5, 0) = 1, b(K.rows() - 3, 0) = -1, b(9, 1) = 2;
  const Eigen::MatrixXd x = fits.solve(b);
  Eigen::MatrixXd r = K * x - b;
  r.row(ground).setZero();
  b.row(ground).setZero();
  EXPECT_LT(r.cwiseAbs().maxCoeff(), 1e-9 * b.cwiseAbs().maxCoeff() * K.cwiseAbs().sum() / double(K.rows()));
  EXPECT_EQ(x.row(ground).cwiseAbs().maxCoeff(), 0.0);
  EXPECT_EQ(fits.solve(Eigen::MatrixXd(K.rows(), 0)).cols(), 0);
}

TEST(SolverRoom, AmgRefusesASetUpOverTheLimit) {
  if (!forward::amg_solver_built()) GTEST_SKIP() << "built without the AMG solver (ECGTWIN_WITH_AMG=OFF)";
  const TetMesh m = test::heart_in_ball(15, Eigen::RowVector3d(0, 1, 0));
  const forward::SparseMatrix K = ball_stiffness(m);
  forward::SolverOptions o;
  o.kind = forward::SolverKind::amg;
  o.memory_limit_bytes = double(K.nonZeros()); // 1 byte a non-zero
  const std::string msg = refusal(K, 0, o);
  EXPECT_NE(msg.find("AMG"), std::string::npos) << msg;
  EXPECT_NE(msg.find("needs an estimated"), std::string::npos) << msg;
  o.memory_limit_bytes = 0; // the memory available: this small model fits
  EXPECT_EQ(refusal(K, 0, o), "");
}

TEST(SolverRoom, AvailableMemoryIsReadOnLinux) {
  const double avail = forward::available_memory_bytes();
  EXPECT_GT(avail, 1e6);      // more than a megabyte is free on any machine running tests
  EXPECT_LT(avail, 1e15);     // and less than a petabyte
  // A limit of 0 means that figure: a model needing more than it is refused.
  EXPECT_THROW(forward::check_memory_estimate("X", 2 * avail, 0, ""), AlgorithmError);
  EXPECT_NO_THROW(forward::check_memory_estimate("X", avail / 2, 0, ""));
}
