#pragma once
/// Activation times of a heart mesh: tissues and velocities (cv table), stimuli, the
/// Eikonal solver, and the checks a user needs (unreached regions, passive nodes).
#include "forward/cv_table.h"
#include "forward/eikonal.h"
#include "forward/eikonal_stimuli.h"
#include "core/errors.h"

#include <string>
#include <vector>

namespace ecgtwin::forward {

/// Active nodes that no stimulus reaches, refused unless ActivationOptions::allow_unreached.
struct UnreachedNodesError : AlgorithmError {
  using AlgorithmError::AlgorithmError;
};

struct ActivationOptions {
  bool allow_unreached = false; ///< false: an active region no stimulus reaches is an error
  std::string mesh_name = "mesh";       ///< names the mesh in errors
  std::string stimuli_name = "stimuli"; ///< names the stimuli file in errors
  /// true: the factored scheme (EikonalOptions::sources), every stimulated node of a node
  /// site a point source with its onset and the metric of its first active tet, a ball
  /// site one source at its centre; false: the plain update. Both keep the sites' fronts
  /// apart (EikonalOptions::sources).
  bool factored = true;
  EikonalOptions eikonal; ///< its sources / initial_source are replaced when factored
};

struct Activation {
  /// #V activation times, ms. NaN for nodes touching no active tet (blood pools) and,
  /// with allow_unreached, for active nodes no front reaches.
  Eigen::VectorXd time;
  double first = 0, last = 0; ///< earliest and latest activation, ms
  long last_node = -1;        ///< the last-activated node
  std::string last_region;    ///< its tissue name (tag table) or "tag N"
  long active_nodes = 0, passive_nodes = 0, unreached_nodes = 0;
  EikonalStats stats;
};

/// Computes activation. Tissue of a tet: mesh.tag through `tags`; velocities: `cv`
/// (tissues without velocity are passive). Throws as tet_metrics and stimulus_times do,
/// and UnreachedNodesError (an AlgorithmError) naming the region size and a node (id, position, tissue) when active
/// nodes are unreached and !allow_unreached.
Activation compute_activation(const TetMesh& mesh, const TagTable& tags, const CvTable& cv,
                              const std::vector<StimulusSite>& stimuli,
                              const ActivationOptions& options = {});

} // namespace ecgtwin::forward
