#include "coords/utc.h"

#include "coords/sections.h"
#include "core/errors.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

namespace ecgtwin::coords {

namespace {

struct Interval {
  double lo, hi;
};

// The longest sub-interval of [lo, hi] not covered by any of `cover` (ties: the lowest).
Interval longest_free(double lo, double hi, std::vector<Interval> cover) {
  std::sort(cover.begin(), cover.end(), [](const Interval& a, const Interval& b) { return a.lo < b.lo; });
  Interval best{lo, lo};
  double at = lo;
  for (const auto& c : cover) {
    if (c.lo > at && c.lo - at > best.hi - best.lo) best = {at, std::min(c.lo, hi)};
    at = std::max(at, c.hi);
  }
  if (hi - at > best.hi - best.lo) best = {at, hi};
  return best;
}

std::string where(const Eigen::Vector3d& p) {
  std::ostringstream s;
  s.precision(4);
  s << "(" << p.x() << ", " << p.y() << ", " << p.z() << ") mm";
  return s.str();
}

Eigen::Vector2d centroid_at(const UtcFrame& f, double h) {
  const auto& H = f.heights;
  if (H.empty()) return {0, 0};
  if (h <= H.front()) return f.centroids.front();
  if (h >= H.back()) return f.centroids.back();
  const size_t i = size_t(std::upper_bound(H.begin(), H.end(), h) - H.begin()) - 1;
  const double t = (h - H[i]) / (H[i + 1] - H[i]);
  return (1 - t) * f.centroids[i] + t * f.centroids[i + 1];
}

} // namespace

double wrap_phi(double phi) {
  phi = std::fmod(phi + 1, 2.0);
  if (phi < 0) phi += 2;
  phi -= 1;
  return phi >= 1 ? -1.0 : phi;
}

UtcFrame make_axes(const Eigen::Vector3d& si, const Eigen::Vector3d& anterior) {
  UtcFrame f;
  if (!(si.norm() > 0) || !si.allFinite()) throw UsageError("UTC: the SI axis must be a non-zero vector");
  f.si = si.normalized();
  const Eigen::Vector3d a = anterior - anterior.dot(f.si) * f.si;
  if (!(a.norm() > 1e-9 * anterior.norm()))
    throw UsageError("UTC: the anterior direction must not be parallel to the SI axis");
  f.anterior = a.normalized();
  f.left = f.anterior.cross(f.si);
  return f;
}

Eigen::Vector2d utc_of_point(const UtcFrame& f, const Eigen::Vector3d& p) {
  const double h = p.dot(f.si);
  const Eigen::Vector2d c = centroid_at(f, h);
  const double da = p.dot(f.anterior) - c.x(), dl = p.dot(f.left) - c.y();
  return {(h - f.h0) / (f.h1 - f.h0), wrap_phi(std::atan2(dl, da) / M_PI)};
}

Eigen::Vector3d axis_point(const UtcFrame& f, double z) {
  const double h = f.h0 + z * (f.h1 - f.h0);
  const Eigen::Vector2d c = centroid_at(f, h);
  return h * f.si + c.x() * f.anterior + c.y() * f.left;
}

Eigen::Vector3d phi_direction(const UtcFrame& f, double phi) {
  return std::cos(M_PI * phi) * f.anterior + std::sin(M_PI * phi) * f.left;
}

Utc compute_utc(const SurfaceMesh& skin, const UtcOptions& o) {
  if (o.sections < 2) throw UsageError("UTC: sections must be at least 2");
  if (skin.F.rows() == 0) throw AlgorithmError("UTC: the skin surface has no triangles");
  Utc out;
  UtcFrame& f = out.frame;
  f = make_axes(o.si, o.anterior);
  const Eigen::VectorXd h = skin.V * f.si;
  const double hmin = h.minCoeff(), hmax = h.maxCoeff();

  // The band: the longest height range crossed by no cut end; holes may not reach into it.
  const auto open = open_boundaries(skin.V, skin.F, h);
  Interval band{hmin, hmax};
  if (!open.empty()) {
    std::vector<Interval> all;
    for (const auto& b : open) all.push_back({b.hmin, b.hmax});
    const Interval first = longest_free(hmin, hmax, all);
    const Section mid = slice_surface(skin.V, skin.F, h, f.anterior, f.left, (first.lo + first.hi) / 2);
    const int m = mid.main_loop();
    if (first.hi <= first.lo || m < 0)
      throw AlgorithmError("UTC: the skin surface has no closed cross-section along the SI axis");
    const double hole_perimeter = o.hole_fraction * mid.loops[size_t(m)].perimeter;
    std::vector<Interval> ends;
    for (const auto& b : open)
      if (b.perimeter >= hole_perimeter) ends.push_back({b.hmin, b.hmax});
    band = longest_free(hmin, hmax, ends);
    for (const auto& b : open)
      if (b.perimeter < hole_perimeter && b.hmax > band.lo && b.hmin < band.hi)
        throw AlgorithmError("UTC: the skin surface has a hole in the sampled band at " +
                             where(b.centre) + " (z = " +
                             std::to_string((b.centre.dot(f.si) - band.lo) / (band.hi - band.lo)) +
                             ", " + std::to_string(b.edges) + " open edges)");
  }
  if (!(band.hi > band.lo))
    throw AlgorithmError("UTC: the skin surface has no closed cross-section along the SI axis");
  f.h0 = band.lo;
  f.h1 = band.hi;

  // Section centroids; the end planes are moved inside by a hair so that a flat cap or a
  // cut rim lying exactly in them does not make them degenerate.
  const int K = o.sections;
  const double inset = 1e-4 * (band.hi - band.lo);
  std::vector<Section> sec(static_cast<size_t>(K));
  tbb::parallel_for(0, K, [&](int k) {
    const double hk = band.lo + inset + (band.hi - band.lo - 2 * inset) * k / (K - 1);
    sec[size_t(k)] = slice_surface(skin.V, skin.F, h, f.anterior, f.left, hk);
  });
  for (const auto& s : sec) {
    const int m = s.main_loop();
    if (m < 0)
      throw AlgorithmError("UTC: the cross-section at height " + std::to_string(s.h) +
                           " mm along SI is not closed (a hole in the skin?)");
    f.heights.push_back(s.h);
    f.centroids.push_back(s.loops[size_t(m)].centroid);
  }

  const Eigen::Index n = skin.V.rows();
  out.z.resize(n);
  out.phi.resize(n);
  tbb::parallel_for(tbb::blocked_range<Eigen::Index>(0, n, 4096), [&](const auto& r) {
    for (Eigen::Index i = r.begin(); i != r.end(); ++i) {
      const Eigen::Vector2d u = utc_of_point(f, skin.V.row(i).transpose());
      out.z[i] = u.x();
      out.phi[i] = u.y();
    }
  });
  return out;
}

} // namespace ecgtwin::coords
