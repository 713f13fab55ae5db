#pragma once
// Synthetic torsos for the UTC tests: a generalised elliptic cylinder, rings of `seg`
// points stacked along SI, optionally dented (non-convex), with slanted open rims,
// capped, tilted and shifted. Ring point j sits at angle θ_j = 2πj/seg from anterior
// towards the subject's left; the surface is mirror-symmetric left/right.
#include "core/mesh.h"

#include <cmath>
#include <vector>

namespace ecgtwin::test {

struct TorsoSpec {
  double a = 160, b = 110;   // lateral and antero-posterior semi-axes, mm
  double height = 420;       // mm
  int rings = 43, seg = 96;  // rings along SI (≥ 2), points per ring
  double dent = 0;           // depth of a posterior (spinal) groove, fraction of radius
  double rim_slant = 0;      // open rims: top at height + s·cos θ, bottom at s·cos θ, mm
  bool caps = false;         // close both ends with a fan around a centre point
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity(); // rotation applied to every point
  Eigen::Vector3d shift{0, 0, 0};                  // then this translation, mm
};

// Radius scale at angle θ: the posterior groove makes the section non-convex.
inline double dent_factor(const TorsoSpec& s, double th) {
  const double d = std::remainder(th - M_PI, 2 * M_PI);
  return 1 - s.dent * std::exp(-(d * d) / (0.22 * 0.22));
}

// Point at ring parameter t ∈ [0,1] (bottom to top) and angle θ, before R and shift.
inline Eigen::Vector3d torso_point(const TorsoSpec& s, double t, double th) {
  const double f = dent_factor(s, th);
  const double bottom = s.rim_slant * std::cos(th), top = s.height + s.rim_slant * std::cos(th);
  return {s.a * f * std::sin(th), s.b * f * std::cos(th), bottom + t * (top - bottom)};
}

inline SurfaceMesh make_torso(const TorsoSpec& s) {
  SurfaceMesh m;
  const int n = s.rings * s.seg + (s.caps ? 2 : 0);
  m.V.resize(n, 3);
  for (int i = 0; i < s.rings; ++i)
    for (int j = 0; j < s.seg; ++j)
      m.V.row(i * s.seg + j) = torso_point(s, double(i) / (s.rings - 1), 2 * M_PI * j / s.seg);
  std::vector<Eigen::Vector3i> f;
  for (int i = 0; i + 1 < s.rings; ++i)
    for (int j = 0; j < s.seg; ++j) {
      const int a = i * s.seg + j, b = i * s.seg + (j + 1) % s.seg;
      // Outward normals: θ runs anterior -> left, i.e. clockwise seen from above.
      f.emplace_back(a, a + s.seg, b);
      f.emplace_back(b, a + s.seg, b + s.seg);
    }
  if (s.caps) {
    const int lo = s.rings * s.seg, hi = lo + 1;
    m.V.row(lo) = Eigen::RowVector3d(0, 0, 0);
    m.V.row(hi) = Eigen::RowVector3d(0, 0, s.height);
    for (int j = 0; j < s.seg; ++j) {
      const int b = (j + 1) % s.seg, top = (s.rings - 1) * s.seg;
      f.emplace_back(lo, j, b);
      f.emplace_back(hi, top + b, top + j);
    }
  }
  m.F.resize(Eigen::Index(f.size()), 3);
  for (size_t k = 0; k < f.size(); ++k) m.F.row(Eigen::Index(k)) = f[k].transpose();
  for (Eigen::Index i = 0; i < m.V.rows(); ++i)
    m.V.row(i) = (s.R * m.V.row(i).transpose() + s.shift).transpose();
  return m;
}

// The same surface without the triangles whose centroid satisfies `drop`.
template <class Pred>
SurfaceMesh remove_faces(const SurfaceMesh& m, Pred drop) {
  SurfaceMesh out;
  out.V = m.V;
  std::vector<Eigen::Index> keep;
  for (Eigen::Index f = 0; f < m.F.rows(); ++f) {
    const Eigen::Vector3d c = (m.V.row(m.F(f, 0)) + m.V.row(m.F(f, 1)) + m.V.row(m.F(f, 2))) / 3;
    if (!drop(c)) keep.push_back(f);
  }
  out.F.resize(Eigen::Index(keep.size()), 3);
  for (size_t k = 0; k < keep.size(); ++k) out.F.row(Eigen::Index(k)) = m.F.row(keep[k]);
  return out;
}

} // namespace ecgtwin::test
