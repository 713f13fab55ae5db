#include "remesh/halo.h"

#include "geometry/axes.h"
#include "geometry/boundary.h"
#include "core/errors.h"
#include "geometry/mesh_quality.h"
#include "geometry/submesh.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <utility>

namespace ecgtwin::remesh {

namespace {
std::string fmt(const char* f, double a, double b = 0, double c = 0, double d = 0) {
  char s[400];
  std::snprintf(s, sizeof s, f, a, b, c, d);
  return s;
}
} // namespace

HaloOptionError::HaloOptionError(const std::string& f, const std::string& r)
    : UsageError("halo: HaloOptions::" + f + " must be " + r), field(f), requirement(r) {}

namespace {
void check_options(const HaloOptions& o) {
  const std::pair<const char*, double> values[] = {{"radius", o.radius}, {"max_translation", o.max_translation},
      {"max_rotation", o.max_rotation}, {"max_scale", o.max_scale}, {"margin", o.margin}, {"clearance", o.clearance},
      {"carve.min_wedge", o.carve.min_wedge}};
  for (const auto& [field, v] : values)
    if (!std::isfinite(v)) throw HaloOptionError(field, "a finite number");
  if (o.max_translation < 0) throw HaloOptionError("max_translation", ">= 0");
  if (o.max_rotation < 0 || o.max_rotation > 180) throw HaloOptionError("max_rotation", "in [0, 180]");
  if (o.max_scale < 1) throw HaloOptionError("max_scale", ">= 1");
  if (o.margin < 0) throw HaloOptionError("margin", ">= 0");
  if (o.radius < 0) throw HaloOptionError("radius", ">= 0");
  if (o.carve.min_wedge < 0 || o.carve.min_wedge >= 180) throw HaloOptionError("carve.min_wedge", "in [0, 180)");
}
} // namespace

namespace {
// The model's cells: heart or kept (tags of the table and options; p.halo_tag, p.kept_tags set).
struct CellKinds {
  std::vector<int> heart_tags;
  std::vector<char> is_heart, kept;
};

CellKinds classify_cells(const TetMesh& model, const TagTable& table, const HaloOptions& o, HaloParts& p) {
  const std::vector<int> halo_tags = table.of("halo");
  if (halo_tags.empty()) throw UsageError("halo: the tag table has no \"halo\" tissue");
  p.halo_tag = halo_tags.front();
  CellKinds k;
  k.heart_tags = table.of(heart_tissues());
  p.kept_tags = o.keep_tissues.empty() ? std::vector<int>{} : resolve_tags(o.keep_tissues, table);
  for (int t : p.kept_tags)
    if (std::binary_search(k.heart_tags.begin(), k.heart_tags.end(), t)) throw HaloOptionError("keep_tissues", "free of heart tissues (tag " + std::to_string(t) + " is one)");
  const long nt = model.T.rows();
  k.is_heart.assign(size_t(nt), 0), k.kept.assign(size_t(nt), 0);
  for (long t = 0; t < nt; ++t) {
    if (model.tag(t) == p.halo_tag) throw UsageError("halo: the model already has halo cells (tag " + std::to_string(p.halo_tag) + ")");
    k.is_heart[size_t(t)] = std::binary_search(k.heart_tags.begin(), k.heart_tags.end(), model.tag(t));
    k.kept[size_t(t)] = std::binary_search(p.kept_tags.begin(), p.kept_tags.end(), model.tag(t));
  }
  return k;
}

// The ball: centre c, the heart's extent and LV offset, the clearance and the radius with
// the sentence saying how it was chosen (p.ball, p.why, ...).
void choose_ball(const TetMesh& model, const TagTable& table, const HaloOptions& o, const std::vector<int>& heart_tags,
                 const TetMesh& heart, const Tris& hF, HaloParts& p) {
  const Eigen::Vector3d c = solid_moments(model, heart_tags).centroid;
  for (long v = 0; v < heart.V.rows(); ++v) p.heart_radius = std::max(p.heart_radius, (heart.V.row(v).transpose() - c).norm());
  const std::vector<int> lv = table.of("lv_blood");
  bool has_lv = false;
  for (long t = 0; t < model.T.rows() && !has_lv; ++t) has_lv = std::binary_search(lv.begin(), lv.end(), model.tag(t));
  p.lv_offset = has_lv ? (solid_moments(model, lv).centroid - c).norm() : 0.0;
  p.clearance = o.clearance >= 0 ? o.clearance : 2 * mean_edge_length(heart.V, hF);
  const double s = o.max_scale, th = o.max_rotation * M_PI / 180;
  p.needed_radius = s * p.heart_radius + o.max_translation + 2 * std::sin(th / 2) * s * p.lv_offset;
  double R = o.radius;
  if (R > 0) {
    p.why = fmt("given (%.3f mm); the study bound would need %.3f mm", R, p.needed_radius + p.clearance + o.margin);
  } else {
    R = p.needed_radius + p.clearance + o.margin;
    p.why = fmt("scale %.3f x heart extent %.3f mm + translation %.3f mm", s, p.heart_radius, o.max_translation) +
            fmt(" + rotation chord 2 sin(%.3g deg / 2) x scale x LV offset %.3f mm = %.3f mm", o.max_rotation, p.lv_offset, p.needed_radius) +
            fmt(", + clearance %.3f mm + margin %.3f mm: a bound on every point of the moved heart", p.clearance, o.margin);
  }
  p.ball = {c, R};
}

// The carve: cells with a point in the ball, not heart, not kept; then cleaned. (So the
// halo boundary lies outside the ball, up to the sagitta of its triangles, wherever no
// kept tissue and no model boundary clips it.) Returns the region flags.
std::vector<char> carve_region(const TetMesh& model, const CellKinds& k, const HaloOptions& o, HaloParts& p) {
  const long nt = model.T.rows();
  std::vector<char> region(size_t(nt), 0), addable(size_t(nt), 0);
  for (long t = 0; t < nt; ++t) {
    bool in = false;
    for (int q = 0; q < 4 && !in; ++q) in = (model.V.row(model.T(t, q)).transpose() - p.ball.centre).norm() < p.ball.radius;
    addable[size_t(t)] = !k.is_heart[size_t(t)] && !k.kept[size_t(t)];
    region[size_t(t)] = k.is_heart[size_t(t)] || (addable[size_t(t)] && in);
  }
  p.carve = clean_region(model, region, k.is_heart, addable, o.carve);
  return region;
}

// The tissues that become halo tissue (p.cut, p.halo_cells).
void count_cut(const TetMesh& model, const TagTable& table, const std::vector<char>& region, const std::vector<char>& is_heart, HaloParts& p) {
  for (long t = 0; t < model.T.rows(); ++t) {
    if (!region[size_t(t)] || is_heart[size_t(t)]) continue;
    const double vol = tet_signed_volume(model.V.row(model.T(t, 0)), model.V.row(model.T(t, 1)), model.V.row(model.T(t, 2)), model.V.row(model.T(t, 3)));
    auto it = std::find_if(p.cut.begin(), p.cut.end(), [&](const HaloCut& h) { return h.tag == model.tag(t); });
    if (it == p.cut.end()) p.cut.push_back({model.tag(t), table.name_of(model.tag(t)), 0, 0}), it = p.cut.end() - 1;
    it->cells += 1, it->volume += std::abs(vol), ++p.halo_cells;
  }
  std::sort(p.cut.begin(), p.cut.end(), [](const HaloCut& a, const HaloCut& b) { return a.tag < b.tag; });
}

// The halo boundary: faces between the region and the outer part, oriented out of the
// region, in outer point ids (p.boundary, p.boundary_points, p.boundary_edge).
void make_boundary(const TetMesh& model, const std::vector<char>& region, const Submesh& outer, HaloParts& p) {
  const long nt = model.T.rows();
  Eigen::VectorXi to_outer = Eigen::VectorXi::Constant(model.V.rows(), -1);
  for (long v = 0; v < outer.point_parent.size(); ++v) to_outer(outer.point_parent(v)) = int(v);
  TetMesh marks;
  marks.V = model.V, marks.T = model.T, marks.tag.resize(nt);
  for (long t = 0; t < nt; ++t) marks.tag(t) = region[size_t(t)] ? 1 : 0;
  const Boundary J = interface_between(marks, {1}, {0});
  std::vector<int> pts;
  for (long f = 0; f < J.F.rows(); ++f)
    for (int k = 0; k < 3; ++k) pts.push_back(to_outer(J.F(f, k)));
  std::sort(pts.begin(), pts.end());
  pts.erase(std::unique(pts.begin(), pts.end()), pts.end());
  std::vector<int> local(size_t(outer.mesh.V.rows()), -1);
  p.boundary.V.resize(long(pts.size()), 3);
  p.boundary_points.resize(long(pts.size()));
  DataArray ids(long(pts.size()), 1);
  for (size_t i = 0; i < pts.size(); ++i) {
    local[size_t(pts[i])] = int(i), p.boundary_points(long(i)) = pts[i], ids(long(i), 0) = pts[i];
    p.boundary.V.row(long(i)) = outer.mesh.V.row(pts[i]);
  }
  p.boundary.point_data["outer_id"] = ids;
  p.boundary.F.resize(J.F.rows(), 3);
  for (long f = 0; f < J.F.rows(); ++f)
    for (int k = 0; k < 3; ++k) p.boundary.F(f, k) = local[size_t(to_outer(J.F(f, k)))];
  p.boundary_edge = mean_edge_length(p.boundary.V, p.boundary.F);
  const SurfaceCheck bc = check_surface(p.boundary.V, p.boundary.F, 1);
  if (!bc.closed()) throw AlgorithmError("halo: the halo boundary is not a closed manifold surface after cleaning");
}
} // namespace

HaloParts carve_halo(const TetMesh& model, const TagTable& table, const HaloOptions& o) {
  check_options(o);
  HaloParts p;
  const CellKinds k = classify_cells(model, table, o, p);
  Submesh heart = extract_cells(model, k.is_heart);
  const Tris hF = heart_surface(heart.mesh, table);
  choose_ball(model, table, o, k.heart_tags, heart.mesh, hF, p);
  const std::vector<char> region = carve_region(model, k, o, p);
  count_cut(model, table, region, k.is_heart, p);
  // Outer: the model's cells outside the region, unchanged.
  std::vector<char> keep(size_t(model.T.rows()), 0);
  for (long t = 0; t < model.T.rows(); ++t) keep[size_t(t)] = !region[size_t(t)];
  Submesh outer = extract_cells(model, keep);
  make_boundary(model, region, outer, p);
  // The unmoved heart must be inside and clear of the boundary.
  const ObstacleTree tree(p.boundary, TagTable{});
  p.reference = inside_clearance(tree, heart.mesh.V, hF);
  require_clearance(p.reference, p.clearance, "halo");
  p.outer = std::move(outer.mesh);
  p.outer_point_parent = outer.point_parent;
  p.outer_cell_parent = outer.cell_parent;
  p.heart = std::move(heart.mesh);
  p.heart_point_parent = heart.point_parent;
  p.heart_cell_parent = heart.cell_parent;
  return p;
}

} // namespace ecgtwin::remesh
