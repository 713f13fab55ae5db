#include "forward/ecg_simulation.h"

#include "forward/ecg_leads.h"
#include "forward/ventricle_coordinate.h"
#include "core/errors.h"
#include "io/read_mesh.h"
#include "geometry/mesh_hash.h"
#include "geometry/submesh.h"

#include <Eigen/Eigenvalues>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <vector>

namespace ecgtwin::forward {
namespace {

/// φ (n × #E) with φ(k, e) = Σ_h W(e, h) V_m(h, k·dt): heart nodes in fixed groups and
/// blocks (independent of the thread count, so the sums are deterministic); per block the
/// AP of each node at every sample, then one matrix product, so W is read once instead of
/// once per sample. The two exponentials of the template (ap_template.h) follow geometric
/// sequences in uniform time, e^(−τ_k/τ_up) and e^((τ_k − APD)/τ_rep), so each is one exp
/// at the node's first active sample and one multiplication per sample after it
/// (relative drift ≤ n·1e-16; e^(−τ/τ_up) < 1e-17 is set to 0, which leaves 1 − e exact);
/// the plateau's linear decline is one addition per sample.
Eigen::MatrixXd blocked_potentials(const RowMatrix& W, const Eigen::VectorXd& T, const Eigen::VectorXd& apd,
                                   const ApTemplate& ap, long n, double dt) {
  constexpr Eigen::Index block = 64, groups = 64;
  const Eigen::Index H = W.cols(), E = W.rows();
  const Eigen::Index per_group = ((H + groups - 1) / groups + block - 1) / block * block;
  const double ru = std::exp(-dt / ap.tau_up), rx = std::exp(dt / ap.tau_rep), amp = ap.peak - ap.rest;
  const double fall = ap.plateau_slope * dt;
  std::vector<Eigen::MatrixXd> part(size_t(groups), Eigen::MatrixXd::Zero(n, E));
  tbb::parallel_for(Eigen::Index(0), groups, [&](Eigen::Index g) {
    RowMatrix vb(n, block);
    double eu[block], x[block], plateau[block];
    long k0[block];
    for (Eigen::Index h0 = g * per_group; h0 < std::min(H, (g + 1) * per_group); h0 += block) {
      const Eigen::Index c = std::min(block, H - h0);
      for (Eigen::Index j = 0; j < block; ++j) {
        if (j >= c) { k0[j] = n; eu[j] = x[j] = plateau[j] = 0; continue; }
        const double Tj = T[h0 + j];
        long k = std::max(0L, long(std::ceil(Tj / dt)) - 1);
        while (k < n && !(double(k) * dt - Tj >= 0)) ++k; // first sample with τ ≥ 0, as ApTemplate::value
        k0[j] = k;
        const double tau = double(k) * dt - Tj;
        eu[j] = std::exp(-tau / ap.tau_up);
        x[j] = std::exp(std::min(700.0, (tau - apd[h0 + j]) / ap.tau_rep));
        plateau[j] = amp - ap.plateau_slope * tau;
      }
      for (long k = 0; k < n; ++k) {
        double* row = vb.row(k).data();
        for (Eigen::Index j = 0; j < block; ++j) {
          const bool on = k >= k0[j];
          row[j] = on ? ap.rest + std::max(0.0, plateau[j]) * (1 - eu[j]) / (1 + x[j]) : ap.rest;
          const double e = eu[j] * ru;
          eu[j] = on ? (e < 1e-17 ? 0.0 : e) : eu[j];
          x[j] = on ? std::min(x[j] * rx, 1e300) : x[j];
          plateau[j] = on ? plateau[j] - fall : plateau[j];
        }
      }
      part[size_t(g)].noalias() += vb.leftCols(c) * W.middleCols(h0, c).transpose();
    }
  });
  Eigen::MatrixXd phi = Eigen::MatrixXd::Zero(n, E);
  for (const auto& p : part) phi += p;
  return phi;
}

} // namespace

Ecg simulate_ecg(const LeadWeights& lw, const Eigen::VectorXd& activation, const ApTemplate& ap,
                           const EcgOptions& o, const ApdCoordinates& coords) {
  const Eigen::Index H = Eigen::Index(lw.heart_nodes.size());
  Eigen::VectorXd T(H);
  for (Eigen::Index h = 0; h < H; ++h) {
    const int node = lw.heart_nodes[size_t(h)];
    if (node >= activation.size())
      throw UsageError("activation has " + std::to_string(activation.size()) + " nodes, the lead weights' model " +
                       "has heart node " + std::to_string(node));
    T[h] = activation[node];
    if (!std::isfinite(T[h]))
      throw AlgorithmError("heart node " + std::to_string(node) + " has no activation time");
  }
  const Eigen::VectorXd apd = node_apds(ap, T, coords, lw.heart_nodes);
  if (!(o.dt_ms > 0) || !(o.duration_ms > 0)) throw UsageError("duration and time step must be positive");
  const long n = long(std::floor(o.duration_ms / o.dt_ms + 1e-9)) + 1;
  const Eigen::MatrixXd phi = blocked_potentials(lw.W, T, apd, ap, n, o.dt_ms);
  return twelve_leads(lw.electrodes, phi, o.dt_ms);
}

Eigen::VectorXd apicobasal_coordinate(const Points& V, const Eigen::VectorXd& activation) {
  std::vector<Eigen::Index> active;
  for (Eigen::Index i = 0; i < activation.size() && i < V.rows(); ++i)
    if (std::isfinite(activation[i])) active.push_back(i);
  Eigen::VectorXd z = Eigen::VectorXd::Constant(V.rows(), NAN);
  if (active.size() < 4) return z;
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (auto i : active) mean += V.row(i).transpose();
  mean /= double(active.size());
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (auto i : active) cov += (V.row(i).transpose() - mean) * (V.row(i).transpose() - mean).transpose();
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(cov);
  const Eigen::Vector3d axis = eig.eigenvectors().col(2); // the long axis (largest variance)
  double lo = INFINITY, hi = -INFINITY;
  for (auto i : active) {
    z[i] = (V.row(i).transpose() - mean).dot(axis);
    lo = std::min(lo, z[i]), hi = std::max(hi, z[i]);
  }
  // The base is the open, wide end: more tissue in its 15 % slab than in the apex's cap.
  long low_end = 0, high_end = 0;
  for (auto i : active) {
    z[i] = (z[i] - lo) / std::max(hi - lo, 1e-12);
    low_end += z[i] < 0.15, high_end += z[i] > 0.85;
  }
  if (low_end > high_end)
    for (auto i : active) z[i] = 1 - z[i];
  return z;
}

ApdCoordinates apd_coordinates(const TetMesh& mesh, const Eigen::VectorXd& activation) {
  ApdCoordinates c;
  const auto it = mesh.point_data.find("transmural");
  if (it != mesh.point_data.end() && it->second.cols() == 1) {
    c.transmural = it->second.col(0);
    for (Eigen::Index i = 0; i < c.transmural.size(); ++i)
      if (c.transmural[i] < 0) c.transmural[i] = NAN; // -1: off the wall
  }
  c.apicobasal = apicobasal_coordinate(mesh.V, activation);
  c.ventricle = ventricle_coordinate(mesh, default_tag_table());
  return c;
}

Eigen::VectorXd read_model_activation(const std::string& path, const std::string& map_path,
                                      const LeadWeights& lw, ApdCoordinates* coords) {
  const TetMesh act = read_mesh(path);
  const auto it = act.point_data.find("activation");
  if (it == act.point_data.end() || it->second.cols() != 1) throw FormatError(path, "no point data array 'activation'");
  if (map_path.empty()) {
    if (mesh_hash(act) != lw.mesh_hash)
      throw AlgorithmError(path + ": not the mesh of the lead weights (hash mismatch); a submesh needs its index map to that mesh");
    if (coords) *coords = apd_coordinates(act, it->second.col(0));
    return it->second.col(0);
  }
  const Eigen::VectorXi map = read_index_map(map_path);
  if (map.size() != act.V.rows())
    throw FormatError(map_path, "has " + std::to_string(map.size()) + " entries, the activation mesh " +
                                    std::to_string(act.V.rows()) + " nodes");
  const int n = map.size() ? map.maxCoeff() + 1 : 0;
  Eigen::VectorXd T =
      Eigen::VectorXd::Constant(std::max(n, lw.heart_nodes.empty() ? 0 : lw.heart_nodes.back() + 1), NAN);
  for (Eigen::Index i = 0; i < map.size(); ++i) T[map[i]] = it->second(i, 0);
  if (coords) { // the submesh's coordinates carried to the model's node ids
    const ApdCoordinates sub = apd_coordinates(act, it->second.col(0));
    coords->transmural = coords->apicobasal = coords->ventricle = Eigen::VectorXd::Constant(T.size(), NAN);
    for (Eigen::Index i = 0; i < map.size(); ++i) {
      if (sub.transmural.size()) coords->transmural[map[i]] = sub.transmural[i];
      if (sub.ventricle.size()) coords->ventricle[map[i]] = sub.ventricle[i];
      coords->apicobasal[map[i]] = sub.apicobasal[i];
    }
    if (!sub.transmural.size()) coords->transmural.resize(0);
    if (!sub.ventricle.size()) coords->ventricle.resize(0);
  }
  return T;
}

} // namespace ecgtwin::forward
