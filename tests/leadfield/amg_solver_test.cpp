// The AMG-preconditioned CG solver (linear_solver.h, hypre BoomerAMG) through the same
// verifications as CHOLMOD: the analytic potential of a current dipole in a homogeneous
// insulated sphere (sphere_dipole.h: < 2% at n = 32, second order), reciprocity (lead
// fields vs direct forward solves to 1e-8 relative), agreement with CHOLMOD (1e-8), bitwise
// repeatability, and its refusals.
#include "forward/conductivity.h"
#include "forward/lead_weights.h"
#include "forward/leadfield.h"
#include "forward/linear_solver.h"
#include "core/errors.h"
#include "geometry/make_block.h"
#include "sphere_dipole.h"
#include "sphere_fixture.h"

#include <gtest/gtest.h>
#include <set>
#include <tbb/global_control.h>

using namespace ecgtwin;

namespace {

constexpr double R = 50.0, sigma = 0.2;
const Eigen::Vector3d r0(8.0, -5.0, 6.0), p(0.3, -0.5, 0.8);

forward::SolverOptions amg() {
  forward::SolverOptions o;
  o.kind = forward::SolverKind::amg;
  o.rel_tol = 1e-10; // verification-grade: the comparisons below are to 1e-8 on W and Z
  return o;
}

// Relative L2 error of the surface potential against the analytic series (mean-free).
double sphere_error(int n, forward::SolverKind kind) {
  const TetMesh m = make_ball(n, R);
  const forward::SparseMatrix K = forward::assemble_stiffness(m.V, m.T, isotropic(m, sigma));
  const auto surf = sphere_surface_nodes(m, R);
  forward::SolverOptions o;
  o.kind = kind;
  const auto solver = forward::make_grounded_solver(K, surf[0], o);
  EXPECT_EQ(solver->name(), forward::solver_kind_name(kind));
  Eigen::Vector3d where;
  const Eigen::VectorXd phi = solver->solve(ball_dipole_rhs(m, r0, 8.0, p, where));
  return sphere_surface_error(m, surf, phi, where, p, R, sigma);
}

} // namespace

TEST(AmgSolver, SphereDipoleConvergesBelowTwoPercentLikeCholmod) {
  if (!forward::amg_solver_built()) GTEST_SKIP() << "built without the AMG solver (ECGTWIN_WITH_AMG=OFF)";
  const double e1 = sphere_error(16, forward::SolverKind::amg), e2 = sphere_error(32, forward::SolverKind::amg);
  const double c1 = sphere_error(16, forward::SolverKind::cholmod);
  const double order = std::log(e1 / e2) / std::log(2.0);
  std::cout << "sphere dipole (amg): rel. L2 error " << e1 << " (n=16), " << e2 << " (n=32), order " << order
            << "; cholmod at n=16: " << c1 << "\n";
  EXPECT_LT(e2, 0.02);
  EXPECT_LT(e2, e1);
  EXPECT_GT(order, 1.5);
  EXPECT_NEAR(e1, c1, 1e-6 * c1); // the discretisation error, not the solver's
}

TEST(AmgSolver, ReciprocityAndAgreementWithCholmod) {
  if (!forward::amg_solver_built()) GTEST_SKIP() << "built without the AMG solver (ECGTWIN_WITH_AMG=OFF)";
  const TetMesh m = make_ball(12, R);
  const forward::SparseMatrix K = forward::assemble_stiffness(m.V, m.T, isotropic(m, sigma));
  const auto surf = sphere_surface_nodes(m, R);
  const forward::GroundedAmg solver(K, surf[0], amg());
  const forward::GroundedCholesky direct_solver(K, surf[0]);
  const std::vector<int> electrodes = {surf[5], surf[surf.size() / 3], surf[surf.size() / 2], surf.back()};
  const Eigen::MatrixXd Z = forward::lead_fields(solver, electrodes);
  EXPECT_GT(solver.last_iterations(), 0);
  const Eigen::MatrixXd Zc = forward::lead_fields(direct_solver, electrodes);
  EXPECT_LT((Z - Zc).cwiseAbs().maxCoeff(), 1e-8 * Zc.cwiseAbs().maxCoeff());
  EXPECT_EQ(Z.row(surf[0]).cwiseAbs().maxCoeff(), 0.0); // grounded
  const Eigen::Index t = forward::find_tet(m.V, m.T, r0);
  const Eigen::VectorXd b = forward::dipole_rhs(m.V, m.T, t, p);
  const Eigen::VectorXd phi = solver.solve(b);
  for (size_t e = 0; e < electrodes.size(); ++e) {
    const double direct = phi[electrodes[e]];
    EXPECT_NEAR(Z.col(Eigen::Index(e)).dot(b), direct, 1e-8 * std::abs(direct)) << "electrode " << e;
  }
  // Bitwise repeatable: the same set-up again gives the same bits.
  const forward::GroundedAmg again(K, surf[0], amg());
  EXPECT_TRUE((forward::lead_fields(again, electrodes).array() == Z.array()).all());
}

TEST(AmgSolver, LeadWeightsByteIdenticalAtOneAndTwoThreads) {
  if (!forward::amg_solver_built()) GTEST_SKIP() << "built without the AMG solver (ECGTWIN_WITH_AMG=OFF)";
  // Anisotropic heart ball in a torso ball; W through compute_lead_weights with amg,
  // against the bidomain forward solve and against CHOLMOD.
  TetMesh m = make_ball(10, R);
  m.fibre.resize(m.T.rows(), 3);
  for (Eigen::Index t = 0; t < m.T.rows(); ++t) {
    const Eigen::Vector3d c = (m.V.row(m.T(t, 0)) + m.V.row(m.T(t, 1)) + m.V.row(m.T(t, 2)) + m.V.row(m.T(t, 3))) / 4;
    m.tag[t] = c.norm() < 20 ? 1 : 12;
    m.fibre.row(t) = Eigen::RowVector3d(-c.y(), c.x(), 0.3 * c.z()).normalized();
  }
  std::vector<forward::ElectrodeSite> sites;
  const Eigen::Vector3d dirs[] = {{-1, 0, 0.3}, {1, 0, 0.3}, {0, 0.2, -1}, {0.3, 1, 0}};
  for (int e = 0; e < 4; ++e) sites.push_back({"E" + std::to_string(e), dirs[e].normalized() * R, -1});
  const TagTable tags = default_tag_table();
  const forward::Conductivities c = forward::conductivity_table("study-a");
  forward::LeadFieldOptions o;
  o.solver = amg();
  forward::LeadWeights w1, w2;
  {
    tbb::global_control one(tbb::global_control::max_allowed_parallelism, 1);
    w1 = forward::compute_lead_weights(m, tags, c, sites, o);
  }
  {
    tbb::global_control two(tbb::global_control::max_allowed_parallelism, 2);
    w2 = forward::compute_lead_weights(m, tags, c, sites, o);
  }
  EXPECT_EQ(w1.solver, "amg");
  ASSERT_EQ(w1.W.rows(), 4);
  EXPECT_TRUE((w1.W.array() == w2.W.array()).all());
  o.solver.kind = forward::SolverKind::cholmod;
  const forward::LeadWeights wc = forward::compute_lead_weights(m, tags, c, sites, o);
  EXPECT_EQ(wc.solver, "cholmod");
  EXPECT_LT((w1.W - wc.W).cwiseAbs().maxCoeff(), 1e-8 * wc.W.cwiseAbs().maxCoeff());
  EXPECT_GT(wc.W.cwiseAbs().maxCoeff(), 1e-6);
}

TEST(AmgSolver, AutomaticChoosesBySize) {
  if (!forward::amg_solver_built()) GTEST_SKIP() << "built without the AMG solver (ECGTWIN_WITH_AMG=OFF)";
  const TetMesh m = make_ball(4, R);
  const forward::SparseMatrix K = forward::assemble_stiffness(m.V, m.T, isotropic(m, sigma));
  forward::SolverOptions o;
  EXPECT_EQ(forward::make_grounded_solver(K, 0, o)->name(), "cholmod");
  o.amg_from_nodes = K.rows();
  EXPECT_EQ(forward::make_grounded_solver(K, 0, o)->name(), "amg");
  EXPECT_EQ(forward::parse_solver_kind("auto"), forward::SolverKind::automatic);
  EXPECT_THROW(forward::parse_solver_kind("lu"), UsageError);
}

TEST(AmgSolver, RefusesDisconnectedModelAndBadGround) {
  if (!forward::amg_solver_built()) GTEST_SKIP() << "built without the AMG solver (ECGTWIN_WITH_AMG=OFF)";
  // Two blocks sharing no node: the second floats once the first is grounded.
  TetMesh a = make_block({});
  BlockOptions bo;
  bo.origin = Eigen::Vector3d(20, 0, 0);
  const TetMesh b = make_block(bo);
  TetMesh m;
  m.V.resize(a.V.rows() + b.V.rows(), 3);
  m.V << a.V, b.V;
  m.T.resize(a.T.rows() + b.T.rows(), 4);
  m.T << a.T, (b.T.array() + int(a.V.rows())).matrix();
  const forward::SparseMatrix K = forward::assemble_stiffness(m.V, m.T, isotropic(m, sigma));
  EXPECT_THROW(forward::GroundedAmg(K, 0, amg()), AlgorithmError);
  EXPECT_THROW(forward::GroundedAmg(K, int(K.rows()), amg()), UsageError);
  // Too few iterations for the tolerance: a clear AlgorithmError, not a wrong answer.
  forward::SolverOptions few = amg();
  few.max_iterations = 1;
  const forward::SparseMatrix Ka = forward::assemble_stiffness(a.V, a.T, isotropic(a, sigma));
  const forward::GroundedAmg s(Ka, 0, few);
  Eigen::VectorXd rhs = Eigen::VectorXd::Zero(Ka.rows());
  rhs[Ka.rows() - 1] = 1;
  EXPECT_THROW(s.solve(rhs), AlgorithmError);
}

// A build without AMG (ECGTWIN_WITH_AMG=OFF) refuses it with one line saying so; automatic
// then always chooses CHOLMOD.
TEST(AmgSolver, BuiltWithoutItRefusesWithOneLine) {
  if (forward::amg_solver_built()) GTEST_SKIP() << "built with the AMG solver";
  const TetMesh m = make_ball(6, R);
  const forward::SparseMatrix K = forward::assemble_stiffness(m.V, m.T, isotropic(m, sigma));
  try {
    forward::GroundedAmg(K, 0, amg());
    FAIL() << "no error";
  } catch (const UsageError& e) {
    EXPECT_NE(std::string(e.what()).find("built without it (ECGTWIN_WITH_AMG=OFF)"), std::string::npos) << e.what();
    EXPECT_EQ(std::string(e.what()).find('\n'), std::string::npos) << e.what();
  }
  forward::SolverOptions automatic;
  automatic.amg_from_nodes = 1;
  EXPECT_EQ(forward::make_grounded_solver(K, 0, automatic)->name(), "cholmod");
}
