#pragma once
/// The quality pass over a halo mesh: CGAL 5.5 tetrahedral_isotropic_remeshing with frozen
/// boundaries, restricted to the halo (the heart is loaded too, with subdomain index 0
/// during the call, so that the loaded domain has one boundary surface; DESIGN.md traps).
#include "remesh/fill.h"

namespace ecgtwin {

struct ImproveOptions {
  int iterations = 3;          ///< CGAL remeshing iterations
  double seconds = 120;        ///< wall-clock bound (child process)
  /// Target edge length near the heart (mm) and near the sphere; the size is blended by
  /// the distances to both: (h_heart·d_sphere + h_sphere·d_heart)/(d_heart + d_sphere).
  double h_heart = 0, h_sphere = 0;
  Eigen::Vector3d centre = Eigen::Vector3d::Zero(); ///< sphere centre, mm
  double radius = 0;                                ///< sphere radius, mm
};

/// Remeshes the interior of `halo` (points [0, n_fixed) are its boundary points, kept).
/// `heart_V`/`heart_T` is the heart inside the hole; `heart_to_halo[v]` = the halo point id
/// of heart point v, or -1 for a heart point that is not on the halo's boundary.
/// `heart_F` = the heart's boundary triangles in heart ids (for the sizing field).
/// Returns the new halo mesh (canonical, checked by check_region against `boundary`).
/// Throws AlgorithmError on failure, timeout or a non-conforming result.
RegionMesh improve_halo(const RegionMesh& halo, int n_fixed, const Tris& boundary,
                        const Points& heart_V, const Tets& heart_T, const Tris& heart_F,
                        const Eigen::VectorXi& heart_to_halo, const ImproveOptions& options);

} // namespace ecgtwin
