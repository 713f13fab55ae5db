// The one translation unit of ecgtwin that instantiates CGAL Mesh_3 (slow to compile).
#include "anatomy/mesh_labelled_domain.h"

#include "core/errors.h"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Labeled_mesh_domain_3.h>
#include <CGAL/Mesh_complex_3_in_triangulation_3.h>
#include <CGAL/Mesh_criteria_3.h>
#include <CGAL/Mesh_triangulation_3.h>
#include <CGAL/Random.h>
#include <CGAL/make_mesh_3.h>

#include <unordered_map>

namespace ecgtwin::anatomy {
namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Domain = CGAL::Labeled_mesh_domain_3<K>;
using Tr = CGAL::Mesh_triangulation_3<Domain, CGAL::Default, CGAL::Sequential_tag>::type;
using C3t3 = CGAL::Mesh_complex_3_in_triangulation_3<Tr>;
using Criteria = CGAL::Mesh_criteria_3<Tr>;

/// CGAL sizing field (MeshDomainField_3) over a std::function.
struct SizeField {
  typedef K::FT FT;
  typedef K::Point_3 Point_3;
  typedef Domain::Index Index;
  const std::function<double(const Eigen::Vector3d&)>* f;
  FT operator()(const Point_3& p, const int, const Index&) const {
    return (*f)(Eigen::Vector3d(p.x(), p.y(), p.z()));
  }
};

TetMesh to_tet_mesh(const C3t3& c3t3) {
  std::unordered_map<Tr::Vertex_handle, int> id; // first-use order over the cells: deterministic
  std::vector<Tr::Vertex_handle> verts;
  const auto ncell = static_cast<Eigen::Index>(c3t3.number_of_cells_in_complex());
  TetMesh m;
  m.T.resize(ncell, 4);
  m.tag.resize(ncell);
  Eigen::Index c = 0;
  for (auto it = c3t3.cells_in_complex_begin(); it != c3t3.cells_in_complex_end(); ++it, ++c) {
    for (int k = 0; k < 4; ++k) {
      const auto v = it->vertex(k);
      auto [pos, fresh] = id.emplace(v, static_cast<int>(verts.size()));
      if (fresh) verts.push_back(v);
      m.T(c, k) = pos->second;
    }
    m.tag(c) = static_cast<int>(c3t3.subdomain_index(it));
  }
  m.V.resize(static_cast<Eigen::Index>(verts.size()), 3);
  for (size_t i = 0; i < verts.size(); ++i) {
    const auto& p = verts[i]->point().point();
    m.V.row(static_cast<Eigen::Index>(i)) << p.x(), p.y(), p.z();
  }
  // CGAL cells are positively oriented; enforce the mesh.h convention regardless.
  for (Eigen::Index t = 0; t < m.T.rows(); ++t) {
    const Eigen::Vector3d a = m.V.row(m.T(t, 0)), b = m.V.row(m.T(t, 1)),
                          cc = m.V.row(m.T(t, 2)), d = m.V.row(m.T(t, 3));
    if ((b - a).dot((cc - a).cross(d - a)) < 0) std::swap(m.T(t, 2), m.T(t, 3));
  }
  return m;
}

} // namespace

TetMesh mesh_labelled_domain(const std::function<int(const Eigen::Vector3d&)>& label,
                             const LabelledMeshingOptions& o) {
  namespace p = CGAL::parameters;
  CGAL::get_default_random() = CGAL::Random(o.seed);
  CGAL::Random rng(o.seed);
  auto f = [&label](const K::Point_3& q) { return label(Eigen::Vector3d(q.x(), q.y(), q.z())); };
  const K::Iso_cuboid_3 box(o.lo.x(), o.lo.y(), o.lo.z(), o.hi.x(), o.hi.y(), o.hi.z());
  Domain domain(p::function = std::function<int(const K::Point_3&)>(f), p::bounding_object = box,
                p::relative_error_bound = o.relative_error_bound, p::p_rng = &rng);
  const SizeField size{&o.size};
  Criteria criteria(p::facet_angle = o.facet_angle, p::facet_size = size,
                    p::facet_distance = o.facet_distance,
                    p::cell_radius_edge_ratio = o.radius_edge_ratio, p::cell_size = size);
  const auto lloyd = o.lloyd ? p::lloyd(p::time_limit = 0, p::max_iteration_number = 10)
                             : p::no_lloyd();
  const auto odt = o.odt ? p::odt(p::time_limit = 0, p::max_iteration_number = 10) : p::no_odt();
  const auto perturb = o.perturb ? p::perturb(p::time_limit = 0, p::sliver_bound = o.sliver_bound)
                                 : p::no_perturb();
  const auto exude = o.exude ? p::exude(p::time_limit = 0, p::sliver_bound = o.sliver_bound)
                             : p::no_exude();
  C3t3 c3t3 = CGAL::make_mesh_3<C3t3>(domain, criteria, p::no_features(), lloyd, odt, perturb, exude);
  TetMesh m = to_tet_mesh(c3t3);
  if (m.T.rows() == 0) throw AlgorithmError("CGAL Mesh_3 produced no tetrahedra (empty domain?)");
  return m;
}

} // namespace ecgtwin::anatomy
