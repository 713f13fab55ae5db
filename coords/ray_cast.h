#pragma once
/// Outermost ray hits on a triangle surface, with Embree 3 (float BVH) and the hit point
/// refined in double precision on the hit triangle's plane; and a brute-force reference.
#include "core/mesh.h"

#include <memory>
#include <optional>

namespace ecgtwin::coords {

/// A ray hit: triangle id, ray parameter (mm, for a unit direction) and point (mm).
struct RayHit {
  int triangle = -1;
  double t = 0;
  Eigen::Vector3d point{0, 0, 0};
};

/// An Embree scene of one surface, built once (O(#F log #F), parallel) and then queried
/// from any number of threads. Holds copies of V and F in float / int.
class SurfaceScene {
public:
  /// V #V by 3 mm, F #F by 3. Throws AlgorithmError if Embree fails.
  SurfaceScene(const Points& V, const Tris& F);
  ~SurfaceScene();
  SurfaceScene(const SurfaceScene&) = delete;
  SurfaceScene& operator=(const SurfaceScene&) = delete;

  /// The hit farthest along the ray origin + t·dir, t ≥ 0 (the outermost crossing of
  /// the surface seen from `origin`), found by one Embree query from beyond the surface
  /// back towards the origin. `dir` need not be unit length; t is in units of |dir|.
  std::optional<RayHit> outermost(const Eigen::Vector3d& origin, const Eigen::Vector3d& dir) const;

private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// The same query by testing every triangle (Möller–Trumbore in double): O(#F).
std::optional<RayHit> outermost_brute_force(const Points& V, const Tris& F,
                                            const Eigen::Vector3d& origin,
                                            const Eigen::Vector3d& dir);

} // namespace ecgtwin::coords
