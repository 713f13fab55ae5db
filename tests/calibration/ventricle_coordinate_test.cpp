// The LV–RV coordinate (forward/ventricle_coordinate.h) and the LV–RV APD difference of
// the source model (ap.json lvrv_ms).
#include "forward/ap_template.h"
#include "forward/ventricle_coordinate.h"
#include "core/errors.h"
#include "geometry/tag_table.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <array>
#include <cmath>
#include <cstdio>
#include <random>

using namespace ecgtwin;

namespace {

/// A slab of n×n×n cubes of edge h, 6 tets each (Kuhn), rotated and moved by a random rigid
/// frame; cells whose centroid lies at local x < a are LV blood, x > b RV blood, the rest
/// myocardium (the septum between two cavities).
struct Slab {
  TetMesh mesh;
  Eigen::VectorXd local_x;
};

Slab make_slab(int n, double h, double a, double b, std::mt19937& rng) {
  Slab s;
  const int m = n + 1;
  auto id = [m](int i, int j, int k) { return (i * m + j) * m + k; };
  std::normal_distribution<double> g(0, 1);
  const Eigen::Matrix3d R = Eigen::Quaterniond(g(rng), g(rng), g(rng), g(rng)).normalized().toRotationMatrix();
  const Eigen::Vector3d shift(50 * g(rng), 50 * g(rng), 50 * g(rng));
  s.mesh.V.resize(m * m * m, 3);
  s.local_x.resize(m * m * m);
  for (int i = 0; i < m; ++i)
    for (int j = 0; j < m; ++j)
      for (int k = 0; k < m; ++k) {
        s.mesh.V.row(id(i, j, k)) = (R * Eigen::Vector3d(i * h, j * h, k * h) + shift).transpose();
        s.local_x[id(i, j, k)] = i * h;
      }
  static const int kuhn[6][4] = {{0, 1, 3, 7}, {0, 1, 5, 7}, {0, 2, 3, 7}, {0, 2, 6, 7}, {0, 4, 5, 7}, {0, 4, 6, 7}};
  std::vector<std::array<int, 4>> tets;
  std::vector<int> tags;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      for (int k = 0; k < n; ++k) {
        int c[8];
        for (int q = 0; q < 8; ++q) c[q] = id(i + (q >> 2 & 1), j + (q >> 1 & 1), k + (q & 1));
        const double x = (i + 0.5) * h;
        const int tag = x < a ? default_tag::lv_blood : x > b ? default_tag::rv_blood : default_tag::myocardium;
        for (const auto& t : kuhn) tets.push_back({c[t[0]], c[t[1]], c[t[2]], c[t[3]]}), tags.push_back(tag);
      }
  s.mesh.T.resize(Eigen::Index(tets.size()), 4);
  s.mesh.tag.resize(Eigen::Index(tets.size()));
  for (size_t t = 0; t < tets.size(); ++t) {
    for (int q = 0; q < 4; ++q) s.mesh.T(Eigen::Index(t), q) = tets[t][size_t(q)];
    s.mesh.tag[Eigen::Index(t)] = tags[t];
  }
  return s;
}

} // namespace

// Between two cavities the coordinate is the wall-crossing fraction (x − a)/(b − a): the
// edge paths along the grid's x edges are the exact distances to the cavities' faces. Random
// frames, grid sizes and cavity positions; 0 in the LV cavity, 1 in the RV's.
TEST(VentricleCoordinate, LinearAcrossASeptumInRandomFrames) {
  std::mt19937 rng(19);
  for (int trial = 0; trial < 6; ++trial) {
    const int n = 6 + trial;
    const double h = 0.5 + 0.3 * trial;
    const int ia = 1 + trial % 2, ib = n - 1 - trial % 3;
    const Slab s = make_slab(n, h, ia * h, ib * h, rng);
    const Eigen::VectorXd v = forward::ventricle_coordinate(s.mesh, default_tag_table());
    ASSERT_EQ(v.size(), s.mesh.V.rows());
    for (Eigen::Index i = 0; i < v.size(); ++i) {
      const double x = s.local_x[i], a = ia * h, b = ib * h;
      const double expected = x <= a ? 0 : x >= b ? 1 : (x - a) / (b - a);
      EXPECT_NEAR(v[i], expected, 1e-9) << "trial " << trial << " node " << i << " x " << x;
    }
  }
}

// Without one of the two pools there is no coordinate; nodes of no ventricular cell are NaN.
TEST(VentricleCoordinate, EmptyWithoutAPoolNanOffTheVentricles) {
  std::mt19937 rng(3);
  Slab s = make_slab(6, 1, 2, 4, rng);
  TagTable no_rv = default_tag_table();
  no_rv.tags.erase("rv_blood");
  EXPECT_EQ(forward::ventricle_coordinate(s.mesh, no_rv).size(), 0);
  for (Eigen::Index c = 0; c < s.mesh.tag.size(); ++c)
    if (s.mesh.tag[c] == default_tag::rv_blood) s.mesh.tag[c] = default_tag::torso;
  EXPECT_EQ(forward::ventricle_coordinate(s.mesh, default_tag_table()).size(), 0);
  Slab t = make_slab(6, 1, 2, 3, rng);
  for (Eigen::Index c = 0; c < t.mesh.tag.size(); ++c) // the cells beyond local x = 4 become torso
    if (t.local_x[t.mesh.T(c, 0)] >= 4 && t.local_x[t.mesh.T(c, 1)] >= 4 && t.local_x[t.mesh.T(c, 2)] >= 4 &&
        t.local_x[t.mesh.T(c, 3)] >= 4)
      t.mesh.tag[c] = default_tag::torso;
  const Eigen::VectorXd v = forward::ventricle_coordinate(t.mesh, default_tag_table());
  for (Eigen::Index i = 0; i < v.size(); ++i) EXPECT_EQ(std::isnan(v[i]), t.local_x[i] > 4) << i;
}

// APD − lvrv_ms·v: the RV (v = 1) shorter by lvrv_ms, the septum's middle by half; a
// non-zero lvrv_ms without the coordinate is refused; ap.json keeps it through a round trip.
TEST(VentricleCoordinate, LvRvApdDifference) {
  forward::ApTemplate ap;
  ap.transmural_ms = ap.apicobasal_ms = 0, ap.k = 0.5, ap.lvrv_ms = 24;
  Eigen::VectorXd T(3);
  T << 0, 10, 10;
  forward::ApdCoordinates c;
  c.ventricle.resize(3);
  c.ventricle << 0, 0.5, 1;
  const Eigen::VectorXd apd = forward::node_apds(ap, T, c);
  EXPECT_NEAR(apd[0], ap.apd0, 1e-12);
  EXPECT_NEAR(apd[1], ap.apd0 - 5 - 12, 1e-12);
  EXPECT_NEAR(apd[2], ap.apd0 - 5 - 24, 1e-12);
  EXPECT_THROW(forward::node_apds(ap, T, forward::ApdCoordinates{}), AlgorithmError);
  ap.lvrv_ms = 0;
  EXPECT_NO_THROW(forward::node_apds(ap, T, forward::ApdCoordinates{}));
  ap.lvrv_ms = 17.25;
  const std::string path = ::testing::TempDir() + "ap_lvrv.json";
  forward::write_ap_template(path, ap);
  EXPECT_EQ(forward::read_ap_template(path).lvrv_ms, 17.25);
  std::remove(path.c_str());
}
