#pragma once
/// Tetrahedral meshing of a labelled domain given by a function (point -> label, 0 =
/// outside) with CGAL Mesh_3 (Labeled_mesh_domain_3, sequential, no feature protection),
/// followed by optional Lloyd/ODT smoothing and perturb + exude for sliver removal.
/// This file pair holds ALL the CGAL Mesh_3 template instantiation of ecgtwin::anatomy.
#include "core/mesh.h"

#include <functional>

namespace ecgtwin::anatomy {

struct LabelledMeshingOptions {
  Eigen::Vector3d lo{-1, -1, -1}, hi{1, 1, 1}; ///< bounding box of the domain, mm
  /// Target size (mm) at a point: CGAL's facet_size and cell_size bound (radius of
  /// surface Delaunay balls and of cell circumspheres).
  std::function<double(const Eigen::Vector3d&)> size;
  double facet_angle = 25;          ///< lower bound on surface triangle angles, degrees
  double facet_distance = 1.0;      ///< surface approximation error bound, mm
  double radius_edge_ratio = 2.5;   ///< cell circumradius / shortest edge bound
  double relative_error_bound = 1e-6; ///< of the surface intersection bisection
  bool lloyd = false, odt = false;  ///< global smoothers (slow), off by default
  bool perturb = true, exude = true;
  double sliver_bound = 12;         ///< perturb/exude target dihedral angle, degrees
  unsigned int seed = 0;            ///< seeds CGAL's random generators
};

/// Meshes the domain. Returns points (mm), positively oriented tets, and tag = the label
/// of each cell. Deterministic for a given seed (sequential Mesh_3, time stamps, no time
/// limits). Throws AlgorithmError if the result is empty.
TetMesh mesh_labelled_domain(const std::function<int(const Eigen::Vector3d&)>& label,
                             const LabelledMeshingOptions& options);

} // namespace ecgtwin::anatomy
