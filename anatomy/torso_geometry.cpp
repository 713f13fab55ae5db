#include "anatomy/torso_geometry.h"
#include "anatomy/tissue_tags.h"

#include "core/errors.h"
#include "geometry/tag_table.h"

#include <Eigen/Geometry>
#include <cmath>
#include <sstream>

namespace ecgtwin::anatomy {
namespace {

using namespace tissue_tags;
constexpr int kTorsoPower = 12; // exponent of the z term: flat, smoothly rounded caps

/// First-order signed distance to an ellipsoid surface, negative inside.
double ellipsoid_value(const Eigen::Vector3d& x, const Eigen::Vector3d& c,
                       const Eigen::Vector3d& r) {
  const Eigen::Vector3d u = (x - c).cwiseQuotient(r);
  const double rho = u.norm();
  if (rho < 1e-12) return -r.minCoeff();
  const double grad = u.cwiseQuotient(r).norm() / rho;
  return (rho - 1.0) / grad;
}

/// Smooth maximum / minimum (hyperbolic blend of width k): smooth intersection / union.
double smax(double a, double b, double k) { return 0.5 * (a + b + std::sqrt((a - b) * (a - b) + k * k)); }
double smin(double a, double b, double k) { return 0.5 * (a + b - std::sqrt((a - b) * (a - b) + k * k)); }

double torso_value(const TorsoDims& d, const Eigen::Vector3d& x, double inset) {
  const double a = d.a - inset, b = d.b - inset, c = d.c - inset;
  return std::pow(x.x() / a, 2) + std::pow(x.y() / b, 2) + std::pow(x.z() / c, kTorsoPower) - 1.0;
}

bool in_ribs(const TorsoDims& d, const Eigen::Vector3d& x) {
  const double inner = d.skin + d.fat;
  const double ci = d.c - inner;
  for (int k = 0; k < d.rib_count; ++k) {
    const double zk = d.rib_z0 + k * d.rib_dz;
    const double dz = (x.z() - zk) / d.rib_half_height;
    if (std::abs(dz) >= 1.0) continue;
    const double shrink = std::sqrt(std::max(0.0, 1.0 - std::pow(zk / ci, kTorsoPower)));
    const double A = (d.a - inner) * shrink - d.rib_inset, B = (d.b - inner) * shrink - d.rib_inset;
    const double rho = std::hypot(x.x() / A, x.y() / B);
    if (rho < 1e-9) continue;
    const double grad = std::hypot(x.x() / (A * A), x.y() / (B * B)) / rho;
    const double dr = (rho - 1.0) / grad / d.rib_half_radial;
    if (dr * dr + dz * dz < 1.0) return true;
  }
  return false;
}

bool in_bone(const TorsoDims& d, const Eigen::Vector3d& x, bool bone = true) {
  if (!bone) return false;
  const double z = std::clamp(x.z(), d.spine_z0, d.spine_z1);
  if (std::hypot(x.x(), x.y() - d.spine_y, x.z() - z) < d.spine_radius) return true;
  if (ellipsoid_value(x, d.sternum_c, d.sternum_r) < 0) return true;
  return in_ribs(d, x);
}

/// Heart label (kMyo, kLv, kRv) or 0 outside the heart.
int heart_label(const TorsoDims& d, const HeartFrame& f, const Eigen::Vector3d& x) {
  const Eigen::Vector3d u = (x - f.origin) / d.heart_scale;
  const Eigen::Vector3d h(u.dot(f.p), u.dot(f.q), u.dot(f.l));
  const double k = d.blend;
  const double base = -d.base - h.z(); // < 0 below the base plane
  const Eigen::Vector3d o = Eigen::Vector3d::Zero();
  const double lv_epi = ellipsoid_value(h, o, {d.lv_epi_r, d.lv_epi_r, d.lv_epi_l});
  const Eigen::Vector3d rc(d.rv_shift, 0, 0);
  const Eigen::Vector3d rr(d.rv_endo_p, d.rv_endo_q, d.rv_endo_l);
  const double rv_epi = ellipsoid_value(h, rc, rr + Eigen::Vector3d::Constant(d.rv_wall));
  if (smax(smin(lv_epi, rv_epi, k), base, k) >= 0) return 0;
  const double lv_endo = ellipsoid_value(h, o, {d.lv_endo_r, d.lv_endo_r, d.lv_endo_l});
  if (smax(lv_endo, base, k) < 0) return kLv;
  const double rv_endo = ellipsoid_value(h, rc, rr);
  if (smax(smax(rv_endo, -lv_epi, k), base, k) < 0) return kRv;
  return kMyo;
}

int non_heart_label(const TorsoDims& d, const Eigen::Vector3d& x, bool bone = true) {
  if (torso_value(d, x, 0) >= 0) return 0;
  if (torso_value(d, x, d.skin) >= 0) return kSkin;
  if (torso_value(d, x, d.skin + d.fat) >= 0) return kFat;
  if (in_bone(d, x, bone)) return kBone;
  Eigen::Vector3d m = x;
  m.x() = std::abs(m.x()); // the right lung mirrors the left one
  if (ellipsoid_value(m, d.lung_left.c, d.lung_left.r) < 0) return kLungs;
  if (ellipsoid_value(x, d.liver.c, d.liver.r) < 0) return kLiver;
  return kTorso;
}

template <class F>
void for_grid(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi, double h, F&& f) {
  const Eigen::Vector3i n = ((hi - lo) / h).array().ceil().cast<int>();
  for (int k = 0; k < n.z(); ++k)
    for (int j = 0; j < n.y(); ++j)
      for (int i = 0; i < n.x(); ++i)
        f(Eigen::Vector3d(lo.x() + (i + 0.5) * h, lo.y() + (j + 0.5) * h, lo.z() + (k + 0.5) * h));
}

} // namespace

HeartFrame heart_frame(const TorsoDims& d) {
  HeartFrame f;
  f.origin = d.heart_origin;
  f.l = d.long_axis.normalized();
  f.p = (d.rv_hint - d.rv_hint.dot(f.l) * f.l).normalized();
  f.q = f.l.cross(f.p);
  return f;
}

int label_at(const TorsoDims& d, const Eigen::Vector3d& x, bool bone) {
  const int outer = non_heart_label(d, x, bone);
  if (outer == 0 || outer == kSkin || outer == kFat) return outer;
  const int h = heart_label(d, heart_frame(d), x);
  return h != 0 ? h : outer;
}

bool near_bone(const TorsoDims& d, const Eigen::Vector3d& x, double margin) {
  TorsoDims g = d;
  g.spine_radius += margin;
  g.sternum_r.array() += margin;
  g.rib_half_radial += margin;
  g.rib_half_height += margin;
  return in_bone(g, x);
}

double heart_distance(const TorsoDims& d, const Eigen::Vector3d& x) {
  const HeartFrame f = heart_frame(d);
  const Eigen::Vector3d u = (x - f.origin) / d.heart_scale;
  const Eigen::Vector3d h(u.dot(f.p), u.dot(f.q), u.dot(f.l));
  const double lv = ellipsoid_value(h, Eigen::Vector3d::Zero(), {d.lv_epi_r, d.lv_epi_r, d.lv_epi_l});
  const Eigen::Vector3d rr(d.rv_endo_p + d.rv_wall, d.rv_endo_q + d.rv_wall, d.rv_endo_l + d.rv_wall);
  const double rv = ellipsoid_value(h, Eigen::Vector3d(d.rv_shift, 0, 0), rr);
  return d.heart_scale * std::max(std::min(lv, rv), -d.base - h.z());
}

double blood_depth(const TorsoDims& d, const Eigen::Vector3d& x) {
  const HeartFrame f = heart_frame(d);
  const Eigen::Vector3d u = (x - f.origin) / d.heart_scale;
  const Eigen::Vector3d h(u.dot(f.p), u.dot(f.q), u.dot(f.l));
  const Eigen::Vector3d o = Eigen::Vector3d::Zero();
  const double base = -d.base - h.z();
  const double lv = std::max(ellipsoid_value(h, o, {d.lv_endo_r, d.lv_endo_r, d.lv_endo_l}), base);
  const double lv_epi = ellipsoid_value(h, o, {d.lv_epi_r, d.lv_epi_r, d.lv_epi_l});
  const double rv = std::max({ellipsoid_value(h, Eigen::Vector3d(d.rv_shift, 0, 0),
                                              Eigen::Vector3d(d.rv_endo_p, d.rv_endo_q, d.rv_endo_l)),
                              -lv_epi, base});
  return -d.heart_scale * std::min(lv, rv);
}

int label_without_heart(const TorsoDims& d, const Eigen::Vector3d& x) { return non_heart_label(d, x); }

std::map<int, double> analytic_volumes(const TorsoDims& d, double h) {
  std::map<int, double> vol;
  const Eigen::Vector3d ext(d.a, d.b, d.c);
  for_grid(-ext, ext, h, [&](const Eigen::Vector3d& x) {
    if (const int t = label_at(d, x)) vol[t] += h * h * h;
  });
  return vol;
}

void check_heart_fits(const TorsoDims& d, double h) {
  const HeartFrame f = heart_frame(d);
  const double reach = d.heart_scale * (d.lv_epi_l + d.base + d.rv_shift + d.rv_endo_p + d.rv_wall);
  const Eigen::Vector3d lo = f.origin.array() - reach, hi = f.origin.array() + reach;
  for_grid(lo, hi, h, [&](const Eigen::Vector3d& x) {
    if (heart_label(d, f, x) == 0) return;
    const int t = non_heart_label(d, x);
    if (t == 0 || t == kSkin || t == kFat || t == kBone) {
      static const char* names[] = {"outside the torso", "", "", "", "", "", "", "", "", "bone",
                                    "fat", "skin"};
      std::ostringstream os;
      os << "the heart does not fit in the torso: it reaches " << names[t] << " at ("
         << x.x() << ", " << x.y() << ", " << x.z() << ") mm (heart scale " << d.heart_scale << ")";
      throw AlgorithmError(os.str());
    }
  });
}

int label_at(const TorsoDims& d, const Eigen::Vector3d& x, bool bone, const HeartLabel& heart) {
  const int outer = non_heart_label(d, x, bone);
  if (outer == 0 || outer == kSkin || outer == kFat) return outer;
  const int h = heart(x);
  return h != 0 ? h : outer;
}

std::map<int, double> analytic_volumes(const TorsoDims& d, double h, const HeartLabel& heart) {
  std::map<int, double> vol;
  const Eigen::Vector3d ext(d.a, d.b, d.c);
  for_grid(-ext, ext, h, [&](const Eigen::Vector3d& x) {
    if (const int t = label_at(d, x, true, heart)) vol[t] += h * h * h;
  });
  return vol;
}

void check_heart_fits(const TorsoDims& d, double h, const HeartLabel& heart, const Eigen::Vector3d& lo,
                      const Eigen::Vector3d& hi, const std::string& what) {
  static const char* names[] = {"outside the torso", "", "", "", "", "", "", "", "", "bone", "fat", "skin"};
  for_grid(lo, hi, h, [&](const Eigen::Vector3d& x) {
    const int t = non_heart_label(d, x);
    if (!(t == 0 || t == kSkin || t == kFat || t == kBone) || heart(x) == 0) return;
    std::ostringstream os;
    os << "the heart of " << what << " does not fit in the torso: it reaches " << names[t] << " at ("
       << x.x() << ", " << x.y() << ", " << x.z() << ") mm (heart scale " << d.heart_scale << ")";
    throw AlgorithmError(os.str());
  });
}

TorsoDims scale_torso(const TorsoDims& d, double s) {
  TorsoDims t = d;
  t.a *= s, t.b *= s, t.c *= s;
  t.lung_left = {d.lung_left.c * s, d.lung_left.r * s};
  t.liver = {d.liver.c * s, d.liver.r * s};
  t.spine_radius *= s, t.spine_y *= s, t.spine_z0 *= s, t.spine_z1 *= s;
  t.sternum_c *= s, t.sternum_r *= s;
  t.rib_z0 *= s, t.rib_dz *= s;
  t.heart_origin *= s;
  return t;
}

double clearance_to_forbidden(const TorsoDims& d, const Eigen::Vector3d& x, double probe, bool bone) {
  auto forbidden = [&](const Eigen::Vector3d& y) {
    const int t = non_heart_label(d, y, bone);
    return t == 0 || t == kSkin || t == kFat || t == kBone;
  };
  if (forbidden(x)) return 0;
  for (int step = 1; step <= 4; ++step) {
    const double r = probe * step / 4.0;
    for (int i = -1; i <= 1; ++i)
      for (int j = -1; j <= 1; ++j)
        for (int k = -1; k <= 1; ++k) {
          if (i == 0 && j == 0 && k == 0) continue;
          if (forbidden(x + r * Eigen::Vector3d(i, j, k).normalized())) return r;
        }
  }
  return probe;
}

Eigen::Vector3d skin_point(const TorsoDims& d, double azimuth_rad, double z) {
  const double cs = std::cos(azimuth_rad), sn = std::sin(azimuth_rad);
  const double rest = 1.0 - std::pow(z / d.c, kTorsoPower);
  const double t = std::sqrt(rest / (cs * cs / (d.a * d.a) + sn * sn / (d.b * d.b)));
  return {t * cs, t * sn, z};
}

Eigen::Vector3d anterior_skin_point(const TorsoDims& d, double x, double z) {
  const double rest = 1.0 - std::pow(x / d.a, 2) - std::pow(z / d.c, kTorsoPower);
  if (rest <= 0) throw UsageError("no anterior skin point at x = " + std::to_string(x));
  return {x, d.b * std::sqrt(rest), z};
}

bool near_torso_surface(const TorsoDims& d, const Eigen::Vector3d& x, double inset, double margin) {
  return torso_value(d, x, inset + margin) >= 0;
}

Eigen::Vector3d torso_normal(const TorsoDims& d, const Eigen::Vector3d& x, double inset) {
  const double a = d.a - inset, b = d.b - inset, c = d.c - inset;
  const Eigen::Vector3d g(2 * x.x() / (a * a), 2 * x.y() / (b * b),
                          kTorsoPower * std::pow(x.z() / c, kTorsoPower - 1) / c);
  return g.normalized();
}

Eigen::Vector3d torso_surface_along(const TorsoDims& d, const Eigen::Vector3d& p, const Eigen::Vector3d& n,
                                    double inset) {
  double lo = 0, hi = std::max(1.0, 2 * d.skin);
  for (int i = 0; i < 60 && torso_value(d, p + hi * n, inset) < 0; ++i) hi *= 2;
  if (torso_value(d, p + lo * n, inset) >= 0) return p;
  for (int i = 0; i < 80; ++i) {
    const double mid = 0.5 * (lo + hi);
    (torso_value(d, p + mid * n, inset) < 0 ? lo : hi) = mid;
  }
  return p + hi * n;
}

} // namespace ecgtwin::anatomy
