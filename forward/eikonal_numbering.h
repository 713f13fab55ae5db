#pragma once
// The solver's own numbering of a mesh (internal to forward/eikonal.cpp).
#include "forward/eikonal.h"

#include <Eigen/Core>

#include <vector>

namespace ecgtwin::forward::detail {

/// The mesh renumbered for memory locality: meshes come with nodes and tets in an
/// arbitrary order (on the sample hearts the vertices of one tet lie ~35k ids apart), so
/// every round waits on memory. Nodes of active tets come first, in Morton order of their
/// position; tets are grouped by their smallest new vertex id. A tet keeps its vertex order
/// and every step of the solver is independent of the numbering (offers are minima, rounds
/// are sets), so the times are the same bit for bit.
struct Renumbered {
  Points V;
  Tets T;
  TetMetrics m;
  Eigen::VectorXd initial;
  EikonalOptions o;
  std::vector<int> old_of; ///< new node id -> given node id
};

/// The mesh, its metrics, initial times and the options' per-node sources in the
/// solver's numbering.
Renumbered renumber(const Points& V, const Tets& T, const TetMetrics& m, const Eigen::VectorXd& initial,
                    const EikonalOptions& o);

} // namespace ecgtwin::forward::detail
