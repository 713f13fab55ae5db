#include "anatomy/sites.h"

#include <cmath>
#include <limits>

namespace ecgtwin::anatomy {
namespace {

// Electrode levels (docs/anatomy.md): 4th and 5th intercostal spaces at the sternum,
// Mason-Likar limb positions (infraclavicular fossae, left lower abdomen).
constexpr double kIcs4Z = 100, kIcs5Z = 75, kSternalBorderX = 20, kClavicleZ = 200,
                 kInfraclavicularX = 0.62, kAbdomenZ = -180, kAbdomenX = 0.55,
                 kMidclavicularX = 0.5, kAnteriorAxillaryDeg = 30;

Eigen::Vector3d to_torso(const TorsoDims& d, const Eigen::Vector3d& h) {
  const HeartFrame f = heart_frame(d);
  return f.origin + d.heart_scale * (h.x() * f.p + h.y() * f.q + h.z() * f.l);
}

/// Point on a prolate ellipsoid (centre shifted by `p0` along p) at longitudinal l and
/// angle theta around the axis (0 = towards the RV).
Eigen::Vector3d on_ellipsoid(double p0, double rp, double rq, double L, double l, double theta) {
  const double s = std::sqrt(std::max(0.0, 1.0 - (l / L) * (l / L)));
  return {p0 + rp * s * std::cos(theta), rq * s * std::sin(theta), l};
}

int nearest(const TetMesh& m, const std::vector<bool>& mask, const Eigen::Vector3d& x) {
  int best = -1;
  double bd = std::numeric_limits<double>::infinity();
  for (Eigen::Index v = 0; v < m.V.rows(); ++v) {
    if (!mask[static_cast<size_t>(v)]) continue;
    const double dd = (m.V.row(v).transpose() - x).squaredNorm();
    if (dd < bd) { bd = dd; best = static_cast<int>(v); }
  }
  return best;
}

nlohmann::json xyz(const Eigen::Vector3d& x) { return {x.x(), x.y(), x.z()}; }

} // namespace

std::vector<Site> fascicle_sites(const TorsoDims& d) {
  const double deg = M_PI / 180.0, r = d.lv_endo_r, L = d.lv_endo_l;
  return {
      {"lv_septal", 0.0, to_torso(d, on_ellipsoid(0, r, r, L, 0.35 * L, 0))},
      {"lv_anterior", 2.0, to_torso(d, on_ellipsoid(0, r, r, L, 0.2 * L, 70 * deg))},
      {"lv_posterior", 2.0, to_torso(d, on_ellipsoid(0, r, r, L, 0.5 * L, -70 * deg))},
      {"rv_septal", 5.0,
       to_torso(d, on_ellipsoid(0, d.lv_epi_r, d.lv_epi_r, d.lv_epi_l, 0.35 * d.lv_epi_l, 0))},
      {"rv_moderator_band", 7.0,
       to_torso(d, on_ellipsoid(d.rv_shift, d.rv_endo_p, d.rv_endo_q, d.rv_endo_l,
                                0.55 * d.rv_endo_l, 0))},
  };
}

nlohmann::json stimuli_json(const TorsoDims& d, const TetMesh& m,
                            const std::vector<bool>& wall_node, double radius) {
  return stimuli_json(d, m, wall_node, radius, fascicle_sites(d));
}

nlohmann::json stimuli_json(const TorsoDims& d, const TetMesh& m, const std::vector<bool>& wall_node,
                            double radius, const std::vector<Site>& given) {
  nlohmann::json sites = nlohmann::json::array();
  const double rad = radius * d.heart_scale;
  for (const Site& s : given) {
    std::vector<int> nodes;
    for (Eigen::Index v = 0; v < m.V.rows(); ++v)
      if (wall_node[static_cast<size_t>(v)] && (m.V.row(v).transpose() - s.centre).norm() <= rad)
        nodes.push_back(static_cast<int>(v));
    if (nodes.empty()) nodes.push_back(nearest(m, wall_node, s.centre));
    sites.push_back({{"name", s.name}, {"onset_ms", s.onset_ms}, {"centre", xyz(s.centre)},
                     {"radius", rad}, {"nodes", nodes}});
  }
  return {{"units", {{"onset_ms", "ms"}, {"centre", "mm"}, {"radius", "mm"}}},
          {"nodes_refer_to", "model.vtu point ids (0-based); re-resolve centre+radius on a submesh"},
          {"sites", sites}};
}

nlohmann::json landmarks_json(const TorsoDims& d, const TetMesh& m, const std::vector<bool>& skin_node) {
  const Eigen::Vector3d v2 = anterior_skin_point(d, kSternalBorderX, kIcs4Z);
  const Eigen::Vector3d v4 = anterior_skin_point(d, kMidclavicularX * d.a, kIcs5Z);
  const Eigen::Vector3d mid = 0.5 * (v2 + v4);
  const std::vector<std::pair<std::string, Eigen::Vector3d>> targets = {
      {"R", anterior_skin_point(d, -kInfraclavicularX * d.a, kClavicleZ)},
      {"L", anterior_skin_point(d, kInfraclavicularX * d.a, kClavicleZ)},
      {"F", anterior_skin_point(d, kAbdomenX * d.a, kAbdomenZ)},
      {"V1", anterior_skin_point(d, -kSternalBorderX, kIcs4Z)},
      {"V2", v2},
      {"V3", anterior_skin_point(d, mid.x(), mid.z())},
      {"V4", v4},
      {"V5", skin_point(d, kAnteriorAxillaryDeg * M_PI / 180.0, kIcs5Z)},
      {"V6", skin_point(d, 0.0, kIcs5Z)},
  };
  nlohmann::json el = nlohmann::json::array();
  for (const auto& [name, x] : targets)
    el.push_back({{"name", name}, {"xyz", xyz(x)}, {"skin_node", nearest(m, skin_node, x)}});
  return {{"units", {{"xyz", "mm"}}},
          {"frame", {{"x", "subject's left"}, {"y", "anterior"}, {"z", "superior"}}},
          {"electrodes", el},
          {"torso_si_axis", {{"inferior", xyz({0, 0, -d.c})}, {"superior", xyz({0, 0, d.c})}}}};
}

} // namespace ecgtwin::anatomy
