// Submeshes and boundaries of the block mesh. Analytic checks: the boundary of an
// nx·ny·nz block has 2(nx·ny + ny·nz + nx·nz)·2 triangles, is closed, oriented outward and
// encloses the box volume; the interface of the two x-halves is the mid plane x = 5 with
// 2·ny·nz triangles whose normals point +x.
#include "geometry/boundary.h"
#include "core/errors.h"
#include "geometry/make_block.h"
#include "geometry/submesh.h"

#include <algorithm>
#include <array>
#include <filesystem>
#include <map>
#include <optional>
#include <random>
#include <vector>
#include <gtest/gtest.h>

using namespace ecgtwin;

namespace {

// Block 10x10x10 mm of nx x ny x nz cubes; tag 1 where the tet centroid has x < 5, else 2.
TetMesh halves(int nx, int ny, int nz) {
  BlockOptions o;
  o.nx = nx; o.ny = ny; o.nz = nz;
  TetMesh m = make_block(o);
  for (Eigen::Index t = 0; t < m.T.rows(); ++t) {
    double cx = 0;
    for (int k = 0; k < 4; ++k) cx += m.V(m.T(t, k), 0) / 4;
    m.tag[t] = cx < 5 ? 1 : 2;
  }
  DataArray id(m.V.rows(), 1);
  for (Eigen::Index i = 0; i < m.V.rows(); ++i) id(i, 0) = double(i);
  m.point_data["id"] = id;
  return m;
}

Eigen::Vector3d normal(const Points& V, const Tris& F, Eigen::Index f) {
  const Eigen::Vector3d a = V.row(F(f, 0)), b = V.row(F(f, 1)), c = V.row(F(f, 2));
  return (b - a).cross(c - a);
}

} // namespace

TEST(Submesh, MapsReproduceParent) {
  const TetMesh m = halves(4, 3, 2);
  const Submesh s = extract_submesh(m, {2});
  EXPECT_EQ(s.mesh.T.rows(), m.T.rows() / 2);
  EXPECT_EQ(s.mesh.V.rows(), 3 * 4 * 3);  // x in {5, 7.5, 10}
  ASSERT_EQ(s.point_parent.size(), s.mesh.V.rows());
  for (Eigen::Index i = 0; i < s.mesh.V.rows(); ++i) {
    EXPECT_EQ(s.mesh.V.row(i), m.V.row(s.point_parent[i]));
    EXPECT_EQ(s.mesh.point_data.at("id")(i, 0), s.point_parent[i]);
    if (i) {
      EXPECT_LT(s.point_parent[i - 1], s.point_parent[i]);
    }
  }
  for (Eigen::Index t = 0; t < s.mesh.T.rows(); ++t) {
    const int p = s.cell_parent[t];
    EXPECT_EQ(s.mesh.tag[t], 2);
    for (int k = 0; k < 4; ++k) EXPECT_EQ(s.point_parent[s.mesh.T(t, k)], m.T(p, k));
  }
  EXPECT_THROW(extract_submesh(m, {3, 7}), AlgorithmError);
}

TEST(Submesh, IndexMapRoundTripIsRawInt32) {
  Eigen::VectorXi ids(4);
  ids << 0, 7, 123456789, 2;
  write_index_map("map.nod", ids);
  EXPECT_EQ(std::filesystem::file_size("map.nod"), 16u);
  EXPECT_EQ(read_index_map("map.nod"), ids);
  std::filesystem::resize_file("map.nod", 15);
  EXPECT_THROW(read_index_map("map.nod"), FormatError);
}

TEST(Boundary, BlockIsClosedOutwardAndCountsMatch) {
  const int nx = 4, ny = 3, nz = 2;
  const TetMesh m = halves(nx, ny, nz);
  const Boundary b = boundary_of(m, {1, 2});
  EXPECT_EQ(b.F.rows(), 2 * (nx * ny + ny * nz + nx * nz) * 2);
  const Eigen::Vector3d centre(5, 5, 5);
  for (Eigen::Index f = 0; f < b.F.rows(); ++f) {
    const Eigen::Vector3d c = (m.V.row(b.F(f, 0)) + m.V.row(b.F(f, 1)) + m.V.row(b.F(f, 2))) / 3;
    EXPECT_GT(normal(m.V, b.F, f).dot(c - centre), 0) << "face " << f;
    EXPECT_EQ(b.neighbour[f], -1);
  }
  const SurfaceCheck c = check_surface(m.V, b.F);
  EXPECT_TRUE(c.closed());
  EXPECT_TRUE(c.oriented());
  EXPECT_NEAR(c.area, 600.0, 1e-9);
  EXPECT_NEAR(c.enclosed_volume, 1000.0, 1e-9);
  Eigen::VectorXi parent;
  const SurfaceMesh s = to_surface(m, b, &parent);
  EXPECT_EQ(s.V.rows(), (nx + 1) * (ny + 1) * (nz + 1) - (nx - 1) * (ny - 1) * (nz - 1));
  for (Eigen::Index i = 0; i < s.V.rows(); ++i) {
    EXPECT_EQ(s.V.row(i), m.V.row(parent[i]));
    EXPECT_EQ(s.point_data.at("parent_id")(i, 0), parent[i]);
  }
  EXPECT_NEAR(check_surface(s.V, s.F).enclosed_volume, 1000.0, 1e-9);
}

TEST(Boundary, HalfIsClosedAndHasNeighbours) {
  const TetMesh m = halves(4, 3, 2);
  const Boundary b = boundary_of(m, {1});
  const SurfaceCheck c = check_surface(m.V, b.F);
  EXPECT_TRUE(c.closed());
  EXPECT_TRUE(c.oriented());
  EXPECT_NEAR(c.enclosed_volume, 500.0, 1e-9);
  long inner = 0;
  for (Eigen::Index f = 0; f < b.F.rows(); ++f)
    if (b.neighbour[f] >= 0) {
      ++inner;
      EXPECT_EQ(m.tag[b.neighbour[f]], 2);
    }
  EXPECT_EQ(inner, 2 * 3 * 2);
}

TEST(Boundary, InterfaceOfHalvesIsMidPlane) {
  const int ny = 3, nz = 2;
  const TetMesh m = halves(4, ny, nz);
  const Boundary b = interface_between(m, {1}, {2});
  EXPECT_EQ(b.F.rows(), 2 * ny * nz);
  double area = 0;
  for (Eigen::Index f = 0; f < b.F.rows(); ++f) {
    for (int k = 0; k < 3; ++k) EXPECT_EQ(m.V(b.F(f, k), 0), 5.0);
    const Eigen::Vector3d n = normal(m.V, b.F, f);
    EXPECT_GT(n.x(), 0);  // out of set A (x < 5) into B
    area += 0.5 * n.norm();
    EXPECT_EQ(m.tag[b.tet[f]], 1);
    EXPECT_EQ(m.tag[b.neighbour[f]], 2);
  }
  EXPECT_NEAR(area, 100.0, 1e-9);
  const SurfaceCheck c = check_surface(m.V, b.F);
  EXPECT_FALSE(c.closed());
  EXPECT_EQ(c.boundary_edges.count, 2 * (ny + nz));
  EXPECT_THROW(interface_between(m, {1, 2}, {2}), UsageError);
}

TEST(Boundary, InvertedTetStillOutward) {
  TetMesh m = halves(2, 2, 2);
  for (Eigen::Index t = 0; t < m.T.rows(); t += 3) std::swap(m.T(t, 0), m.T(t, 1));
  const Boundary b = boundary_of(m, {1, 2});
  EXPECT_NEAR(check_surface(m.V, b.F).enclosed_volume, 1000.0, 1e-9);
  EXPECT_TRUE(check_surface(m.V, b.F).oriented());
}

namespace {

// The boundary of a tag set by its definition, over every face of every tet: (tet, local
// face, neighbour) of each face of a set tet that no other set tet has; neighbour the one
// other tet holding it (-1: none). Empty optional: a face of the set held by > 2 tets.
std::optional<std::vector<std::array<int, 3>>> boundary_by_definition(const TetMesh& m, const std::vector<int>& tags) {
  const auto in = [&](Eigen::Index t) { return std::find(tags.begin(), tags.end(), m.tag[t]) != tags.end(); };
  std::map<std::array<int, 3>, std::vector<int>> users;
  for (Eigen::Index t = 0; t < m.T.rows(); ++t)
    for (int k = 0; k < 4; ++k) {
      std::array<int, 3> f;
      for (int i = 0; i < 3; ++i) f[size_t(i)] = m.T(t, kTetFaces[k][i]);
      std::sort(f.begin(), f.end());
      users[f].push_back(int(t * 4 + k));
    }
  std::vector<std::array<int, 3>> out;
  for (const auto& [f, codes] : users) {
    const long set_users = std::count_if(codes.begin(), codes.end(), [&](int c) { return in(c >> 2); });
    if (set_users == 0) continue;
    if (codes.size() > 2) return std::nullopt;
    if (set_users == 2) continue;
    const int mine = in(codes[0] >> 2) ? codes[0] : codes[1];
    const int other = codes.size() == 2 ? (mine == codes[0] ? codes[1] : codes[0]) >> 2 : -1;
    out.push_back({mine >> 2, mine & 3, other});
  }
  std::sort(out.begin(), out.end());
  return out;
}

} // namespace

// Random tag sets on blocks of random sizes, with tets duplicated to make non-manifold
// faces: boundary_of gives the faces, tets and neighbours of the definition, or throws
// exactly when the definition finds a face of the set held by more than two tets.
TEST(Boundary, RandomTagSetsMatchTheDefinition) {
  std::mt19937 rng(12345);
  for (int trial = 0; trial < 60; ++trial) {
    BlockOptions o;
    o.nx = 1 + int(rng() % 4), o.ny = 1 + int(rng() % 4), o.nz = 1 + int(rng() % 3);
    TetMesh m = make_block(o);
    if (trial % 3 == 2) { // a duplicated tet: its four faces are held by three tets
      const Eigen::Index t = Eigen::Index(rng() % std::uint32_t(m.T.rows()));
      m.T.conservativeResize(m.T.rows() + 1, 4);
      m.T.row(m.T.rows() - 1) = m.T.row(t);
      m.tag.conservativeResize(m.tag.size() + 1);
    }
    for (Eigen::Index t = 0; t < m.tag.size(); ++t) m.tag[t] = 1 + int(rng() % 4);
    const std::vector<int> tags = trial % 2 ? std::vector<int>{1, 3} : std::vector<int>{2};
    const auto want = boundary_by_definition(m, tags);
    if (!want) {
      EXPECT_THROW(boundary_of(m, tags), AlgorithmError) << "trial " << trial;
      continue;
    }
    const Boundary b = boundary_of(m, tags);
    std::vector<std::array<int, 3>> got;
    for (Eigen::Index f = 0; f < b.F.rows(); ++f) {
      int local = -1;
      for (int k = 0; k < 4; ++k) {
        std::array<int, 3> a{m.T(b.tet[f], kTetFaces[k][0]), m.T(b.tet[f], kTetFaces[k][1]), m.T(b.tet[f], kTetFaces[k][2])};
        std::array<int, 3> g{b.F(f, 0), b.F(f, 1), b.F(f, 2)};
        std::sort(a.begin(), a.end()), std::sort(g.begin(), g.end());
        if (a == g) local = k;
      }
      got.push_back({b.tet[f], local, b.neighbour[f]});
    }
    EXPECT_TRUE(std::is_sorted(got.begin(), got.end())) << "trial " << trial; // (tet, local face) order
    EXPECT_EQ(got, *want) << "trial " << trial;
  }
}
