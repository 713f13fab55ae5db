#include "remesh/morph.h"

#include "core/atomic_file.h"
#include "core/errors.h"
#include "geometry/mesh_quality.h"

#include <Eigen/Dense>
#include <Eigen/IterativeLinearSolvers>
#include <Eigen/Sparse>
#include <tbb/blocked_range.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_reduce.h>

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <memory>

namespace ecgtwin::remesh {

namespace {
constexpr char kMagic[] = "ECGTWIN-HALOREF1";   // version 1 (read only); 16 bytes, no terminator written
constexpr char kMagic2[] = "ECGTWIN-HALOREF2";  // version 2

double since(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}

template <class T> void put(std::ostream& os, const T* p, size_t n) {
  os.write(reinterpret_cast<const char*>(p), std::streamsize(n * sizeof(T)));
}


// The element matrix of tet t for the harmonic extension with weights 1 / volume:
// vol * (1 / vol) * G G^T with G the P1 basis gradients; `vol` gets the tet's volume.
Eigen::Matrix4d extension_element(const RegionMesh& m, long t, double& vol) {
  Eigen::Matrix<double, 4, 3> G;
  tet_gradients(m.V.row(m.T(t, 0)).transpose(), m.V.row(m.T(t, 1)).transpose(), m.V.row(m.T(t, 2)).transpose(),
                m.V.row(m.T(t, 3)).transpose(), G, vol);
  return G * G.transpose();
}

// The tets incident to each point, in tet order: those of point v are
// tets[start[v] .. start[v + 1]). AlgorithmError if a tet is inverted (checked in parallel,
// reported for the first in tet order).
struct PointTets {
  std::vector<int> start, tets;
};

PointTets incident_tets(const RegionMesh& m) {
  const long nt = m.T.rows(), nv = m.V.rows();
  std::vector<char> inverted(static_cast<size_t>(nt), 0);
  tbb::parallel_for(tbb::blocked_range<long>(0, nt, 4096), [&](const tbb::blocked_range<long>& range) {
    for (long t = range.begin(); t < range.end(); ++t) {
      double vol = 0;
      extension_element(m, t, vol);
      inverted[size_t(t)] = !(vol > 0);
    }
  });
  PointTets pt{std::vector<int>(size_t(nv) + 1, 0), std::vector<int>(size_t(nt) * 4)};
  for (long t = 0; t < nt; ++t) {
    if (inverted[size_t(t)]) throw AlgorithmError("morph: tet " + std::to_string(t) + " is inverted before a solve");
    for (int k = 0; k < 4; ++k) ++pt.start[size_t(m.T(t, k)) + 1];
  }
  for (long v = 0; v < nv; ++v) pt.start[size_t(v) + 1] += pt.start[size_t(v)];
  std::vector<int> fill(pt.start.begin(), pt.start.end() - 1);
  for (long t = 0; t < nt; ++t)
    for (int k = 0; k < 4; ++k) pt.tets[size_t(fill[size_t(m.T(t, k))]++)] = int(t);
  return pt;
}

// The harmonic extension's linear system over the free points (local ids >= nb): A x = rhs,
// one right-hand side column per coordinate, the fixed points [ns, nb) moved by `ub` and
// points [0, ns) not moving.
struct ExtensionSystem {
  Eigen::SparseMatrix<double, Eigen::RowMajor> A;
  Eigen::MatrixXd rhs;
};

// Rows assembled point by point over the incident tets (in tet order: deterministic; rows in
// parallel, each row's sums in the same order at any thread count) straight into A's CSR
// arrays; the element matrices are recomputed per incidence instead of stored (1.1M 4x4
// matrices at paper size cost more in fresh memory than in arithmetic).
ExtensionSystem assemble_extension(const RegionMesh& m, long ns, long nb, const Points& ub) {
  const long nfree = m.V.rows() - nb;
  const PointTets pt = incident_tets(m);
  // The free neighbours (columns) of free point i, sorted, into `cols`; a per-thread stamp
  // array (nfree entries) marks those already listed in this call.
  struct Seen {
    std::vector<long> at;
    long stamp = 0;
  };
  tbb::enumerable_thread_specific<Seen> seen_of([&] { return Seen{std::vector<long>(size_t(nfree), 0), 0}; });
  auto columns = [&](long i, std::vector<int>& cols) {
    Seen& seen = seen_of.local();
    const long stamp = ++seen.stamp;
    const int v = int(nb + i);
    cols.clear();
    for (int e = pt.start[size_t(v)]; e < pt.start[size_t(v) + 1]; ++e)
      for (int k = 0; k < 4; ++k) {
        const int c = m.T(pt.tets[size_t(e)], k) - int(nb);
        if (c >= 0 && seen.at[size_t(c)] != stamp) seen.at[size_t(c)] = stamp, cols.push_back(c);
      }
    std::sort(cols.begin(), cols.end());
  };
  ExtensionSystem sys{Eigen::SparseMatrix<double, Eigen::RowMajor>(nfree, nfree), Eigen::MatrixXd::Zero(nfree, 3)};
  int* outer = sys.A.outerIndexPtr();
  outer[0] = 0;
  tbb::parallel_for(tbb::blocked_range<long>(0, nfree, 1024), [&](const tbb::blocked_range<long>& range) {
    std::vector<int> cols;
    for (long i = range.begin(); i < range.end(); ++i) columns(i, cols), outer[i + 1] = int(cols.size());
  });
  for (long i = 0; i < nfree; ++i) outer[i + 1] += outer[i];
  sys.A.resizeNonZeros(outer[nfree]);
  int* inner = sys.A.innerIndexPtr();
  double* values = sys.A.valuePtr();
  tbb::parallel_for(tbb::blocked_range<long>(0, nfree, 1024), [&](const tbb::blocked_range<long>& range) {
    std::vector<int> cols;
    for (long i = range.begin(); i < range.end(); ++i) {
      const int v = int(nb + i);
      columns(i, cols);
      const size_t base = size_t(outer[i]);
      std::copy(cols.begin(), cols.end(), inner + base);
      std::fill(values + base, values + base + cols.size(), 0.0);
      for (int e = pt.start[size_t(v)]; e < pt.start[size_t(v) + 1]; ++e) {
        const int t = pt.tets[size_t(e)];
        int a = 0;
        while (m.T(t, a) != v) ++a;
        double vol = 0;
        const Eigen::Matrix4d K = extension_element(m, t, vol);
        for (int b = 0; b < 4; ++b) {
          const int vb = m.T(t, b);
          const double k = K(a, b);
          if (vb >= nb) {
            const auto c = std::lower_bound(cols.begin(), cols.end(), vb - int(nb)) - cols.begin();
            values[base + size_t(c)] += k;
          } else if (vb >= ns) {
            sys.rhs.row(i) -= k * ub.row(vb - ns);
          }
        }
      }
    }
  });
  return sys;
}

// The displacement of the free points (local ids >= nb) that extends `ub` (the displacement
// of points [ns, nb); points [0, ns) do not move) harmonically with element weights
// 1 / volume (assemble_extension). Conjugate gradients with a Jacobi preconditioner (Eigen,
// single-threaded: deterministic).
Points solve_extension(const RegionMesh& m, long ns, long nb, const Points& ub, const MorphOptions& o, MorphReport& r) {
  const auto t0 = std::chrono::steady_clock::now();
  const long nfree = m.V.rows() - nb;
  Points U = Points::Zero(nfree, 3);
  if (nfree == 0) return U;
  const ExtensionSystem sys = assemble_extension(m, ns, nb, ub);
  r.seconds_matrix += since(t0);
  const auto t1 = std::chrono::steady_clock::now();
  Eigen::ConjugateGradient<Eigen::SparseMatrix<double, Eigen::RowMajor>, Eigen::Lower | Eigen::Upper> cg;
  cg.setTolerance(o.tolerance);
  cg.setMaxIterations(o.max_iterations);
  cg.compute(sys.A);
  if (cg.info() != Eigen::Success) throw AlgorithmError("morph: the displacement Laplacian could not be set up");
  for (int k = 0; k < 3; ++k) {
    const Eigen::VectorXd x = cg.solve(sys.rhs.col(k));
    if (!x.allFinite()) throw AlgorithmError("morph: the displacement solve diverged");
    U.col(k) = x;
    r.cg_iterations = std::max(r.cg_iterations, long(cg.iterations()));
  }
  r.seconds_cg += since(t1);
  return U;
}

// The smallest min dihedral angle over the tets (-1 if one is inverted or flat); in parallel
// (a minimum: the same at any thread count).
double min_dihedral(const RegionMesh& m) {
  return tbb::parallel_reduce(
      tbb::blocked_range<long>(0, m.T.rows(), 4096), 180.0,
      [&](const tbb::blocked_range<long>& range, double q) {
        for (long t = range.begin(); t < range.end(); ++t)
          q = std::min(q, tet_min_dihedral(m.V.row(m.T(t, 0)).transpose(), m.V.row(m.T(t, 1)).transpose(),
                                           m.V.row(m.T(t, 2)).transpose(), m.V.row(m.T(t, 3)).transpose()));
        return q;
      },
      [](double a, double b) { return std::min(a, b); });
}
} // namespace

void write_reference(const std::string& path, const HaloReference& ref) {
  write_atomically(path, [&](std::ostream& os) {
    os.write(kMagic2, 16);
    const std::int64_t n[6] = {ref.boundary_points.size(), ref.heart_points.size(), ref.mesh.V.rows(), ref.mesh.T.rows(),
                               ref.heart_tags.size(), ref.heart_triangles.rows()};
    put(os, n, 6);
    put(os, ref.boundary_points.data(), size_t(n[0]));
    put(os, ref.heart_points.data(), size_t(n[1]));
    put(os, ref.mesh.V.data(), size_t(n[2]) * 3);
    put(os, ref.mesh.T.data(), size_t(n[3]) * 4);
    put(os, ref.heart_tags.data(), size_t(n[4]));
    put(os, ref.heart_triangles.data(), size_t(n[5]) * 3);
  });
}

HaloReference read_reference(const std::string& path) {
  const std::string s = read_file(path);
  // Version 2 has two more counts (heart tags, heart triangles) and their arrays at the end.
  const bool v2 = s.size() >= 16 && std::memcmp(s.data(), kMagic2, 16) == 0;
  std::int64_t n[6] = {0, 0, 0, 0, 0, 0};
  const size_t header = 16 + sizeof(std::int64_t) * (v2 ? 6 : 4);
  if (s.size() < header || (!v2 && std::memcmp(s.data(), kMagic, 16) != 0))
    throw FormatError(path, "not a halo reference file (expected the header " + std::string(kMagic2) + " or " + std::string(kMagic) + ")");
  std::memcpy(n, s.data() + 16, header - 16);
  const bool sane = n[0] > 0 && n[1] > 0 && n[2] >= n[0] + n[1] && n[3] > 0 && n[2] < (1ll << 31) && n[3] < (1ll << 31) &&
                    n[4] >= 0 && n[5] >= 0 && n[4] < (1ll << 20) && n[5] < (1ll << 31);
  const size_t want = header + size_t(n[0] + n[1]) * 4 + size_t(n[2]) * 24 + size_t(n[3]) * 16 + size_t(n[4]) * 4 + size_t(n[5]) * 12;
  if (!sane || s.size() != want)
    throw FormatError(path, "halo reference has inconsistent counts or size (" + std::to_string(s.size()) + " bytes)");
  HaloReference r;
  r.boundary_points.resize(n[0]), r.heart_points.resize(n[1]);
  r.mesh.V.resize(n[2], 3), r.mesh.T.resize(n[3], 4);
  r.heart_tags.resize(n[4]), r.heart_triangles.resize(n[5], 3);
  const char* p = s.data() + header;
  std::memcpy(r.boundary_points.data(), p, size_t(n[0]) * 4), p += size_t(n[0]) * 4;
  std::memcpy(r.heart_points.data(), p, size_t(n[1]) * 4), p += size_t(n[1]) * 4;
  std::memcpy(r.mesh.V.data(), p, size_t(n[2]) * 24), p += size_t(n[2]) * 24;
  std::memcpy(r.mesh.T.data(), p, size_t(n[3]) * 16), p += size_t(n[3]) * 16;
  std::memcpy(r.heart_tags.data(), p, size_t(n[4]) * 4), p += size_t(n[4]) * 4;
  std::memcpy(r.heart_triangles.data(), p, size_t(n[5]) * 12);
  if (r.mesh.T.minCoeff() < 0 || r.mesh.T.maxCoeff() >= n[2]) throw FormatError(path, "halo reference tet refers to a point out of range");
  if (!r.mesh.V.allFinite()) throw FormatError(path, "halo reference has a non-finite point");
  // The heart triangles must use exactly the heart surface points listed.
  if (n[5] > 0) {
    std::vector<int> used(r.heart_triangles.data(), r.heart_triangles.data() + n[5] * 3);
    std::sort(used.begin(), used.end());
    used.erase(std::unique(used.begin(), used.end()), used.end());
    if (long(used.size()) != n[1] || !std::equal(used.begin(), used.end(), r.heart_points.data()))
      throw FormatError(path, "halo reference's heart triangles do not use exactly its heart surface points");
  }
  return r;
}

RegionMesh morph_halo(const HaloReference& ref, const Points& heart_surface, const Tris& boundary,
                      const MorphOptions& o, MorphReport& r) {
  const auto t0 = std::chrono::steady_clock::now();
  const long ns = ref.boundary_points.size(), nh = ref.heart_points.size(), nb = ns + nh;
  if (heart_surface.rows() != nh) throw UsageError("morph: " + std::to_string(heart_surface.rows()) + " heart surface points for a reference with " + std::to_string(nh));
  const Points H0 = ref.mesh.V.middleRows(ns, nh);
  const Points D = heart_surface - H0;
  RegionMesh cur = ref.mesh;
  double done = 0, step = 1, last_min = 180, tried = 0;
  // One solve per accepted step: the extension is linear in the boundary displacement, so a
  // fraction of the remaining move is that fraction of the solution; it is halved (no new
  // solve) until every tet keeps the floor.
  while (done < 1) {
    if (r.solves >= std::max(1, o.max_steps)) {
      char msg[300];
      std::snprintf(msg, sizeof msg, "morph: step budget of %d solves spent at %.3f of the displacement (the last fraction tried, %.4f, gave a min dihedral of %.2f deg; the floor is %.2f)",
                    std::max(1, o.max_steps), done, tried, last_min, o.step_floor_deg);
      throw AlgorithmError(msg);
    }
    auto t = std::chrono::steady_clock::now();
    ++r.solves;
    const Points Ub = heart_surface - cur.V.middleRows(ns, nh);
    const Points U = solve_extension(cur, ns, nb, Ub, o, r);
    const double rest = 1 - done;
    bool accepted = false;
    RegionMesh trial = cur;
    for (step = std::min(step, rest); step >= o.min_fraction; step /= 2) {
      const double next = step >= rest ? 1.0 : done + step;
      tried = next - done;
      const double f = next >= 1 ? 1.0 : step / rest;
      trial.V = cur.V;
      trial.V.middleRows(ns, nh) = next >= 1 ? heart_surface : Points(H0 + next * D);
      trial.V.bottomRows(U.rows()) += f * U;
      last_min = min_dihedral(trial);
      if (last_min >= o.step_floor_deg) {
        accepted = true, done = next;
        break;
      }
    }
    r.seconds_solve += since(t);
    if (!accepted) {
      char msg[300];
      std::snprintf(msg, sizeof msg, "morph: at %.3f of the displacement, no fraction down to %.4f keeps the min dihedral above %.2f deg (%.2f)",
                    done, o.min_fraction, o.step_floor_deg, last_min);
      throw AlgorithmError(msg);
    }
    cur = std::move(trial), ++r.steps;
    r.fractions.push_back(done), r.step_min_deg.push_back(last_min);
    if (done < 1 && o.optimize.target_deg > 0) {
      t = std::chrono::steady_clock::now();
      OptimizeReport rep;
      OptimizeOptions so = o.optimize;
      if (o.step_target_deg > 0) so.target_deg = std::min(so.target_deg, o.step_target_deg);
      cur = optimize_halo(cur, int(nb), boundary, so, o.optimize_seconds, rep, false);  // checked once, at the end
      r.optimizer_insertions += rep.insertions;
      r.seconds_optimize += since(t);
    }
  }
  if (o.check) {
    Points fixed(nb, 3);
    fixed << ref.mesh.V.topRows(ns), heart_surface;
    const std::string bad = check_region(cur, boundary, fixed);
    if (!bad.empty()) throw AlgorithmError("morph: the morphed halo does not conform to the boundary: " + bad);
  }
  r.seconds = since(t0);
  return cur;
}

} // namespace ecgtwin::remesh
