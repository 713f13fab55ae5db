#include "geometry/boundary.h"

#include "core/errors.h"

#include <algorithm>
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <utility>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

namespace ecgtwin {

const int kTetFaces[4][3] = {{1, 2, 3}, {0, 3, 2}, {0, 1, 3}, {0, 2, 1}};

namespace {

bool same_face(const TetFace& a, const TetFace& b) {
  return a.v[0] == b.v[0] && a.v[1] == b.v[1] && a.v[2] == b.v[2];
}

// Face `code` (4·tet + local face) with its point ids sorted.
TetFace tet_face(const Tets& T, std::uint32_t code) {
  TetFace f;
  const Eigen::Index t = Eigen::Index(code >> 2);
  for (int i = 0; i < 3; ++i) f.v[i] = T(t, kTetFaces[code & 3][i]);
  std::sort(f.v, f.v + 3);
  f.code = code;
  return f;
}

// The order of sorted_tet_faces: by point ids, then code. Total (codes are unique), so
// the sorted faces do not depend on the thread count. A function object, so that the
// sort inlines it.
struct FaceLess {
  bool operator()(const TetFace& a, const TetFace& b) const {
    if (a.v[0] != b.v[0]) return a.v[0] < b.v[0];
    if (a.v[1] != b.v[1]) return a.v[1] < b.v[1];
    if (a.v[2] != b.v[2]) return a.v[2] < b.v[2];
    return a.code < b.code;
  }
};

bool face_before(const TetFace& a, const TetFace& b) {
  if (a.v[0] != b.v[0]) return a.v[0] < b.v[0];
  if (a.v[1] != b.v[1]) return a.v[1] < b.v[1];
  return a.v[2] < b.v[2];
}

size_t point_count(const Tets& T) { return T.size() > 0 ? size_t(T.maxCoeff()) + 1 : 0; }

// The smallest point id of face `code`.
int smallest_point(const Tets& T, std::uint32_t code) {
  const Eigen::Index t = Eigen::Index(code >> 2);
  const int* f = kTetFaces[code & 3];
  return std::min(std::min(T(t, f[0]), T(t, f[1])), T(t, f[2]));
}

// The faces code_of(0 .. count − 1), sorted by FaceLess: placed straight into buckets by
// their smallest point id (counted first, so no second array of faces), then each bucket
// (about 20 faces) sorted alone. Counting and placing run in parallel with atomic
// counters: where a face lands inside its bucket depends on the threads, its place after
// the bucket's sort does not (FaceLess is total). Faster than one comparison sort of
// millions of faces.
// Codes are 4·tet + local face in 32 bits: #T < 2^30. n_points: point_count(T).
template <class CodeOf>
std::vector<TetFace> bucket_sorted_faces(const Tets& T, size_t n_points, size_t count, CodeOf code_of) {
  if (T.rows() >= (Eigen::Index(1) << 30))
    throw AlgorithmError("sorted_tet_faces: more than 2^30 tets");
  std::vector<std::atomic<size_t>> fill(n_points + 1);
  for (auto& f : fill) f.store(0, std::memory_order_relaxed);
  const tbb::blocked_range<size_t> all(0, count, 16384);
  tbb::parallel_for(all, [&](const auto& r) {
    for (size_t i = r.begin(); i != r.end(); ++i)
      fill[size_t(smallest_point(T, code_of(i))) + 1].fetch_add(1, std::memory_order_relaxed);
  });
  std::vector<size_t> start(n_points + 1, 0);
  for (size_t p = 0; p < n_points; ++p) {
    start[p + 1] = start[p] + fill[p + 1].load(std::memory_order_relaxed);
    fill[p].store(start[p], std::memory_order_relaxed);
  }
  std::vector<TetFace> faces(count);
  tbb::parallel_for(all, [&](const auto& r) {
    for (size_t i = r.begin(); i != r.end(); ++i) {
      const TetFace f = tet_face(T, code_of(i));
      faces[fill[size_t(f.v[0])].fetch_add(1, std::memory_order_relaxed)] = f;
    }
  });
  tbb::parallel_for(tbb::blocked_range<size_t>(0, n_points, 1024), [&](const auto& r) {
    for (size_t p = r.begin(); p != r.end(); ++p)
      std::sort(faces.begin() + std::ptrdiff_t(start[p]), faces.begin() + std::ptrdiff_t(start[p + 1]), FaceLess{});
  });
  return faces;
}

// The listed faces, sorted as by sorted_tet_faces.
std::vector<TetFace> sorted_faces(const Tets& T, size_t n_points, const std::vector<std::uint32_t>& codes) {
  return bucket_sorted_faces(T, n_points, codes.size(), [&](size_t i) { return codes[i]; });
}

// The faces of the tets in `in`, and those of the other tets whose three points all
// belong to a tet in `in` (the only ones that can share a face with the set), each sorted.
// Sorting these instead of every face of the mesh: a heart's muscle is a fraction of a
// mesh with its halo.
std::pair<std::vector<TetFace>, std::vector<TetFace>> set_and_rim_faces(const Tets& T, const std::vector<char>& in) {
  const size_t n_points = point_count(T);
  std::vector<char> point_in(n_points, 0);
  std::vector<std::uint32_t> own, rim;
  for (Eigen::Index t = 0; t < T.rows(); ++t)
    if (in[size_t(t)])
      for (int k = 0; k < 4; ++k) point_in[size_t(T(t, k))] = 1, own.push_back(std::uint32_t(t * 4 + k));
  for (Eigen::Index t = 0; t < T.rows(); ++t) {
    if (in[size_t(t)]) continue;
    const int inside = point_in[size_t(T(t, 0))] + point_in[size_t(T(t, 1))] + point_in[size_t(T(t, 2))] +
                       point_in[size_t(T(t, 3))];
    if (inside < 3) continue;
    for (int k = 0; k < 4; ++k)
      if (inside == 4 || !point_in[size_t(T(t, k))]) rim.push_back(std::uint32_t(t * 4 + k));
  }
  return {sorted_faces(T, n_points, own), sorted_faces(T, n_points, rim)};
}

std::vector<char> tag_mask(const Eigen::VectorXi& tag, std::vector<int> tags) {
  std::sort(tags.begin(), tags.end());
  std::vector<char> in(size_t(tag.size()));
  tbb::parallel_for(tbb::blocked_range<Eigen::Index>(0, tag.size(), 8192), [&](const auto& r) {
    for (Eigen::Index t = r.begin(); t != r.end(); ++t)
      in[size_t(t)] = std::binary_search(tags.begin(), tags.end(), tag[t]);
  });
  return in;
}

std::string face_name(const TetFace& f) {
  return "face (" + std::to_string(f.v[0]) + ", " + std::to_string(f.v[1]) + ", " +
         std::to_string(f.v[2]) + ")";
}

// A face of `tet` with its normal pointing away from the tet's fourth vertex.
Eigen::RowVector3i oriented_face(const TetMesh& m, int tet, int local) {
  const auto& f = kTetFaces[local];
  Eigen::RowVector3i tri(m.T(tet, f[0]), m.T(tet, f[1]), m.T(tet, f[2]));
  const Eigen::Vector3d a = m.V.row(m.T(tet, 0)), b = m.V.row(m.T(tet, 1)),
                        c = m.V.row(m.T(tet, 2)), d = m.V.row(m.T(tet, 3));
  if ((b - a).dot((c - a).cross(d - a)) < 0) std::swap(tri[1], tri[2]);
  return tri;
}

struct Pick {
  std::uint32_t code;
  int neighbour;
};

Boundary assemble(const TetMesh& m, std::vector<Pick>& picks) {
  std::sort(picks.begin(), picks.end(), [](const Pick& a, const Pick& b) { return a.code < b.code; });
  Boundary b;
  b.F.resize(Eigen::Index(picks.size()), 3);
  b.tet.resize(Eigen::Index(picks.size()));
  b.neighbour.resize(Eigen::Index(picks.size()));
  for (size_t i = 0; i < picks.size(); ++i) {
    const int tet = int(picks[i].code >> 2), local = int(picks[i].code & 3);
    b.F.row(Eigen::Index(i)) = oriented_face(m, tet, local);
    b.tet[Eigen::Index(i)] = tet;
    b.neighbour[Eigen::Index(i)] = picks[i].neighbour;
  }
  return b;
}

} // namespace

std::vector<TetFace> sorted_tet_faces(const Tets& T) {
  return bucket_sorted_faces(T, point_count(T), size_t(T.rows()) * 4, [](size_t i) { return std::uint32_t(i); });
}

std::vector<std::uint32_t> single_face_codes(const Tets& T) {
  const std::vector<TetFace> faces = sorted_tet_faces(T);
  std::vector<std::uint32_t> out;
  for (size_t i = 0; i < faces.size();) {
    size_t j = i + 1;
    while (j < faces.size() && same_face(faces[i], faces[j])) ++j;
    if (j - i == 1) out.push_back(faces[i].code);
    i = j;
  }
  return out;
}

Boundary boundary_of(const TetMesh& m, const std::vector<int>& tags) {
  const std::vector<char> in = tag_mask(m.tag, tags);
  const auto [faces, rim] = set_and_rim_faces(m.T, in);
  std::vector<Pick> picks;
  size_t r = 0; // the rim faces before r precede faces[i]
  for (size_t i = 0; i < faces.size();) {
    size_t j = i + 1;
    while (j < faces.size() && same_face(faces[i], faces[j])) ++j;
    while (r < rim.size() && face_before(rim[r], faces[i])) ++r;
    size_t e = r;
    while (e < rim.size() && same_face(rim[e], faces[i])) ++e;
    const size_t users = (j - i) + (e - r);
    if (users > 2)
      throw AlgorithmError(face_name(faces[i]) + " is shared by " + std::to_string(users) +
                           " tets (non-manifold); run `ecgtwin info` on the mesh");
    if (j - i == 1) picks.push_back({faces[i].code, e > r ? int(rim[r].code >> 2) : -1});
    i = j;
  }
  return assemble(m, picks);
}

Boundary interface_between(const TetMesh& m, const std::vector<int>& tags_a,
                           const std::vector<int>& tags_b) {
  for (int a : tags_a)
    if (std::find(tags_b.begin(), tags_b.end(), a) != tags_b.end())
      throw UsageError("interface: tag " + std::to_string(a) + " is in both sets");
  const std::vector<char> in_a = tag_mask(m.tag, tags_a), in_b = tag_mask(m.tag, tags_b);
  const std::vector<TetFace> faces = sorted_tet_faces(m.T);
  std::vector<Pick> picks;
  for (size_t i = 0; i < faces.size();) {
    size_t j = i + 1;
    while (j < faces.size() && same_face(faces[i], faces[j])) ++j;
    const auto tet = [&](size_t k) { return size_t(faces[k].code >> 2); };
    if (j - i == 2) {
      if (in_a[tet(i)] && in_b[tet(i + 1)]) picks.push_back({faces[i].code, int(tet(i + 1))});
      if (in_a[tet(i + 1)] && in_b[tet(i)]) picks.push_back({faces[i + 1].code, int(tet(i))});
    } else if (j - i > 2) {
      for (size_t k = i; k < j; ++k)
        if (in_a[tet(k)] || in_b[tet(k)])
          throw AlgorithmError(face_name(faces[i]) + " is shared by " + std::to_string(j - i) +
                               " tets (non-manifold); run `ecgtwin info` on the mesh");
    }
    i = j;
  }
  return assemble(m, picks);
}

SurfaceMesh to_surface(const TetMesh& m, const Boundary& b, Eigen::VectorXi* parent_point) {
  std::vector<int> local(size_t(m.V.rows()), -1);
  for (Eigen::Index f = 0; f < b.F.rows(); ++f)
    for (int k = 0; k < 3; ++k) local[size_t(b.F(f, k))] = 0;
  std::vector<int> ids;
  for (size_t p = 0; p < local.size(); ++p)
    if (local[p] == 0) {
      local[p] = int(ids.size());
      ids.push_back(int(p));
    }
  SurfaceMesh s;
  s.V.resize(Eigen::Index(ids.size()), 3);
  DataArray pid(Eigen::Index(ids.size()), 1);
  for (size_t i = 0; i < ids.size(); ++i) {
    s.V.row(Eigen::Index(i)) = m.V.row(ids[i]);
    pid(Eigen::Index(i), 0) = ids[i];
  }
  s.F.resize(b.F.rows(), 3);
  s.label.resize(b.F.rows());
  DataArray ptet(b.F.rows(), 1), ntag(b.F.rows(), 1);
  for (Eigen::Index f = 0; f < b.F.rows(); ++f) {
    for (int k = 0; k < 3; ++k) s.F(f, k) = local[size_t(b.F(f, k))];
    s.label[f] = m.tag[b.tet[f]];
    ptet(f, 0) = b.tet[f];
    ntag(f, 0) = b.neighbour[f] < 0 ? -1 : m.tag[b.neighbour[f]];
  }
  s.point_data["parent_id"] = pid;
  s.cell_data["parent_tet"] = ptet;
  s.cell_data["neighbour_tag"] = ntag;
  if (parent_point) *parent_point = Eigen::Map<const Eigen::VectorXi>(ids.data(), Eigen::Index(ids.size()));
  return s;
}

SurfaceCheck check_surface(const Points& V, const Tris& F, int max_examples) {
  SurfaceCheck c;
  const auto add = [&](DefectList& d, std::vector<long> e) {
    if (long(d.examples.size()) < max_examples) d.examples.push_back(std::move(e));
    ++d.count;
  };
  struct Edge {
    int lo, hi;
    bool forward;
  };
  std::vector<Edge> edges;
  edges.reserve(size_t(F.rows()) * 3);
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    const Eigen::Vector3d a = V.row(F(f, 0)), b = V.row(F(f, 1)), d = V.row(F(f, 2));
    const Eigen::Vector3d n = (b - a).cross(d - a);
    c.area += 0.5 * n.norm();
    c.enclosed_volume += a.dot(b.cross(d)) / 6.0;
    if (F(f, 0) == F(f, 1) || F(f, 1) == F(f, 2) || F(f, 0) == F(f, 2) || n.squaredNorm() == 0)
      add(c.degenerate_faces, {long(f)});
    for (int k = 0; k < 3; ++k) {
      const int u = F(f, k), w = F(f, (k + 1) % 3);
      if (u != w) edges.push_back({std::min(u, w), std::max(u, w), u < w});
    }
  }
  std::sort(edges.begin(), edges.end(), [](const Edge& a, const Edge& b) {
    return a.lo != b.lo ? a.lo < b.lo : a.hi != b.hi ? a.hi < b.hi : a.forward < b.forward;
  });
  for (size_t i = 0; i < edges.size();) {
    size_t j = i + 1;
    while (j < edges.size() && edges[j].lo == edges[i].lo && edges[j].hi == edges[i].hi) ++j;
    const std::vector<long> e = {edges[i].lo, edges[i].hi};
    if (j - i == 1) add(c.boundary_edges, e);
    else if (j - i > 2) add(c.nonmanifold_edges, e);
    else if (edges[i].forward == edges[i + 1].forward) add(c.misoriented_edges, e);
    i = j;
  }
  return c;
}

} // namespace ecgtwin
