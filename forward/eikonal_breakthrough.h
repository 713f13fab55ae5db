#pragma once
/// Epicardial breakthrough sites of an activation map: where the excitation first reaches
/// the outer surface of the heart muscle.
#include "core/mesh.h"
#include "geometry/tag_table.h"

#include <string>
#include <vector>

namespace ecgtwin::forward {

struct BreakthroughOptions {
  double radius_mm = 10; ///< a site is the earliest epicardial node within this distance
  int max_sites = 10;    ///< at most this many, earliest first
};

struct BreakthroughSite {
  long node = -1;                       ///< mesh node id
  double time_ms = 0;                   ///< its activation time
  Eigen::Vector3d xyz{0, 0, 0};         ///< mm
};

/// The epicardium: boundary faces of the heart-muscle tets (myocardium, endocardium)
/// whose inside tet is myocardium and whose other side is not a blood pool (lv/rv/la/ra
/// blood) — on a heart-only mesh that drops the endocardial layer's faces too. A
/// breakthrough site is an epicardial node with a finite activation time that is the
/// earliest of all epicardial nodes within `radius_mm` (ties to the lower id). Sorted by
/// time, then id; empty if no epicardial node is activated. Throws UsageError if
/// `activation` does not have one entry per node.
std::vector<BreakthroughSite> breakthrough_sites(const TetMesh& mesh, const TagTable& tags,
                                                 const Eigen::VectorXd& activation,
                                                 const BreakthroughOptions& options = {});

} // namespace ecgtwin::forward
