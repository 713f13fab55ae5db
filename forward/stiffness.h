#pragma once
/// P1 finite-element stiffness matrices of tetrahedral meshes.
#include "core/mesh.h"
#include "geometry/mesh_quality.h"  // tet_gradients

#include <Eigen/Sparse>

namespace ecgtwin::forward {

using SparseMatrix = Eigen::SparseMatrix<double>; ///< column-major, int indices
/// Per-tet 3x3 tensors, 9 values per tet, row-major (a 3x3 tensor per row).
using Tensors = Eigen::Matrix<double, Eigen::Dynamic, 9, Eigen::RowMajor>;

/// K (#V by #V), K_ij = Σ_t ∫_t ∇φ_i · S_t ∇φ_j. With S in S/m and points in mm, K is in
/// mS: K·φ with φ in mV gives µA. Tets with S = 0 add explicit zeros only.
/// Throws AlgorithmError naming the tet if one is inverted or degenerate.
/// Deterministic at any thread count (fixed-order summation): each entry sums its tets'
/// contributions in tet order, bit for bit the matrix of Eigen's setFromTriplets on the
/// tets' 16 triplets in order, built without the triplet list (a third of the memory).
SparseMatrix assemble_stiffness(const Points& V, const Tets& T, const Tensors& S);

/// As assemble_stiffness over the tets whose tensor is not zero; the others add no
/// entries (not even explicit zeros). For the intracellular stiffness, zero outside the
/// heart: its products with vectors are the same bit for bit as the full pattern's (a
/// product sums from +0, and adding a zero term never changes such a sum).
SparseMatrix assemble_stiffness_nonzero(const Points& V, const Tets& T, const Tensors& S);

} // namespace ecgtwin::forward
