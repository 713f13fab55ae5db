#pragma once
/// Cleaning of a carved region of a tetrahedral mesh (the halo of `ecgtwin halo`): cells
/// are added to or removed from the region until its boundary against the rest of the
/// mesh is a closed 2-manifold without thin notches, so that the region can be meshed
/// again against that boundary with good dihedral angles (docs/remesh.md). Units: deg.
#include "core/errors.h"
#include "core/mesh.h"

#include <array>
#include <utility>
#include <vector>

namespace ecgtwin::remesh {

struct CarveOptions {
  /// The region-side angle at every boundary edge (the sum of the dihedral angles at that
  /// edge of the region's cells around it) must be at least this (deg); the cells of a
  /// thinner wedge leave the region. A tet of the remeshed region that has a face on the
  /// boundary cannot have a larger dihedral angle there than this wedge.
  double min_wedge = 60;
  int max_rounds = 80;   ///< rounds of checks and fixes before giving up (AlgorithmError)
  int fill_rounds = 4;   ///< in the first rounds, addable cells with >= 3 faces on the region join it
};

/// The carved region is still not clean after CarveOptions::max_rounds (a larger or smaller
/// ball, or another min_wedge, may succeed).
struct CarveNotCleanError : AlgorithmError {
  explicit CarveNotCleanError(int rounds);
  int rounds;
};

/// What the cleaning did.
struct CarveStats {
  int rounds = 0;
  long added = 0, removed = 0, detached = 0, enclosed = 0; ///< cells
  long boundary_faces = 0;
  double min_wedge = 0;   ///< smallest region-side angle at a boundary edge, deg
};

/// Face neighbours of a tet mesh: nbr[4t + k] = the tet across face k (kTetFaces) of tet t,
/// -1 on the mesh's boundary.
std::vector<int> face_neighbours(const Tets& T);

/// Where a set of triangles (point ids < n_points) is not a closed 2-manifold: edges not
/// shared by exactly two triangles, and points whose triangles do not form one fan.
struct ManifoldDefects {
  std::vector<std::pair<int, int>> edges;
  std::vector<int> points;
  bool empty() const { return edges.empty() && points.empty(); }
};
ManifoldDefects manifold_defects(const std::vector<std::array<int, 3>>& faces, long n_points);

/// Cleans `region` (one flag per cell of m, 1 = in the region) in place. `fixed` cells are
/// in the region and never leave it (the heart); `addable` cells may join it. Rules, until
/// none applies: a region cell on the mesh's outer boundary leaves; region cells not face-
/// connected to a fixed cell leave; non-region cells enclosed by the region (not face-
/// connected to the mesh's outer boundary) join if addable; in the first fill_rounds, an
/// addable cell with three or four faces on the region joins; at every boundary edge that
/// is not shared by exactly two boundary faces, or whose region-side angle is below
/// min_wedge, and at every boundary vertex whose boundary faces do not form one fan, the
/// non-fixed region cells at that edge/vertex leave. Cells that left never rejoin by the
/// fill rule. Throws AlgorithmError if a fixed cell would have to leave or has a point on
/// the boundary, if an enclosed cell is not addable, or CarveNotCleanError after max_rounds.
CarveStats clean_region(const TetMesh& m, std::vector<char>& region, const std::vector<char>& fixed,
                        const std::vector<char>& addable, const CarveOptions& options = {});

} // namespace ecgtwin::remesh
