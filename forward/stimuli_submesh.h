#pragma once
/// A model's stimuli.json carried onto a submesh of it (e.g. the heart that `ecgtwin halo`
/// cuts out): node ids of the model become node ids of the submesh, through the
/// submesh's index map (meshtool's .nod: the model point of each submesh point, as halo's
/// heart.nod and extract's .nod hold). No mesh is read: the map is exact where matching
/// points by position would need both meshes (1.7 million points at the paper's
/// resolution).
#include <Eigen/Core>

#include <cstddef>
#include <string>

namespace ecgtwin::forward {

struct StimuliOnSubmesh {
  std::size_t sites = 0;       ///< sites in the file
  std::size_t node_sites = 0;  ///< sites given by node ids (renumbered)
  std::size_t nodes_in = 0;    ///< node ids read over all node sites
  std::size_t nodes_kept = 0;  ///< of them on the submesh (written)
};

/// Reads `stimuli_path` (strictly, as read_stimuli does), renumbers every site's "nodes"
/// onto the submesh whose map is `point_parent` (submesh point i is model point
/// point_parent[i]), keeping their order and dropping the ids not on the submesh, sets
/// "nodes_refer_to" to `nodes_refer_to`, and writes `output_path` atomically; every other
/// key (centre, radius, onset_ms, units, ...) is kept as it is, in the file's key order.
/// A centre/radius site without nodes is copied unchanged. Throws FormatError naming
/// `map_name` for a negative or repeated model id in the map, FormatError naming the
/// stimuli file for a malformed one, AlgorithmError naming the site for a node site none
/// of whose nodes is on the submesh.
StimuliOnSubmesh stimuli_on_submesh(const std::string& stimuli_path, const Eigen::VectorXi& point_parent,
                                    const std::string& map_name, const std::string& nodes_refer_to,
                                    const std::string& output_path);

} // namespace ecgtwin::forward
