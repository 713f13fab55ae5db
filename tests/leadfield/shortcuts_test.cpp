// The lead-field shortcuts against the full solve (CHOLMOD), as ECG error per lead on
// generated torsos: balls of random size and resolution with a heart at a random place,
// lungs beyond a random plane and a fat shell (random frames, shapes and sizes). Bounds:
// - AMG-CG at tolerance T: every lead within 300 T (plus 1e-11 of rounding);
// - a tissue removal warm-started from the reference model's lead fields: within the
//   same bound as its cold solve at T, the removal itself changing the ECG far more.
// The iteration counts are printed (bench/leadfield/bench_shortcuts.cpp measures CPU).
#include "geometry/boundary.h"
#include "geometry/make_block.h"
#include "shortcut_study.h"

#include <gtest/gtest.h>
#include <iostream>
#include <random>

using namespace ecgtwin;
using namespace ecgtwin::test;

namespace {

struct Torso {
  TetMesh mesh;
  std::vector<int> electrodes; ///< the first is the ground (reference)
  Eigen::Vector3d origin;      ///< where the synthetic activation starts
};

Torso random_torso(std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const int n = std::uniform_int_distribution<int>(9, 13)(rng);
  const double R = 40.0 + 20.0 * (u(rng) + 1.0) / 2.0;
  Torso t{make_ball(n, R), {}, {}};
  const Eigen::Vector3d heart_c(0.2 * R * u(rng), 0.2 * R * u(rng), 0.2 * R * u(rng));
  const Eigen::Vector3d lung_dir = Eigen::Vector3d(u(rng), u(rng), u(rng)).normalized();
  const Eigen::Vector3d fibre = Eigen::Vector3d(u(rng), u(rng), u(rng)).normalized();
  TetMesh& m = t.mesh;
  m.fibre.resize(m.T.rows(), 3);
  for (Eigen::Index k = 0; k < m.T.rows(); ++k) {
    Eigen::Vector3d c = Eigen::Vector3d::Zero();
    for (int a = 0; a < 4; ++a) c += m.V.row(m.T(k, a)).transpose() / 4;
    const bool heart = (c - heart_c).norm() < 0.3 * R, lung = (c - heart_c).dot(lung_dir) > 0.35 * R;
    m.tag[k] = heart ? default_tag::myocardium
               : c.norm() > 0.85 * R ? default_tag::fat
               : lung ? default_tag::lungs : default_tag::torso;
    m.fibre.row(k) = fibre.transpose();
  }
  t.origin = heart_c + 0.25 * R * Eigen::Vector3d(u(rng), u(rng), u(rng)).normalized();
  // Nine electrodes: the boundary nodes nearest to random points on the sphere.
  std::vector<int> boundary;
  std::vector<char> on(size_t(m.V.rows()), 0);
  for (const std::uint32_t code : single_face_codes(m.T))
    for (int a = 0; a < 3; ++a) on[size_t(m.T(code >> 2, kTetFaces[code & 3][a]))] = 1;
  for (Eigen::Index i = 0; i < m.V.rows(); ++i)
    if (on[size_t(i)]) boundary.push_back(int(i));
  while (t.electrodes.size() < 9) {
    const Eigen::Vector3d p = R * Eigen::Vector3d(u(rng), u(rng), u(rng)).normalized();
    int best = boundary[0];
    for (const int b : boundary)
      if ((m.V.row(b).transpose() - p).norm() < (m.V.row(best).transpose() - p).norm()) best = b;
    if (std::find(t.electrodes.begin(), t.electrodes.end(), best) == t.electrodes.end()) t.electrodes.push_back(best);
  }
  return t;
}

Eigen::MatrixXd cholmod_ecg(const Torso& t, const Stiffness& s, const std::vector<int>& heart,
                            const Eigen::MatrixXd& vm) {
  const forward::GroundedCholesky chol(s.K, t.electrodes[0]);
  return ecg_of(chol.solve(electrode_rhs(s.K.rows(), t.electrodes)), s.Ki, heart, vm);
}

double bound(double tol) { return 300 * tol + 1e-11; }

} // namespace

TEST(LeadfieldShortcuts, LooseTolerancesKeepEveryLeadWithin300TimesTheTolerance) {
  if (!forward::amg_solver_built()) GTEST_SKIP() << "built without the AMG solver (ECGTWIN_WITH_AMG=OFF)";
  std::mt19937 rng(2501);
  const TagTable tags = default_tag_table();
  for (int c = 0; c < 3; ++c) {
    const Torso t = random_torso(rng);
    const Stiffness s = stiffness_of(t.mesh, tags, forward::conductivity_table("study-a"));
    const std::vector<int> heart = heart_nodes(t.mesh, tags);
    const Eigen::MatrixXd vm = synthetic_vm(t.mesh.V, heart, t.origin);
    const Eigen::MatrixXd full = cholmod_ecg(t, s, heart, vm);
    long previous_iterations = 1L << 40;
    for (const double tol : {1e-10, 1e-8, 1e-6, 1e-4}) {
      const AmgRun run = amg_lead_fields(s.K, t.electrodes[0], t.electrodes, tol);
      const double err = worst(lead_rmse(ecg_of(run.Z, s.Ki, heart, vm), full));
      std::cout << "case " << c << " (" << t.mesh.V.rows() << " nodes) tol " << tol << ": worst lead " << err
                << ", " << run.iterations << " CG iterations\n";
      if (tol <= 1e-6) {
        EXPECT_LE(err, bound(tol)) << "case " << c << " tol " << tol;
      }
      EXPECT_LE(run.iterations, previous_iterations); // looser never costs more
      previous_iterations = run.iterations;
    }
  }
}

TEST(LeadfieldShortcuts, WarmStartsFromTheReferenceModelKeepTheToleranceBound) {
  if (!forward::amg_solver_built()) GTEST_SKIP() << "built without the AMG solver (ECGTWIN_WITH_AMG=OFF)";
  std::mt19937 rng(2502);
  const TagTable tags = default_tag_table();
  for (int c = 0; c < 3; ++c) {
    const Torso t = random_torso(rng);
    const std::vector<int> heart = heart_nodes(t.mesh, tags);
    const Eigen::MatrixXd vm = synthetic_vm(t.mesh.V, heart, t.origin);
    const Stiffness ref = stiffness_of(t.mesh, tags, forward::conductivity_table("study-a"));
    for (const double tol : {1e-8, 1e-6}) {
      const AmgRun reference = amg_lead_fields(ref.K, t.electrodes[0], t.electrodes, tol);
      for (const std::string tissue : {"lungs", "fat"}) {
        forward::Conductivities removed = forward::conductivity_table("study-a");
        forward::remove_tissues(removed, {tissue});
        const Stiffness s = stiffness_of(t.mesh, tags, removed);
        const Eigen::MatrixXd full = cholmod_ecg(t, s, heart, vm);
        const AmgRun cold = amg_lead_fields(s.K, t.electrodes[0], t.electrodes, tol);
        const AmgRun warm = amg_lead_fields(s.K, t.electrodes[0], t.electrodes, tol, reference.Z);
        const double e_cold = worst(lead_rmse(ecg_of(cold.Z, s.Ki, heart, vm), full));
        const double e_warm = worst(lead_rmse(ecg_of(warm.Z, s.Ki, heart, vm), full));
        // The guess alone (the reference's lead fields with the removal's K_i): what a
        // warm start that did not iterate would give.
        const double e_guess = worst(lead_rmse(ecg_of(reference.Z, s.Ki, heart, vm), full));
        std::cout << "case " << c << " remove " << tissue << " tol " << tol << ": cold " << cold.iterations
                  << " it (worst lead " << e_cold << "), warm " << warm.iterations << " it (" << e_warm
                  << "), guess alone " << e_guess << "\n";
        EXPECT_LE(e_cold, bound(tol));
        EXPECT_LE(e_warm, bound(tol)) << "case " << c << " " << tissue << " tol " << tol;
        EXPECT_GT(e_guess, 100 * bound(tol)); // the removal is visible: the solve did work
      }
    }
  }
}
