#pragma once
// Analytic test meshes for the axes tests: a tetrahedralised ellipsoid "heart" with LV and
// RV blood balls, and a box-in-box model for clearance.
#include "geometry/make_block.h"
#include "core/mesh.h"

#include <cmath>
#include <vector>

namespace ecgtwin::test {

// A stair-stepped solid ellipsoid with semi-axes (a, b, c) along the columns of R, centred
// at `centre`: the tets of an n³ Kuhn block over [-1,1]³ whose centroid is in the unit
// ball, then scaled and rotated. In unit coordinates the LV blood (tag 2) is the ball of
// radius 0.35 at (-0.3, 0, 0) and the RV blood (tag 3) the ball of radius 0.25 at
// (-0.3, 0.5, 0); the rest is myocardium (tag 1). So base -> apex is +x (R·e_x), and the
// LV -> RV direction is +y (R·e_y). Fibres: a helix-like unit field per tet.
inline TetMesh make_ellipsoid_heart(double a, double b, double c, const Eigen::Matrix3d& R,
                                    const Eigen::Vector3d& centre, int n = 24) {
  BlockOptions o;
  o.nx = o.ny = o.nz = n;
  o.origin = {-1, -1, -1};
  o.size = {2, 2, 2};
  const TetMesh block = make_block(o);
  std::vector<int> keep;
  for (Eigen::Index t = 0; t < block.T.rows(); ++t) {
    Eigen::Vector3d g = Eigen::Vector3d::Zero();
    for (int k = 0; k < 4; ++k) g += block.V.row(block.T(t, k)).transpose() / 4.0;
    if (g.norm() < 1.0) keep.push_back(int(t));
  }
  std::vector<int> id(size_t(block.V.rows()), -1);
  TetMesh m;
  m.T.resize(Eigen::Index(keep.size()), 4);
  m.tag.resize(Eigen::Index(keep.size()));
  m.fibre.resize(Eigen::Index(keep.size()), 3);
  m.sheet.resize(Eigen::Index(keep.size()), 3);
  int nv = 0;
  for (size_t i = 0; i < keep.size(); ++i)
    for (int k = 0; k < 4; ++k) {
      int& v = id[size_t(block.T(keep[i], k))];
      if (v < 0) v = nv++;
      m.T(Eigen::Index(i), k) = v;
    }
  m.V.resize(nv, 3);
  const Eigen::Vector3d s(a, b, c);
  for (Eigen::Index p = 0; p < block.V.rows(); ++p)
    if (id[size_t(p)] >= 0)
      m.V.row(id[size_t(p)]) = (R * block.V.row(p).transpose().cwiseProduct(s) + centre).transpose();
  for (size_t i = 0; i < keep.size(); ++i) {
    Eigen::Vector3d g = Eigen::Vector3d::Zero();
    for (int k = 0; k < 4; ++k) g += block.V.row(block.T(keep[i], k)).transpose() / 4.0;
    int tag = 1;
    if ((g - Eigen::Vector3d(-0.3, 0, 0)).norm() < 0.35) tag = 2;
    else if ((g - Eigen::Vector3d(-0.3, 0.5, 0)).norm() < 0.25) tag = 3;
    m.tag[Eigen::Index(i)] = tag;
    const double h = 1.2 * g.x(); // helix angle varying along the long axis (rad)
    const Eigen::Vector3d f(std::sin(h), std::cos(h) * 0.8, std::cos(h) * 0.6);
    const Eigen::Vector3d sh = f.unitOrthogonal();
    m.fibre.row(Eigen::Index(i)) = (R * f.normalized()).transpose();
    m.sheet.row(Eigen::Index(i)) = (R * sh).transpose();
  }
  return m;
}

} // namespace ecgtwin::test
