#include "remesh/boundary_check.h"

#include "geometry/boundary.h"
#include "remesh/carve.h"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/self_intersections.h>
#include <CGAL/Surface_mesh.h>

#include <array>
#include <cstdio>
#include <iterator>
#include <utility>

namespace ecgtwin::remesh {

namespace {
using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Mesh = CGAL::Surface_mesh<K::Point_3>;

std::string at(const Points& P, const std::vector<int>& ids) {
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  for (int v : ids) c += P.row(v).transpose() / double(ids.size());
  char s[96];
  std::snprintf(s, sizeof s, " at (%.2f, %.2f, %.2f) mm", c.x(), c.y(), c.z());
  return s;
}

std::string face_name(const Points& P, const Tris& F, long f) {
  return "face (" + std::to_string(F(f, 0)) + ", " + std::to_string(F(f, 1)) + ", " + std::to_string(F(f, 2)) + ")" +
         at(P, {F(f, 0), F(f, 1), F(f, 2)});
}

std::string edge_defect(const Points& P, const DefectList& d, const std::string& name, const char* kind) {
  if (d.count == 0) return "";
  const std::vector<long>& e = d.examples.front();
  return "the " + name + " has " + std::to_string(d.count) + " " + kind + " edge(s), e.g. edge (" + std::to_string(e[0]) + ", " +
         std::to_string(e[1]) + ")" + at(P, {int(e[0]), int(e[1])});
}

// Open edges and degenerate faces of one surface.
std::string surface_defect(const Points& P, const Tris& F, const SurfaceCheck& c, const std::string& name) {
  if (std::string d = edge_defect(P, c.boundary_edges, name, "open"); !d.empty()) return d;
  if (c.degenerate_faces.count > 0)
    return "the " + name + " has " + std::to_string(c.degenerate_faces.count) + " degenerate face(s), e.g. " +
           face_name(P, F, c.degenerate_faces.examples.front()[0]);
  return "";
}

// The surfaces as one CGAL mesh, faces in the order of `all`; false if a face could not
// be added (a surface whose faces run an edge the same way), then the ids do not match.
bool to_cgal(const Points& P, const Tris& all, Mesh& m) {
  std::vector<Mesh::Vertex_index> vi(size_t(P.rows()));
  for (long v = 0; v < P.rows(); ++v) vi[size_t(v)] = m.add_vertex(K::Point_3(P(v, 0), P(v, 1), P(v, 2)));
  for (long f = 0; f < all.rows(); ++f)
    if (m.add_face(vi[size_t(all(f, 0))], vi[size_t(all(f, 1))], vi[size_t(all(f, 2))]) == Mesh::null_face()) return false;
  return true;
}
} // namespace

namespace {
// The first pair of intersecting faces of `all` (faces of the surfaces in order), or "".
std::string intersection(const Points& P, const Tris& all, const std::vector<size_t>& owner,
                         const std::vector<std::pair<const Tris*, std::string>>& surfaces) {
  Mesh m;
  if (!to_cgal(P, all, m)) return "";
  std::vector<std::pair<Mesh::Face_index, Mesh::Face_index>> pairs;
  CGAL::Polygon_mesh_processing::self_intersections(m, std::back_inserter(pairs));
  if (pairs.empty()) return "";
  auto [a, b] = pairs.front();
  if (b < a) std::swap(a, b);
  const long fa = long(size_t(a)), fb = long(size_t(b));
  return std::to_string(pairs.size()) + " pair(s) of boundary faces intersect, e.g. " + surfaces[owner[size_t(fa)]].second +
         " " + face_name(P, all, fa) + " and " + surfaces[owner[size_t(fb)]].second + " " + face_name(P, all, fb);
}
} // namespace

BoundaryDiagnosis diagnose_region_boundary(const Points& P, const Tris& outside, const std::vector<Tris>& holes) {
  std::vector<std::pair<const Tris*, std::string>> surfaces{{&outside, "outer boundary"}};
  for (size_t h = 0; h < holes.size(); ++h)
    surfaces.push_back({&holes[h], holes.size() == 1 ? "heart surface" : "hole " + std::to_string(h + 1)});
  BoundaryDiagnosis d;
  bool manifold_oriented = true;
  long n = 0;
  for (const auto& [F, name] : surfaces) {
    const SurfaceCheck c = check_surface(P, *F, 1);
    if (d.fatal.empty()) d.fatal = surface_defect(P, *F, c, name);
    if (d.nonmanifold.empty()) d.nonmanifold = edge_defect(P, c.nonmanifold_edges, name, "non-manifold");
    manifold_oriented = manifold_oriented && c.closed() && c.oriented();
    n += F->rows();
  }
  Tris all(n, 3);
  std::vector<std::array<int, 3>> faces;
  std::vector<size_t> owner;  // surface of each face of `all`
  for (size_t s = 0, row = 0; s < surfaces.size(); ++s)
    for (long f = 0; f < surfaces[s].first->rows(); ++f, ++row) {
      all.row(long(row)) = surfaces[s].first->row(f);
      faces.push_back({all(long(row), 0), all(long(row), 1), all(long(row), 2)});
      owner.push_back(s);
    }
  const ManifoldDefects md = manifold_defects(faces, P.rows());
  if (d.nonmanifold.empty() && !md.points.empty())
    d.nonmanifold = "the boundary has " + std::to_string(md.points.size()) + " point(s) whose faces form more than one fan, e.g. point " +
                    std::to_string(md.points.front()) + at(P, {md.points.front()});
  if (d.fatal.empty() && manifold_oriented && md.points.empty()) d.fatal = intersection(P, all, owner, surfaces);
  return d;
}

} // namespace ecgtwin::remesh
