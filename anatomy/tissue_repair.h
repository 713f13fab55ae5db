#pragma once
/// After meshing, every tissue submesh must be a valid mesh on its own: `halo`, `extract`
/// and openCARP cut the model by tags, and a submesh with non-manifold edges or vertices
/// (two pieces of a tissue meeting only along an edge or at a point, e.g. at a thin strip
/// of base between the LV and RV openings) breaks them. repair_tissue_submeshes re-tags
/// the few tets around each such edge or vertex; check_tissue_submeshes refuses what is
/// left. docs/anatomy.md, "Checks after meshing".
#include "core/mesh.h"

#include <string>
#include <vector>

namespace ecgtwin::anatomy {

/// One tissue submesh: its name (for messages) and tags; `retaggable`, if not empty, the
/// tags its repair may change and change to (instead of the repair call's list), e.g. the
/// tissues outside the heart for an organ, so that repairing it leaves the heart alone.
struct TissueGroup {
  std::string name;
  std::vector<int> tags;
  std::vector<int> retaggable{};
};

struct TissueRepairReport {
  int rounds = 0;                    ///< rounds run (each: find every defect, re-tag)
  long retagged = 0;                 ///< tets whose tag changed
  long edges = 0, vertices = 0;      ///< non-manifold edges / vertices met (all rounds)
  std::vector<std::string> repaired; ///< "heart: 3 edges, 1 vertex" per group repaired
};

/// The submeshes repaired and checked after meshing besides the heart, in the default tag
/// numbering: lv_blood and rv_blood (re-tagged only among the heart tissues) and lungs and
/// liver (re-tagged only among the tissues outside the heart, so the heart is left alone).
/// Not in it, counted only: the heart wall alone (one to three tets thick on a real heart),
/// bone and fat (tagged by volume fraction, one tet thick by construction), skin and torso;
/// repairing those too re-tagged 6,840 of the 75,751 tets of a tiny model of the dilated
/// test heart (9 %, mostly fat) and still left defects after 16 rounds.
std::vector<TissueGroup> organ_groups();

/// At each non-manifold boundary edge (vertex) of a group's submesh, the tets around the
/// edge (vertex) are split into those in the group and the others; the smaller side is
/// re-tagged: the others take the group's most common tag there (filling the notch), or
/// the group's tets take the most common other tag (cutting the pinch). Only tags in
/// the group's `retaggable` (if empty: the call's `retaggable`) change, and only to tags in
/// it (both empty: any). Up to `max_rounds` rounds,
/// deterministic (sequential, in id order).
TissueRepairReport repair_tissue_submeshes(TetMesh& m, const std::vector<TissueGroup>& groups,
                                           const std::vector<int>& retaggable = {}, int max_rounds = 8);

/// Throws AlgorithmError naming the group, the defect, its entity and where (mm) if the
/// whole mesh or a group's submesh is not valid (geometry/mesh_defects.h).
void check_tissue_submeshes(const TetMesh& m, const std::vector<TissueGroup>& groups);

/// Per group with defects: "fat: 12 non-manifold edges, 3 non-manifold vertices" (not refused).
std::vector<std::string> count_tissue_defects(const TetMesh& m, const std::vector<TissueGroup>& groups);

} // namespace ecgtwin::anatomy
