// The long axis of compute_axes (geometry/axes.cpp): the blood pools' openings and the
// plane fitted to them, the four AB candidates (pca, base_normal, lv_cavity, apex_base)
// and the rule that chooses among them.
#include "geometry/axes_long_axis.h"

#include "core/errors.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <numeric>
#include <sstream>

namespace ecgtwin::axes_detail {

std::string fmt(double x) {
  std::ostringstream s;
  s.precision(4);
  s << x;
  return s.str();
}

double angle_between(const Eigen::Vector3d& u, const Eigen::Vector3d& v) {
  return std::atan2(u.cross(v).norm(), u.dot(v)) * 180.0 / M_PI;
}

namespace {

// One opening face: area, centroid and ∫ x xᵀ dA about the reference point.
struct OpeningFace {
  double area;
  Eigen::Vector3d centroid;
  Eigen::Matrix3d second;
};

Openings moments_of_faces(const std::vector<OpeningFace>& faces, const std::vector<char>& keep, const Eigen::Vector3d& ref) {
  Openings o;
  Eigen::Vector3d first = Eigen::Vector3d::Zero();
  Eigen::Matrix3d second = Eigen::Matrix3d::Zero();
  for (size_t i = 0; i < faces.size(); ++i)
    if (keep[i]) o.area += faces[i].area, first += faces[i].area * faces[i].centroid, second += faces[i].second;
  if (!(o.area > 0)) return o;
  const Eigen::Vector3d c = first / o.area;
  o.centre = c + ref;
  o.covariance = second / o.area - c * c.transpose();
  return o;
}

// The patches of opening faces (connected through shared edges) with at least a tenth of
// the largest one's area: the valve openings / base cut, not the small contacts of a blood
// pool with the outside through a wall thinner than a tet.
std::vector<char> large_patches(const std::vector<OpeningFace>& faces, const std::vector<std::array<int, 3>>& ids) {
  std::vector<size_t> parent(faces.size());
  std::iota(parent.begin(), parent.end(), size_t(0));
  auto root = [&](size_t x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
  };
  std::vector<std::array<size_t, 3>> edges; // sorted node pair, face
  for (size_t f = 0; f < ids.size(); ++f)
    for (int k = 0; k < 3; ++k) {
      const int a = ids[f][size_t(k)], b = ids[f][size_t((k + 1) % 3)];
      edges.push_back({size_t(std::min(a, b)), size_t(std::max(a, b)), f});
    }
  std::sort(edges.begin(), edges.end());
  for (size_t e = 1; e < edges.size(); ++e)
    if (edges[e][0] == edges[e - 1][0] && edges[e][1] == edges[e - 1][1]) parent[root(edges[e][2])] = root(edges[e - 1][2]);
  std::map<size_t, double> area;
  for (size_t f = 0; f < faces.size(); ++f) area[root(f)] += faces[f].area;
  double largest = 0;
  for (const auto& [r, a] : area) largest = std::max(largest, a);
  std::vector<char> keep(faces.size());
  for (size_t f = 0; f < faces.size(); ++f) keep[f] = area[root(f)] >= 0.1 * largest;
  return keep;
}

// The kept faces' area in the slab |x·n − offset| <= delta that holds the most of it, and
// that slab's offset (a sliding window over the faces sorted along n).
std::pair<double, double> densest_slab(const std::vector<OpeningFace>& faces, const std::vector<char>& keep,
                                       const Eigen::Vector3d& n, double delta) {
  std::vector<std::pair<double, double>> at; // (centroid · n, area)
  for (size_t i = 0; i < faces.size(); ++i)
    if (keep[i]) at.emplace_back(faces[i].centroid.dot(n), faces[i].area);
  std::sort(at.begin(), at.end());
  double best = -1, offset = 0, inside = 0;
  for (size_t lo = 0, hi = 0; lo < at.size(); inside -= at[lo++].second) {
    for (; hi < at.size() && at[hi].first <= at[lo].first + 2 * delta; ++hi) inside += at[hi].second;
    if (inside > best) best = inside, offset = at[lo].first + delta;
  }
  return {best, offset};
}

// The normal (within `span` degrees of n0, on a grid of `step` degrees) whose densest slab
// holds the most opening area: a Hough transform of the openings' plane.
Eigen::Vector3d densest_normal(const std::vector<OpeningFace>& faces, const std::vector<char>& keep,
                               const Eigen::Vector3d& n0, double delta, double span, double step) {
  const Eigen::Vector3d e = std::abs(n0.x()) < 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
  const Eigen::Vector3d f1 = n0.cross(e).normalized(), f2 = n0.cross(f1);
  const int k = int(std::lround(span / step));
  double best = -1;
  Eigen::Vector3d normal = n0;
  for (int i = -k; i <= k; ++i)
    for (int j = -k; j <= k; ++j) {
      if (i * i + j * j > k * k) continue;
      const Eigen::Vector3d n =
          (n0 + std::tan(i * step * M_PI / 180) * f1 + std::tan(j * step * M_PI / 180) * f2).normalized();
      const double area = densest_slab(faces, keep, n, delta).first;
      if (area > best) best = area, normal = n;
    }
  return normal;
}

// The openings' plane, robust to outliers: where a real wall is thinner than a tet, a blood
// pool touches the tissue outside away from the base, in patches joined to the base cut
// (on the septal-strip test heart, a quarter of the openings' area, down the RV free wall).
// A least-squares fit is pulled towards them; the plane that holds the most opening area
// within a slab of ±delta (delta = max(2 mm, the faces' median size), the stair-stepping of
// a cut through tets) is not. Search: within 30° of the least-squares normal at 3°, then
// within 3° of the best at 0.5° (0.5° tilts a 100 mm opening by 0.9 mm at its rim, less
// than delta: enough to pick the faces that the least-squares refit below uses).
Openings fit_openings(const std::vector<OpeningFace>& faces, std::vector<char> keep, const Eigen::Vector3d& ref) {
  Openings o = moments_of_faces(faces, keep, ref);
  if (!(o.area > 0)) return o;
  std::vector<double> size;
  for (size_t i = 0; i < faces.size(); ++i)
    if (keep[i]) size.push_back(std::sqrt(2 * faces[i].area));
  std::nth_element(size.begin(), size.begin() + ptrdiff_t(size.size() / 2), size.end());
  const double delta = std::max(2.0, size[size.size() / 2]);
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(o.covariance);
  Eigen::Vector3d n = densest_normal(faces, keep, es.eigenvectors().col(0), delta, 30, 3);
  n = densest_normal(faces, keep, n, delta, 3, 0.5);
  // The faces in the densest slab are the openings; a least-squares fit to them (two
  // rounds, each keeping the faces within delta of the last plane) gives the normal: on a
  // flat cut every normal near the true one holds all of it, so the search alone is coarse.
  const double offset = densest_slab(faces, keep, n, delta).second;
  std::vector<char> in(faces.size());
  for (size_t i = 0; i < faces.size(); ++i) in[i] = keep[i] && std::abs(faces[i].centroid.dot(n) - offset) <= delta;
  for (int round = 0; round < 3; ++round) {
    o = moments_of_faces(faces, in, ref);
    if (!(o.area > 0)) return o;
    o.normal = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(o.covariance).eigenvectors().col(0);
    for (size_t i = 0; i < faces.size(); ++i)
      in[i] = keep[i] && std::abs((faces[i].centroid + ref - o.centre).dot(o.normal)) <= delta;
  }
  return o;
}

} // namespace

Openings find_openings(const TetMesh& m, const std::vector<char>& heart_in, const std::vector<char>& pool_in) {
  static const int face_of[4][3] = {{1, 2, 3}, {0, 2, 3}, {0, 1, 3}, {0, 1, 2}};
  std::vector<std::array<int, 4>> faces; // three sorted node ids, then the tet
  for (Eigen::Index t = 0; t < m.T.rows(); ++t) {
    if (!heart_in[size_t(t)]) continue;
    for (const auto& f : face_of) {
      std::array<int, 4> k{m.T(t, f[0]), m.T(t, f[1]), m.T(t, f[2]), int(t)};
      std::sort(k.begin(), k.begin() + 3);
      faces.push_back(k);
    }
  }
  std::sort(faces.begin(), faces.end());
  if (faces.empty()) return {};
  const Eigen::Vector3d ref = m.V.row(faces[0][0]);
  std::vector<OpeningFace> open;
  std::vector<std::array<int, 3>> open_ids;
  for (size_t i = 0; i < faces.size();) {
    size_t j = i + 1;
    while (j < faces.size() && std::equal(faces[i].begin(), faces[i].begin() + 3, faces[j].begin())) ++j;
    if (j == i + 1 && pool_in[size_t(faces[i][3])]) {
      Eigen::Vector3d v[3];
      for (int k = 0; k < 3; ++k) v[k] = m.V.row(faces[i][size_t(k)]).transpose() - ref;
      const double area = 0.5 * (v[1] - v[0]).cross(v[2] - v[0]).norm();
      const Eigen::Vector3d sum = v[0] + v[1] + v[2];
      Eigen::Matrix3d outer = sum * sum.transpose();
      for (const auto& x : v) outer += x * x.transpose();
      open.push_back({area, sum / 3.0, area / 12.0 * outer}); // exact ∫ x xᵀ over a triangle
      open_ids.push_back({faces[i][0], faces[i][1], faces[i][2]});
    }
    i = j;
  }
  return fit_openings(open, large_patches(open, open_ids), ref);
}

// First principal axis of a covariance; valid when the two largest eigenvalues differ by
// at least `min_gap` (relative).
AxisCandidate principal_axis(const std::string& name, const Eigen::Matrix3d& cov, double min_gap,
                             const std::string& what) {
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(cov);
  const Eigen::Vector3d ev = es.eigenvalues().reverse();
  AxisCandidate c;
  c.name = name;
  c.axis = es.eigenvectors().col(2).normalized();
  const double gap = (ev[0] - ev[1]) / ev[0];
  c.valid = gap >= min_gap;
  c.note = c.valid ? "first principal axis of the " + what
                   : "the " + what + "'s long axis is ill-defined: the two largest eigenvalues " + fmt(ev[0]) +
                         " and " + fmt(ev[1]) + " mm² differ by " + fmt(100 * gap) + "% (< " + fmt(100 * min_gap) + "%)";
  return c;
}

// Normal of the least-squares plane of the openings; refused when they are not planar
// (smallest / middle eigenvalue of their area covariance above 0.1).
AxisCandidate base_normal_of(const Openings& op) {
  AxisCandidate c;
  c.name = "base_normal";
  if (!(op.area > 0)) {
    c.note = "the blood pools have no opening (closed heart)";
    return c;
  }
  const Eigen::Vector3d mu = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(op.covariance).eigenvalues();
  c.axis = op.normal.normalized();
  c.valid = mu[0] <= 0.1 * mu[1];
  c.note = c.valid ? "normal of the plane that holds the most of the blood pools' openings (" + fmt(op.area) + " mm²)"
                   : "the blood pools' openings are not planar (eigenvalues " + fmt(mu[0]) + ", " + fmt(mu[1]) +
                         " mm²)";
  return c;
}

// The end of the heart's extent along `ab` farther from `vent` is the apex: +1 or −1.
double extent_sign(const TetMesh& m, const std::vector<char>& heart_in, const Eigen::Vector3d& vent,
                   const Eigen::Vector3d& ab) {
  double lo = 0, hi = 0;
  for (Eigen::Index t = 0; t < m.T.rows(); ++t) {
    if (!heart_in[size_t(t)]) continue;
    for (int k = 0; k < 4; ++k) {
      const double s = (m.V.row(m.T(t, k)).transpose() - vent).dot(ab);
      lo = std::min(lo, s);
      hi = std::max(hi, s);
    }
  }
  return -lo > hi ? -1.0 : 1.0;
}

// Base centre → the heart point farthest along the (oriented) base normal.
AxisCandidate apex_base_of(const TetMesh& m, const std::vector<char>& heart_in, const Openings& op,
                           const AxisCandidate& normal) {
  AxisCandidate c;
  c.name = "apex_base";
  if (!normal.valid) {
    c.note = "needs the base normal: " + normal.note;
    return c;
  }
  double far = -1e300;
  Eigen::Vector3d apex = op.centre;
  for (Eigen::Index t = 0; t < m.T.rows(); ++t) {
    if (!heart_in[size_t(t)]) continue;
    for (int k = 0; k < 4; ++k) {
      const Eigen::Vector3d x = m.V.row(m.T(t, k)).transpose();
      if ((x - op.centre).dot(normal.axis) > far) { far = (x - op.centre).dot(normal.axis); apex = x; }
    }
  }
  c.valid = (apex - op.centre).norm() > 0;
  c.axis = c.valid ? Eigen::Vector3d((apex - op.centre).normalized()) : Eigen::Vector3d::Zero();
  c.note = "from the openings' centre to the apex (the heart point farthest along base_normal), " +
           fmt((apex - op.centre).norm()) + " mm";
  return c;
}

const AxisCandidate& candidate(const std::vector<AxisCandidate>& c, const std::string& name) {
  for (const auto& x : c)
    if (x.name == name) return x;
  throw UsageError("unknown long axis candidate '" + name + "' (pca, base_normal, lv_cavity, apex_base)");
}

namespace {

// The rule without a base normal (closed blood pools, or openings too small to fit a
// plane): the study's axis unless the LV cavity's axis is far from it (the heart is then
// broader than long, and the LV cavity, long in any adult heart, gives the long axis).
std::pair<std::string, std::string> without_base_normal(const AxisCandidate& pca, const AxisCandidate& lv,
                                                        const AxisCandidate& base, const AxesOptions& o) {
  const std::string why = "no base normal (" + base.note + ")";
  if (!pca.valid && lv.valid) return {"lv_cavity", "LV cavity's axis: " + why + "; " + pca.note};
  if (!lv.valid || !pca.valid) return {"pca", "first principal axis (the study's definition): " + why};
  const double angle = angle_between(pca.axis, lv.axis);
  if (angle <= o.max_pca_to_lv_deg)
    return {"pca", "first principal axis (the study's definition): " + why + ", and it is " + fmt(angle) +
                       " degrees from the LV cavity's axis (<= " + fmt(o.max_pca_to_lv_deg) + ")"};
  return {"lv_cavity", "LV cavity's axis: " + why + ", and the first principal axis is " + fmt(angle) +
                           " degrees from it (> " + fmt(o.max_pca_to_lv_deg) + ", the heart is broader than long)"};
}

} // namespace

// The rule of compute_axes: which candidate is AB, and why.
std::pair<std::string, std::string> choose_long_axis(const std::vector<AxisCandidate>& c, bool has_atria,
                                                     const AxesOptions& o) {
  if (o.long_axis != "auto") return {candidate(c, o.long_axis).name, "requested by the caller (" + o.long_axis + ")"};
  const AxisCandidate &pca = candidate(c, "pca"), &base = candidate(c, "base_normal");
  if (has_atria) return {"pca", "the heart has atria: first principal axis (the study's definition)"};
  if (!base.valid) return without_base_normal(pca, candidate(c, "lv_cavity"), base, o);
  const double angle = angle_between(pca.axis, base.axis);
  if (pca.valid && angle <= o.max_pca_to_base_deg)
    return {"pca", "first principal axis (the study's definition): " + fmt(angle) + " degrees from the base normal (<= " +
                       fmt(o.max_pca_to_base_deg) + ")"};
  return {"base_normal", "base normal: the first principal axis is " + fmt(angle) + " degrees from it (> " +
                             fmt(o.max_pca_to_base_deg) + (angle > 45 ? ", the heart is broader than long)" : ")") +
                             (pca.valid ? "" : "; " + pca.note)};
}

} // namespace ecgtwin::axes_detail
