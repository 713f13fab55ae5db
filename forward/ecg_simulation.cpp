#include "forward/ecg_simulation.h"

#include "forward/ecg_leads.h"
#include "geometry/errors.h"
#include "geometry/io/read_mesh.h"
#include "geometry/mesh_hash.h"
#include "geometry/submesh.h"

#include <tbb/parallel_for.h>

#include <cmath>
#include <vector>

namespace ecgtwin {
namespace {

/// φ (n × #E) with φ(k, e) = Σ_h W(e, h) V_m(h, k·dt): heart nodes in fixed groups and
/// blocks (independent of the thread count, so the sums are deterministic); per block the
/// AP of each node at every sample (vectorised over time), then one matrix product, so
/// W is read once instead of once per sample.
Eigen::MatrixXd blocked_potentials(const RowMatrix& W, const Eigen::VectorXd& T, const Eigen::VectorXd& apd,
                                   const ApTemplate& ap, long n, double dt) {
  const Eigen::Index H = W.cols(), E = W.rows(), block = 64, groups = 64;
  const Eigen::Index per_group = ((H + groups - 1) / groups + block - 1) / block * block;
  const Eigen::ArrayXd t = Eigen::ArrayXd::LinSpaced(n, 0, double(n - 1)) * dt;
  std::vector<Eigen::MatrixXd> part(size_t(groups), Eigen::MatrixXd::Zero(n, E));
  tbb::parallel_for(Eigen::Index(0), groups, [&](Eigen::Index g) {
    Eigen::MatrixXd vb(n, block);
    for (Eigen::Index h0 = g * per_group; h0 < std::min(H, (g + 1) * per_group); h0 += block) {
      const Eigen::Index c = std::min(block, H - h0);
      for (Eigen::Index j = 0; j < c; ++j) {
        const Eigen::ArrayXd tau = t - T[h0 + j];
        const Eigen::ArrayXd tp = tau.max(0.0);
        const Eigen::ArrayXd v = ap.rest + (ap.peak - ap.rest) * (1 - (-tp / ap.tau_up).exp()) /
                                               (1 + ((tp - apd[h0 + j]) / ap.tau_rep).exp());
        vb.col(j) = (tau >= 0).select(v, ap.rest).matrix();
      }
      part[size_t(g)].noalias() += vb.leftCols(c) * W.middleCols(h0, c).transpose();
    }
  });
  Eigen::MatrixXd phi = Eigen::MatrixXd::Zero(n, E);
  for (const auto& p : part) phi += p;
  return phi;
}

} // namespace

analysis::Ecg simulate_ecg(const LeadWeights& lw, const Eigen::VectorXd& activation, const ApTemplate& ap,
                           const EcgOptions& o) {
  const Eigen::Index H = Eigen::Index(lw.heart_nodes.size());
  Eigen::VectorXd T(H), apd(H);
  for (Eigen::Index h = 0; h < H; ++h) {
    const int node = lw.heart_nodes[size_t(h)];
    if (node >= activation.size())
      throw UsageError("activation has " + std::to_string(activation.size()) + " nodes, the lead weights' model " +
                       "has heart node " + std::to_string(node));
    T[h] = activation[node];
    if (!std::isfinite(T[h]))
      throw AlgorithmError("heart node " + std::to_string(node) + " has no activation time");
  }
  const double tmin = T.minCoeff();
  for (Eigen::Index h = 0; h < H; ++h) {
    apd[h] = ap.apd(T[h], tmin);
    if (!(apd[h] > 0)) throw AlgorithmError("APD at heart node " + std::to_string(lw.heart_nodes[size_t(h)]) +
                                            " is not positive: APD0 too short for k");
  }
  if (!(o.dt_ms > 0) || !(o.duration_ms > 0)) throw UsageError("duration and time step must be positive");
  const long n = long(std::floor(o.duration_ms / o.dt_ms + 1e-9)) + 1;
  const Eigen::MatrixXd phi = blocked_potentials(lw.W, T, apd, ap, n, o.dt_ms);
  return twelve_leads(lw.electrodes, phi, o.dt_ms);
}

Eigen::VectorXd read_model_activation(const std::string& path, const std::string& map_path,
                                      const LeadWeights& lw) {
  const TetMesh act = read_mesh(path);
  const auto it = act.point_data.find("activation");
  if (it == act.point_data.end() || it->second.cols() != 1) throw FormatError(path, "no point data array 'activation'");
  if (map_path.empty()) {
    if (mesh_hash(act) != lw.mesh_hash)
      throw AlgorithmError(path + ": not the mesh of the lead weights (hash mismatch); give --map for a submesh");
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
  return T;
}

} // namespace ecgtwin
