#pragma once
// Biventricular test hearts cut at the base, with a known long axis: an LV (truncated
// prolate wall and cavity) and an RV crescent beside it, everything below a base plane
// whose normal is the long axis. The shape is evaluated in the heart's own frame
// (u = long axis from the base plane towards the apex, p = towards the RV, q = u × p),
// sampled on a Kuhn block in the model frame (so the base cut is stair-stepped, as on a
// real mesh), optionally surrounded by torso tissue (tag 12).
#include "geometry/make_block.h"
#include "core/mesh.h"
#include "geometry/submesh.h"
#include "sampled_heart.h"

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

namespace ecgtwin::test {

struct BiventricularShape {
  std::string name;
  double lv_equator = 15;   ///< mm from the base plane down to the LV equator
  double lv_length = 85;    ///< LV epicardial semi-axis along u (apex at equator + this)
  double lv_radius = 30;    ///< LV epicardial radius
  double lv_wall = 9;       ///< LV wall thickness
  double rv_shift = 22;     ///< RV centre along p
  double rv_equator = 20;   ///< RV centre below the base plane
  double rv_length = 65, rv_p = 34, rv_q = 38; ///< RV cavity semi-axes (u, p, q)
  double rv_wall = 4;
  double lid = 0;           ///< > 0: the base closed by this much wall (no openings)
};

inline double ellipsoid(double u, double p, double q, double a, double b, double c) {
  return (u / a) * (u / a) + (p / b) * (p / b) + (q / c) * (q / c);
}

/// Tag at heart-frame point (u, p, q): 1 wall, 2 LV blood, 3 RV blood, 12 outside.
inline int biventricular_tag(const BiventricularShape& s, double u, double p, double q) {
  if (u < -s.lid) return 12; // above the base plane (and the lid)
  const double lu = u - s.lv_equator, ru = u - s.rv_equator, rp = p - s.rv_shift;
  const bool lv_epi = ellipsoid(lu, p, q, s.lv_length, s.lv_radius, s.lv_radius) < 1;
  const bool lv_cav = ellipsoid(lu, p, q, s.lv_length - s.lv_wall, s.lv_radius - s.lv_wall, s.lv_radius - s.lv_wall) < 1;
  const bool rv_out = ellipsoid(ru, rp, q, s.rv_length + s.rv_wall, s.rv_p + s.rv_wall, s.rv_q + s.rv_wall) < 1;
  const bool rv_cav = ellipsoid(ru, rp, q, s.rv_length, s.rv_p, s.rv_q) < 1;
  if (u < 0) return lv_epi || rv_out ? 1 : 12; // the lid: wall over both cavities
  if (lv_cav) return 2;
  if (rv_cav && !lv_epi) return 3;
  if (lv_epi || rv_out) return 1;
  return 12;
}

/// The heart of shape `s` with frame R (columns u, p, q in model coordinates) and base
/// centre `base`, on a block of `cell` mm cubes. Without `torso`, only heart tets are kept.
inline TetMesh make_biventricular_heart(const BiventricularShape& s, const Eigen::Matrix3d& R,
                                        const Eigen::Vector3d& base, double cell, bool torso) {
  // The model-frame bounding box of the heart-frame box around the shape.
  const double qm = std::max(s.lv_radius, s.rv_q + s.rv_wall) + cell;
  const Eigen::Vector3d hlo(-2 * cell - s.lid, -s.lv_radius - cell, -qm);
  const Eigen::Vector3d hhi(std::max(s.lv_equator + s.lv_length, s.rv_equator + s.rv_length + s.rv_wall) + cell,
                            std::max(s.lv_radius, s.rv_shift + s.rv_p + s.rv_wall) + cell, qm);
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e300), hi = -lo;
  for (int c = 0; c < 8; ++c) {
    const Eigen::Vector3d corner((c & 1) ? hhi.x() : hlo.x(), (c & 2) ? hhi.y() : hlo.y(), (c & 4) ? hhi.z() : hlo.z());
    lo = lo.cwiseMin(base + R * corner);
    hi = hi.cwiseMax(base + R * corner);
  }
  TetMesh block = block_covering(lo, hi, cell);
  std::vector<char> keep(size_t(block.T.rows()), 0);
  for (Eigen::Index t = 0; t < block.T.rows(); ++t) {
    Eigen::Vector3d g = Eigen::Vector3d::Zero();
    for (int k = 0; k < 4; ++k) g += block.V.row(block.T(t, k)).transpose() / 4.0;
    const Eigen::Vector3d h = R.transpose() * (g - base);
    const int tag = biventricular_tag(s, h.x(), h.y(), h.z());
    if (tag == 12 && !torso) continue;
    keep[size_t(t)] = 1;
    block.tag[t] = tag;
  }
  return extract_cells(block, keep).mesh;
}

/// The shapes of the axes table (mm): long-axis dominant, geo1-like broad (broader along
/// LV→RV than long), dilated (1.7× the long one's volume), elongated, and a thin
/// septal strip at the base (RV hugging the LV).
inline std::vector<BiventricularShape> biventricular_shapes() {
  std::vector<BiventricularShape> v;
  v.push_back({"long", 15, 85, 30, 9, 22, 20, 65, 34, 38, 4});
  v.push_back({"broad", 8, 62, 33, 6, 34, 10, 50, 42, 40, 3});
  v.push_back({"dilated", 18, 101, 36, 7, 26, 24, 77, 40, 45, 4});
  v.push_back({"elongated", 12, 105, 26, 8, 18, 16, 85, 28, 32, 4});
  v.push_back({"septal_strip", 10, 70, 31, 7, 30, 8, 58, 36, 40, 3});
  return v;
}

} // namespace ecgtwin::test
