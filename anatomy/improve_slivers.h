#pragma once
/// Removes the slivers that CGAL's perturb/exude leave behind (tets whose four vertices
/// all lie on tissue interfaces, which exude cannot touch): a deterministic greedy
/// hill-climb that moves one vertex of a bad tet at a time to the candidate position that
/// maximises the smallest dihedral angle over the vertex's tets. Connectivity and tags
/// never change; a vertex moves at most `max_move` times its shortest incident edge in
/// total, so interfaces move by a fraction of the local mesh size.
#include "core/mesh.h"

#include <vector>

namespace ecgtwin::anatomy {

struct SliverOptions {
  double target_deg = 12;  ///< tets below this minimum dihedral angle are worked on
  int passes = 12;         ///< sweeps over the bad tets
  double max_move = 0.35;  ///< total displacement bound, fraction of the shortest edge
  std::vector<bool> fixed; ///< per node: never moved (empty: every node may move)
};

struct SliverReport {
  double min_before_deg = 0, min_after_deg = 0; ///< smallest dihedral angle
  long bad_before = 0, bad_after = 0;           ///< tets below target_deg
  double max_displacement = 0;                  ///< mm
};

/// Moves points of `mesh` in place. Result is independent of thread count (serial).
SliverReport improve_slivers(TetMesh& mesh, const SliverOptions& options = {});

} // namespace ecgtwin::anatomy
