#include "coords/nearest_node.h"

#include "core/errors.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

namespace ecgtwin::coords {

NearestNode::NearestNode(const Points& V, double cell) : V_(V) {
  if (V.rows() == 0) throw AlgorithmError("nearest node: no points");
  lo_ = V.colwise().minCoeff().transpose();
  const Eigen::Vector3d ext = V.colwise().maxCoeff().transpose() - lo_;
  if (cell <= 0) {
    // About two points per occupied cell for points spread over a surface.
    const double area = 2 * (ext.x() * ext.y() + ext.y() * ext.z() + ext.z() * ext.x());
    cell = std::sqrt(std::max(area, 1e-12) * 2 / double(V.rows()));
  }
  h_ = std::max(cell, 1e-9);
  for (int a = 0; a < 3; ++a) n_[a] = std::min<long>(long(ext[a] / h_) + 1, 1 << 20);
  keys_.resize(size_t(V.rows()));
  std::vector<std::uint64_t> k(size_t(V.rows()));
  for (Eigen::Index i = 0; i < V.rows(); ++i) {
    long c[3];
    for (int a = 0; a < 3; ++a) c[a] = std::clamp(long((V(i, a) - lo_[a]) / h_), 0L, n_[a] - 1);
    k[size_t(i)] = key(c[0], c[1], c[2]);
  }
  ids_.resize(size_t(V.rows()));
  std::iota(ids_.begin(), ids_.end(), 0);
  std::stable_sort(ids_.begin(), ids_.end(), [&](int a, int b) { return k[size_t(a)] < k[size_t(b)]; });
  for (size_t i = 0; i < ids_.size(); ++i) keys_[i] = k[size_t(ids_[i])];
}

std::uint64_t NearestNode::key(long i, long j, long k) const {
  return (std::uint64_t(k) << 42) | (std::uint64_t(j) << 21) | std::uint64_t(i);
}

int NearestNode::nearest(const Eigen::Vector3d& p) const {
  long c[3];
  for (int a = 0; a < 3; ++a) c[a] = std::clamp(long(std::floor((p[a] - lo_[a]) / h_)), 0L, n_[a] - 1);
  // Distance from p to the grid box, so that rings are bounded correctly for far points.
  double outside = 0;
  for (int a = 0; a < 3; ++a) {
    const double lo = lo_[a], hi = lo_[a] + h_ * double(n_[a]);
    outside = std::max({outside, lo - p[a], p[a] - hi});
  }
  int best = -1;
  double best_d2 = std::numeric_limits<double>::infinity();
  const long rmax = std::max({n_[0], n_[1], n_[2]});
  for (long r = 0; r <= rmax; ++r) {
    for (long k = c[2] - r; k <= c[2] + r; ++k) {
      if (k < 0 || k >= n_[2]) continue;
      for (long j = c[1] - r; j <= c[1] + r; ++j) {
        if (j < 0 || j >= n_[1]) continue;
        // Cells (i, j, k) of one row are consecutive in key order: one binary search per
        // run of cells, then a forward scan. Rows on the shell are scanned whole, rows
        // inside it only at their two end cells.
        auto scan = [&](long ia, long ib) {
          ia = std::max(0L, ia);
          ib = std::min(n_[0] - 1, ib);
          if (ia > ib) return;
          const std::uint64_t last = key(ib, j, k);
          for (auto it = std::lower_bound(keys_.begin(), keys_.end(), key(ia, j, k)); it != keys_.end() && *it <= last; ++it) {
            const int id = ids_[size_t(it - keys_.begin())];
            const double d2 = (V_.row(id).transpose() - p).squaredNorm();
            if (d2 < best_d2 || (d2 == best_d2 && id < best)) {
              best_d2 = d2;
              best = id;
            }
          }
        };
        if (r == 0 || std::abs(k - c[2]) == r || std::abs(j - c[1]) == r) {
          scan(c[0] - r, c[0] + r);
        } else {
          scan(c[0] - r, c[0] - r);
          scan(c[0] + r, c[0] + r);
        }
      }
    }
    // Every point in a cell beyond ring r is at least r·h away in one axis, and `outside`
    // away in the axis along which p lies off the grid.
    const double reach2 = outside * outside + double(r) * h_ * double(r) * h_;
    if (best >= 0 && best_d2 <= reach2) break;
  }
  return best;
}

} // namespace ecgtwin::coords
