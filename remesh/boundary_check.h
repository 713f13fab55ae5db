#pragma once
/// The check of a region's boundary around its tetrahedralisation (remesh/fill.h): a
/// boundary that does not define a region is refused before Gmsh runs, and what can make
/// Gmsh's boundary recovery fail ("boundary face ... is used by 0 tets", or HXT's "unknown
/// exception") is named in the error when every attempt fails.
#include "core/mesh.h"

#include <string>
#include <vector>

namespace ecgtwin::remesh {

/// What is wrong with a region's boundary, each "" or one line naming the first case: its
/// face, edge or point, where (mm) and on which surface (the outer boundary, then each
/// hole: "heart surface" when there is one). Ids are into P.
struct BoundaryDiagnosis {
  /// The region is not defined: a surface with an open edge or a degenerate face (repeated
  /// point or zero area), or two faces that intersect (of one surface or of two; CGAL's
  /// exact predicates; only tested when every surface is manifold and oriented).
  std::string fatal;
  /// Gmsh may still mesh it (the region fills the notch), or fail to recover the boundary:
  /// a non-manifold edge, or a point whose faces form more than one fan (the surfaces
  /// taken together: a hole touching the outer boundary at a point counts).
  std::string nonmanifold;
};
BoundaryDiagnosis diagnose_region_boundary(const Points& P, const Tris& outside, const std::vector<Tris>& holes);

} // namespace ecgtwin::remesh
