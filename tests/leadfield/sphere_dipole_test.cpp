// Verification of the lead-field machinery against the analytic potential of a current
// dipole in a homogeneous insulated sphere (sphere_dipole.h), and reciprocity: lead
// fields and direct forward solves agree to 1e-8.
#include "forward/conductivity.h"
#include "forward/leadfield.h"
#include "geometry/make_block.h"
#include "sphere_dipole.h"
#include "sphere_fixture.h"

#include <gtest/gtest.h>
#include <set>

using namespace ecgtwin;

namespace {

constexpr double R = 50.0, sigma = 0.2;
const Eigen::Vector3d r0(8.0, -5.0, 6.0), p(0.3, -0.5, 0.8);

// Relative L2 error of the FEM surface potential (direct solve), both sides mean-free.
double sphere_error(int n) {
  const TetMesh m = make_ball(n, R);
  const forward::SparseMatrix K = forward::assemble_stiffness(m.V, m.T, isotropic(m, sigma));
  const auto surf = sphere_surface_nodes(m, R);
  const forward::GroundedCholesky solver(K, surf[0]);
  Eigen::Vector3d where;
  const Eigen::VectorXd phi = solver.solve(ball_dipole_rhs(m, r0, 8.0, p, where));
  return sphere_surface_error(m, surf, phi, where, p, R, sigma);
}

} // namespace

TEST(SphereDipole, AnalyticSeriesMatchesCentredLimit) {
  // Independent check of the series: a dipole very near the centre gives 3 p·r̂/(4πσR²).
  const Eigen::Vector3d r(0, 0.6 * R, 0.8 * R);
  const double v = sphere_dipole_potential(r, Eigen::Vector3d(1e-6, 0, 0), p, R, sigma);
  EXPECT_NEAR(v, 3 * p.dot(r / R) / (4 * M_PI * sigma * R * R), 1e-9);
}

TEST(SphereDipole, SurfacePotentialConvergesBelowTwoPercent) {
  const double e1 = sphere_error(16), e2 = sphere_error(32);
  const double order = std::log(e1 / e2) / std::log(2.0);
  RecordProperty("error_n16", std::to_string(e1));
  RecordProperty("error_n32", std::to_string(e2));
  std::cout << "sphere dipole: rel. L2 error " << e1 << " (n=16), " << e2 << " (n=32, h = 3.1 mm), order " << order << "\n";
  EXPECT_LT(e2, 0.02);
  EXPECT_LT(e2, e1);
  EXPECT_GT(order, 1.5); // P1 with a polyhedral boundary: second order expected
}

TEST(SphereDipole, ReciprocityLeadFieldsMatchDirectSolve) {
  const TetMesh m = make_ball(12, R);
  const forward::SparseMatrix K = forward::assemble_stiffness(m.V, m.T, isotropic(m, sigma));
  const auto surf = sphere_surface_nodes(m, R);
  const forward::GroundedCholesky solver(K, surf[0]);
  const std::vector<int> electrodes = {surf[5], surf[surf.size() / 3], surf[surf.size() / 2], surf.back()};
  const Eigen::MatrixXd Z = forward::lead_fields(solver, electrodes);
  const Eigen::Index t = forward::find_tet(m.V, m.T, r0);
  const Eigen::VectorXd phi = solver.solve(forward::dipole_rhs(m.V, m.T, t, p));
  const Eigen::VectorXd b = forward::dipole_rhs(m.V, m.T, t, p);
  for (size_t e = 0; e < electrodes.size(); ++e) {
    const double direct = phi[electrodes[e]];
    const double recip = Z.col(Eigen::Index(e)).dot(b); // = p · ∇Z_e(r0)
    EXPECT_NEAR(recip, direct, 1e-8 * std::abs(direct)) << "electrode " << e;
  }
}

TEST(SphereDipole, LeadWeightsReproduceBidomainForwardSolve) {
  // An anisotropic "heart" ball inside the sphere; V_m a smooth field on its nodes.
  TetMesh m = make_ball(10, R);
  m.fibre.resize(m.T.rows(), 3);
  TagTable tags;
  tags.tags = {{"myocardium", {1}}, {"torso", {2}}};
  for (Eigen::Index t = 0; t < m.T.rows(); ++t) {
    const Eigen::Vector3d c = (m.V.row(m.T(t, 0)) + m.V.row(m.T(t, 1)) + m.V.row(m.T(t, 2)) + m.V.row(m.T(t, 3))) / 4;
    m.tag[t] = c.norm() < 20 ? 1 : 2;
    m.fibre.row(t) = Eigen::RowVector3d(-c.y(), c.x(), 0.3 * c.z()).normalized();
  }
  forward::Conductivities c = forward::conductivity_table("study-a");
  const forward::SparseMatrix K = forward::assemble_stiffness(m.V, m.T, conductivity_tensors(m, tags, c, forward::HeartPart::bulk));
  const forward::SparseMatrix Ki = forward::assemble_stiffness(m.V, m.T, conductivity_tensors(m, tags, c, forward::HeartPart::intra));
  const auto surf = sphere_surface_nodes(m, R);
  const forward::GroundedCholesky solver(K, surf[0]);
  std::set<int> heart_set;
  for (Eigen::Index t = 0; t < m.T.rows(); ++t)
    if (m.tag[t] == 1) for (int a = 0; a < 4; ++a) heart_set.insert(m.T(t, a));
  const std::vector<int> heart(heart_set.begin(), heart_set.end());
  Eigen::VectorXd Vm_heart(heart.size()), Vm = Eigen::VectorXd::Zero(m.V.rows());
  for (size_t h = 0; h < heart.size(); ++h) {
    const Eigen::Vector3d x = m.V.row(heart[h]).transpose();
    Vm_heart[h] = Vm[heart[h]] = -85 + 100 / (1 + std::exp(-(x.x() + 0.5 * x.y()) / 3));
  }
  const std::vector<int> electrodes = {surf[3], surf[surf.size() / 4], surf[surf.size() / 2]};
  const Eigen::MatrixXd W = forward::lead_weights(forward::lead_fields(solver, electrodes), Ki, heart);
  const Eigen::VectorXd via_weights = W * Vm_heart;
  const Eigen::VectorXd direct = solver.solve(-(Ki * Vm));
  for (size_t e = 0; e < electrodes.size(); ++e)
    EXPECT_NEAR(via_weights[Eigen::Index(e)], direct[electrodes[e]], 1e-8 * direct.cwiseAbs().maxCoeff());
  EXPECT_GT(direct.cwiseAbs().maxCoeff(), 1e-3); // the source is not trivially zero
}
