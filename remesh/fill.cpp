#include "remesh/fill.h"

#include "core/errors.h"
#include "geometry/mesh_quality.h"
#include "remesh/boundary_check.h"
#include "remesh/bounded.h"

#ifdef ECGTWIN_WITH_GMSH
#include <gmsh.h>
#endif
#include <cstdio>

#include <tbb/parallel_sort.h>

#include <algorithm>
#include <array>
#include <cstring>
#include <numeric>

namespace ecgtwin::remesh {

const char* const gmsh_missing = "Gmsh is not available: ecgtwin was built without it (ECGTWIN_WITH_GMSH=OFF)";

namespace {
#ifdef ECGTWIN_WITH_GMSH
RegionMesh gmsh_fill(const Points& P, const Tris& outside, const std::vector<Tris>& holes,
                     const FillOptions& o) {
  gmsh::initialize(0, nullptr, false);
  gmsh::option::setNumber("General.Terminal", 0);
  gmsh::option::setNumber("General.Verbosity", 0);
  gmsh::option::setNumber("General.NumThreads", 1);
  gmsh::option::setNumber("Mesh.MaxNumThreads3D", 1);
  gmsh::option::setNumber("Mesh.Algorithm3D", o.algorithm);
  gmsh::option::setNumber("Mesh.Optimize", o.optimize ? 1 : 0);
  for (const auto& [name, value] : o.set) gmsh::option::setNumber(name, value);
  gmsh::model::add("region");
  std::vector<const Tris*> surfaces{&outside};
  for (const auto& h : holes) surfaces.push_back(&h);
  // Nodes go on the surface that first uses them (a node belongs to one entity).
  std::vector<int> owner(size_t(P.rows()), 0);
  for (size_t s = 0; s < surfaces.size(); ++s)
    for (int i = 0; i < surfaces[s]->size(); ++i)
      if (!owner[size_t((*surfaces[s])(i))]) owner[size_t((*surfaces[s])(i))] = int(s) + 1;
  std::vector<int> loops;
  for (size_t s = 0; s < surfaces.size(); ++s) {
    const int tag = int(s) + 1;
    gmsh::model::addDiscreteEntity(2, tag);
    std::vector<size_t> nodes;
    std::vector<double> xyz;
    for (int v = 0; v < P.rows(); ++v)
      if (owner[size_t(v)] == tag) {
        nodes.push_back(size_t(v) + 1);
        xyz.insert(xyz.end(), {P(v, 0), P(v, 1), P(v, 2)});
      }
    gmsh::model::mesh::addNodes(2, tag, nodes, xyz);
    std::vector<size_t> conn;
    const Tris& F = *surfaces[s];
    for (int f = 0; f < F.rows(); ++f)
      for (int k = 0; k < 3; ++k) conn.push_back(size_t(F(f, k)) + 1);
    gmsh::model::mesh::addElementsByType(tag, 2, {}, conn);
  }
  for (size_t s = 0; s < surfaces.size(); ++s) loops.push_back(gmsh::model::geo::addSurfaceLoop({int(s) + 1}));
  gmsh::model::geo::addVolume(loops, 1);
  gmsh::model::geo::synchronize();
  gmsh::model::mesh::generate(3);
  std::vector<size_t> tags, conn;
  std::vector<double> xyz, par;
  gmsh::model::mesh::getNodes(tags, xyz, par, -1, -1, false, false);
  const long n = P.rows();
  std::vector<long> index(tags.size());
  std::vector<size_t> extra; // positions in `tags` of new nodes
  for (size_t i = 0; i < tags.size(); ++i)
    if (tags[i] > size_t(n)) extra.push_back(i);
  RegionMesh m;
  m.V.resize(n + long(extra.size()), 3);
  m.V.topRows(n) = P;
  std::vector<long> new_id; // by gmsh tag
  size_t max_tag = tags.empty() ? 0 : *std::max_element(tags.begin(), tags.end());
  new_id.assign(max_tag + 1, -1);
  for (long v = 0; v < n; ++v) new_id[size_t(v) + 1] = v;
  for (size_t k = 0; k < extra.size(); ++k) {
    const size_t i = extra[k];
    new_id[tags[i]] = n + long(k);
    for (int d = 0; d < 3; ++d) m.V(n + long(k), d) = xyz[3 * i + size_t(d)];
  }
  // Original nodes must not have moved.
  for (size_t i = 0; i < tags.size(); ++i)
    if (tags[i] <= size_t(n))
      for (int d = 0; d < 3; ++d)
        if (xyz[3 * i + size_t(d)] != P(long(tags[i]) - 1, d))
          throw AlgorithmError("Gmsh moved boundary node " + std::to_string(tags[i] - 1));
  std::vector<size_t> etags;
  gmsh::model::mesh::getElementsByType(4, etags, conn, -1);
  gmsh::finalize();
  m.T.resize(long(etags.size()), 4);
  for (size_t e = 0; e < etags.size(); ++e)
    for (int k = 0; k < 4; ++k) {
      const size_t t = conn[4 * e + size_t(k)];
      if (t >= new_id.size() || new_id[t] < 0) throw AlgorithmError("Gmsh returned an unknown node " + std::to_string(t));
      m.T(long(e), k) = int(new_id[t]);
    }
  return m;
}
#else
RegionMesh gmsh_fill(const Points&, const Tris&, const std::vector<Tris>&, const FillOptions&) {
  throw UsageError(gmsh_missing);
}
#endif
} // namespace

bool gmsh_built() {
#ifdef ECGTWIN_WITH_GMSH
  return true;
#else
  return false;
#endif
}

void canonicalize(RegionMesh& m, int n_fixed) {
  const long n = m.V.rows();
  std::vector<long> order(size_t(n - n_fixed));
  std::iota(order.begin(), order.end(), long(n_fixed));
  // Parallel sorts (tbb): every order here is total (ties broken by id, or equal elements
  // that are the same bits), so the result does not depend on the thread count.
  tbb::parallel_sort(order.begin(), order.end(), [&](long a, long b) {
    for (int d = 0; d < 3; ++d)
      if (m.V(a, d) != m.V(b, d)) return m.V(a, d) < m.V(b, d);
    return a < b;
  });
  std::vector<int> map(static_cast<size_t>(n));
  std::iota(map.begin(), map.begin() + n_fixed, 0);
  Points V = m.V;
  for (size_t k = 0; k < order.size(); ++k) map[size_t(order[k])] = n_fixed + int(k), V.row(n_fixed + long(k)) = m.V.row(order[k]);
  m.V = V;
  std::vector<std::array<int, 4>> tets(size_t(m.T.rows()));
  for (long t = 0; t < m.T.rows(); ++t) {
    std::array<int, 4> a{map[size_t(m.T(t, 0))], map[size_t(m.T(t, 1))], map[size_t(m.T(t, 2))], map[size_t(m.T(t, 3))]};
    // even permutations keep the orientation: rotate so that the smallest id comes first
    const int k = int(std::min_element(a.begin(), a.end()) - a.begin());
    static const int even[4][4] = {{0, 1, 2, 3}, {1, 0, 3, 2}, {2, 3, 0, 1}, {3, 2, 1, 0}};
    std::array<int, 4> b{a[size_t(even[k][0])], a[size_t(even[k][1])], a[size_t(even[k][2])], a[size_t(even[k][3])]};
    // then the smaller of the remaining three second (a cyclic rotation of the last three)
    while (!(b[1] < b[2] && b[1] < b[3])) b = {b[0], b[2], b[3], b[1]};
    tets[size_t(t)] = b;
  }
  tbb::parallel_sort(tets.begin(), tets.end());
  for (size_t t = 0; t < tets.size(); ++t)
    for (int k = 0; k < 4; ++k) m.T(long(t), k) = tets[t][size_t(k)];
}

std::string check_region(const RegionMesh& m, const Tris& boundary, const Points& fixed, long n_outside) {
  const long n = fixed.rows();
  if (m.V.rows() < n) return "fewer points than the fixed ones";
  for (long v = 0; v < n; ++v)
    if (std::memcmp(m.V.row(v).data(), fixed.row(v).data(), 3 * sizeof(double)) != 0)
      return "fixed point " + std::to_string(v) + " moved";
  for (long t = 0; t < m.T.rows(); ++t) {
    for (int k = 0; k < 4; ++k)
      if (m.T(t, k) < 0 || m.T(t, k) >= m.V.rows()) return "tet " + std::to_string(t) + " has an id out of range";
    const double vol = tet_signed_volume(m.V.row(m.T(t, 0)), m.V.row(m.T(t, 1)), m.V.row(m.T(t, 2)), m.V.row(m.T(t, 3)));
    if (!(vol > 0)) return "tet " + std::to_string(t) + " is inverted or flat (volume " + std::to_string(vol) + " mm^3)";
  }
  std::vector<unsigned char> used(size_t(m.V.rows()), 0);
  for (long t = 0; t < m.T.rows(); ++t)
    for (int k = 0; k < 4; ++k) used[size_t(m.T(t, k))] = 1;
  for (long v = n; v < m.V.rows(); ++v)
    if (!used[size_t(v)]) return "point " + std::to_string(v) + " is in no tet";
  using Face = std::array<int, 4>; // sorted ids + source (0 tet, 1 boundary)
  std::vector<Face> faces;
  faces.reserve(size_t(4 * m.T.rows() + boundary.rows()));
  static const int fk[4][3] = {{1, 2, 3}, {0, 2, 3}, {0, 1, 3}, {0, 1, 2}};
  for (long t = 0; t < m.T.rows(); ++t)
    for (const auto& f : fk) {
      std::array<int, 3> a{m.T(t, f[0]), m.T(t, f[1]), m.T(t, f[2])};
      std::sort(a.begin(), a.end());
      faces.push_back({a[0], a[1], a[2], 0});
    }
  for (long f = 0; f < boundary.rows(); ++f) {
    std::array<int, 3> a{boundary(f, 0), boundary(f, 1), boundary(f, 2)};
    std::sort(a.begin(), a.end());
    faces.push_back({a[0], a[1], a[2], int(f) + 1}); // the boundary row + 1
  }
  tbb::parallel_sort(faces.begin(), faces.end());  // equal faces are equal bits: any order of them is the same
  for (size_t i = 0; i < faces.size();) {
    size_t j = i;
    int tets = 0, bnd = 0, row = 0;
    while (j < faces.size() && std::equal(faces[j].begin(), faces[j].begin() + 3, faces[i].begin())) {
      (faces[j].back() ? bnd : tets) += 1;
      row = std::max(row, faces[j].back());
      ++j;
    }
    // The face, where it is, and which surface it belongs to.
    Eigen::Vector3d c = Eigen::Vector3d::Zero();
    for (int k = 0; k < 3; ++k) c += m.V.row(faces[i][size_t(k)]).transpose() / 3.0;
    char at[96];
    std::snprintf(at, sizeof at, " at (%.2f, %.2f, %.2f) mm", c.x(), c.y(), c.z());
    const std::string surface = row == 0 ? "" : n_outside < 0 ? "" : row - 1 < n_outside ? ", outer boundary" : ", heart surface";
    const std::string name = "face (" + std::to_string(faces[i][0]) + ", " + std::to_string(faces[i][1]) + ", " +
                             std::to_string(faces[i][2]) + at + surface + ")";
    if (bnd > 1) return "boundary " + name + " given twice";
    if (bnd == 1 && tets != 1) return "boundary " + name + " is used by " + std::to_string(tets) + " tets (expected 1)";
    if (bnd == 0 && tets != 2) return name + " is used by " + std::to_string(tets) + " tet(s) but is not a boundary triangle";
    i = j;
  }
  return "";
}

std::string pack(const RegionMesh& m) {
  const long nv = m.V.rows(), nt = m.T.rows();
  std::string s(2 * sizeof(long) + size_t(nv) * 3 * sizeof(double) + size_t(nt) * 4 * sizeof(int), '\0');
  char* p = s.data();
  std::memcpy(p, &nv, sizeof nv), p += sizeof nv;
  std::memcpy(p, &nt, sizeof nt), p += sizeof nt;
  std::memcpy(p, m.V.data(), size_t(nv) * 3 * sizeof(double)), p += size_t(nv) * 3 * sizeof(double);
  std::memcpy(p, m.T.data(), size_t(nt) * 4 * sizeof(int));
  return s;
}

RegionMesh unpack(const std::string& s) {
  long nv = 0, nt = 0;
  if (s.size() < 2 * sizeof(long)) throw AlgorithmError("worker result truncated");
  std::memcpy(&nv, s.data(), sizeof nv);
  std::memcpy(&nt, s.data() + sizeof nv, sizeof nt);
  if (nv < 0 || nt < 0 || s.size() != 2 * sizeof(long) + size_t(nv) * 3 * sizeof(double) + size_t(nt) * 4 * sizeof(int))
    throw AlgorithmError("worker result has the wrong size");
  RegionMesh m;
  m.V.resize(nv, 3), m.T.resize(nt, 4);
  const char* p = s.data() + 2 * sizeof(long);
  std::memcpy(m.V.data(), p, size_t(nv) * 3 * sizeof(double));
  std::memcpy(m.T.data(), p + size_t(nv) * 3 * sizeof(double), size_t(nt) * 4 * sizeof(int));
  return m;
}

RegionMesh fill_region(const Points& P, const Tris& outside, const std::vector<Tris>& holes,
                       const FillOptions& options) {
  if (!gmsh_built()) throw UsageError(gmsh_missing); // before run_bounded, which reports errors as failures
  RegionMesh m = unpack(run_bounded("gmsh", options.seconds, [&] { return pack(gmsh_fill(P, outside, holes, options)); }));
  // Gmsh's orientation convention is not ours: orient by geometry.
  for (long t = 0; t < m.T.rows(); ++t)
    if (tet_signed_volume(m.V.row(m.T(t, 0)), m.V.row(m.T(t, 1)), m.V.row(m.T(t, 2)), m.V.row(m.T(t, 3))) < 0)
      std::swap(m.T(t, 2), m.T(t, 3));
  canonicalize(m, int(P.rows()));
  Tris all = outside;
  for (const auto& h : holes) {
    Tris a(all.rows() + h.rows(), 3);
    a << all, h;
    all = a;
  }
  const std::string bad = check_region(m, all, P, outside.rows());
  if (!bad.empty()) throw AlgorithmError("gmsh result does not conform to the boundary: " + bad);
  return m;
}

RegionMesh fill_region_with_fallback(const Points& P, const Tris& outside, const std::vector<Tris>& holes,
                                     const FillOptions& options, std::string& note) {
  // A boundary that bounds no region is named before any tetrahedraliser runs; a
  // non-manifold one is tried (the region may fill the notch) and named if all fail.
  const BoundaryDiagnosis diagnosis = diagnose_region_boundary(P, outside, holes);
  if (!diagnosis.fatal.empty()) throw AlgorithmError("the region's boundary cannot be meshed: " + diagnosis.fatal);
  auto name = [](int a) { return std::string(a == 10 ? "hxt" : a == 1 ? "delaunay" : "algorithm " + std::to_string(a)); };
  std::vector<std::pair<std::string, FillOptions>> tries{{"gmsh " + name(options.algorithm), options}};
  // The fallbacks drop the user's extra Gmsh options (they may be what failed).
  FillOptions other = options;
  other.set.clear();
  other.algorithm = options.algorithm == 10 ? 1 : 10;
  tries.push_back({"gmsh " + name(other.algorithm), other});
  FillOptions plain = other;
  plain.algorithm = 1, plain.optimize = false; // Gmsh's own optimiser can break a recovered boundary
  tries.push_back({"gmsh delaunay without Gmsh's optimiser", plain});
  FillOptions frontal = other;
  frontal.algorithm = 4, frontal.optimize = false;
  tries.push_back({"gmsh frontal", frontal});
  std::string failed;
  for (const auto& [label, fo] : tries) {
    try {
      RegionMesh m = fill_region(P, outside, holes, fo);
      note = failed.empty() ? "" : failed + "; then " + label + " succeeded";
      return m;
    } catch (const AlgorithmError& e) {
      failed += (failed.empty() ? "" : "; ") + label + " failed: " + e.what();
    }
  }
  throw AlgorithmError("every tetrahedraliser failed on this boundary" +
                       (diagnosis.nonmanifold.empty() ? std::string() : ", where " + diagnosis.nonmanifold) + ": " + failed);
}

} // namespace ecgtwin::remesh
