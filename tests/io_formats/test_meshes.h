#pragma once
// Test meshes and comparisons shared by the io_formats tests.
#include "geometry/make_block.h"
#include "core/mesh.h"

#include <gtest/gtest.h>

#include <fstream>
#include <sstream>
#include <string>

namespace ecgtwin::test {

/// A 3x2x2 block with awkward coordinates (no short decimal form), three tags, fibres and
/// sheets that differ per tet.
inline TetMesh tagged_block() {
  BlockOptions o;
  o.nx = 3; o.ny = 2; o.nz = 2;
  o.origin = {-1.3, 2.7, 0.1};
  o.size = {10.1, 3.3, 7.7};
  TetMesh m = make_block(o);
  m.tag.resize(m.T.rows());
  m.fibre.resize(m.T.rows(), 3);
  m.sheet.resize(m.T.rows(), 3);
  for (Eigen::Index t = 0; t < m.T.rows(); ++t) {
    m.tag(t) = (t % 7 == 0) ? 5 : (t % 3 == 0 ? 2 : 1); // interleaved tags
    const double a = 0.1 * static_cast<double>(t);
    m.fibre.row(t) << std::cos(a), std::sin(a), 0.0;
    m.sheet.row(t) << 0.0, 0.0, 1.0 / 3.0;
  }
  return m;
}

/// The boundary-like surface of a block's tets (their first faces), with labels.
inline SurfaceMesh labelled_surface() {
  const TetMesh m = tagged_block();
  SurfaceMesh s;
  s.V = m.V;
  s.F.resize(m.T.rows(), 3);
  s.label.resize(m.T.rows());
  for (Eigen::Index t = 0; t < m.T.rows(); ++t) {
    s.F.row(t) << m.T(t, 0), m.T(t, 1), m.T(t, 2);
    s.label(t) = m.tag(t);
  }
  return s;
}

/// Vertices renumbered in order of first use by the faces, unused ones dropped (the order
/// assimp's vertex joining produces); coordinates rounded to float32.
inline SurfaceMesh canonical_float(const SurfaceMesh& in) {
  std::vector<int> map(static_cast<size_t>(in.V.rows()), -1);
  std::vector<int> order;
  SurfaceMesh s;
  s.F.resize(in.F.rows(), 3);
  for (Eigen::Index f = 0; f < in.F.rows(); ++f)
    for (int k = 0; k < 3; ++k) {
      int& id = map[static_cast<size_t>(in.F(f, k))];
      if (id < 0) {
        id = static_cast<int>(order.size());
        order.push_back(in.F(f, k));
      }
      s.F(f, k) = id;
    }
  s.V.resize(static_cast<Eigen::Index>(order.size()), 3);
  for (size_t i = 0; i < order.size(); ++i)
    for (int k = 0; k < 3; ++k)
      s.V(static_cast<Eigen::Index>(i), k) = static_cast<float>(in.V(order[i], k));
  return s;
}

inline std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

inline void spit(const std::string& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
}

inline bool exists(const std::string& path) { return std::ifstream(path).good(); }

#define EXPECT_MAT_EQ(a, b)                                              \
  do {                                                                   \
    ASSERT_EQ((a).rows(), (b).rows());                                   \
    ASSERT_EQ((a).cols(), (b).cols());                                   \
    EXPECT_TRUE(((a).array() == (b).array()).all()) << #a " != " #b;    \
  } while (0)

} // namespace ecgtwin::test
