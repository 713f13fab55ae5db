// Lead-field set-up and solves on a block "torso" of (n+1)³ nodes (n = 99: 1M nodes)
// whose central cube (a fraction of the nodes, default 0.5) is anisotropic heart
// muscle, the rest torso with two lung slabs, with each solver of the list in turn
// (set-up + 9 solves, CPU, wall and peak RSS after it; put amg first: the peak is the
// process's so far; one solver in memory at a time); after the first solver, the 600 ms
// ECG from the heart's lead weights, and in the same run the alternative of one forward solve per sample
// (K φ = −K_i V_m(t), in batches of `batch` samples per solve call as `ecgtwin bspm`
// does; `forward_batches` batches timed, the 601-sample total extrapolated). Prints JSON.
// usage: bench_leadfield [n=99] [heart_fraction=0.5] [forward_batches=1] [solvers=amg,cholmod] [batch=8]
//                        [amg_rel_tol: the SolverOptions default, 1e-8; docs/benchmarks.md used 1e-10]
#include "forward/ecg_simulation.h"
#include "forward/leadfield.h"
#include "forward/linear_solver.h"
#include "geometry/make_block.h"
#include "geometry/mesh_hash.h"

#include <nlohmann/json.hpp>
#include <tbb/global_control.h>

#include <chrono>
#include <cmath>
#include <iostream>
#include <numeric>
#include <set>

#include "process_usage.h"

using namespace ecgtwin;
using bench::cpu;
using bench::peak_gib;

namespace {
double now() { return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count(); }
} // namespace

int main(int argc, char** argv) {
  const int n = argc > 1 ? std::atoi(argv[1]) : 99;
  const double frac = argc > 2 ? std::atof(argv[2]) : 0.5;
  const int batches = argc > 3 ? std::atoi(argv[3]) : 1;
  const std::string solver_list = argc > 4 ? argv[4] : "amg,cholmod";
  const Eigen::Index B = argc > 5 ? std::atoi(argv[5]) : 8;
  const double rel_tol = argc > 6 ? std::atof(argv[6]) : forward::SolverOptions{}.rel_tol;
  std::vector<std::string> solvers;
  for (size_t a = 0, b; a <= solver_list.size(); a = b + 1) {
    b = solver_list.find(',', a);
    if (b == std::string::npos) b = solver_list.size();
    solvers.push_back(solver_list.substr(a, b - a));
  }
  const double L = 2.0 * n; // 2 mm spacing
  BlockOptions bo;
  bo.nx = bo.ny = bo.nz = n;
  bo.size = Eigen::Vector3d(L, L, L);
  TetMesh m = make_block(bo);
  const double half = 0.5 * L * std::cbrt(frac); // half-width of the heart cube
  const Eigen::Vector3d c(L / 2, L / 2, L / 2);
  m.fibre.resize(m.T.rows(), 3);
  for (Eigen::Index t = 0; t < m.T.rows(); ++t) {
    Eigen::Vector3d x = Eigen::Vector3d::Zero();
    for (int a = 0; a < 4; ++a) x += m.V.row(m.T(t, a)).transpose() / 4;
    const Eigen::Vector3d d = x - c;
    const bool heart = d.cwiseAbs().maxCoeff() < half;
    m.tag[t] = heart ? 1 : (std::abs(d.x()) > 0.8 * L / 2 && std::abs(d.z()) < L / 4 ? 7 : 12);
    const double a = std::atan2(d.y(), d.x()) + d.z() / L;
    m.fibre.row(t) = Eigen::RowVector3d(-std::sin(a), std::cos(a), 0.3).normalized();
  }
  const TagTable tags = default_tag_table();
  const forward::Conductivities cond = forward::conductivity_table("study-a");
  nlohmann::json out;
  out["units"] = {{"time", "s"}, {"memory", "GiB"}};
  out["nodes"] = m.V.rows();
  out["tets"] = m.T.rows();

  double w0 = now(), c0 = cpu();
  const forward::SparseMatrix K = forward::assemble_stiffness(m.V, m.T, conductivity_tensors(m, tags, cond, forward::HeartPart::bulk));
  const forward::SparseMatrix Ki = forward::assemble_stiffness(m.V, m.T, conductivity_tensors(m, tags, cond, forward::HeartPart::intra));
  out["assembly"] = {{"wall", now() - w0}, {"cpu", cpu() - c0}};
  // Nine electrodes on the faces of the block (surface nodes).
  auto node_at = [&](double x, double y, double z) {
    Eigen::Index i;
    (m.V.rowwise() - Eigen::RowVector3d(x, y, z)).rowwise().squaredNorm().minCoeff(&i);
    return int(i);
  };
  std::vector<int> el = {node_at(0, L / 2, 0.8 * L), node_at(L, L / 2, 0.8 * L), node_at(L / 2, L / 2, 0)};
  for (int k = 0; k < 6; ++k) el.push_back(node_at(0.3 * L + 0.08 * L * k, 0, 0.5 * L));
  const double assembly_cpu = cpu() - c0;
  // The 600 ms ECG and the forward-solve alternative, with the first solver before the
  // others are set up (so that only one solver is in memory at a time).
  auto ecg_and_forward = [&](const forward::GroundedSolver& solver, const Eigen::MatrixXd& Z) {
    // Lead weights of the heart and a synthetic activation (a front from one corner, 80 ms).
    forward::LeadWeights lw;
    lw.electrodes = {"R", "L", "F", "V1", "V2", "V3", "V4", "V5", "V6"};
    std::set<int> hs;
    for (Eigen::Index t = 0; t < m.T.rows(); ++t)
      if (m.tag[t] == 1) for (int a = 0; a < 4; ++a) hs.insert(m.T(t, a));
    lw.heart_nodes.assign(hs.begin(), hs.end());
    lw.W = forward::lead_weights(Z, Ki, lw.heart_nodes);
    Eigen::VectorXd act = Eigen::VectorXd::Constant(m.V.rows(), NAN);
    const Eigen::RowVector3d corner = (c - Eigen::Vector3d::Constant(half)).transpose();
    for (int h : lw.heart_nodes) act[h] = (m.V.row(h) - corner).norm() / (2 * std::sqrt(3.0) * half) * 80.0;
    out["heart_nodes"] = lw.heart_nodes.size();
    forward::EcgOptions eo; // 600 ms at 1 ms
    forward::ApTemplate block_ap; // the block has no transmural or apico-basal coordinates
    block_ap.transmural_ms = 0;
    block_ap.apicobasal_ms = 0;
    w0 = now(), c0 = cpu();
    const Ecg ecg = forward::simulate_ecg(lw, act, block_ap, eo);
    const double t_ecg = now() - w0, t_ecg_cpu = cpu() - c0;
    out["ecg_600ms_lead_weights"] = {{"wall", t_ecg}, {"cpu", t_ecg_cpu}, {"samples", ecg.samples()},
                                     {"II_max_mv", ecg.mv.col(1).maxCoeff()}};

    // The alternative: one forward solve per sample, B samples per solve call.
    const forward::ApTemplate& ap = block_ap;
    const double tmin = 0;
    Eigen::MatrixXd vm = Eigen::MatrixXd::Constant(m.V.rows(), B, ap.rest);
    double check = 0;
    w0 = now(), c0 = cpu();
    for (int b = 0; b < batches; ++b) {
      for (Eigen::Index j = 0; j < B; ++j)
        for (int h : lw.heart_nodes) vm(h, j) = ap.value(double(b * B + j) + 20 - act[h], ap.apd(act[h], tmin));
      const Eigen::MatrixXd x = solver.solve(-(Ki * vm));
      for (Eigen::Index j = 0; j < B; ++j) {
        // Reciprocity check on the way: F - R of the direct solve against the ECG's lead II.
        const double ii = x(el[2], j) - x(el[0], j);
        check = std::max(check, std::abs(ii - ecg.mv(b * B + j + 20, 1)) / ecg.mv.col(1).cwiseAbs().maxCoeff());
      }
    }
    const double t_fwd = (now() - w0) / double(batches * B);
    out["forward_solve_per_sample"] = {{"wall", t_fwd}, {"cpu", (cpu() - c0) / double(batches * B)},
                                       {"batch", B}, {"timed_samples", batches * B}, {"solver", solver.name()},
                                       {"extrapolated_601_wall", 601 * t_fwd},
                                       {"lead_II_rel_diff_to_lead_weights", check}};
    out["ratio_forward_over_lead_weights"] = 601 * t_fwd / t_ecg;
    out["ratio_forward_over_lead_weights_cpu"] = 601 * out["forward_solve_per_sample"]["cpu"].get<double>() /
                                                 out["ecg_600ms_lead_weights"]["cpu"].get<double>();
  };
  Eigen::MatrixXd Z; // the first solver's lead fields
  for (const std::string& name : solvers) {
    forward::SolverOptions so;
    so.kind = forward::parse_solver_kind(name);
    so.rel_tol = rel_tol;
    w0 = now(), c0 = cpu();
    auto s = forward::make_grounded_solver(K, el[0], so);
    const double setup_wall = now() - w0, setup_cpu = cpu() - c0;
    w0 = now(), c0 = cpu();
    Eigen::MatrixXd z = forward::lead_fields(*s, el);
    const double solve_wall = now() - w0, solve_cpu = cpu() - c0;
    nlohmann::json r = {{"setup", {{"wall", setup_wall}, {"cpu", setup_cpu}}},
                        {"nine_solves", {{"wall", solve_wall}, {"cpu", solve_cpu}}},
                        {"setup_and_nine_solves_cpu_with_assembly", assembly_cpu + setup_cpu + solve_cpu},
                        {"peak_gib_so_far", peak_gib()}};
    if (auto* a = dynamic_cast<const forward::GroundedAmg*>(s.get())) {
      r["max_cg_iterations"] = a->last_iterations();
      r["rel_tol"] = rel_tol;
    }
    if (Z.size()) {
      r["max_rel_diff_Z_to_first"] = (z - Z).cwiseAbs().maxCoeff() / Z.cwiseAbs().maxCoeff();
      out["solvers"][solvers[0]]["ratio_cpu_" + name + "_over_this"] =
          r["setup_and_nine_solves_cpu_with_assembly"].get<double>() /
          out["solvers"][solvers[0]]["setup_and_nine_solves_cpu_with_assembly"].get<double>();
      out["solvers"][name] = r;
    } else {
      out["solvers"][name] = r;
      Z = std::move(z);
      ecg_and_forward(*s, Z);
    }
  }
  out["peak_gib"] = peak_gib();
  std::cout << out.dump(1) << std::endl;
}
