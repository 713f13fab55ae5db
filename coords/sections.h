#pragma once
/// Cross-sections of a triangle surface by planes of constant height along an axis, and
/// the open boundaries (holes, cut ends) of the surface. Building blocks of UTC.
#include "core/mesh.h"

#include <vector>

namespace ecgtwin::coords {

/// One connected curve of a cross-section, in the plane's 2D coordinates (u, v) = (p·U,
/// p·V) for the two in-plane unit axes U, V (mm).
struct SectionLoop {
  bool closed = false;        ///< the curve returns to its start (no boundary edge cut)
  double area = 0;            ///< enclosed area, mm² (|shoelace|; 0 when open)
  double perimeter = 0;       ///< mm
  Eigen::Vector2d centroid{0, 0}; ///< area centroid (u, v), mm; vertex mean when area is 0
};

/// The cross-section of a surface at height h: all its curves.
struct Section {
  double h = 0;                   ///< mm along the axis
  std::vector<SectionLoop> loops; ///< in a deterministic order
  bool closed() const;            ///< every loop is closed and there is at least one
  /// Index of the closed loop of largest area (the torso), or -1 if none is closed.
  int main_loop() const;
};

/// Cuts the surface (V #V by 3 mm, F #F by 3) with the plane {p : height(p) = h}.
/// `height` (#V) holds p·axis of each point; U, V2 are the in-plane unit axes. A point
/// exactly at height h counts as above the plane (symbolic perturbation), so sections
/// through vertices are well defined. Cost: O(#F).
Section slice_surface(const Points& V, const Tris& F, const Eigen::VectorXd& height,
                      const Eigen::Vector3d& U, const Eigen::Vector3d& V2, double h);

/// A connected set of boundary edges (edges used by exactly one triangle): a hole or a
/// cut end of the surface.
struct OpenBoundary {
  long edges = 0;          ///< number of boundary edges
  double hmin = 0, hmax = 0; ///< height range of its points, mm
  double perimeter = 0;    ///< total edge length, mm
  Eigen::Vector3d centre{0, 0, 0}; ///< mean of its points, mm
};

/// The open boundaries of a surface, ordered by their smallest point id. Edges used by
/// more than two triangles are not boundary edges. Cost: O(#F log #F) (parallel sort).
std::vector<OpenBoundary> open_boundaries(const Points& V, const Tris& F,
                                          const Eigen::VectorXd& height);

} // namespace ecgtwin::coords
