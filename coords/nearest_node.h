#pragma once
/// Nearest point queries on a point cloud through a uniform grid (exact, deterministic:
/// ties go to the smallest id).
#include "core/mesh.h"

#include <cstdint>
#include <vector>

namespace ecgtwin::coords {

class NearestNode {
public:
  /// V #V by 3 (mm), #V ≥ 1. `cell` is the grid spacing (mm); 0 picks one from the
  /// point density. Build O(#V log #V).
  explicit NearestNode(const Points& V, double cell = 0);
  /// Id of the point nearest to p (Euclidean).
  int nearest(const Eigen::Vector3d& p) const;

private:
  std::uint64_t key(long i, long j, long k) const;
  const Points& V_;
  Eigen::Vector3d lo_;
  double h_ = 1;
  long n_[3] = {1, 1, 1};
  std::vector<std::uint64_t> keys_; ///< sorted cell keys, one per point
  std::vector<int> ids_;            ///< point ids in key order
};

} // namespace ecgtwin::coords
