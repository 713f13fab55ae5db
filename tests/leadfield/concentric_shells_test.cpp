// Verification against the analytic surface potential of a current dipole in three
// concentric spherical shells of different conductivity (de Munck 1988 / Zhang 1995
// series, sphere_dipole.h: shells_dipole_potential). The ball mesh (make_ball) maps the
// cube's |x|∞ levels onto spheres, so with 10 mm levels the interfaces at 30 and 40 mm
// are node-conforming polyhedra. Source: a uniformly polarised 8 mm ball in the inner
// layer (its outside field is exactly a point dipole's).
#include "forward/leadfield.h"
#include "geometry/make_block.h"
#include "sphere_dipole.h"
#include "sphere_fixture.h"

#include <gtest/gtest.h>
#include <iostream>

using namespace ecgtwin;

namespace {

const std::vector<double> radii = {30, 40, 50};     // mm
const std::vector<double> sigmas = {0.2, 0.04, 0.25}; // S/m: heart/blood, lung-like shell, torso
const Eigen::Vector3d r0(6.0, -4.0, 5.0), p(0.3, -0.5, 0.8);

double shells_error(int n) {
  TetMesh m = make_ball(n, radii.back());
  forward::Tensors S = forward::Tensors::Zero(m.T.rows(), 9);
  for (Eigen::Index t = 0; t < m.T.rows(); ++t) {
    double rmax = 0;
    for (int a = 0; a < 4; ++a) rmax = std::max(rmax, m.V.row(m.T(t, a)).norm());
    size_t l = 0;
    while (l + 1 < radii.size() && rmax > radii[l] + 1e-9) ++l;
    S(t, 0) = S(t, 4) = S(t, 8) = sigmas[l];
  }
  const forward::SparseMatrix K = forward::assemble_stiffness(m.V, m.T, S);
  std::vector<int> surf;
  for (Eigen::Index i = 0; i < m.V.rows(); ++i)
    if (std::abs(m.V.row(i).norm() - radii.back()) < 1e-9) surf.push_back(int(i));
  const forward::GroundedCholesky solver(K, surf[0]);
  Eigen::Vector3d where;
  const Eigen::VectorXd phi = solver.solve(ball_dipole_rhs(m, r0, 8.0, p, where));
  return surface_error(m, surf, phi, [&](const Eigen::Vector3d& x) {
    return shells_dipole_potential(x, where, p, radii, sigmas);
  });
}

} // namespace

TEST(ConcentricShells, SeriesReducesToHomogeneousSphere) {
  // Equal conductivities in every shell: the one-sphere formula.
  const std::vector<double> same = {0.2, 0.2, 0.2};
  for (const Eigen::Vector3d& r : {Eigen::Vector3d(0, 30, 40), Eigen::Vector3d(-50, 0, 0), Eigen::Vector3d(20, -20, 41.23)}) {
    const Eigen::Vector3d rs = r.normalized() * 50;
    EXPECT_NEAR(shells_dipole_potential(rs, r0, p, radii, same), sphere_dipole_potential(rs, r0, p, 50, 0.2),
                1e-10 * std::abs(sphere_dipole_potential(rs, r0, p, 50, 0.2)) + 1e-14);
  }
  // A poorly conducting middle shell changes the surface potential (so the test can fail).
  const Eigen::Vector3d rs(0, 30, 40);
  EXPECT_GT(std::abs(shells_dipole_potential(rs, r0, p, radii, sigmas) - sphere_dipole_potential(rs, r0, p, 50, 0.2)),
            0.05 * std::abs(sphere_dipole_potential(rs, r0, p, 50, 0.2)));
}

TEST(ConcentricShells, SurfacePotentialConvergesBelowTwoPercent) {
  const double e1 = shells_error(20), e2 = shells_error(40);
  const double order = std::log(e1 / e2) / std::log(2.0);
  RecordProperty("error_h5", std::to_string(e1));
  RecordProperty("error_h2.5", std::to_string(e2));
  std::cout << "concentric shells: rel. L2 error " << e1 << " (h = 5 mm), " << e2 << " (h = 2.5 mm), order " << order
            << "\n";
  EXPECT_LT(e2, 0.02);
  EXPECT_GT(order, 1.5);
}
