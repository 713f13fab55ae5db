#pragma once
// A tet mesh of a labelled region sampled on a Kuhn block in the model frame: the label of
// a tet is the label shared by its four corners, or, where they differ, the label at its
// centroid (so only boundary tets cost an extra query). Label 0 (outside) is dropped. The
// boundaries are stair-stepped at the cell size in whatever direction the shape lies, as
// on a real mesh in a random frame.
#include "geometry/make_block.h"
#include "core/mesh.h"
#include "geometry/submesh.h"

#include <cmath>
#include <functional>
#include <vector>

namespace ecgtwin::test {

/// Kuhn-tet cubes of `cell` mm from lo covering [lo, hi], every tag 0.
inline TetMesh block_covering(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi, double cell) {
  BlockOptions o;
  o.nx = int(std::ceil((hi.x() - lo.x()) / cell));
  o.ny = int(std::ceil((hi.y() - lo.y()) / cell));
  o.nz = int(std::ceil((hi.z() - lo.z()) / cell));
  o.origin = lo;
  o.size = Eigen::Vector3d(o.nx, o.ny, o.nz) * cell;
  TetMesh block = make_block(o);
  block.tag.setZero(block.T.rows());
  return block;
}

/// The tets of the block [lo, hi] (cubes of `cell` mm) whose label is not 0; tags = labels.
inline TetMesh sample_labelled_region(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi, double cell,
                                      const std::function<int(const Eigen::Vector3d&)>& label) {
  TetMesh block = block_covering(lo, hi, cell);
  std::vector<int> node(size_t(block.V.rows()));
  for (Eigen::Index p = 0; p < block.V.rows(); ++p) node[size_t(p)] = label(block.V.row(p).transpose());
  std::vector<char> keep(size_t(block.T.rows()), 0);
  for (Eigen::Index t = 0; t < block.T.rows(); ++t) {
    int tag = node[size_t(block.T(t, 0))];
    bool same = true;
    for (int k = 1; k < 4; ++k) same = same && node[size_t(block.T(t, k))] == tag;
    if (!same) {
      Eigen::Vector3d g = Eigen::Vector3d::Zero();
      for (int k = 0; k < 4; ++k) g += block.V.row(block.T(t, k)).transpose() / 4.0;
      tag = label(g);
    }
    if (tag == 0) continue;
    keep[size_t(t)] = 1;
    block.tag[t] = tag;
  }
  return extract_cells(block, keep).mesh;
}

} // namespace ecgtwin::test
