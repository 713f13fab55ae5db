#include "forward/bspm.h"

#include "forward/ecg_simulation.h"
#include "forward/leadfield.h"
#include "core/atomic_file.h"
#include "geometry/boundary.h"
#include "core/errors.h"
#include "io/igb.h"
#include "io/read_mesh.h"
#include "geometry/mesh_hash.h"
#include "core/parse_number.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <set>

namespace ecgtwin::forward {
namespace {

std::string format_ms(double t) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", t);
  return buf;
}

/// Index of electrode `name` in the lead weights, or -1.
long electrode_index(const LeadWeights& lw, const std::string& name) {
  const auto it = std::find(lw.electrodes.begin(), lw.electrodes.end(), name);
  return it == lw.electrodes.end() ? -1 : long(it - lw.electrodes.begin());
}

/// The time of a lead's extremum within its window (sample times of the ECG).
BspmInstant find_extremum(const Ecg& ecg, const LeadExtremum& x, double tmin, double tmax) {
  const int col = ecg.lead_index(canonical_lead_name(x.lead));
  if (col < 0) throw AlgorithmError("bspm: unknown lead '" + x.lead + "' (the 12 standard leads are available)");
  const double from = std::isnan(x.from_ms) ? tmin : x.from_ms, to = std::isnan(x.to_ms) ? tmax + 10 : x.to_ms;
  const double dt = 1000.0 / ecg.fs_hz;
  long best = -1;
  for (long k = 0; k < ecg.samples(); ++k) {
    const double t = ecg.t0_ms + double(k) * dt;
    if (t < from - 1e-9 || t > to + 1e-9) continue;
    const double v = ecg.mv(k, col);
    if (best < 0 || (x.max ? v > ecg.mv(best, col) : v < ecg.mv(best, col))) best = k;
  }
  if (best < 0)
    throw UsageError("bspm: the window " + format_ms(from) + "-" + format_ms(to) + " ms of " + x.lead +
                     " holds no ECG sample");
  BspmInstant in;
  in.lead = ecg.leads[size_t(col)];
  in.kind = x.max ? "max" : "min";
  in.name = "phi_" + in.lead + "_" + in.kind;
  in.time_ms = ecg.t0_ms + double(best) * dt;
  in.lead_mv = ecg.mv(best, col);
  in.from_ms = from;
  in.to_ms = to;
  return in;
}

/// The nodes of R, L and F (Wilson's central terminal) when the reference is wct, else
/// none; refuses an unknown reference first.
std::vector<long> wct_nodes(const LeadWeights& lw, const BspmOptions& o) {
  if (o.reference != "wct" && o.reference != "mean" && o.reference != "ground")
    throw UsageError("bspm: reference must be wct, mean or ground, not '" + o.reference + "'");
  std::vector<long> wct;
  if (o.reference == "wct")
    for (const char* e : {"R", "L", "F"}) {
      const long i = electrode_index(lw, e);
      if (i < 0) throw AlgorithmError(std::string("bspm: the lead weights have no electrode ") + e +
                                      " for Wilson's central terminal; take the reference 'mean' or 'ground'");
      wct.push_back(lw.electrode_nodes[size_t(i)]);
    }
  return wct;
}

/// Activation on the heart nodes (the columns of W), checked as for the ECG.
Eigen::VectorXd heart_activation(const LeadWeights& lw, const Eigen::VectorXd& activation) {
  const Eigen::Index H = Eigen::Index(lw.heart_nodes.size());
  Eigen::VectorXd T(H);
  for (Eigen::Index h = 0; h < H; ++h) {
    const int node = lw.heart_nodes[size_t(h)];
    T[h] = node < activation.size() ? activation[node] : NAN;
    if (!std::isfinite(T[h])) throw AlgorithmError("bspm: heart node " + std::to_string(node) + " has no activation time");
  }
  return T;
}

/// The instants asked (times, then lead extrema of the simulated ECG) into out.instants
/// (and out.ecg); returns every time to solve for: the instants, then the series samples.
std::vector<double> instant_times(BodySurfacePotentials& out, const LeadWeights& lw, const Eigen::VectorXd& activation,
                                  const ApTemplate& ap, const BspmOptions& o, const ApdCoordinates& coords,
                                  const Eigen::VectorXd& T, long& series) {
  const double tmin = T.size() ? T.minCoeff() : 0, tmax = T.size() ? T.maxCoeff() : 0;
  std::set<std::string> names;
  auto add = [&](const BspmInstant& in) {
    if (!(in.time_ms >= 0)) throw UsageError("bspm: instant " + format_ms(in.time_ms) + " ms is negative");
    if (!names.insert(in.name).second) throw UsageError("bspm: instant " + in.name + " asked twice");
    out.instants.push_back(in);
  };
  for (double t : o.times_ms) {
    BspmInstant in;
    in.kind = "time";
    in.time_ms = t;
    in.name = "phi_t" + format_ms(t) + "ms";
    add(in);
  }
  if (!o.extrema.empty()) {
    EcgOptions eo;
    eo.duration_ms = o.ecg_duration_ms;
    eo.dt_ms = o.ecg_dt_ms;
    out.ecg = simulate_ecg(lw, activation, ap, eo, coords);
    for (const auto& x : o.extrema) add(find_extremum(out.ecg, x, tmin, tmax));
  }
  std::vector<double> times;
  for (const auto& in : out.instants) times.push_back(in.time_ms);
  series = 0;
  if (o.series_dt_ms > 0) {
    series = long(std::floor(o.ecg_duration_ms / o.series_dt_ms + 1e-9)) + 1;
    for (long s = 0; s < series; ++s) times.push_back(double(s) * o.series_dt_ms);
  }
  if (times.empty()) throw UsageError("bspm: no instant asked (give times, lead extrema or a series step)");
  return times;
}

/// φ at the skin nodes for every time (rows), referenced as asked. One solver set-up,
/// grounded at the lead weights' reference node; batches of solves (at most 2^24 values
/// of V_m per batch: three such blocks live at once).
Eigen::MatrixXd skin_potentials(const TetMesh& model, const TagTable& tags, const LeadWeights& lw,
                                const ApTemplate& ap, const BspmOptions& o, const Eigen::VectorXd& T,
                                const Eigen::VectorXd& apd, const std::vector<double>& times,
                                const Eigen::VectorXi& skin, const std::vector<long>& wct, std::string& solver_name) {
  Tensors sigma = conductivity_tensors(model, tags, lw.conductivities, HeartPart::bulk);
  const SparseMatrix K = assemble_stiffness(model.V, model.T, sigma);
  fill_conductivity_tensors(model, tags, lw.conductivities, HeartPart::intra, sigma); // in the same memory
  const SparseMatrix Ki = assemble_stiffness_nonzero(model.V, model.T, sigma);
  sigma = Tensors();
  const long ref = electrode_index(lw, lw.reference);
  const auto solver = make_grounded_solver(K, int(lw.electrode_nodes[size_t(ref < 0 ? 0 : ref)]), o.solver);
  solver_name = solver->name();
  const Eigen::Index N = model.V.rows(), S = skin.size(), H = T.size();
  Eigen::MatrixXd phi(Eigen::Index(times.size()), S);
  const Eigen::Index batch = std::clamp<Eigen::Index>((Eigen::Index(1) << 24) / std::max<Eigen::Index>(N, 1), 1, 32);
  Eigen::MatrixXd vm = Eigen::MatrixXd::Constant(N, batch, ap.rest);
  for (Eigen::Index b0 = 0; b0 < Eigen::Index(times.size()); b0 += batch) {
    const Eigen::Index nb = std::min(batch, Eigen::Index(times.size()) - b0);
    for (Eigen::Index j = 0; j < nb; ++j)
      for (Eigen::Index h = 0; h < H; ++h)
        vm(lw.heart_nodes[size_t(h)], j) = ap.value(times[size_t(b0 + j)] - T[h], apd[h]);
    const Eigen::MatrixXd x = solver->solve(-(Ki * vm.leftCols(nb)));
    for (Eigen::Index j = 0; j < nb; ++j) {
      double r = 0;
      if (o.reference == "wct") r = (x(wct[0], j) + x(wct[1], j) + x(wct[2], j)) / 3;
      for (Eigen::Index s = 0; s < S; ++s) phi(b0 + j, s) = x(skin[s], j) - r;
      if (o.reference == "mean") phi.row(b0 + j).array() -= phi.row(b0 + j).mean();
    }
  }
  return phi;
}

} // namespace

LeadExtremum parse_lead_extremum(const std::string& spec) {
  LeadExtremum x;
  const auto c1 = spec.find(':');
  const auto c2 = c1 == std::string::npos ? c1 : spec.find(':', c1 + 1);
  const std::string kind = c1 == std::string::npos ? "" : spec.substr(c1 + 1, c2 == std::string::npos ? c2 : c2 - c1 - 1);
  if (c1 == 0 || (kind != "max" && kind != "min"))
    throw UsageError("'" + spec + "': expected LEAD:max or LEAD:min, optionally :FROM-TO (ms)");
  x.lead = spec.substr(0, c1);
  x.max = kind == "max";
  if (c2 == std::string::npos) return x;
  // FROM ends at the first '-' that closes a number, so it may be negative or have an
  // exponent ("-5-20", "1e-3-5"); TO is the rest.
  const std::string w = spec.substr(c2 + 1);
  for (size_t dash = w.find('-', 1); dash != std::string::npos; dash = w.find('-', dash + 1)) {
    const std::optional<double> from = parse_double(w.substr(0, dash));
    if (!from) continue;
    const std::optional<double> to = parse_double(w.substr(dash + 1));
    if (!to || !(*to >= *from)) throw UsageError("'" + spec + "': the window must be FROM-TO in ms with FROM <= TO");
    x.from_ms = *from, x.to_ms = *to;
    return x;
  }
  throw UsageError("'" + spec + "': the window must be FROM-TO in ms");
}

BodySurfacePotentials body_surface_potentials(const TetMesh& model, const TagTable& tags, const LeadWeights& lw,
                                              const Eigen::VectorXd& activation, const ApTemplate& ap,
                                              const BspmOptions& o, const ApdCoordinates& coords) {
  if (mesh_hash(model) != lw.mesh_hash)
    throw AlgorithmError("bspm: the model is not the mesh of the lead weights (hash mismatch)");
  const std::vector<long> wct = wct_nodes(lw, o);
  BodySurfacePotentials out;
  const Eigen::VectorXd T = heart_activation(lw, activation);
  const Eigen::VectorXd apd = node_apds(ap, T, coords, lw.heart_nodes);
  long series = 0;
  const std::vector<double> times = instant_times(out, lw, activation, ap, o, coords, T, series);

  // The skin: the outer boundary of the whole model.
  std::vector<int> all(model.tag.data(), model.tag.data() + model.tag.size());
  std::sort(all.begin(), all.end());
  all.erase(std::unique(all.begin(), all.end()), all.end());
  Eigen::VectorXi skin;
  out.skin = to_surface(model, boundary_of(model, all), &skin);

  const Eigen::MatrixXd phi = skin_potentials(model, tags, lw, ap, o, T, apd, times, skin, wct, out.solver);
  const Eigen::Index I = Eigen::Index(out.instants.size());
  out.maps = phi.topRows(I);
  for (Eigen::Index i = 0; i < I; ++i) out.skin.point_data[out.instants[size_t(i)].name] = out.maps.row(i).transpose();
  if (series) {
    out.series = phi.bottomRows(series).cast<float>();
    out.series_dt_ms = o.series_dt_ms;
  }
  return out;
}

void write_body_surface_potentials(const std::string& vtp_path, const std::string& series_path,
                                   const BodySurfacePotentials& b, const LeadWeights& lw, const BspmOptions& o) {
  using json = nlohmann::json;
  json j;
  j["units"] = {{"time", "ms"}, {"potential", "mV"}, {"coordinates", "mm"}};
  j["mesh_hash"] = lw.mesh_hash;
  j["reference"] = o.reference;
  j["skin_nodes"] = b.skin.V.rows();
  if (!b.solver.empty()) j["solver"] = b.solver;
  j["instants"] = json::array();
  for (const auto& in : b.instants) {
    json e = {{"name", in.name}, {"time_ms", in.time_ms}, {"kind", in.kind}};
    if (!in.lead.empty()) e["lead"] = in.lead, e["lead_mv"] = in.lead_mv, e["window_ms"] = {in.from_ms, in.to_ms};
    j["instants"].push_back(e);
  }
  if (b.series.size() && !series_path.empty()) {
    TimeAxis st;
    st.step = b.series_dt_ms;
    st.count = b.series.rows();
    write_igb(series_path, b.series, st);
    j["series"] = {{"file", series_path}, {"dt_ms", b.series_dt_ms}, {"samples", b.series.rows()},
                   {"format", "igb: x = skin nodes in the VTP's point order, t = samples from 0 ms, float, mV"}};
  }
  write_surface(vtp_path, b.skin);
  const std::string ext = extension_of(vtp_path);
  const std::string stem = ext.empty() ? vtp_path : vtp_path.substr(0, vtp_path.size() - ext.size() - 1);
  write_atomically(stem + ".json", [&](std::ostream& os) { os << j.dump(1) << '\n'; });
}

} // namespace ecgtwin::forward
