#include "remesh/sphere.h"

#include "geometry/boundary.h"

#include <cmath>
#include <map>
#include <vector>

namespace ecgtwin {

SurfaceMesh icosphere(const Eigen::Vector3d& centre, double radius, int level) {
  const double t = (1 + std::sqrt(5.0)) / 2;
  std::vector<Eigen::Vector3d> p = {{-1, t, 0}, {1, t, 0}, {-1, -t, 0}, {1, -t, 0}, {0, -1, t}, {0, 1, t},
                                    {0, -1, -t}, {0, 1, -t}, {t, 0, -1}, {t, 0, 1}, {-t, 0, -1}, {-t, 0, 1}};
  for (auto& q : p) q.normalize();
  std::vector<std::array<int, 3>> f = {{0, 11, 5}, {0, 5, 1}, {0, 1, 7}, {0, 7, 10}, {0, 10, 11},
                                       {1, 5, 9}, {5, 11, 4}, {11, 10, 2}, {10, 7, 6}, {7, 1, 8},
                                       {3, 9, 4}, {3, 4, 2}, {3, 2, 6}, {3, 6, 8}, {3, 8, 9},
                                       {4, 9, 5}, {2, 4, 11}, {6, 2, 10}, {8, 6, 7}, {9, 8, 1}};
  for (int l = 0; l < level; ++l) {
    std::map<std::pair<int, int>, int> mid;
    auto m = [&](int a, int b) {
      const auto key = std::minmax(a, b);
      auto it = mid.find(key);
      if (it != mid.end()) return it->second;
      p.push_back((p[size_t(a)] + p[size_t(b)]).normalized());
      return mid[key] = int(p.size()) - 1;
    };
    std::vector<std::array<int, 3>> g;
    for (const auto& [a, b, c] : f) {
      const int ab = m(a, b), bc = m(b, c), ca = m(c, a);
      g.push_back({a, ab, ca}), g.push_back({b, bc, ab}), g.push_back({c, ca, bc}), g.push_back({ab, bc, ca});
    }
    f.swap(g);
  }
  SurfaceMesh s;
  s.V.resize(long(p.size()), 3);
  for (size_t i = 0; i < p.size(); ++i) s.V.row(long(i)) = (centre + radius * p[i]).transpose();
  s.F.resize(long(f.size()), 3);
  for (size_t i = 0; i < f.size(); ++i) s.F.row(long(i)) << f[i][0], f[i][1], f[i][2];
  return s;
}

int icosphere_level(double radius, double edge) {
  int best = 0;
  double best_err = 1e300;
  for (int l = 0; l <= 8; ++l) {
    // mean edge of level l ≈ icosahedron edge (1.0515 r) / 2^l
    const double e = 1.0515 * radius / std::pow(2.0, l);
    const double err = std::abs(std::log(e / edge));
    if (err < best_err) best_err = err, best = l;
  }
  return best;
}

double inscribed_radius(const Points& V, const Tris& F, const Eigen::Vector3d& centre) {
  double r = 1e300;
  for (long f = 0; f < F.rows(); ++f) {
    const Eigen::Vector3d a = V.row(F(f, 0)), b = V.row(F(f, 1)), c = V.row(F(f, 2));
    const Eigen::Vector3d n = (b - a).cross(c - a).normalized();
    r = std::min(r, std::abs(n.dot(a - centre)));
  }
  return r;
}

void append_region(TetMesh& m, const Points& new_points, const Tets& new_tets, int tag) {
  const long nv = m.V.rows(), nt = m.T.rows();
  Points V(nv + new_points.rows(), 3);
  V << m.V, new_points;
  m.V = V;
  Tets T(nt + new_tets.rows(), 4);
  T << m.T, new_tets;
  m.T = T;
  Eigen::VectorXi tg(nt + new_tets.rows());
  tg << m.tag, Eigen::VectorXi::Constant(new_tets.rows(), tag);
  m.tag = tg;
  for (Vectors* f : {&m.fibre, &m.sheet})
    if (f->rows() == nt) f->conservativeResize(nt + new_tets.rows(), 3), f->bottomRows(new_tets.rows()).setZero();
  for (auto& [name, a] : m.point_data) a.conservativeResize(V.rows(), a.cols()), a.bottomRows(new_points.rows()).setZero();
  for (auto& [name, a] : m.cell_data) a.conservativeResize(T.rows(), a.cols()), a.bottomRows(new_tets.rows()).setZero();
}

} // namespace ecgtwin
