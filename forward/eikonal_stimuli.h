#pragma once
/// Stimulus sites (stimuli.json), the interchange file written by the anatomy generator:
///   {"units": {"onset_ms": "ms", "centre": "mm", "radius": "mm"},
///    "sites": [{"name": "lv_septum", "onset_ms": 0.0, "nodes": [12, 40, ...]},
///              {"name": "rv_free", "onset_ms": 5.0, "centre": [x, y, z], "radius": 2.0}]}
/// Node ids are 0-based ids of the mesh given to `ecgtwin eikonal`. A centre/radius site
/// stimulates every node of an active tet within `radius` of `centre`, at the exact time
/// from the centre; a node site stimulates its nodes at one onset.
#include "core/mesh.h"

#include <array>
#include <string>
#include <vector>

namespace ecgtwin::forward {

struct StimulusSite {
  std::string name;
  double onset_ms = 0;          ///< ms
  std::vector<long> nodes;      ///< node ids (if given)
  bool ball = false;            ///< true: centre/radius site instead of nodes
  Eigen::Vector3d centre{0, 0, 0}; ///< mm
  double radius = 0;            ///< mm
};

/// Reads stimuli.json; throws FormatError "file: sites[2].nodes[5]: ..." on an unknown key
/// (top level: units, sites, nodes_refer_to; units: onset_ms, centre, radius; a site: name,
/// onset_ms, nodes, centre, radius), a missing field, a negative node id, a negative radius, a non-finite number, wrong units, no
/// sites, or malformed JSON; IoError when the file cannot be read. Ranges are checked
/// against the mesh by stimulus_times.
std::vector<StimulusSite> read_stimuli(const std::string& path);
void write_stimuli(const std::string& path, const std::vector<StimulusSite>& sites);

/// The solver's initial state from the sites.
struct StimulusInit {
  Eigen::VectorXd time; ///< #V ms, +inf where no site stimulates
  std::vector<int> site; ///< #V index of the site that gave the time (−1: none)
  /// Per site, the metric D⁻¹ (as TetMetrics) of the tet holding a ball site's centre (or
  /// of the nearest active node's first active tet when the centre lies outside); zeros
  /// for node sites.
  std::vector<std::array<double, 6>> ball_metric;
};

/// Initial times: a node site gives each of its active nodes its onset (one onset for the
/// whole set); a ball site gives each active node within `radius` (Euclidean) of its
/// centre the exact time onset + sqrt((x − c)ᵀ M (x − c)), M = D⁻¹ of the tet holding the
/// centre. A node in several sites takes the earliest time. `active` (#V) marks nodes of
/// active tets, `metrics` are the solver's (NaN rows passive).
/// Throws FormatError naming `stimuli_name` for a node id out of range, AlgorithmError for
/// a site whose nodes all lie outside active tissue or a ball holding no active node.
StimulusInit stimulus_init(const std::vector<StimulusSite>& sites, const Points& V, const Tets& T,
                           const Eigen::Matrix<double, Eigen::Dynamic, 6, Eigen::RowMajor>& metrics,
                           const std::vector<char>& active, const std::string& stimuli_name);

} // namespace ecgtwin::forward
