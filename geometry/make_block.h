#pragma once
/// Structured tetrahedral meshes of a box, for tests, verification and benchmarks.
#include "core/mesh.h"

namespace ecgtwin {

struct BlockOptions {
  int nx = 10, ny = 10, nz = 10;              ///< cubes along x, y, z (each ≥ 1)
  Eigen::Vector3d origin{0, 0, 0};            ///< corner, mm
  Eigen::Vector3d size{10, 10, 10};           ///< edge lengths of the box, mm
  int tag = 1;                                ///< tag of every tet
};

/// A box of nx·ny·nz hexahedral cells, each split into 6 tets sharing the main diagonal
/// (Kuhn / Freudenthal split): conforming, no new points, every tet positively oriented.
/// #V = (nx+1)(ny+1)(nz+1), #T = 6·nx·ny·nz. Point id = i + (nx+1)(j + (ny+1)k).
/// Throws UsageError if a count is < 1 or a size is not positive.
TetMesh make_block(const BlockOptions& options);

} // namespace ecgtwin

namespace ecgtwin {

/// A ball of `radius` mm centred at `centre`: make_block of the cube [-r, r]^3 with n
/// cubes per side, mapped radially by x -> x·|x|∞/|x|₂ so that the cube's faces land on
/// the sphere (boundary points lie exactly on it). The map's Jacobian is |x|∞³/|x|₂³ > 0,
/// so every tet stays positively oriented. For verification against analytic solutions.
TetMesh make_ball(int n, double radius, const Eigen::Vector3d& centre = Eigen::Vector3d::Zero(), int tag = 1);

} // namespace ecgtwin
