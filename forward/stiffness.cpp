#include "forward/stiffness.h"

#include "core/errors.h"

#include <Eigen/LU>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cstdint>
#include <limits>
#include <vector>

namespace ecgtwin::forward {
namespace {

/// |vol| G S Gᵀ of every listed tet, 16 values each (row-major 4x4), in parallel.
/// Throws AlgorithmError naming the first inverted or degenerate tet.
std::vector<double> element_matrices(const Points& V, const Tets& T, const Tensors& S,
                                     const std::vector<Eigen::Index>& tets) {
  const size_t nt = tets.size();
  std::vector<double> ke(16 * nt);
  std::vector<char> bad(nt, 0);
  tbb::parallel_for(tbb::blocked_range<size_t>(0, nt), [&](const auto& r) {
    for (size_t k = r.begin(); k < r.end(); ++k) {
      const Eigen::Index t = tets[k];
      Eigen::Matrix<double, 4, 3> G;
      double vol;
      tet_gradients(V.row(T(t, 0)).transpose(), V.row(T(t, 1)).transpose(),
                    V.row(T(t, 2)).transpose(), V.row(T(t, 3)).transpose(), G, vol);
      if (!(vol > 0)) bad[k] = 1;
      Eigen::Matrix3d s;
      for (int a = 0; a < 3; ++a)
        for (int b = 0; b < 3; ++b) s(a, b) = S(t, 3 * a + b);
      const Eigen::Matrix4d Ke = std::abs(vol) * G * s * G.transpose();
      for (int a = 0; a < 4; ++a)
        for (int b = 0; b < 4; ++b) ke[16 * k + 4 * size_t(a) + size_t(b)] = Ke(a, b);
    }
  });
  for (size_t k = 0; k < nt; ++k)
    if (bad[k]) throw AlgorithmError("tet " + std::to_string(tets[k]) + " is inverted or degenerate");
  return ke;
}

/// The (listed tet k, corner c) incidences of every node as 4k + c, in increasing k:
/// node i's are code[start[i] .. start[i+1]).
void node_incidence(const Tets& T, const std::vector<Eigen::Index>& tets, Eigen::Index nv,
                    std::vector<Eigen::Index>& start, std::vector<std::uint32_t>& code) {
  if (tets.size() > std::numeric_limits<std::uint32_t>::max() / 4)
    throw AlgorithmError("the mesh has more tets than the assembly can index (" + std::to_string(tets.size()) + ")");
  start.assign(size_t(nv) + 1, 0);
  for (const Eigen::Index t : tets)
    for (int c = 0; c < 4; ++c) ++start[size_t(T(t, c)) + 1];
  for (size_t i = 0; i < size_t(nv); ++i) start[i + 1] += start[i];
  code.resize(4 * tets.size());
  std::vector<Eigen::Index> next(start.begin(), start.end() - 1);
  for (size_t k = 0; k < tets.size(); ++k)
    for (int c = 0; c < 4; ++c) code[size_t(next[size_t(T(tets[k], c))]++)] = std::uint32_t(4 * k + size_t(c));
}

/// Per-thread scratch of the column passes: for each node, the last column that met it
/// and its position in that column.
struct ColumnScratch {
  std::vector<Eigen::Index> seen;
  std::vector<int> at, rows;
  explicit ColumnScratch(Eigen::Index nv) : seen(size_t(nv), -1), at(size_t(nv), 0) {}
};

/// The sorted distinct rows of column j (the nodes of the tets around node j) into
/// w.rows, and w.at[row] = the row's position among them.
void column_rows(const Tets& T, const std::vector<Eigen::Index>& tets, const std::vector<Eigen::Index>& start,
                 const std::vector<std::uint32_t>& code, Eigen::Index j, ColumnScratch& w) {
  w.rows.clear();
  for (Eigen::Index p = start[size_t(j)]; p < start[size_t(j) + 1]; ++p)
    for (int a = 0; a < 4; ++a) {
      const int i = T(tets[code[size_t(p)] >> 2], a);
      if (w.seen[size_t(i)] != j) w.seen[size_t(i)] = j, w.rows.push_back(i);
    }
  std::sort(w.rows.begin(), w.rows.end());
  for (size_t k = 0; k < w.rows.size(); ++k) w.at[size_t(w.rows[k])] = int(k);
}

/// K over the listed tets, built column by column straight into compressed storage:
/// no triplet list (16 per tet, twice the memory of the element matrices) and no global
/// sort. Every entry sums its tets' contributions in increasing tet order from -0.0, the
/// additive identity, which is the order and the result of Eigen's setFromTriplets on
/// the triplets of the tets in order: the matrix is the same bit for bit.
SparseMatrix assemble_listed(const Points& V, const Tets& T, const Tensors& S, const std::vector<Eigen::Index>& tets) {
  const Eigen::Index nv = V.rows();
  const std::vector<double> ke = element_matrices(V, T, S, tets);
  std::vector<Eigen::Index> start;
  std::vector<std::uint32_t> code;
  node_incidence(T, tets, nv, start, code);
  tbb::enumerable_thread_specific<ColumnScratch> scratch([nv] { return ColumnScratch(nv); });
  std::vector<Eigen::Index> count(size_t(nv) + 1, 0);
  tbb::parallel_for(tbb::blocked_range<Eigen::Index>(0, nv), [&](const auto& r) {
    ColumnScratch& w = scratch.local();
    for (Eigen::Index j = r.begin(); j < r.end(); ++j) {
      column_rows(T, tets, start, code, j, w);
      count[size_t(j) + 1] = Eigen::Index(w.rows.size());
    }
  });
  for (size_t j = 0; j < size_t(nv); ++j) count[j + 1] += count[j];
  if (count.back() > std::numeric_limits<int>::max())
    throw AlgorithmError("the stiffness matrix has more non-zeros than its indices hold (" +
                         std::to_string(count.back()) + ")");
  SparseMatrix K(nv, nv);
  K.resizeNonZeros(count.back());
  for (size_t j = 0; j <= size_t(nv); ++j) K.outerIndexPtr()[j] = int(count[j]);
  int* inner = K.innerIndexPtr();
  double* value = K.valuePtr();
  for (auto& w : scratch) std::fill(w.seen.begin(), w.seen.end(), -1);
  tbb::parallel_for(tbb::blocked_range<Eigen::Index>(0, nv), [&](const auto& r) {
    ColumnScratch& w = scratch.local();
    for (Eigen::Index j = r.begin(); j < r.end(); ++j) {
      column_rows(T, tets, start, code, j, w);
      double* col = value + count[size_t(j)];
      std::copy(w.rows.begin(), w.rows.end(), inner + count[size_t(j)]);
      std::fill(col, col + w.rows.size(), -0.0);
      for (Eigen::Index p = start[size_t(j)]; p < start[size_t(j) + 1]; ++p) {
        const size_t k = code[size_t(p)] >> 2, c = code[size_t(p)] & 3;
        for (size_t a = 0; a < 4; ++a) // the triplet (row T(t,a), column T(t,c), Ke(a,c))
          col[w.at[size_t(T(tets[k], Eigen::Index(a)))]] += ke[16 * k + 4 * a + c];
      }
    }
  });
  return K;
}

} // namespace

SparseMatrix assemble_stiffness(const Points& V, const Tets& T, const Tensors& S) {
  std::vector<Eigen::Index> all(size_t(T.rows()));
  for (Eigen::Index t = 0; t < T.rows(); ++t) all[size_t(t)] = t;
  return assemble_listed(V, T, S, all);
}

SparseMatrix assemble_stiffness_nonzero(const Points& V, const Tets& T, const Tensors& S) {
  std::vector<Eigen::Index> nonzero;
  for (Eigen::Index t = 0; t < T.rows(); ++t)
    if (S.row(t).any()) nonzero.push_back(t);
  return assemble_listed(V, T, S, nonzero);
}

} // namespace ecgtwin::forward
