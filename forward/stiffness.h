#pragma once
/// P1 finite-element stiffness matrices of tetrahedral meshes.
#include "geometry/mesh.h"
#include "geometry/mesh_quality.h"  // tet_gradients

#include <Eigen/Sparse>

namespace ecgtwin {

using SparseMatrix = Eigen::SparseMatrix<double>; ///< column-major, int indices
/// Per-tet 3x3 tensors, 9 values per tet, row-major (a 3x3 tensor per row).
using Tensors = Eigen::Matrix<double, Eigen::Dynamic, 9, Eigen::RowMajor>;

/// K (#V by #V), K_ij = Σ_t ∫_t ∇φ_i · S_t ∇φ_j. With S in S/m and points in mm, K is in
/// mS: K·φ with φ in mV gives µA. Tets with S = 0 add explicit zeros only.
/// Throws AlgorithmError naming the tet if one is inverted or degenerate.
/// Deterministic at any thread count (fixed-order summation).
SparseMatrix assemble_stiffness(const Points& V, const Tets& T, const Tensors& S);

} // namespace ecgtwin
