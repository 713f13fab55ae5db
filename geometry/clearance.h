#pragma once
/// Clearance of a moved heart: the minimum distance between its boundary surface and the
/// halo sphere, or (without a halo) the torso's tissue surfaces. Units: mm.
#include "core/mesh.h"
#include "geometry/tag_table.h"

#include <memory>
#include <string>

namespace ecgtwin {

/// The halo boundary: a sphere (halo.json: {"centre": [x,y,z], "radius": r, "units": ...}).
struct HaloSphere {
  Eigen::Vector3d centre = Eigen::Vector3d::Zero(); ///< mm
  double radius = 0;                                ///< mm, > 0
};
/// Reads halo.json ("centre" or "center", "radius"); FormatError naming file and key.
HaloSphere read_halo(const std::string& path);

/// The halo boundary surface named by halo.json ("boundary": {"file": F}, F relative to
/// halo.json's folder; written by `ecgtwin halo`): the closed triangle surface that the
/// moved heart must stay inside. nullptr for a halo.json without "boundary" (a plain
/// sphere, checked with halo_clearance). FormatError naming the file if it is unreadable
/// or not a closed surface.
std::shared_ptr<const SurfaceMesh> read_halo_surface(const std::string& path);

/// The closest approach found by a clearance query.
struct Clearance {
  double distance = 0;            ///< mm; ≤ 0 when the heart touches or crosses the obstacle
  Eigen::Vector3d heart_point;    ///< point of the moved heart surface, mm
  Eigen::Vector3d obstacle_point; ///< closest point of the obstacle, mm
  std::string obstacle;           ///< "halo boundary" or the tissue whose surface it is
};

/// The heart's boundary triangles (outward), in the heart mesh's point ids: they never
/// change under transform_mesh, so one surface serves every variant. Uses boundary_of.
/// Throws AlgorithmError if the mesh has no heart cell.
Tris heart_surface(const TetMesh& heart, const TagTable& table);

/// Mean edge length of a surface (mm); the default clearance is twice it.
double mean_edge_length(const Points& V, const Tris& F);

/// Distance from the surface (points V, triangles F) to the sphere, positive inside.
/// Exact: the farthest point of a triangle from the centre is one of its vertices.
Clearance halo_clearance(const Points& V, const Tris& F, const HaloSphere& halo);

/// Obstacle surfaces of a model: every face of a non-heart cell on the model's outer
/// boundary or between two different non-heart tags (skin, lungs, liver, bone, ... and
/// the halo boundary if the model has a halo tag). Faces against heart cells are left out
/// (the heart's old place is not an obstacle). label = the tag of the cell inside.
SurfaceMesh obstacle_surface(const TetMesh& model, const TagTable& table);

/// An AABB tree (CGAL) over obstacle triangles, built once, queried per variant.
class ObstacleTree {
public:
  /// `names` maps labels to tissue names for messages (may be default-constructed).
  ObstacleTree(const SurfaceMesh& obstacles, const TagTable& names);
  ~ObstacleTree();
  ObstacleTree(const ObstacleTree&) = delete;
  ObstacleTree& operator=(const ObstacleTree&) = delete;

  /// Minimum distance from the vertices of the surface (V, F) to the obstacle triangles
  /// (parallel, deterministic); 0 if a triangle of F intersects an obstacle triangle.
  /// A heart wholly inside an organ without touching its surface is not detected.
  Clearance query(const Points& V, const Tris& F) const;
  /// Whether p is inside the closed obstacle surface (parity of ray crossings, majority
  /// of three fixed directions).
  bool contains(const Eigen::Vector3d& p) const;
  long size() const;

private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// Clearance of the surface (V, F) inside a closed halo boundary (`boundary`, a tree over
/// its triangles): the minimum distance from F's vertices to the boundary triangles, 0 if
/// a triangle of F crosses one, and minus the distance if F lies outside the boundary
/// (tested at F's first vertex). obstacle = "halo boundary" (+ " (crossed)"/" (outside)").
Clearance inside_clearance(const ObstacleTree& boundary, const Points& V, const Tris& F);

/// "x,y,z" → a point (mm); UsageError naming `what` unless three finite numbers.
Eigen::Vector3d parse_point(const std::string& text, const std::string& what);

/// What a moved heart is checked against: the halo boundary surface if `use_halo` and
/// `halo_surface` are set (inside_clearance), the halo sphere if only `halo` is, else the
/// obstacle surfaces of `against` (a whole model), else nothing.
struct ClearanceOptions {
  bool use_halo = false;
  HaloSphere halo;
  std::shared_ptr<const SurfaceMesh> halo_surface; ///< read_halo_surface; null: the sphere
  const TetMesh* against = nullptr; ///< not owned; used during construction only
  double minimum = -1;              ///< mm; < 0: twice the heart surface's mean edge length
};

/// The clearance test of one heart for many transformations: the heart surface and the
/// obstacle tree are built once. Throws UsageError for a non-positive halo radius.
class ClearanceCheck {
public:
  ClearanceCheck(const TetMesh& heart, const TagTable& table, const ClearanceOptions& options);
  bool enabled() const { return halo_ || tree_; }
  double minimum() const { return minimum_; }
  /// "halo boundary (centre (x, y, z), radius r mm)" or "obstacle surfaces (N triangles)".
  const std::string& against() const { return against_; }
  /// Clearance of the heart moved by `matrix` (4×4, x' = M·[x; 1]).
  Clearance measure(const Eigen::Matrix4d& matrix) const;

private:
  Points V_;
  Tris F_;
  bool halo_ = false;
  HaloSphere sphere_;
  std::shared_ptr<ObstacleTree> tree_;
  bool inside_ = false; ///< tree_ is a closed halo boundary (inside_clearance)
  double minimum_ = 0;
  std::string against_;
};

/// Throws AlgorithmError when c.distance < minimum: "<what>: clearance D mm to the
/// <obstacle> is below M mm: heart point (x, y, z), closest obstacle point (x, y, z)".
void require_clearance(const Clearance& c, double minimum, const std::string& what);

} // namespace ecgtwin
