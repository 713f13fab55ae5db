#pragma once
// A synthetic heart-in-torso model for the remesh tests: a Kuhn block (tag 12, torso) with
// a stair-stepped "heart" (cells whose centroid is within 40 mm of the centre: myocardium 1,
// within 20 mm of (-8, 0, 0): lv_blood 2), fibres on heart cells, a point and a cell array.
#include "geometry/make_block.h"
#include "core/mesh.h"

namespace ecgtwin::test {

inline TetMesh make_heart_in_box(int n = 16, double half = 120) {
  BlockOptions o;
  o.nx = o.ny = o.nz = n;
  o.origin = {-half, -half, -half};
  o.size = {2 * half, 2 * half, 2 * half};
  o.tag = 12;
  TetMesh m = make_block(o);
  const long nt = m.T.rows();
  m.fibre = Vectors::Zero(nt, 3);
  m.sheet = Vectors::Zero(nt, 3);
  m.cell_data["region_id"] = DataArray::Zero(nt, 1);
  for (long t = 0; t < nt; ++t) {
    Eigen::Vector3d g = Eigen::Vector3d::Zero();
    for (int k = 0; k < 4; ++k) g += m.V.row(m.T(t, k)).transpose() / 4;
    if (g.norm() < 40) {
      m.tag(t) = (g - Eigen::Vector3d(-8, 0, 0)).norm() < 20 ? 2 : 1;
      m.fibre.row(t) = Eigen::Vector3d(g.y(), -g.x(), 10).normalized().transpose();
      m.sheet.row(t) = Eigen::Vector3d(0, 0, 1).transpose();
    }
    m.cell_data["region_id"](t, 0) = double(t % 7);
  }
  m.point_data["potential"] = DataArray(m.V.rows(), 1);
  for (long v = 0; v < m.V.rows(); ++v) m.point_data["potential"](v, 0) = m.V(v, 0) * 0.01;
  return m;
}

} // namespace ecgtwin::test
