#include "forward/eikonal.h"

#include "forward/eikonal_factor.h"
#include "forward/eikonal_local.h"
#include "geometry/errors.h"

#include <tbb/blocked_range.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_sort.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <ctime>
#include <limits>
#include <memory>
#include <vector>

#if defined(__linux__)
#include <sys/mman.h>
#endif

namespace ecgtwin {
namespace {

using eikonal_detail::kInf;
using eikonal_detail::LocalMin;
using eikonal_detail::NodeFactor;
using eikonal_detail::factor_correct;
using eikonal_detail::source_distance;

/// An uninitialised array of n trivial values in 2 MiB-aligned memory, marked for
/// transparent huge pages on Linux: the big per-tet arrays then cost a few hundred page
/// faults instead of tens of thousands (which dominated the set-up's system time).
template <class V>
struct BigArray {
  struct Free {
    void operator()(V* p) const { std::free(p); }
  };
  std::unique_ptr<V[], Free> p;
  explicit BigArray(std::size_t n) {
    constexpr std::size_t align = std::size_t(2) << 20;
    const std::size_t bytes = std::max<std::size_t>((n * sizeof(V) + align - 1) / align * align, align);
    p.reset(static_cast<V*>(std::aligned_alloc(align, bytes)));
    if (!p) throw std::bad_alloc();
#if defined(MADV_HUGEPAGE)
    madvise(p.get(), bytes, MADV_HUGEPAGE);
#endif
  }
  V& operator[](std::size_t i) { return p[i]; }
  const V& operator[](std::size_t i) const { return p[i]; }
};

/// Compressed rows: the items of row i are items[start[i] .. start[i+1]).
struct Csr {
  std::vector<long> start;
  BigArray<int> items{0};
};

/// Node -> incident active tets; an item is 4·t + l with l the node's local index in t.
Csr node_tets(const Tets& T, const TetMetrics& m, long nv) {
  std::vector<unsigned char> active(T.rows());
  tbb::parallel_for(tbb::blocked_range<long>(0, T.rows()), [&](const tbb::blocked_range<long>& r) {
    for (long t = r.begin(); t < r.end(); ++t) active[t] = !m.row(t).hasNaN();
  });
  Csr c;
  c.start.assign(nv + 1, 0);
  for (long t = 0; t < T.rows(); ++t)
    if (active[t])
      for (int k = 0; k < 4; ++k) ++c.start[T(t, k) + 1];
  for (long i = 0; i < nv; ++i) c.start[i + 1] += c.start[i];
  c.items = BigArray<int>(std::size_t(c.start[nv]));
  std::vector<long> fill(c.start.begin(), c.start.end() - 1);
  for (long t = 0; t < T.rows(); ++t)
    if (active[t])
      for (int k = 0; k < 4; ++k) c.items[fill[T(t, k)]++] = int(4 * t + k);
  return c;
}

/// Per tet, the Gram matrix K = EᵀME of its edges E = [x1−x0, x2−x0, x3−x0] in the metric
/// (k11, k12, k13, k22, k23, k33): every metric product a local update needs is a sum of
/// these, so the updates read no coordinates. The face heights used for pruning are kept
/// in their own array (16 bytes a tet), so a pruned visit does not read K.
struct TetGrams {
  BigArray<eikonal_detail::TetGram> k;  ///< k11, k12, k13, k22, k23, k33
  BigArray<std::array<float, 4>> height; ///< metric distance of each vertex to its opposite face's plane, ms
  explicit TetGrams(std::size_t n) : k(n), height(n) {}
};

TetGrams tet_grams(const Points& V, const Tets& T, const TetMetrics& m) {
  TetGrams K(std::size_t(T.rows()));
  tbb::parallel_for(tbb::blocked_range<long>(0, T.rows()), [&](const tbb::blocked_range<long>& r) {
    for (long t = r.begin(); t < r.end(); ++t) {
      Eigen::Matrix3d M;
      M << m(t, 0), m(t, 1), m(t, 2), m(t, 1), m(t, 3), m(t, 4), m(t, 2), m(t, 4), m(t, 5);
      Eigen::Matrix3d E;
      for (int k = 0; k < 3; ++k) E.col(k) = (V.row(T(t, k + 1)) - V.row(T(t, 0))).transpose();
      const Eigen::Matrix3d G = E.transpose() * M * E;
      K.k[t] = {G(0, 0), G(0, 1), G(0, 2), G(1, 1), G(1, 2), G(2, 2)};
      // Lower bounds for pruning: shrunk a little so that float rounding never prunes a
      // face that could still lower a value.
      // Squared metric height of vertex l above its face: 1 / |∇λ_l|²_D, with
      // |∇λ_k|²_D = (G⁻¹)_kk for k = 1..3 and |∇λ_0|²_D = 1ᵀG⁻¹1.
      const Eigen::Matrix3d Gi = G.inverse();
      const double g2[4] = {Gi.sum(), Gi(0, 0), Gi(1, 1), Gi(2, 2)};
      for (int l = 0; l < 4; ++l)
        K.height[t][l] = g2[l] > 0 && std::isfinite(g2[l]) ? float(0.999 / std::sqrt(g2[l])) : 0.f;
    }
  });
  return K;
}

template <class F>
std::vector<int> gather(long n, F&& keep) {
  tbb::enumerable_thread_specific<std::vector<int>> parts;
  tbb::parallel_for(tbb::blocked_range<long>(0, n), [&](const tbb::blocked_range<long>& r) {
    auto& p = parts.local();
    for (long k = r.begin(); k < r.end(); ++k) keep(k, p);
  });
  std::vector<int> out;
  for (auto& p : parts) out.insert(out.end(), p.begin(), p.end());
  tbb::parallel_sort(out.begin(), out.end()); // order is irrelevant to the values; sorted for locality
  return out;
}

} // namespace

Eigen::Matrix<double, 1, 6> metric_from_velocities(const Eigen::Vector3d& fibre,
                                                   const Eigen::Vector3d& sheet, double vf,
                                                   double vs, double vn) {
  const Eigen::Vector3d f = fibre.normalized();
  const Eigen::Vector3d s = (sheet - sheet.dot(f) * f).normalized();
  const Eigen::Vector3d n = f.cross(s);
  const Eigen::Matrix3d M = f * f.transpose() / (vf * vf) + s * s.transpose() / (vs * vs) +
                            n * n.transpose() / (vn * vn);
  Eigen::Matrix<double, 1, 6> r;
  r << M(0, 0), M(0, 1), M(0, 2), M(1, 1), M(1, 2), M(2, 2);
  return r;
}

Eigen::VectorXd solve_eikonal(const Points& V, const Tets& T, const TetMetrics& metrics,
                              const Eigen::VectorXd& initial, const EikonalOptions& o,
                              EikonalStats* stats) {
  const long nv = V.rows();
  if (metrics.rows() != T.rows() || initial.size() != nv)
    throw UsageError("solve_eikonal: " + std::to_string(metrics.rows()) + " metrics for " +
                     std::to_string(T.rows()) + " tets, " + std::to_string(initial.size()) +
                     " initial times for " + std::to_string(nv) + " nodes");
  if (T.size() > 0 && (T.minCoeff() < 0 || T.maxCoeff() >= nv))
    throw UsageError("solve_eikonal: tet node id out of range");
  if (T.rows() >= (1L << 29)) throw UsageError("solve_eikonal: more than 2^29 tets");
  const std::clock_t c0 = std::clock();
  const auto w0 = std::chrono::steady_clock::now();
  const Csr nt = node_tets(T, metrics, nv);
  const auto K = tet_grams(V, T, metrics);

  Eigen::VectorXd u = initial;
  std::vector<unsigned char> changed(nv, 0), pending_flag(nv, 0);
  std::vector<std::atomic<unsigned char>> marked(nv);
  for (auto& a : marked) a.store(0, std::memory_order_relaxed);
  // Released: the nodes whose value changed in the last round; every round reads the
  // values of the previous one only (Jacobi), so the result never depends on scheduling.
  std::vector<int> pending, released;
  for (long i = 0; i < nv; ++i)
    if (u[i] < kInf) pending.push_back(int(i)), pending_flag[i] = 1;
  // Factored scheme: the source of each node's value and T0 of that source at the node.
  const bool factored = !o.sources.empty();
  std::vector<NodeFactor> nf;
  auto factor_at = [&](int s, long i) {
    return NodeFactor{s < 0 ? 0.0 : source_distance(o.sources[s], V(i, 0), V(i, 1), V(i, 2)), s};
  };
  if (factored) {
    nf.assign(nv, NodeFactor{});
    if (!o.initial_source.empty() && long(o.initial_source.size()) != nv)
      throw UsageError("solve_eikonal: " + std::to_string(o.initial_source.size()) + " initial sources for " +
                       std::to_string(nv) + " nodes");
    for (long i = 0; i < long(o.initial_source.size()); ++i) {
      const int s = o.initial_source[i];
      if (s >= long(o.sources.size()) || s < -1)
        throw UsageError("solve_eikonal: node " + std::to_string(i) + " has factor source " + std::to_string(s) +
                         " of " + std::to_string(o.sources.size()));
      if (s >= 0 && u[i] < kInf) nf[i] = factor_at(s, i);
    }
  }

  const eikonal_detail::FactorContext fctx(V, nf, o.sources, o.factor_metric_tolerance, o.factor_min_cos);
  EikonalStats st;
  const std::clock_t c1 = std::clock();
  st.setup_cpu = double(c1 - c0) / CLOCKS_PER_SEC;
  const auto w1 = std::chrono::steady_clock::now();
  st.setup_wall = std::chrono::duration<double>(w1 - w0).count();
  const long max_rounds = o.max_rounds > 0 ? o.max_rounds : 20 * std::max(nv, 1L);
  std::vector<double> next;
  std::vector<int> next_src;
  while (!pending.empty()) {
    if (st.rounds >= max_rounds)
      throw AlgorithmError("eikonal: no convergence after " + std::to_string(st.rounds) + " rounds");
    ++st.rounds;
    released.swap(pending);
    pending.clear();
    for (int p : released) changed[p] = 1, pending_flag[p] = 0;
    // Active list: the neighbours of released nodes (a set, so independent of scheduling).
    std::vector<int> active = gather(long(released.size()), [&](long k, std::vector<int>& out) {
      const int c = released[k];
      for (long e = nt.start[c]; e < nt.start[c + 1]; ++e) {
        const int* tv = &T(nt.items[e] >> 2, 0);
        for (int k = 0; k < 4; ++k) {
          auto& m = marked[tv[k]]; // plain load first: most neighbours are already marked
          if (tv[k] != c && m.load(std::memory_order_relaxed) == 0 && m.exchange(1, std::memory_order_relaxed) == 0)
            out.push_back(tv[k]);
        }
      }
    });
    next.resize(active.size());
    if (factored) next_src.resize(active.size());
    static const int others[4][3] = {{1, 2, 3}, {0, 2, 3}, {0, 1, 3}, {0, 1, 2}};
    tbb::parallel_for(tbb::blocked_range<long>(0, long(active.size())), [&](const tbb::blocked_range<long>& r) {
      for (long k = r.begin(); k < r.end(); ++k) {
        const int i = active[k];
        double best = u[i];
        int best_src = factored ? nf[i].s : -1;
        for (long e = nt.start[i]; e < nt.start[i + 1]; ++e) {
          const int t = nt.items[e] >> 2, l = nt.items[e] & 3;
          const int* tv = &T(t, 0);
          unsigned char ch[4] = {changed[tv[0]], changed[tv[1]], changed[tv[2]], changed[tv[3]]};
          ch[l] = 0;
          const bool fresh = (ch[0] | ch[1] | ch[2] | ch[3]) != 0;
          // Only a tet with a vertex released this round can lower the value, and only
          // if its smallest time plus the height of the node above the face does.
          if (!fresh) continue;
          const int* o3 = others[l];
          const double Tf[3] = {u[tv[o3[0]]], u[tv[o3[1]]], u[tv[o3[2]]]};
          const double lower = std::min(std::min(Tf[0], Tf[1]), Tf[2]);
          if (lower + K.height[t][l] >= best) continue;
          const eikonal_detail::LocalGram lg = eikonal_detail::local_gram(K.k[t], l);
          LocalMin c = eikonal_detail::tet_update(lg, Tf[0], Tf[1], Tf[2]);
          if (!factored) {
            best = std::min(best, c.t);
            continue;
          }
          if (!(c.t < kInf)) continue;
          const int f[3] = {tv[o3[0]], tv[o3[1]], tv[o3[2]]};
          const double x[3] = {V(i, 0), V(i, 1), V(i, 2)};
          const int cs = factor_correct(c, best, K.k[t], lg, &metrics(t, 0), x, f, Tf, fctx);
          if (c.t < best) best = c.t, best_src = cs;
        }
        next[k] = best;
        if (factored) next_src[k] = best_src;
      }
    });
    st.updates += long(active.size());
    for (int c : released) changed[c] = 0;
    const std::vector<int> improved = gather(long(active.size()), [&](long k, std::vector<int>& out) {
      const int i = active[k];
      marked[i].store(0, std::memory_order_relaxed);
      const double old = u[i];
      if (next[k] < old && (old == kInf || old - next[k] > o.rel_tolerance * next[k] + o.abs_tolerance))
        out.push_back(int(k));
    });
    for (int q : improved) {
      const int i = active[q];
      u[i] = next[q];
      if (factored && nf[i].s != next_src[q]) nf[i] = factor_at(next_src[q], i);
      if (!pending_flag[i]) pending_flag[i] = 1, pending.push_back(i);
    }
    st.changes += long(improved.size());
  }
  st.solve_cpu = double(std::clock() - c1) / CLOCKS_PER_SEC;
  st.solve_wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - w1).count();
  if (stats) *stats = st;
  return u;
}

} // namespace ecgtwin
