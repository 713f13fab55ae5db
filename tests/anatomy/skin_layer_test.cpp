// The skin prism layer (anatomy/skin_layer.h): the global-index prism split, the layer on
// a block, and the tiny anatomy generated with a true skin layer.
#include "anatomy/generate_anatomy.h"
#include "anatomy/mesh_statistics.h"
#include "anatomy/skin_layer.h"
#include "geometry/make_block.h"

#include <gtest/gtest.h>
#include <algorithm>
#include <map>
#include <numeric>
#include <set>

using namespace ecgtwin;
using namespace ecgtwin::anatomy;

namespace {
/// Count of uses of every face (sorted node triple).
std::map<std::array<int, 3>, int> face_uses(const Tets& T) {
  std::map<std::array<int, 3>, int> f;
  for (Eigen::Index t = 0; t < T.rows(); ++t)
    for (int k = 0; k < 4; ++k) {
      std::array<int, 3> key{T(t, (k + 1) % 4), T(t, (k + 2) % 4), T(t, (k + 3) % 4)};
      std::sort(key.begin(), key.end());
      ++f[key];
    }
  return f;
}
/// The diagonal (sorted pair) that the split of a prism puts on its quad face (a, b, B, A).
std::set<std::pair<int, int>> edges_of(const std::array<std::array<int, 4>, 3>& tets) {
  std::set<std::pair<int, int>> e;
  for (const auto& t : tets)
    for (int i = 0; i < 4; ++i)
      for (int j = i + 1; j < 4; ++j) e.insert({std::min(t[i], t[j]), std::max(t[i], t[j])});
  return e;
}
} // namespace

TEST(SkinLayer, PrismSplitFillsThePrismAndSharedQuadsAgreeForEveryIdOrder) {
  // Unit right prism over the triangle (0,0),(1,0),(0,1); ids permuted over all 720 orders.
  const Eigen::Vector3d x[6] = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {1, 0, 1}, {0, 1, 1}};
  std::array<int, 6> ids{0, 1, 2, 3, 4, 5};
  int orders = 0;
  do {
    std::array<int, 6> v{};
    std::map<int, int> pos; // id -> local vertex
    for (int k = 0; k < 6; ++k) { v[k] = ids[k]; pos[ids[k]] = k; }
    const auto tets = split_prism(v);
    double vol = 0;
    for (const auto& t : tets) {
      const Eigen::Vector3d a = x[pos[t[0]]];
      const double s = (x[pos[t[1]]] - a).dot((x[pos[t[2]]] - a).cross(x[pos[t[3]]] - a)) / 6.0;
      EXPECT_GT(std::abs(s), 1e-3); // no flat tet
      vol += std::abs(s);
    }
    EXPECT_NEAR(vol, 0.5, 1e-12); // the three tets tile the prism (volume 1/2)
    // Each quad face (bottom edge i-j) is split along the diagonal through its smallest id.
    const auto e = edges_of(tets);
    for (auto [i, j] : {std::pair{0, 1}, {1, 2}, {2, 0}}) {
      const int q[4] = {v[i], v[j], v[j + 3], v[i + 3]};
      const int m = static_cast<int>(std::min_element(q, q + 4) - q);
      const int a = q[m], b = q[(m + 2) % 4];
      EXPECT_TRUE(e.count({std::min(a, b), std::max(a, b)})) << "quad " << i << j;
    }
    ++orders;
  } while (std::next_permutation(ids.begin(), ids.end()));
  EXPECT_EQ(orders, 720);
}

TEST(SkinLayer, LayerOnABlockIsConformingWithOneOuterNodePerBoundaryNode) {
  BlockOptions b;
  b.nx = 3; b.ny = 2; b.nz = 2; b.size = {30, 20, 20};
  TetMesh m = make_block(b);
  const Eigen::Index nv = m.V.rows(), nt = m.T.rows();
  const auto before = face_uses(m.T);
  long boundary = 0;
  for (const auto& [f, n] : before) boundary += n == 1;
  const double t = 2.0;
  const SkinLayerReport r = add_skin_layer(
      m, [&](const Eigen::Vector3d& p, const Eigen::Vector3d& n) { return Eigen::Vector3d(p + t * n); }, 11);
  EXPECT_EQ(r.prisms, boundary);
  EXPECT_EQ(m.T.rows(), nt + 3 * boundary);
  EXPECT_EQ(m.V.rows(), nv + r.boundary_nodes);
  EXPECT_EQ(static_cast<long>(r.outer_nodes.size()), r.boundary_nodes);
  EXPECT_NEAR(r.inner_area, 2 * (30 * 20 + 30 * 20 + 20 * 20), 1e-9);
  EXPECT_NEAR(r.min_height, t, 1e-12);
  EXPECT_NEAR(r.max_height, t, 1e-12);
  // Conforming: every face is used once (the new outer surface) or twice.
  long outer = 0;
  for (const auto& [f, n] : face_uses(m.T)) {
    EXPECT_LE(n, 2);
    outer += n == 1;
  }
  EXPECT_EQ(outer, boundary);
  const MeshStatistics s = mesh_statistics(m);
  EXPECT_EQ(s.inverted_or_degenerate, 0);
  EXPECT_GT(s.min_volume, 0);
  EXPECT_EQ(s.tets.at(11), 3 * boundary);
  // Face nodes move t along the face normal, edge and corner nodes t along the diagonal
  // normal (t/sqrt(2), t/sqrt(3) off each face): the layer is at most area x t thick.
  EXPECT_LT(s.volume.at(11), r.inner_area * t);
  EXPECT_GT(s.volume.at(11), r.inner_area * t / std::sqrt(3.0));
}

TEST(SkinLayer, TinyWithATrueSkinLayerMatchesAreaTimesThicknessAndKeepsTenDegrees) {
  AnatomyOptions o;
  o.preset = preset_by_name("tiny");
  // The measured configuration of docs/anatomy.md (36k tets: over tiny's budget).
  o.preset.skin = 5;
  o.preset.fat_prisms = true;
  o.preset.boundary_size = 16;
  o.preset.heart_size = 6;
  o.preset.blood_cap = 4;
  const Anatomy a = generate_anatomy(o);
  const TetMesh& m = a.mesh;
  const MeshStatistics s = mesh_statistics(m);
  EXPECT_EQ(s.inverted_or_degenerate, 0);
  EXPECT_GE(s.min_dihedral_deg, 10.0);
  const TorsoDims d = preset_dims(o.preset, TorsoDims{});
  EXPECT_DOUBLE_EQ(d.skin, 5);
  EXPECT_DOUBLE_EQ(d.skin + d.fat, 17);
  // Skin volume = outer area x thickness (and the analytic skin) within 10%.
  const double area = a.sidecar["skin_layer"]["outer_area_mm2"];
  EXPECT_NEAR(area, 5.1e5, 0.3e5); // the torso's outer surface, ~0.51 m^2
  EXPECT_NEAR(s.volume.at(11) / (area * 5.0), 1.0, 0.10);
  const auto expected = analytic_volumes(d, 1.0);
  for (const auto& tags : std::vector<std::vector<int>>{{11}, {10}, {10, 11}, {12}, {7}, {8}, {9}, {2}, {3}}) {
    double me = 0, ex = 0;
    for (int t : tags) { me += s.volume.at(t); ex += expected.at(t); }
    EXPECT_NEAR(me / ex, 1.0, 0.10) << "tag " << tags.front() << ": " << me / 1000 << " ml vs " << ex / 1000;
  }
  EXPECT_NEAR((s.volume.at(1) + s.volume.at(14)) / expected.at(1), 1.0, 0.10);
  // The outer nodes are on the analytic outer surface; each electrode's skin node is one of them.
  std::set<int> outer;
  for (Eigen::Index t = 0; t < m.T.rows(); ++t)
    if (m.tag(t) == 11)
      for (int k = 0; k < 4; ++k) {
        const Eigen::Vector3d x = m.V.row(m.T(t, k));
        const double f = std::pow(x.x() / d.a, 2) + std::pow(x.y() / d.b, 2) + std::pow(x.z() / d.c, 12);
        if (std::abs(f - 1) < 1e-9) outer.insert(m.T(t, k));
      }
  EXPECT_EQ(static_cast<long>(outer.size()), a.sidecar["skin_layer"]["outer_nodes"].get<long>());
  for (const auto& e : a.landmarks["electrodes"]) EXPECT_TRUE(outer.count(e["skin_node"].get<int>())) << e["name"];
}
