#include "remesh/halo.h"

#include "geometry/axes.h"
#include "geometry/boundary.h"
#include "geometry/errors.h"
#include "geometry/submesh.h"
#include "remesh/sphere.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace ecgtwin {

namespace {
std::string fmt(const char* f, double a, double b = 0, double c = 0, double d = 0) {
  char s[400];
  std::snprintf(s, sizeof s, f, a, b, c, d);
  return s;
}
} // namespace

HaloParts carve_halo(const TetMesh& model, const TagTable& table, const HaloOptions& o) {
  for (double v : {o.radius, o.max_translation, o.max_rotation, o.max_scale, o.margin, o.clearance, o.gap})
    if (!std::isfinite(v)) throw UsageError("halo: options must be finite numbers");
  if (o.max_translation < 0 || o.max_rotation < 0 || o.max_rotation > 180 || o.max_scale < 1 || o.margin < 0 || o.gap <= 0 || o.radius < 0)
    throw UsageError("halo: need --max-translation >= 0, 0 <= --max-rotation <= 180, --max-scale >= 1, --margin >= 0, --gap > 0, --radius >= 0");
  HaloParts p;
  const std::vector<int> halo_tags = table.of("halo");
  if (halo_tags.empty()) throw UsageError("halo: the tag table has no \"halo\" tissue");
  p.halo_tag = halo_tags.front();
  const std::vector<int> heart_tags = table.of(heart_tissues());
  const long nt = model.T.rows();
  std::vector<char> is_heart(size_t(nt), 0);
  for (long t = 0; t < nt; ++t) is_heart[size_t(t)] = std::binary_search(heart_tags.begin(), heart_tags.end(), model.tag(t));
  for (long t = 0; t < nt; ++t)
    if (model.tag(t) == p.halo_tag) throw UsageError("halo: the model already has halo cells (tag " + std::to_string(p.halo_tag) + ")");
  Submesh heart = extract_cells(model, is_heart);
  const SolidMoments hm = solid_moments(model, heart_tags);
  const Eigen::Vector3d c = hm.centroid;
  for (long v = 0; v < heart.mesh.V.rows(); ++v) p.heart_radius = std::max(p.heart_radius, (heart.mesh.V.row(v).transpose() - c).norm());
  const std::vector<int> lv = table.of("lv_blood");
  bool has_lv = false;
  for (long t = 0; t < nt && !has_lv; ++t) has_lv = std::binary_search(lv.begin(), lv.end(), model.tag(t));
  p.lv_offset = has_lv ? (solid_moments(model, lv).centroid - c).norm() : 0.0;
  const Tris hF = heart_surface(heart.mesh, table);
  p.clearance = o.clearance >= 0 ? o.clearance : 2 * mean_edge_length(heart.mesh.V, hF);
  const double s = o.max_scale, th = o.max_rotation * M_PI / 180;
  p.needed_radius = s * p.heart_radius + o.max_translation + 2 * std::sin(th / 2) * s * p.lv_offset;
  double R = o.radius;
  if (R > 0) {
    p.why = fmt("given (--radius %.3f mm); the study bound would need %.3f mm", R, p.needed_radius + p.clearance + o.margin);
  } else {
    R = p.needed_radius + p.clearance + o.margin;
    p.why = fmt("scale %.3f x heart extent %.3f mm + translation %.3f mm", s, p.heart_radius, o.max_translation) +
            fmt(" + rotation chord 2 sin(%.3g deg / 2) x scale x LV offset %.3f mm = %.3f mm", o.max_rotation, p.lv_offset, p.needed_radius) +
            fmt(", + clearance %.3f mm + margin %.3f mm", p.clearance, o.margin);
  }
  // The sphere's edge: the median edge of the non-heart cells around radius R.
  std::vector<double> edges;
  for (int pass = 0; pass < 2 && edges.empty(); ++pass)
    for (long t = 0; t < nt; ++t) {
      if (is_heart[size_t(t)]) continue;
      Eigen::Vector3d g = Eigen::Vector3d::Zero();
      for (int k = 0; k < 4; ++k) g += model.V.row(model.T(t, k)).transpose() / 4;
      const double d = (g - c).norm();
      if (pass == 0 && (d < R || d > 1.5 * R)) continue;
      edges.push_back((model.V.row(model.T(t, 0)) - model.V.row(model.T(t, 1))).norm());
    }
  if (edges.empty()) throw AlgorithmError("halo: the model has no cell outside the heart");
  std::nth_element(edges.begin(), edges.begin() + long(edges.size() / 2), edges.end());
  const double h_torso = edges[edges.size() / 2];
  // The sphere's edge: the torso's, but not coarser than half the heart-to-sphere gap
  // (nor finer than the heart's edges), so that the halo can grade between them.
  const double h_heart = mean_edge_length(heart.mesh.V, hF);
  const double h_target = std::min(h_torso, std::max(h_heart, 0.5 * (R - p.heart_radius)));
  const int level = icosphere_level(R, h_target);
  SurfaceMesh S = icosphere(c, R, level);
  // A chosen radius is the inscribed one: the triangles' planes lie inside the vertices.
  if (o.radius <= 0) R *= R / inscribed_radius(S.V, S.F, c), S = icosphere(c, R, level);
  p.vertex_radius = R;
  p.sphere = {c, inscribed_radius(S.V, S.F, c)};
  p.sphere_edge = mean_edge_length(S.V, S.F);
  if (p.heart_radius + p.clearance > p.sphere.radius)
    throw AlgorithmError(fmt("halo: the heart (extent %.3f mm from its centre) is within the clearance %.3f mm of the sphere (inscribed radius %.3f mm)",
                             p.heart_radius, p.clearance, p.sphere.radius));
  p.carve_radius = R + o.gap * p.sphere_edge;
  // Cut: heart cells and every non-heart cell with a vertex inside the carve radius.
  std::vector<char> cut(size_t(nt), 0), keep(size_t(nt), 0);
  for (long t = 0; t < nt; ++t) {
    bool in = is_heart[size_t(t)];
    for (int k = 0; k < 4 && !in; ++k) in = (model.V.row(model.T(t, k)).transpose() - c).norm() < p.carve_radius;
    cut[size_t(t)] = in, keep[size_t(t)] = !in;
  }
  TetMesh marks;
  marks.V = model.V, marks.T = model.T, marks.tag.resize(nt);
  for (long t = 0; t < nt; ++t) marks.tag(t) = cut[size_t(t)] ? 1 : 0;
  // The cut must stay inside the model: no cut cell on the model's outer boundary. The
  // radius that would fit: the cells on that boundary must keep all vertices beyond the cut.
  auto require_inside = [&] {
    const Boundary all = boundary_of(marks, {0, 1});
    double fit = 1e300;
    bool reaches = false;
    for (long f = 0; f < all.F.rows(); ++f) {
      const long t = all.tet(f);
      if (cut[size_t(t)]) reaches = true;
      if (is_heart[size_t(t)]) continue;
      for (int k = 0; k < 4; ++k) fit = std::min(fit, (model.V.row(model.T(t, k)).transpose() - c).norm());
    }
    if (reaches)
      throw AlgorithmError(fmt("halo: the ball of radius %.3f mm (cut at %.3f mm) reaches the model's outer boundary; "
                               "the largest radius that fits is about %.3f mm (the cells on the boundary come to %.3f mm "
                               "from the centre; give a smaller --radius or --max-translation)",
                               R, p.carve_radius, fit - o.gap * p.sphere_edge, fit));
  };
  require_inside();
  // Where the interface of the kept cells is not edge-manifold, cut the kept cells at the
  // offending edges' points too (a few rounds).
  Boundary J;
  for (int round = 0;; ++round) {
    J = interface_between(marks, {0}, {1});
    const SurfaceCheck jc = check_surface(model.V, J.F, 1 << 30);
    if (jc.closed()) break;
    if (round == 8) throw AlgorithmError("halo: the carved interface is not a closed manifold surface (" + std::to_string(jc.boundary_edges.count + jc.nonmanifold_edges.count) + " bad edges); try another --radius or --gap");
    std::vector<char> bad(size_t(model.V.rows()), 0);
    for (const auto* list : {&jc.boundary_edges, &jc.nonmanifold_edges})
      for (const auto& e : list->examples)
        for (long v : e) bad[size_t(v)] = 1;
    for (long t = 0; t < nt; ++t)
      if (!cut[size_t(t)])
        for (int k = 0; k < 4; ++k)
          if (bad[size_t(model.T(t, k))]) cut[size_t(t)] = 1, keep[size_t(t)] = 0, marks.tag(t) = 1;
  }
  require_inside();
  for (long t = 0; t < nt; ++t) {
    if (!cut[size_t(t)] || is_heart[size_t(t)]) continue;
    const double vol = tet_signed_volume(model.V.row(model.T(t, 0)), model.V.row(model.T(t, 1)), model.V.row(model.T(t, 2)), model.V.row(model.T(t, 3)));
    auto it = std::find_if(p.cut.begin(), p.cut.end(), [&](const HaloCut& h) { return h.tag == model.tag(t); });
    if (it == p.cut.end()) p.cut.push_back({model.tag(t), table.name_of(model.tag(t)), 0, 0}), it = p.cut.end() - 1;
    it->cells += 1, it->volume += vol;
  }
  std::sort(p.cut.begin(), p.cut.end(), [](const HaloCut& a, const HaloCut& b) { return a.tag < b.tag; });
  // Outer: kept cells, then the layer between their inner boundary J and the sphere.
  Submesh outer = extract_cells(model, keep);
  Eigen::VectorXi to_outer = Eigen::VectorXi::Constant(model.V.rows(), -1);
  for (long v = 0; v < outer.point_parent.size(); ++v) to_outer(outer.point_parent(v)) = int(v);
  // Region points: the outer points used by J (as they are), then the sphere's points.
  std::vector<int> jpts;
  for (long f = 0; f < J.F.rows(); ++f)
    for (int k = 0; k < 3; ++k) jpts.push_back(to_outer(J.F(f, k)));
  std::sort(jpts.begin(), jpts.end());
  jpts.erase(std::unique(jpts.begin(), jpts.end()), jpts.end());
  std::vector<int> local(size_t(outer.mesh.V.rows()), -1);
  const long nj = long(jpts.size()), ns = S.V.rows();
  Points P(nj + ns, 3);
  for (long i = 0; i < nj; ++i) local[size_t(jpts[size_t(i)])] = int(i), P.row(i) = outer.mesh.V.row(jpts[size_t(i)]);
  P.bottomRows(ns) = S.V;
  Tris JF(J.F.rows(), 3), SF = S.F.array() + int(nj);
  for (long f = 0; f < J.F.rows(); ++f)
    for (int k = 0; k < 3; ++k) JF(f, k) = local[size_t(to_outer(J.F(f, k)))];
  const RegionMesh layer = fill_region(P, JF, {SF}, o.fill);
  p.layer_tets = layer.T.rows();
  p.layer_quality = summarize_quality(tet_quality(layer.V, layer.T));
  // Append: sphere points and layer interior points get new outer ids.
  const long no = outer.mesh.V.rows();
  std::vector<int> to_new(size_t(layer.V.rows()));
  for (long i = 0; i < nj; ++i) to_new[size_t(i)] = jpts[size_t(i)];
  for (long i = nj; i < layer.V.rows(); ++i) to_new[size_t(i)] = int(no + i - nj);
  Tets LT(layer.T.rows(), 4);
  for (long t = 0; t < layer.T.rows(); ++t)
    for (int k = 0; k < 4; ++k) LT(t, k) = to_new[size_t(layer.T(t, k))];
  p.outer = std::move(outer.mesh);
  append_region(p.outer, layer.V.bottomRows(layer.V.rows() - nj), LT, p.halo_tag);
  p.outer_point_parent = Eigen::VectorXi::Constant(p.outer.V.rows(), -1);
  p.outer_point_parent.head(no) = outer.point_parent;
  p.outer_cell_parent = Eigen::VectorXi::Constant(p.outer.T.rows(), -1);
  p.outer_cell_parent.head(outer.cell_parent.size()) = outer.cell_parent;
  p.sphere_points.resize(ns);
  for (long i = 0; i < ns; ++i) p.sphere_points(i) = int(no + i);
  p.sphere_triangles = S.F.array() + int(no);
  p.heart = std::move(heart.mesh);
  p.heart_point_parent = heart.point_parent;
  p.heart_cell_parent = heart.cell_parent;
  return p;
}

} // namespace ecgtwin
