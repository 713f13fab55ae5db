#pragma once
/// The tetrahedralisation of a region bounded by given triangles, keeping every boundary
/// triangle exactly (Gmsh 4.8 C++ API: discrete surfaces, a volume with holes), and the
/// checks that a result conforms to its boundary. Units: mm.
#include "core/mesh.h"

#include <string>
#include <utility>
#include <vector>

namespace ecgtwin::remesh {

struct FillOptions {
  int algorithm = 1;       ///< Gmsh Mesh.Algorithm3D: 1 Delaunay (default), 10 HXT, 4 Frontal
  bool optimize = true;    ///< Gmsh's tet optimiser (Mesh.Optimize)
  double seconds = 600;    ///< wall-clock bound of the Gmsh run (in a child process); paper resolution needs ~120 s under load
  /// Further Gmsh options set before meshing (name, value), e.g. {"Mesh.OptimizeNetgen", 1}.
  std::vector<std::pair<std::string, double>> set;
};

/// A region mesh: points = the input points (same ids, same coordinates) followed by new
/// interior points; tets positively oriented.
struct RegionMesh {
  Points V;   ///< #V by 3, the first n rows are the input points, mm
  Tets T;     ///< #T by 4
};

/// Tetrahedralises the region inside the closed surface `outside` (ids into P) and
/// outside each closed surface of `holes` (all in the same id space). Gmsh runs single-
/// threaded in a child process (run_bounded), General.Terminal = 0. The result is
/// canonical: new points sorted by coordinates, tets sorted, so it does not depend on
/// Gmsh's numbering. Throws AlgorithmError if Gmsh fails, times out, or the result does
/// not conform to the boundary (check_region).
/// Whether this build has Gmsh (CMake option ECGTWIN_WITH_GMSH, default ON). Without it,
/// fill_region and fill_region_with_fallback throw UsageError saying so.
bool gmsh_built();
extern const char* const gmsh_missing; ///< that UsageError's message

RegionMesh fill_region(const Points& P, const Tris& outside, const std::vector<Tris>& holes,
                       const FillOptions& options = {});

/// Checks a region mesh against its boundary: every tet has positive volume, every face
/// is shared by two tets or is one of `boundary` (exactly once, as an unordered triple),
/// every boundary triangle is used, and points [0, n_fixed) equal `fixed` bit for bit.
/// Returns "" if all hold, else a one-line description of the first failure.
/// A failing face is named with its ids, its centroid (mm) and, when `n_outside` >= 0 (the
/// first n_outside rows of `boundary` are the outer boundary, the rest the heart surface),
/// the surface it belongs to.
std::string check_region(const RegionMesh& m, const Tris& boundary, const Points& fixed, long n_outside = -1);

/// fill_region, falling back when Gmsh fails or its result does not conform: first the
/// boundary is checked (remesh/boundary_check.h: AlgorithmError naming a fatal defect;
/// a non-manifold edge or point is named in the final error if every attempt fails), then the requested
/// algorithm, then (without the extra options `set`) the other of Delaunay/HXT, Delaunay
/// without Gmsh's optimiser, Frontal. `note`
/// lists the failed attempts ("" if the first succeeded). Throws AlgorithmError listing
/// every attempt and its reason (each names the face and where) if all fail.
RegionMesh fill_region_with_fallback(const Points& P, const Tris& outside, const std::vector<Tris>& holes,
                                     const FillOptions& options, std::string& note);

/// Canonical order: points [n_fixed, #V) sorted lexicographically by coordinates, each
/// tet rotated (keeping orientation) to start with its smallest id, tets sorted.
void canonicalize(RegionMesh& m, int n_fixed);

/// Binary (de)serialisation of a RegionMesh, for the child-process boundary.
std::string pack(const RegionMesh& m);
RegionMesh unpack(const std::string& bytes);

} // namespace ecgtwin::remesh
