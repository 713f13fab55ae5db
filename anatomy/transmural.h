#pragma once
/// Transmural coordinate of the heart wall: the P1 finite-element solution of Laplace's
/// equation on the wall tets with phi = 0 on the endocardial nodes and phi = 1 on the
/// epicardial nodes (natural Neumann condition elsewhere, e.g. on the base). One sparse
/// Cholesky factorisation (CHOLMOD, simplicial so that the result does not depend on the
/// BLAS thread count).
#include "core/mesh.h"

#include <vector>

namespace ecgtwin::anatomy {

/// `wall` (#T) marks the tets of the wall; `endo`, `epi` (#V) mark the Dirichlet nodes
/// (endo wins where both are set). Returns #V values: phi in [0,1] on wall nodes, -1 on
/// every other node. Throws AlgorithmError if the wall has no endo or no epi node, or if
/// the factorisation fails.
Eigen::VectorXd transmural_coordinate(const TetMesh& mesh, const std::vector<bool>& wall,
                                      const std::vector<bool>& endo,
                                      const std::vector<bool>& epi);

/// P1 gradient (1/mm) of nodal values `u` on tet t.
Eigen::Vector3d tet_gradient(const TetMesh& mesh, Eigen::Index t, const Eigen::VectorXd& u);

} // namespace ecgtwin::anatomy
