#pragma once
/// Small pieces of myocardium that Mesh_3 leaves cut off from the ventricular wall (a few
/// tets inside a blood pool or against the base, touching the wall through passive tissue
/// only). No stimulus can reach them, so `eikonal` would refuse the model; they are given
/// back to the passive tissue around them here, before the wall is used.
#include "core/mesh.h"

namespace ecgtwin::anatomy {

struct IslandReport {
  long components = 0;   ///< node-connected components of `active_tag` cells
  long removed_tets = 0; ///< cells re-tagged (all components but the largest, if small)
  long kept_large = 0;   ///< other components left alone because they are not small
};

/// Components are formed through shared nodes (what the Eikonal solver propagates over).
/// Every component but the largest with at most `max_fraction` of the active cells gets,
/// cell by cell, the most common non-active tag among the cells sharing a node with it
/// (ties: the smallest tag; none: `fallback_tag`). Deterministic, sequential.
IslandReport remove_wall_islands(TetMesh& m, int active_tag, int fallback_tag, double max_fraction = 0.01);

} // namespace ecgtwin::anatomy
