#pragma once
/// Fascicle root sites (stimuli.json) and 12-lead electrode targets (landmarks.json) of
/// the analytic model; positions and sources in docs/anatomy.md.
#include "anatomy/torso_geometry.h"
#include "core/mesh.h"

#include <nlohmann/json.hpp>
#include <vector>

namespace ecgtwin::anatomy {

struct Site {
  std::string name;
  double onset_ms = 0;
  Eigen::Vector3d centre; ///< mm, on the analytic endocardium
};

/// The five root sites: lv_septal, lv_anterior, lv_posterior, rv_septal, rv_moderator_band.
std::vector<Site> fascicle_sites(const TorsoDims& d);

/// stimuli.json: {"units", "sites": [{name, onset_ms, centre, radius, nodes}]}; nodes are
/// the `wall_node` ids within `radius` of the centre, or the nearest one if none is.
nlohmann::json stimuli_json(const TorsoDims& d, const TetMesh& mesh,
                            const std::vector<bool>& wall_node, double radius);
/// The same for given sites (e.g. moved onto a real endocardium).
nlohmann::json stimuli_json(const TorsoDims& d, const TetMesh& mesh, const std::vector<bool>& wall_node,
                            double radius, const std::vector<Site>& sites);

/// landmarks.json: electrode targets R, L, F, V1..V6 on the analytic skin (mm) with the
/// nearest `skin_node`, and the torso SI axis ends.
nlohmann::json landmarks_json(const TorsoDims& d, const TetMesh& mesh,
                              const std::vector<bool>& skin_node);

} // namespace ecgtwin::anatomy
