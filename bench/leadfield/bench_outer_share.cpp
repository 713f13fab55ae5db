// What reusing the outer part's assembly across anatomy variants could save: the CPU of
// one variant's lead-field call (compute_lead_weights, as `ecgtwin leadfield` runs it,
// plus the mesh read) against the CPU of assembling the stiffness contributions of the
// outer cells (the cells a variant shares with every other: remesh writes them first,
// `layout.cells.outer` of its quality.json). Each part is timed alone, single-threaded, so
// the CPU figures add up and do not depend on the load. Prints JSON.
// usage: bench_outer_share MODEL.vtu ELECTRODES.json OUTER_CELLS [tol=1e-8]
//        bench_outer_share block N [tol=1e-8]   (a generated (N+1)³-node block: a heart cube
//        of 22 % of the tets, a halo shell around it up to 49 %, the outer 51 % beyond:
//        the shares of the paper model's halo.json)
#include "forward/conductivity.h"
#include "forward/lead_weights.h"
#include "forward/leadfield.h"
#include "io/read_mesh.h"
#include "geometry/make_block.h"

#include <nlohmann/json.hpp>
#include <tbb/global_control.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <iostream>

#include "process_usage.h"

using namespace ecgtwin;
using bench::cpu;
using bench::peak_gib;
using json = nlohmann::json;

namespace {

/// The bench_leadfield block with the outer cells first: heart cube (tag 1), halo
/// shell (torso), outer (torso and two lung slabs), so that cells [0, outer) are the outer part.
TetMesh paper_like_block(int n, Eigen::Index& outer) {
  BlockOptions bo;
  bo.nx = bo.ny = bo.nz = n;
  const double L = 2.0 * n;
  bo.size = Eigen::Vector3d(L, L, L);
  TetMesh b = make_block(bo);
  const Eigen::Vector3d c(L / 2, L / 2, L / 2);
  const double heart = 0.5 * L * std::cbrt(0.22), halo = 0.5 * L * std::cbrt(0.49);
  std::vector<Eigen::Index> order[3]; // outer, halo, heart
  Eigen::VectorXi tag(b.T.rows());
  for (Eigen::Index t = 0; t < b.T.rows(); ++t) {
    Eigen::Vector3d x = Eigen::Vector3d::Zero();
    for (int a = 0; a < 4; ++a) x += b.V.row(b.T(t, a)).transpose() / 4;
    const Eigen::Vector3d d = x - c;
    const double r = d.cwiseAbs().maxCoeff();
    const int part = r < heart ? 2 : r < halo ? 1 : 0;
    order[part].push_back(t);
    tag[t] = part == 2 ? 1 : (part == 0 && std::abs(d.x()) > 0.8 * L / 2 && std::abs(d.z()) < L / 4 ? 7 : 12);
  }
  TetMesh m;
  m.V = b.V;
  m.T.resize(b.T.rows(), 4);
  m.tag.resize(b.T.rows());
  m.fibre.resize(b.T.rows(), 3);
  Eigen::Index k = 0;
  for (const auto& part : order)
    for (const Eigen::Index t : part) {
      m.T.row(k) = b.T.row(t);
      m.tag[k] = tag[t];
      Eigen::Vector3d x = Eigen::Vector3d::Zero();
      for (int a = 0; a < 4; ++a) x += b.V.row(b.T(t, a)).transpose() / 4;
      const double ang = std::atan2(x.y() - c.y(), x.x() - c.x()) + (x.z() - c.z()) / L;
      m.fibre.row(k++) = Eigen::RowVector3d(-std::sin(ang), std::cos(ang), 0.3).normalized();
    }
  outer = Eigen::Index(order[0].size());
  return m;
}

std::vector<forward::ElectrodeSite> block_electrodes(const TetMesh& m) {
  const double L = m.V.col(0).maxCoeff();
  std::vector<Eigen::Vector3d> at = {{0, L / 2, 0.8 * L}, {L, L / 2, 0.8 * L}, {L / 2, L / 2, 0}};
  for (int k = 0; k < 6; ++k) at.emplace_back(0.3 * L + 0.08 * L * k, 0, 0.5 * L);
  const char* names[] = {"R", "L", "F", "V1", "V2", "V3", "V4", "V5", "V6"};
  std::vector<forward::ElectrodeSite> sites;
  for (size_t e = 0; e < at.size(); ++e) sites.push_back({names[e], at[e], -1});
  return sites;
}

/// The cells [begin, end) of m as a mesh on all of m's points.
TetMesh cell_range(const TetMesh& m, Eigen::Index begin, Eigen::Index end) {
  TetMesh s;
  s.V = m.V;
  s.T = m.T.middleRows(begin, end - begin);
  s.tag = m.tag.segment(begin, end - begin);
  if (m.fibre.rows() == m.T.rows()) s.fibre = m.fibre.middleRows(begin, end - begin);
  return s;
}

/// CPU of the conductivity tensors and the stiffness assembly of both matrices (bulk
/// and intracellular) over a mesh, as compute_lead_weight_sets makes them; the least of
/// 3 repeats of each (the first run of an allocation pays its page faults).
json assembly_cpu(const TetMesh& m, const TagTable& tags, const forward::Conductivities& c) {
  double tensors = 1e30, k = 1e30, ki = 1e30;
  Eigen::Index nnz = 0;
  for (int r = 0; r < 3; ++r) {
    double c0 = cpu();
    const forward::Tensors Sb = conductivity_tensors(m, tags, c, forward::HeartPart::bulk);
    const forward::Tensors Si = conductivity_tensors(m, tags, c, forward::HeartPart::intra);
    tensors = std::min(tensors, cpu() - c0);
    c0 = cpu();
    const forward::SparseMatrix K = forward::assemble_stiffness(m.V, m.T, Sb);
    k = std::min(k, cpu() - c0);
    c0 = cpu();
    const forward::SparseMatrix Ki = forward::assemble_stiffness_nonzero(m.V, m.T, Si);
    ki = std::min(ki, cpu() - c0);
    nnz = K.nonZeros();
  }
  return {{"tensors", tensors}, {"K", k}, {"Ki", ki}, {"K_nonzeros", nnz}, {"total", tensors + k + ki}};
}

/// One lead-field call's phases in the order compute_lead_weight_sets runs them, each
/// timed once in this fresh process (so each pays its first-touch page faults as the
/// verb does), with the AMG solver.
json call_phases(const TetMesh& m, const TagTable& tags, const forward::Conductivities& c,
                 const std::vector<forward::ElectrodeSite>& sites, const forward::SolverOptions& so) {
  json j;
  double c0 = cpu();
  std::vector<int> nodes;
  forward::LeadFieldOptions lo;
  for (const long n : forward::place_electrode_nodes(m, sites, lo)) nodes.push_back(int(n));
  j["place_electrodes"] = cpu() - c0;
  c0 = cpu();
  forward::Tensors Si = conductivity_tensors(m, tags, c, forward::HeartPart::bulk); // the bulk field first, as the verb
  j["tensors_bulk"] = cpu() - c0;
  c0 = cpu();
  const forward::SparseMatrix K = forward::assemble_stiffness(m.V, m.T, Si);
  j["assemble_K"] = cpu() - c0;
  c0 = cpu();
  forward::fill_conductivity_tensors(m, tags, c, forward::HeartPart::intra, Si);
  j["tensors_intra"] = cpu() - c0;
  c0 = cpu();
  const forward::SparseMatrix Ki = forward::assemble_stiffness_nonzero(m.V, m.T, Si);
  j["assemble_Ki"] = cpu() - c0;
  c0 = cpu();
  const auto solver = forward::make_grounded_solver(K, nodes[0], so);
  j["solver_setup"] = cpu() - c0;
  c0 = cpu();
  std::vector<int> heart;
  for (Eigen::Index t = 0; t < m.T.rows(); ++t)
    if (Si.row(t).any()) heart.push_back(m.T(t, 0)), heart.push_back(m.T(t, 1)), heart.push_back(m.T(t, 2)),
                          heart.push_back(m.T(t, 3));
  std::sort(heart.begin(), heart.end());
  heart.erase(std::unique(heart.begin(), heart.end()), heart.end());
  const Eigen::MatrixXd W = forward::lead_weights(forward::lead_fields(*solver, nodes), Ki, heart);
  j["solves_and_W"] = cpu() - c0;
  j["heart_nodes"] = heart.size();
  j["W_norm"] = W.norm();
  double total = 0;
  for (const auto& [k, v] : j.items())
    if (k != "heart_nodes" && k != "W_norm") total += v.get<double>();
  j["total"] = total;
  return j;
}

} // namespace

int main(int argc, char** argv) {
  if (argc < 3) {
    std::cerr << "usage: bench_outer_share MODEL.vtu ELECTRODES.json OUTER_CELLS [tol] | block N [tol]\n";
    return 2;
  }
  tbb::global_control one_thread(tbb::global_control::max_allowed_parallelism, 1);
  const bool block = std::string(argv[1]) == "block";
  const int tol_arg = block ? 3 : 4;
  forward::SolverOptions so;
  so.kind = forward::SolverKind::amg; // the paper study's solver (auto picks it from 100,000 nodes)
  if (argc > tol_arg) so.rel_tol = std::atof(argv[tol_arg]);
  json out;
  out["units"] = {{"cpu", "s"}, {"memory", "GiB"}};
  double c0 = cpu();
  TetMesh m;
  Eigen::Index outer = 0;
  std::vector<forward::ElectrodeSite> sites;
  if (block) {
    m = paper_like_block(std::atoi(argv[2]), outer);
    sites = block_electrodes(m);
  } else {
    m = read_mesh(argv[1]);
    sites = forward::read_electrode_sites(argv[2]);
    outer = std::atol(argv[3]);
  }
  out[block ? "generate" : "read"] = cpu() - c0;
  out["nodes"] = m.V.rows();
  out["tets"] = m.T.rows();
  out["outer_tets"] = outer;
  out["rel_tol"] = so.rel_tol;
  const TagTable tags = default_tag_table();
  const forward::Conductivities c = forward::conductivity_table("study-a");
  const json call = call_phases(m, tags, c, sites, so);
  out["call"] = call;
  // Warm repeats (memory already touched), for the outer cells' fraction of the assembly.
  out["warm_all"] = assembly_cpu(m, tags, c);
  out["warm_outer"] = assembly_cpu(cell_range(m, 0, outer), tags, c);
  // What a reuse would still do: assemble the other cells, add the stored outer part.
  {
    const TetMesh rest = cell_range(m, outer, m.T.rows());
    const forward::SparseMatrix Ko = forward::assemble_stiffness(m.V, cell_range(m, 0, outer).T,
                                               conductivity_tensors(cell_range(m, 0, outer), tags, c));
    double k_rest = 1e30, add = 1e30;
    for (int r = 0; r < 3; ++r) {
      double c1 = cpu();
      const forward::SparseMatrix Kr = forward::assemble_stiffness(rest.V, rest.T, conductivity_tensors(rest, tags, c));
      k_rest = std::min(k_rest, cpu() - c1);
      c1 = cpu();
      const forward::SparseMatrix K = Ko + Kr;
      add = std::min(add, cpu() - c1);
    }
    const double k_all = out["warm_all"]["K"].get<double>() + out["warm_all"]["tensors"].get<double>() / 2;
    out["warm_reuse"] = {{"K_rest_with_tensors", k_rest}, {"add_outer", add}, {"K_all_with_tensors", k_all},
                         {"net_fraction_saved", (k_all - k_rest - add) / k_all}};
  }
  const double outer_fraction_K = out["warm_outer"]["K"].get<double>() / out["warm_all"]["K"].get<double>();
  const double read = block ? 0.0 : out["read"].get<double>();
  const double call_cpu = call["total"].get<double>() + read;
  const double saved = outer_fraction_K * (call["assemble_K"].get<double>() + call["tensors_bulk"].get<double>());
  out["outer_fraction_of_K_assembly"] = outer_fraction_K;
  out["share_of_call"] = {{"assembly_K_and_Ki", (call["assemble_K"].get<double>() + call["assemble_Ki"].get<double>() +
                                                 call["tensors_bulk"].get<double>() + call["tensors_intra"].get<double>()) /
                                                    call_cpu},
                          {"outer_K_upper_bound", saved / call_cpu},
                          {"outer_K_net_of_the_addition",
                           out["warm_reuse"]["net_fraction_saved"].get<double>() *
                               (call["assemble_K"].get<double>() + call["tensors_bulk"].get<double>()) / call_cpu},
                          {"assembly_Ki", call["assemble_Ki"].get<double>() / call_cpu}};
  out["peak_rss"] = peak_gib();
  std::cout << out.dump(2) << '\n';
}
