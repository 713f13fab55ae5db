#pragma once
/// The error and cost of the lead-field solver's shortcuts against the full solve, shared
/// by tests/leadfield/shortcuts_test.cpp (asserted bounds on generated models) and
/// bench/leadfield/bench_shortcuts.cpp (figures on larger and real models):
/// - a looser AMG-CG tolerance (rel_tol) than the tight solve;
/// - a warm start: a tissue removal's lead fields started from the reference model's
///   (same mesh, same electrodes, one tissue's conductivity changed).
/// The error is the one the study sees: the ECG φ(t) = W V_m(t) of each electrode (a
/// lead against the grounded reference electrode) for a synthetic activation, relative
/// L2 over time against the CHOLMOD solve of the same system.
#include "forward/conductivity.h"
#include "forward/lead_weights.h"
#include "forward/leadfield.h"
#include "forward/linear_solver.h"
#include "forward/stiffness.h"
#include "core/mesh.h"
#include "geometry/tag_table.h"

#include <algorithm>
#include <cmath>
#include <ctime>
#include <vector>

namespace ecgtwin::test {

/// The two stiffness matrices of a conductivity field: bulk K (σ_i + σ_e in the heart) and
/// intracellular K_i.
struct Stiffness {
  forward::SparseMatrix K, Ki;
};

inline Stiffness stiffness_of(const TetMesh& m, const TagTable& tags, const forward::Conductivities& c) {
  return {forward::assemble_stiffness(m.V, m.T, conductivity_tensors(m, tags, c, forward::HeartPart::bulk)),
          forward::assemble_stiffness(m.V, m.T, conductivity_tensors(m, tags, c, forward::HeartPart::intra))};
}

/// Nodes of the heart-muscle tets (myocardium, endocardium), sorted: the lead fields' own rule.
inline std::vector<int> heart_nodes(const TetMesh& m, const TagTable& tags) { return forward::heart_nodes_of(m, tags); }

/// Synthetic transmembrane potentials (#heart nodes by samples, mV, dt = 2 ms from 0):
/// a wave from `origin` at 0.6 mm/ms, upstroke over ~2 ms from -85 to +20 mV, and a
/// repolarisation whose time shortens away from the origin (APD 280 - 0.5 mm⁻¹·ms·d), so
/// that both QRS and T waves carry signal.
inline Eigen::MatrixXd synthetic_vm(const Points& V, const std::vector<int>& heart, const Eigen::Vector3d& origin,
                                    int samples = 250) {
  auto s = [](double x) { return 1.0 / (1.0 + std::exp(-x)); };
  Eigen::MatrixXd vm(Eigen::Index(heart.size()), samples);
  for (size_t h = 0; h < heart.size(); ++h) {
    const double d = (V.row(heart[h]).transpose() - origin).norm();
    const double act = d / 0.6, apd = 280.0 - 0.5 * d;
    for (int k = 0; k < samples; ++k) {
      const double t = 2.0 * k;
      vm(Eigen::Index(h), k) = -85.0 + 105.0 * s((t - act) / 0.7) * (1.0 - s((t - act - apd) / 12.0));
    }
  }
  return vm;
}

/// Unit right-hand sides at the electrode nodes (1 µA in; the ground row is ignored).
inline Eigen::MatrixXd electrode_rhs(Eigen::Index n, const std::vector<int>& electrodes) {
  Eigen::MatrixXd rhs = Eigen::MatrixXd::Zero(n, Eigen::Index(electrodes.size()));
  for (size_t e = 0; e < electrodes.size(); ++e) rhs(electrodes[e], Eigen::Index(e)) = 1.0;
  return rhs;
}

/// φ(t) per electrode (#electrodes by samples) from lead fields Z.
inline Eigen::MatrixXd ecg_of(const Eigen::MatrixXd& Z, const forward::SparseMatrix& Ki, const std::vector<int>& heart,
                              const Eigen::MatrixXd& vm) {
  return forward::lead_weights(Z, Ki, heart) * vm;
}

/// Relative L2 error over time of each lead of `ecg` against `full`; the grounded
/// electrode (a zero lead in both) is skipped.
inline std::vector<double> lead_rmse(const Eigen::MatrixXd& ecg, const Eigen::MatrixXd& full) {
  std::vector<double> out;
  for (Eigen::Index e = 0; e < full.rows(); ++e)
    if (full.row(e).norm() > 0) out.push_back((ecg.row(e) - full.row(e)).norm() / full.row(e).norm());
  return out;
}

inline double worst(const std::vector<double>& v) { return v.empty() ? 0.0 : *std::max_element(v.begin(), v.end()); }

inline double cpu_seconds() { return double(std::clock()) / CLOCKS_PER_SEC; }

/// One AMG solve of a shortcut: the lead fields, CG iterations (all columns) and CPU.
struct AmgRun {
  Eigen::MatrixXd Z;
  long iterations = 0;
  double setup_cpu_s = 0, solve_cpu_s = 0;
};

/// AMG set-up and solve of the electrodes' lead fields at `rel_tol`, from `guess` when it
/// is non-empty (a warm start), from 0 otherwise.
inline AmgRun amg_lead_fields(const forward::SparseMatrix& K, int ground, const std::vector<int>& electrodes, double rel_tol,
                              const Eigen::MatrixXd& guess = {}) {
  forward::SolverOptions o;
  o.kind = forward::SolverKind::amg;
  o.rel_tol = rel_tol;
  AmgRun run;
  const double t0 = cpu_seconds();
  const forward::GroundedAmg amg(K, ground, o);
  const double t1 = cpu_seconds();
  const Eigen::MatrixXd rhs = electrode_rhs(K.rows(), electrodes);
  run.Z = guess.size() ? amg.solve_from(rhs, guess) : amg.solve(rhs);
  run.solve_cpu_s = cpu_seconds() - t1;
  run.setup_cpu_s = t1 - t0;
  run.iterations = amg.last_total_iterations();
  return run;
}

} // namespace ecgtwin::test
