#pragma once
/// A 50 mm ball (make_ball(8, 50)) with a "heart" of myocardium (tag 1) inside radius
/// heart_radius (mm) around the centre, uniform fibres, torso (tag 12) elsewhere and, when
/// lungs_above_z is finite, lungs (tag 7) above that height (mm). Shared by the lead-field
/// tests.
#include "geometry/make_block.h"
#include "core/mesh.h"

#include <limits>

namespace ecgtwin::test {

inline TetMesh heart_in_ball(double heart_radius, const Eigen::RowVector3d& fibre,
                             double lungs_above_z = std::numeric_limits<double>::infinity()) {
  TetMesh m = make_ball(8, 50.0);
  m.fibre.resize(m.T.rows(), 3);
  for (Eigen::Index t = 0; t < m.T.rows(); ++t) {
    Eigen::Vector3d c = Eigen::Vector3d::Zero();
    for (int a = 0; a < 4; ++a) c += m.V.row(m.T(t, a)).transpose() / 4;
    m.tag[t] = c.norm() < heart_radius ? 1 : (c.z() > lungs_above_z ? 7 : 12);
    m.fibre.row(t) = fibre.normalized();
  }
  return m;
}

} // namespace ecgtwin::test
