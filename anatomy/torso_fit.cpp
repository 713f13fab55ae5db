// The torso fit around a real heart surface (generate_anatomy with --heart-surface): the
// smallest torso scale at which the placed heart and every heart of the variant envelope
// keep their clearances.
#include "anatomy/torso_fit.h"

#include "core/errors.h"

#include <Eigen/Geometry>

#include <algorithm>
#include <array>
#include <cmath>
#include <sstream>
#include <utility>
#include <vector>

namespace ecgtwin::anatomy {
namespace {

// Whether every point keeps `margin` from forbidden tissue (probed at 1/4 ... 4/4 of margin
// in 26 directions; bone only if `bone`); `shift` moves the points (the heart moves with the
// scaled torso). The point that failed last (`worst`, an index) is tried first: at the next
// torso scale it is usually the one that still fails, so a failing scale costs one point's probes.
bool heart_points_clear(const TorsoDims& d, const std::vector<Eigen::Vector3d>& pts, const Eigen::Vector3d& shift,
                        double margin, bool bone, std::size_t& worst) {
  auto clear = [&](std::size_t i) { return clearance_to_forbidden(d, pts[i] + shift, margin, bone) >= margin; };
  if (!clear(worst)) return false;
  for (std::size_t i = 0; i < pts.size(); ++i)
    if (i != worst && !clear(i)) {
      worst = i;
      return false;
    }
  return true;
}

/// A heart of the envelope: its name (as cohort's plan names it) and its moved vertices.
struct MovedHeart {
  std::string name;
  std::vector<Eigen::Vector3d> points;
  std::size_t worst = 0;
};

/// The envelope's single-parameter moves at both signs of each bound (the study plan's
/// variants): translations along the torso axes, rotations about the heart frame's axes and
/// scaling, both through the vertex centroid. Moving with the scaled torso then only adds
/// the torso's shift to every point.
std::vector<MovedHeart> envelope_hearts(const VariantEnvelope& e, const PlacedHeart& h) {
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  for (const Eigen::Vector3d& x : h.points) c += x / double(h.points.size());
  const Eigen::Translation3d to(c), from(-c);
  std::vector<std::pair<std::string, Eigen::Affine3d>> moves;
  for (const int sg : {1, -1}) {
    const std::string pm = sg > 0 ? "+" : "-";
    auto num = [](double v) { std::ostringstream os; os << v; return os.str(); };
    const std::array<std::pair<const char*, double>, 3> tr{{{"rl", e.translate_rl}, {"pa", e.translate_pa}, {"si", e.translate_si}}};
    for (int k = 0; k < 3; ++k)
      if (tr[static_cast<size_t>(k)].second > 0)
        moves.emplace_back(std::string("tra-") + tr[static_cast<size_t>(k)].first + pm + num(tr[static_cast<size_t>(k)].second),
                           Eigen::Affine3d(Eigen::Translation3d(sg * tr[static_cast<size_t>(k)].second * Eigen::Vector3d::Unit(k))));
    const std::array<std::pair<const char*, Eigen::Vector3d>, 3> ax{{{"ab", h.frame.l}, {"rl", h.frame.p}, {"pa", h.frame.q}}};
    if (e.rotate_deg > 0)
      for (const auto& [name, axis] : ax)
        moves.emplace_back(std::string("rot-") + name + pm + num(e.rotate_deg),
                           to * Eigen::AngleAxisd(sg * e.rotate_deg * std::acos(-1.0) / 180, axis) * from);
    if (e.scale > 0) moves.emplace_back("sca" + pm + num(100 * e.scale), to * Eigen::Scaling(1 + sg * e.scale) * from);
  }
  std::vector<MovedHeart> out;
  for (const auto& [name, m] : moves) {
    MovedHeart mh{name, {}, 0};
    for (const Eigen::Vector3d& x : h.points) mh.points.push_back(m * x);
    out.push_back(std::move(mh));
  }
  return out;
}

} // namespace

namespace detail {

double envelope_clearance(const AnatomyOptions& o, const AnatomyPreset& pr) {
  return o.variants.clearance >= 0 ? o.variants.clearance : 3 * pr.heart_size;
}

// The radius the moved hearts are probed at. Every direction lies within 27.6 deg of one of
// the 26 probe directions, so a locally flat fat surface missed by the probes at radius r
// is farther than r cos(27.6 deg) = 0.886 r; and Mesh_3's facets of the fat/torso interface
// (the halo boundary there) may lie facet_distance inside the analytic surface.
double envelope_probe(const AnatomyOptions& o, const AnatomyPreset& pr) {
  return (envelope_clearance(o, pr) + pr.facet_distance) / 0.886;
}

TorsoFit fit_torso_scale(const TorsoDims& d, const PlacedHeart& h, const AnatomyOptions& o, const AnatomyPreset& pr) {
  std::size_t worst = 0;
  std::vector<MovedHeart> moved = envelope_hearts(o.variants, h);
  const double vc = envelope_probe(o, pr);
  const int steps = int(std::lround((o.max_torso_scale - 1) / 0.01));
  const MovedHeart* failed = nullptr;
  for (int k = 0; k <= steps; ++k) {
    const double s = 1 + 0.01 * k;
    const TorsoDims ds = scale_torso(d, s);
    const Eigen::Vector3d shift = (s - 1) * d.heart_origin;
    failed = nullptr;
    if (!heart_points_clear(ds, h.points, shift, o.heart_margin, true, worst)) continue;
    for (MovedHeart& mh : moved)
      if (!heart_points_clear(ds, mh.points, shift, vc, false, mh.worst)) { failed = &mh; break; }
    if (failed) continue;
    TorsoFit f{s, 1e300, 1e300, ""};
    for (const Eigen::Vector3d& x : h.points)
      f.clearance = std::min(f.clearance, clearance_to_forbidden(ds, x + shift, 4 * o.heart_margin));
    for (const MovedHeart& mh : moved)
      for (const Eigen::Vector3d& x : mh.points) {
        const double c = clearance_to_forbidden(ds, x + shift, 4 * vc, false);
        if (c < f.variant_clearance) f.variant_clearance = c, f.closest_variant = mh.name;
      }
    if (moved.empty()) f.variant_clearance = -1;
    return f;
  }
  const Eigen::Vector3d shift = (o.max_torso_scale - 1) * d.heart_origin;
  const Eigen::Vector3d w = (failed ? failed->points[failed->worst] : h.points[worst]) + shift;
  std::ostringstream os;
  os << "the heart of " << o.heart_surface << " does not fit in the torso even scaled by " << o.max_torso_scale
     << ": " << (failed ? "moved as the variant " + failed->name + ", " : std::string()) << "its point (" << w.x()
     << ", " << w.y() << ", " << w.z() << ") mm stays within " << (failed ? vc : o.heart_margin) << " mm of "
     << (failed ? "fat, skin or the outside" : "bone, fat, skin or the outside") << " (heart scale " << d.heart_scale << ")";
  throw AlgorithmError(os.str());
}

} // namespace detail
} // namespace ecgtwin::anatomy
