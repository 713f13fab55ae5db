#include "geometry/make_block.h"

#include "core/errors.h"

#include <array>

namespace ecgtwin {

TetMesh make_block(const BlockOptions& o) {
  if (o.nx < 1 || o.ny < 1 || o.nz < 1) throw UsageError("make_block: counts must be >= 1");
  if (!(o.size.minCoeff() > 0)) throw UsageError("make_block: sizes must be positive");
  const long px = o.nx + 1, py = o.ny + 1, pz = o.nz + 1;
  TetMesh m;
  m.V.resize(px * py * pz, 3);
  for (long k = 0; k < pz; ++k)
    for (long j = 0; j < py; ++j)
      for (long i = 0; i < px; ++i) {
        const long id = i + px * (j + py * k);
        m.V.row(id) << o.origin.x() + o.size.x() * double(i) / o.nx,
            o.origin.y() + o.size.y() * double(j) / o.ny,
            o.origin.z() + o.size.z() * double(k) / o.nz;
      }
  // Cube corners by bit pattern (x = bit 0, y = bit 1, z = bit 2). The six Kuhn tets run
  // from corner 0 to corner 7 along the permutations of the three axis steps.
  static const std::array<std::array<int, 3>, 6> perms = {
      {{1, 2, 4}, {1, 4, 2}, {2, 1, 4}, {2, 4, 1}, {4, 1, 2}, {4, 2, 1}}};
  m.T.resize(6L * o.nx * o.ny * o.nz, 4);
  long t = 0;
  for (long k = 0; k < o.nz; ++k)
    for (long j = 0; j < o.ny; ++j)
      for (long i = 0; i < o.nx; ++i) {
        auto corner = [&](int bits) {
          return int((i + (bits & 1)) + px * ((j + ((bits >> 1) & 1)) + py * (k + ((bits >> 2) & 1))));
        };
        for (const auto& p : perms) {
          std::array<int, 4> v = {corner(0), corner(p[0]), corner(p[0] | p[1]), corner(7)};
          const Eigen::Vector3d a = m.V.row(v[1]) - m.V.row(v[0]);
          const Eigen::Vector3d b = m.V.row(v[2]) - m.V.row(v[0]);
          const Eigen::Vector3d c = m.V.row(v[3]) - m.V.row(v[0]);
          if (a.dot(b.cross(c)) < 0) std::swap(v[2], v[3]);
          m.T.row(t++) << v[0], v[1], v[2], v[3];
        }
      }
  m.tag = Eigen::VectorXi::Constant(m.T.rows(), o.tag);
  return m;
}

} // namespace ecgtwin

namespace ecgtwin {

TetMesh make_ball(int n, double radius, const Eigen::Vector3d& centre, int tag) {
  BlockOptions o;
  o.nx = o.ny = o.nz = n;
  o.origin = Eigen::Vector3d::Constant(-radius);
  o.size = Eigen::Vector3d::Constant(2 * radius);
  o.tag = tag;
  TetMesh m = make_block(o);
  for (Eigen::Index i = 0; i < m.V.rows(); ++i) {
    const Eigen::Vector3d x = m.V.row(i).transpose();
    const double l2 = x.norm();
    const Eigen::Vector3d y = l2 > 0 ? Eigen::Vector3d(x * (x.cwiseAbs().maxCoeff() / l2)) : x;
    m.V.row(i) = (y + centre).transpose();
  }
  return m;
}

} // namespace ecgtwin
