#include "forward/eikonal_numbering.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_sort.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <utility>
#include <vector>

namespace ecgtwin::forward::detail {
namespace {

/// Spreads the low 21 bits of x to every third bit (a Morton code's one axis).
std::uint64_t spread3(std::uint64_t x) {
  x &= 0x1fffff;
  x = (x | x << 32) & 0x1f00000000ffffULL;
  x = (x | x << 16) & 0x1f0000ff0000ffULL;
  x = (x | x << 8) & 0x100f00f00f00f00fULL;
  x = (x | x << 4) & 0x10c30c30c30c30c3ULL;
  x = (x | x << 2) & 0x1249249249249249ULL;
  return x;
}

/// Per node: whether an active tet holds it.
std::vector<unsigned char> active_nodes(const Tets& T, const TetMetrics& m, long nv) {
  std::vector<unsigned char> active(static_cast<std::size_t>(nv), 0);
  for (long t = 0; t < T.rows(); ++t)
    if (!std::isnan(m(t, 0)))
      for (int k = 0; k < 4; ++k) active[std::size_t(T(t, k))] = 1;
  return active;
}

/// New node id -> given node id: active nodes first, each part in Morton order of position
/// (ties: the given order).
std::vector<int> locality_order(const Points& V, const Tets& T, const TetMetrics& m) {
  const long nv = V.rows();
  if (nv == 0) return {};
  const std::vector<unsigned char> active = active_nodes(T, m, nv);
  const Eigen::RowVector3d lo = V.colwise().minCoeff();
  const double span = std::max((V.colwise().maxCoeff() - lo).maxCoeff(), 1e-300);
  std::vector<std::pair<std::uint64_t, int>> key(static_cast<std::size_t>(nv));
  tbb::parallel_for(tbb::blocked_range<long>(0, nv), [&](const tbb::blocked_range<long>& r) {
    for (long i = r.begin(); i < r.end(); ++i) {
      std::uint64_t code = std::uint64_t(!active[std::size_t(i)]) << 63;
      for (int d = 0; d < 3; ++d)
        code |= spread3(std::uint64_t(std::clamp((V(i, d) - lo[d]) / span, 0.0, 1.0) * double(0x1fffff))) << d;
      key[std::size_t(i)] = {code, int(i)};
    }
  });
  tbb::parallel_sort(key.begin(), key.end()); // the keys are distinct: the same order at any thread count
  std::vector<int> old_of(static_cast<std::size_t>(nv));
  for (long i = 0; i < nv; ++i) old_of[std::size_t(i)] = key[std::size_t(i)].second;
  return old_of;
}

/// New tet -> given tet: grouped by their smallest new vertex id (a counting sort, so ties
/// keep the given order).
std::vector<long> tet_order(const Tets& T, const std::vector<int>& new_of) {
  const long nt = T.rows();
  std::vector<int> first(static_cast<std::size_t>(nt));
  std::vector<long> given(static_cast<std::size_t>(nt)), start(new_of.size() + 1, 0);
  tbb::parallel_for(tbb::blocked_range<long>(0, nt), [&](const tbb::blocked_range<long>& r) {
    for (long t = r.begin(); t < r.end(); ++t) {
      int f = new_of[std::size_t(T(t, 0))];
      for (int k = 1; k < 4; ++k) f = std::min(f, new_of[std::size_t(T(t, k))]);
      first[std::size_t(t)] = f;
    }
  });
  for (long t = 0; t < nt; ++t) ++start[std::size_t(first[std::size_t(t)]) + 1];
  for (std::size_t i = 0; i + 1 < start.size(); ++i) start[i + 1] += start[i];
  for (long t = 0; t < nt; ++t) given[std::size_t(start[std::size_t(first[std::size_t(t)])]++)] = t;
  return given;
}

} // namespace

Renumbered renumber(const Points& V, const Tets& T, const TetMetrics& m, const Eigen::VectorXd& initial,
                    const EikonalOptions& o) {
  Renumbered r;
  const long nv = V.rows(), nt = T.rows();
  r.old_of = locality_order(V, T, m);
  std::vector<int> new_of(static_cast<std::size_t>(nv));
  for (long i = 0; i < nv; ++i) new_of[std::size_t(r.old_of[std::size_t(i)])] = int(i);
  r.V.resize(nv, 3);
  r.initial.resize(nv);
  for (long i = 0; i < nv; ++i) r.V.row(i) = V.row(r.old_of[std::size_t(i)]), r.initial[i] = initial[r.old_of[std::size_t(i)]];
  const std::vector<long> given = tet_order(T, new_of);
  r.T.resize(nt, 4);
  r.m.resize(nt, 6);
  tbb::parallel_for(tbb::blocked_range<long>(0, nt), [&](const tbb::blocked_range<long>& b) {
    for (long n = b.begin(); n < b.end(); ++n) {
      const long t = given[std::size_t(n)];
      for (int k = 0; k < 4; ++k) r.T(n, k) = new_of[std::size_t(T(t, k))];
      for (int k = 0; k < 6; ++k) r.m(n, k) = m(t, k);
    }
  });
  r.o = o;
  for (std::size_t i = 0; i < o.initial_source.size(); ++i)
    r.o.initial_source[i] = o.initial_source[std::size_t(r.old_of[i])];
  return r;
}


} // namespace ecgtwin::forward::detail
