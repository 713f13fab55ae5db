#include "remesh/improve.h"

#include "geometry/errors.h"
#include "remesh/bounded.h"

#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/AABB_triangle_primitive.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Mesh_3/tet_soup_to_c3t3.h>
#include <CGAL/tetrahedral_remeshing.h>
#include <CGAL/Tetrahedral_remeshing/Remeshing_triangulation_3.h>

#include <array>
#include <map>

namespace ecgtwin {

namespace {
using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Tr = CGAL::Tetrahedral_remeshing::Remeshing_triangulation_3<K>;
using Point = Tr::Point;
using Triangle = K::Triangle_3;
using Tree = CGAL::AABB_tree<CGAL::AABB_traits<K, CGAL::AABB_triangle_primitive<K, std::vector<Triangle>::const_iterator>>>;

RegionMesh run(const RegionMesh& halo, int n_fixed, const Points& hV, const Tets& hT, const Tris& hF,
               const Eigen::VectorXi& heart_to_halo, const ImproveOptions& o) {
  // Points: the halo's, then the heart points that are not on the halo boundary.
  std::vector<Point> points;
  for (long v = 0; v < halo.V.rows(); ++v) points.emplace_back(halo.V(v, 0), halo.V(v, 1), halo.V(v, 2));
  std::vector<int> hid(size_t(hV.rows()));
  for (long v = 0; v < hV.rows(); ++v) {
    if (heart_to_halo(v) >= 0) hid[size_t(v)] = heart_to_halo(v);
    else hid[size_t(v)] = int(points.size()), points.emplace_back(hV(v, 0), hV(v, 1), hV(v, 2));
  }
  std::vector<std::array<int, 5>> cells;
  for (long t = 0; t < halo.T.rows(); ++t) cells.push_back({halo.T(t, 0), halo.T(t, 1), halo.T(t, 2), halo.T(t, 3), 1});
  for (long t = 0; t < hT.rows(); ++t)
    cells.push_back({hid[size_t(hT(t, 0))], hid[size_t(hT(t, 1))], hid[size_t(hT(t, 2))], hid[size_t(hT(t, 3))], 0});
  Tr tr;
  std::vector<Tr::Vertex_handle> handles;
  const std::map<std::array<int, 3>, Tr::Cell::Surface_patch_index> no_facets;
  if (!CGAL::build_triangulation<Tr, true>(tr, points, cells, no_facets, handles, false, false))
    throw AlgorithmError("CGAL could not build a triangulation from the halo and heart tets");
  // Sizing: blend of the heart and sphere sizes by the distances to both.
  std::vector<Triangle> tris;
  for (long f = 0; f < hF.rows(); ++f) {
    auto p = [&](int k) { return Point(hV(hF(f, k), 0), hV(hF(f, k), 1), hV(hF(f, k), 2)); };
    tris.emplace_back(p(0), p(1), p(2));
  }
  Tree tree(tris.begin(), tris.end());
  tree.accelerate_distance_queries();
  const Point c(o.centre.x(), o.centre.y(), o.centre.z());
  auto sizing = [&](const Point& p) {
    const double dh = std::sqrt(tree.squared_distance(p));
    const double ds = std::max(0.0, o.radius - std::sqrt(CGAL::squared_distance(p, c)));
    if (dh + ds <= 0) return o.h_heart;
    return (o.h_heart * ds + o.h_sphere * dh) / (dh + ds);
  };
  auto selected = [](Tr::Cell_handle ch) { return ch->subdomain_index() == 1; };
  CGAL::tetrahedral_isotropic_remeshing(tr, sizing,
      CGAL::parameters::remesh_boundaries(false).number_of_iterations(std::size_t(o.iterations)).cell_is_selected_map(selected));
  // Back to ids: fixed points by exact coordinates, the others new.
  std::map<std::array<double, 3>, int> fixed;
  for (int v = 0; v < n_fixed; ++v) fixed[{halo.V(v, 0), halo.V(v, 1), halo.V(v, 2)}] = v;
  std::map<Tr::Vertex_handle, int> id;
  RegionMesh out;
  std::vector<std::array<double, 3>> extra;
  std::vector<std::array<int, 4>> tets;
  for (auto ch = tr.finite_cells_begin(); ch != tr.finite_cells_end(); ++ch) {
    if (ch->subdomain_index() != 1) continue;
    std::array<int, 4> t{};
    for (int k = 0; k < 4; ++k) {
      const auto vh = ch->vertex(k);
      auto it = id.find(vh);
      if (it == id.end()) {
        const Point& p = vh->point();
        const std::array<double, 3> xyz{p.x(), p.y(), p.z()};
        auto f = fixed.find(xyz);
        int i;
        if (f != fixed.end()) i = f->second;
        else i = n_fixed + int(extra.size()), extra.push_back(xyz);
        it = id.emplace(vh, i).first;
      }
      t[size_t(k)] = it->second;
    }
    tets.push_back(t);
  }
  out.V.resize(n_fixed + long(extra.size()), 3);
  out.V.topRows(n_fixed) = halo.V.topRows(n_fixed);
  for (size_t k = 0; k < extra.size(); ++k)
    for (int d = 0; d < 3; ++d) out.V(n_fixed + long(k), d) = extra[k][size_t(d)];
  out.T.resize(long(tets.size()), 4);
  for (size_t t = 0; t < tets.size(); ++t)
    for (int k = 0; k < 4; ++k) out.T(long(t), k) = tets[t][size_t(k)];
  return out;
}
} // namespace

RegionMesh improve_halo(const RegionMesh& halo, int n_fixed, const Tris& boundary,
                        const Points& heart_V, const Tets& heart_T, const Tris& heart_F,
                        const Eigen::VectorXi& heart_to_halo, const ImproveOptions& options) {
  RegionMesh m = unpack(run_bounded("cgal remeshing", options.seconds, [&] {
    return pack(run(halo, n_fixed, heart_V, heart_T, heart_F, heart_to_halo, options));
  }));
  canonicalize(m, n_fixed);
  const std::string bad = check_region(m, boundary, halo.V.topRows(n_fixed));
  if (!bad.empty()) throw AlgorithmError("cgal result does not conform to the boundary: " + bad);
  return m;
}

} // namespace ecgtwin
