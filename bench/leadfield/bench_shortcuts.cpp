// The lead-field shortcuts on a model file, against the full solve: AMG-CG at each
// tolerance of a list, cold, and each tissue removal of a list solved cold and
// warm-started from the reference model's lead fields at the same tolerance. The full
// solve is CHOLMOD (`full=cholmod`, models that fit) or AMG at 1e-13 (`full=amg`). Error:
// the ECG of a synthetic activation from the heart's centroid (tests/leadfield/
// shortcut_study.h), relative L2 per lead (electrode against the reference electrode,
// the first of electrodes.json). Prints JSON: nodes, CG iterations, set-up and solve CPU,
// worst and per-lead error, load average, peak RSS.
// usage: bench_shortcuts MODEL.vtu ELECTRODES.json [tolerances=1e-4,1e-6,1e-8,1e-10]
//                        [removals=lungs,fat; a+b removes both at once] [full=cholmod]
#include "../../tests/leadfield/shortcut_study.h"
#include "forward/lead_weights.h"
#include "io/read_mesh.h"

#include <nlohmann/json.hpp>

#include <cstdlib>
#include <iostream>
#include <sstream>

#include "process_usage.h"

using namespace ecgtwin;
using bench::peak_gib;
using namespace ecgtwin::test;
using json = nlohmann::json;

namespace {

std::vector<std::string> split(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream in(s);
  for (std::string item; std::getline(in, item, ',');)
    if (!item.empty()) out.push_back(item);
  return out;
}

/// The model node of each electrode, as `ecgtwin leadfield` places them.
std::vector<int> electrode_nodes(const TetMesh& m, const std::vector<forward::ElectrodeSite>& sites) {
  std::vector<int> nodes;
  for (const long n : forward::place_electrode_nodes(m, sites, forward::LeadFieldOptions{})) nodes.push_back(int(n));
  return nodes;
}

json lead_errors(const std::vector<forward::ElectrodeSite>& sites, const Eigen::MatrixXd& ecg, const Eigen::MatrixXd& full) {
  json per = json::object();
  for (Eigen::Index e = 0; e < full.rows(); ++e)
    if (full.row(e).norm() > 0) per[sites[size_t(e)].name] = (ecg.row(e) - full.row(e)).norm() / full.row(e).norm();
  return per;
}

json run_json(const AmgRun& r, const std::vector<forward::ElectrodeSite>& sites, const Eigen::MatrixXd& ecg,
              const Eigen::MatrixXd& full) {
  return {{"cg_iterations", r.iterations}, {"setup_cpu_s", r.setup_cpu_s}, {"solve_cpu_s", r.solve_cpu_s},
          {"worst_lead_rmse", worst(lead_rmse(ecg, full))}, {"lead_rmse", lead_errors(sites, ecg, full)}};
}

/// The full solve's ECG: CHOLMOD, or AMG at 1e-13.
Eigen::MatrixXd full_ecg(const Stiffness& s, const std::vector<int>& el, const std::vector<int>& heart,
                         const Eigen::MatrixXd& vm, bool cholmod) {
  if (!cholmod) return ecg_of(amg_lead_fields(s.K, el[0], el, 1e-13).Z, s.Ki, heart, vm);
  const forward::GroundedCholesky chol(s.K, el[0]);
  return ecg_of(chol.solve(electrode_rhs(s.K.rows(), el)), s.Ki, heart, vm);
}

} // namespace

int main(int argc, char** argv) {
  if (argc < 3) {
    std::cerr << "usage: bench_shortcuts MODEL.vtu ELECTRODES.json [tolerances] [removals] [full=cholmod|amg]\n";
    return 2;
  }
  const TetMesh m = read_mesh(argv[1]);
  const auto sites = forward::read_electrode_sites(argv[2]);
  std::vector<double> tols;
  for (const auto& t : split(argc > 3 ? argv[3] : "1e-4,1e-6,1e-8,1e-10")) tols.push_back(std::atof(t.c_str()));
  const std::vector<std::string> removals = split(argc > 4 ? argv[4] : "lungs,fat");
  const bool cholmod = argc <= 5 || std::string(argv[5]) != "amg";
  const TagTable tags = default_tag_table();
  const std::vector<int> el = electrode_nodes(m, sites), heart = heart_nodes(m, tags);
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  for (const int h : heart) centroid += m.V.row(h).transpose() / double(heart.size());
  const Eigen::MatrixXd vm = synthetic_vm(m.V, heart, centroid);

  json out = {{"model", argv[1]}, {"nodes", m.V.rows()}, {"tets", m.T.rows()}, {"electrodes", sites.size()},
              {"full_solve", cholmod ? "cholmod" : "amg at 1e-13"}};
  const Stiffness ref = stiffness_of(m, tags, forward::conductivity_table("study-a"));
  const Eigen::MatrixXd ref_full = full_ecg(ref, el, heart, vm, cholmod);
  std::vector<AmgRun> reference;
  for (const double tol : tols) {
    reference.push_back(amg_lead_fields(ref.K, el[0], el, tol));
    json j = run_json(reference.back(), sites, ecg_of(reference.back().Z, ref.Ki, heart, vm), ref_full);
    j["tolerance"] = tol;
    out["tolerance"].push_back(j);
  }
  for (const std::string& tissue : removals) {
    forward::Conductivities c = forward::conductivity_table("study-a");
    std::vector<std::string> names;
    for (std::string rest = tissue; !rest.empty();) { // "a+b": one removal of both tissues
      const auto plus = rest.find('+');
      names.push_back(rest.substr(0, plus));
      rest = plus == std::string::npos ? "" : rest.substr(plus + 1);
    }
    forward::remove_tissues(c, names);
    const Stiffness s = stiffness_of(m, tags, c);
    const Eigen::MatrixXd full = full_ecg(s, el, heart, vm, cholmod);
    for (size_t k = 0; k < tols.size(); ++k) {
      const AmgRun cold = amg_lead_fields(s.K, el[0], el, tols[k]);
      const AmgRun warm = amg_lead_fields(s.K, el[0], el, tols[k], reference[k].Z);
      out["warm_start"].push_back({{"removed", tissue}, {"tolerance", tols[k]},
                                   {"cold", run_json(cold, sites, ecg_of(cold.Z, s.Ki, heart, vm), full)},
                                   {"warm", run_json(warm, sites, ecg_of(warm.Z, s.Ki, heart, vm), full)},
                                   {"guess_alone_worst_lead_rmse",
                                    worst(lead_rmse(ecg_of(reference[k].Z, s.Ki, heart, vm), full))}});
    }
  }
  double load[3] = {0, 0, 0};
  if (getloadavg(load, 3) < 0) load[0] = -1;
  out["load_average_1min"] = load[0];
  out["peak_rss_gib"] = peak_gib();
  std::cout << out.dump(1) << "\n";
}
