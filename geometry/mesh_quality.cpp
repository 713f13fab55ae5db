#include "geometry/mesh_quality.h"

#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

namespace ecgtwin {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kPi = 3.14159265358979323846;

// Nearest-rank percentile of sorted values.
double nearest_rank(const std::vector<double>& sorted, double p) {
  if (sorted.empty()) return kNaN;
  const double rank = std::ceil(p / 100.0 * double(sorted.size()));
  const long i = std::clamp(long(rank) - 1, 0L, long(sorted.size()) - 1);
  return sorted[size_t(i)];
}

} // namespace

double tet_signed_volume(const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                         const Eigen::Vector3d& c, const Eigen::Vector3d& d) {
  return (b - a).dot((c - a).cross(d - a)) / 6.0;
}

std::array<double, 6> tet_dihedral_angles(const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                                          const Eigen::Vector3d& c, const Eigen::Vector3d& d) {
  // Area normals of the faces opposite each vertex, all outward for a positive tet (all
  // inward for a negative one, which leaves the angles between them unchanged).
  const std::array<Eigen::Vector3d, 4> n = {(c - b).cross(d - b), (d - a).cross(c - a),
                                            (b - a).cross(d - a), (c - a).cross(b - a)};
  // The edge (i, j) is shared by the faces opposite the other two vertices (k, l).
  static const int opp[6][2] = {{2, 3}, {1, 3}, {1, 2}, {0, 3}, {0, 2}, {0, 1}};
  std::array<double, 6> out;
  for (int e = 0; e < 6; ++e) {
    const Eigen::Vector3d& u = n[opp[e][0]];
    const Eigen::Vector3d& v = n[opp[e][1]];
    if (u.squaredNorm() == 0 || v.squaredNorm() == 0) {
      out[e] = kNaN;
      continue;
    }
    // atan2 keeps precision near 0° and 180°, where acos does not.
    out[e] = (kPi - std::atan2(u.cross(v).norm(), u.dot(v))) * 180.0 / kPi;
  }
  return out;
}

double tet_min_dihedral_angle(const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                              const Eigen::Vector3d& c, const Eigen::Vector3d& d) {
  double lo = kNaN;
  for (double x : tet_dihedral_angles(a, b, c, d))
    if (!std::isnan(x)) lo = std::isnan(lo) ? x : std::min(lo, x);
  return lo;
}

void tet_gradients(const Eigen::Vector3d& x0, const Eigen::Vector3d& x1, const Eigen::Vector3d& x2,
                   const Eigen::Vector3d& x3, Eigen::Matrix<double, 4, 3>& G, double& volume) {
  Eigen::Matrix3d J;
  J.col(0) = x1 - x0;
  J.col(1) = x2 - x0;
  J.col(2) = x3 - x0;
  const double det = J.determinant();
  volume = det / 6.0;
  // Rows 1..3 of G are the rows of J^{-1}; the gradient of λ0 is minus their sum.
  const Eigen::Matrix3d Jinv = J.inverse();
  G.block<3, 3>(1, 0) = Jinv;
  G.row(0) = -Jinv.colwise().sum();
}

double tet_radius_edge(const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                       const Eigen::Vector3d& c, const Eigen::Vector3d& d) {
  const Eigen::Vector3d u = b - a, v = c - a, w = d - a;
  const double det2 = 2.0 * u.dot(v.cross(w));
  const double shortest = std::sqrt(std::min({u.squaredNorm(), v.squaredNorm(), w.squaredNorm(),
                                              (c - b).squaredNorm(), (d - b).squaredNorm(),
                                              (d - c).squaredNorm()}));
  if (det2 == 0 || shortest == 0) return std::numeric_limits<double>::infinity();
  const Eigen::Vector3d centre =
      (u.squaredNorm() * v.cross(w) + v.squaredNorm() * w.cross(u) + w.squaredNorm() * u.cross(v)) /
      det2;
  return centre.norm() / shortest;
}

TetQuality tet_quality(const Points& V, const Tets& T) {
  TetQuality q;
  const Eigen::Index nt = T.rows(), nv = V.rows();
  q.volume.resize(nt);
  q.min_dihedral.resize(nt);
  q.max_dihedral.resize(nt);
  q.radius_edge.resize(nt);
  tbb::parallel_for(tbb::blocked_range<Eigen::Index>(0, nt, 4096), [&](const auto& r) {
    for (Eigen::Index t = r.begin(); t != r.end(); ++t) {
      bool ok = true;
      for (int k = 0; k < 4; ++k) ok = ok && T(t, k) >= 0 && T(t, k) < nv;
      if (!ok) {
        q.volume[t] = q.min_dihedral[t] = q.max_dihedral[t] = q.radius_edge[t] = kNaN;
        continue;
      }
      const Eigen::Vector3d a = V.row(T(t, 0)), b = V.row(T(t, 1)), c = V.row(T(t, 2)),
                            d = V.row(T(t, 3));
      q.volume[t] = tet_signed_volume(a, b, c, d);
      const auto ang = tet_dihedral_angles(a, b, c, d);
      double lo = kNaN, hi = kNaN;
      for (double x : ang) {
        if (std::isnan(x)) continue;
        lo = std::isnan(lo) ? x : std::min(lo, x);
        hi = std::isnan(hi) ? x : std::max(hi, x);
      }
      q.min_dihedral[t] = lo;
      q.max_dihedral[t] = hi;
      q.radius_edge[t] = tet_radius_edge(a, b, c, d);
    }
  });
  return q;
}

QualitySummary summarize_quality(const TetQuality& q, const QualityOptions& o) {
  QualitySummary s;
  s.percentiles = o.percentiles;
  const int bins = std::max(1, o.dihedral_bins);
  s.min_dihedral_histogram.assign(size_t(bins), 0);
  std::vector<double> re;
  re.reserve(size_t(q.radius_edge.size()));
  bool first = true;
  // One pass in tet order: the sums are the same at any thread count.
  for (Eigen::Index t = 0; t < q.volume.size(); ++t) {
    if (std::isnan(q.volume[t])) continue;
    ++s.tets;
    const double v = q.volume[t];
    s.total_volume += v;
    if (first) {
      s.min_volume = s.max_volume = v;
    } else {
      s.min_volume = std::min(s.min_volume, v);
      s.max_volume = std::max(s.max_volume, v);
    }
    const double lo = q.min_dihedral[t], hi = q.max_dihedral[t];
    if (!std::isnan(lo)) {
      if (first || lo < s.min_dihedral) s.min_dihedral = lo;
      if (first || hi > s.max_dihedral) s.max_dihedral = hi;
      const int b = std::clamp(int(lo / (180.0 / bins)), 0, bins - 1);
      ++s.min_dihedral_histogram[size_t(b)];
    }
    first = false;
    if (!std::isnan(q.radius_edge[t])) re.push_back(q.radius_edge[t]);
  }
  std::sort(re.begin(), re.end());
  if (!re.empty()) {
    s.radius_edge_min = re.front();
    s.radius_edge_max = re.back();
  }
  for (double p : o.percentiles) s.radius_edge_percentiles.push_back(nearest_rank(re, p));
  return s;
}

std::vector<TagVolume> tag_volumes(const Eigen::VectorXi& tag, const Eigen::VectorXd& volume) {
  std::map<int, TagVolume> by_tag;
  for (Eigen::Index t = 0; t < tag.size(); ++t) {
    TagVolume& e = by_tag[tag[t]];
    e.tag = tag[t];
    ++e.cells;
    if (t < volume.size() && !std::isnan(volume[t])) e.volume += volume[t];
  }
  std::vector<TagVolume> out;
  for (const auto& [t, e] : by_tag) out.push_back(e);
  return out;
}

} // namespace ecgtwin
