#pragma once
/// Triangulated spheres (subdivided icosahedra) and the small mesh-assembly helpers the
/// halo code shares. Units: mm.
#include "geometry/mesh.h"

namespace ecgtwin {

/// The icosahedron subdivided `level` times (20·4^level triangles, 10·4^level + 2
/// points), every point projected onto the sphere (centre, radius); triangles outward.
SurfaceMesh icosphere(const Eigen::Vector3d& centre, double radius, int level);

/// The level whose mean edge length is closest (in ratio) to `edge` (level 0..8).
int icosphere_level(double radius, double edge);

/// The smallest distance from `centre` to the planes of the triangles (the radius of
/// the ball inscribed in a convex polyhedron around the centre), mm.
double inscribed_radius(const Points& V, const Tris& F, const Eigen::Vector3d& centre);

/// Appends points and tets (ids into the extended point array) with tag `tag` to `m`;
/// fibres/sheets (if m has them) and every cell/point data array are extended with zeros.
void append_region(TetMesh& m, const Points& new_points, const Tets& new_tets, int tag);

} // namespace ecgtwin
