#include "remesh/remesh.h"

#include "geometry/clearance.h"
#include "geometry/errors.h"

#include <chrono>

namespace ecgtwin {

namespace {
RemeshCandidate named(const std::string& name, long tets = 0, double min_dihedral = 0, double seconds = 0) {
  RemeshCandidate c;
  c.name = name, c.tets = tets, c.min_dihedral = min_dihedral, c.seconds = seconds;
  return c;
}

double since(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}

// Concatenates two meshes' arrays; an array missing on one side is zero there.
void merge_arrays(DataArrays& out, const DataArrays& a, long na, const DataArrays& b, long nb) {
  for (const auto* side : {&a, &b})
    for (const auto& [name, arr] : *side) {
      if (out.count(name)) continue;
      const auto ia = a.find(name), ib = b.find(name);
      const long cols = arr.cols();
      if ((ia != a.end() && ia->second.cols() != cols) || (ib != b.end() && ib->second.cols() != cols))
        throw UsageError("remesh: data array \"" + name + "\" has different component counts in the outer part and the heart");
      DataArray m = DataArray::Zero(na + nb, cols);
      if (ia != a.end()) m.topRows(na) = ia->second;
      if (ib != b.end()) m.bottomRows(nb) = ib->second;
      out[name] = m;
    }
}

// Appends points and tets (ids into the extended point array) with tag `tag` to `m`;
// fibres/sheets (if m has them) and every cell/point data array are extended with zeros.
void append_region(TetMesh& m, const Points& new_points, const Tets& new_tets, int tag) {
  const long nv = m.V.rows(), nt = m.T.rows();
  Points V(nv + new_points.rows(), 3);
  V << m.V, new_points;
  m.V = V;
  Tets T(nt + new_tets.rows(), 4);
  T << m.T, new_tets;
  m.T = T;
  Eigen::VectorXi tg(nt + new_tets.rows());
  tg << m.tag, Eigen::VectorXi::Constant(new_tets.rows(), tag);
  m.tag = tg;
  for (Vectors* f : {&m.fibre, &m.sheet})
    if (f->rows() == nt) f->conservativeResize(nt + new_tets.rows(), 3), f->bottomRows(new_tets.rows()).setZero();
  for (auto& [name, a] : m.point_data) a.conservativeResize(V.rows(), a.cols()), a.bottomRows(new_points.rows()).setZero();
  for (auto& [name, a] : m.cell_data) a.conservativeResize(T.rows(), a.cols()), a.bottomRows(new_tets.rows()).setZero();
}

Vectors merge_vectors(const Vectors& a, long na, const Vectors& b, long nb) {
  if (a.rows() == 0 && b.rows() == 0) return {};
  Vectors v = Vectors::Zero(na + nb, 3);
  if (a.rows() == na) v.topRows(na) = a;
  if (b.rows() == nb) v.bottomRows(nb) = b;
  return v;
}
} // namespace

TetMesh remesh_variant(const HaloDir& halo, const TetMesh& heart, const TagTable& table,
                       const RemeshOptions& o, RemeshReport& r) {
  const auto t0 = std::chrono::steady_clock::now();
  if (heart.T.rows() != halo.heart.T.rows() || heart.V.rows() != halo.heart.V.rows() || heart.T != halo.heart.T)
    throw UsageError("remesh: the moved heart does not have the connectivity of the halo's heart.vtu (" +
                     std::to_string(heart.V.rows()) + " points, " + std::to_string(heart.T.rows()) + " tets vs " +
                     std::to_string(halo.heart.V.rows()) + ", " + std::to_string(halo.heart.T.rows()) + ")");
  const Tris hF = heart_surface(heart, table);
  r.minimum_clearance = o.clearance >= 0 ? o.clearance : halo.clearance;
  {
    const ObstacleTree tree(halo.boundary, TagTable{});
    r.clearance = inside_clearance(tree, heart.V, hF);
  }
  require_clearance(r.clearance, r.minimum_clearance, "remesh");
  // Boundary points: the halo boundary's (outer ids), then the heart surface's (heart ids).
  const long ns = halo.boundary_points.size();
  std::vector<int> heart_local(size_t(heart.V.rows()), -1);
  std::vector<int> hpts;
  for (long f = 0; f < hF.rows(); ++f)
    for (int k = 0; k < 3; ++k)
      if (heart_local[size_t(hF(f, k))] < 0) heart_local[size_t(hF(f, k))] = 0, hpts.push_back(hF(f, k));
  std::sort(hpts.begin(), hpts.end());
  const long nh = long(hpts.size()), nb = ns + nh;
  Points P(nb, 3);
  std::vector<int> outer_local(size_t(halo.outer.V.rows()), -1);
  for (long i = 0; i < ns; ++i) outer_local[size_t(halo.boundary_points(i))] = int(i), P.row(i) = halo.outer.V.row(halo.boundary_points(i));
  for (long i = 0; i < nh; ++i) heart_local[size_t(hpts[size_t(i)])] = int(ns + i), P.row(ns + i) = heart.V.row(hpts[size_t(i)]);
  Tris SF = halo.boundary.F, HF(hF.rows(), 3);
  for (long f = 0; f < HF.rows(); ++f)
    for (int k = 0; k < 3; ++k) HF(f, k) = heart_local[size_t(hF(f, k))];
  Tris boundary(SF.rows() + HF.rows(), 3);
  boundary << SF, HF;
  // Gmsh; below the goal, CGAL on it; still below, the other Gmsh algorithm. The best
  // minimum dihedral angle wins.
  auto alg_name = [](int a) { return std::string(a == 10 ? "hxt" : a == 1 ? "delaunay" : "algorithm " + std::to_string(a)); };
  auto t = std::chrono::steady_clock::now();
  // The optimiser on a candidate mesh (in place, with its name and minimum angle), kept if
  // it does not lower the minimum dihedral angle (it cannot, by construction).
  auto optimize = [&](RegionMesh& mesh, double& min_deg, std::string& name) {
    if (!(o.optimize.target_deg > 0)) return;
    const auto t1 = std::chrono::steady_clock::now();
    RemeshCandidate cand = named(name + " + optimize");
    cand.optimized = true;
    try {
      RegionMesh x = optimize_halo(mesh, int(nb), boundary, o.optimize, o.optimize_seconds, cand.optimizer);
      const QualitySummary q = summarize_quality(tet_quality(x.V, x.T));
      cand.tets = x.T.rows(), cand.min_dihedral = q.min_dihedral;
      if (q.min_dihedral >= min_deg) mesh = std::move(x), min_deg = q.min_dihedral, name = cand.name;
    } catch (const AlgorithmError& e) {
      cand.note = e.what();
    }
    cand.seconds = since(t1);
    r.seconds_optimize += since(t1);
    r.candidates.push_back(cand);
  };
  RegionMesh g = fill_region(P, SF, {HF}, o.fill);
  r.seconds_gmsh = since(t);
  r.gmsh_tets = g.T.rows();
  r.gmsh = summarize_quality(tet_quality(g.V, g.T));
  r.candidates.push_back(named("gmsh " + alg_name(o.fill.algorithm), g.T.rows(), r.gmsh.min_dihedral, r.seconds_gmsh));
  RegionMesh best = g;
  double best_min = r.gmsh.min_dihedral;
  r.method = r.candidates.back().name;
  if (o.iterations > 0) {
    t = std::chrono::steady_clock::now();
    ImproveOptions io;
    io.iterations = o.iterations, io.seconds = o.cgal_seconds;
    io.h_heart = mean_edge_length(heart.V, hF);
    io.h_outer = halo.boundary_edge > 0 ? halo.boundary_edge : mean_edge_length(halo.boundary.V, halo.boundary.F);
    Eigen::VectorXi heart_to_halo(heart.V.rows()), outer_to_halo(halo.outer.V.rows());
    for (long v = 0; v < heart.V.rows(); ++v) heart_to_halo(v) = heart_local[size_t(v)];
    for (long v = 0; v < halo.outer.V.rows(); ++v) outer_to_halo(v) = outer_local[size_t(v)];
    const std::vector<Shell> shells{make_shell(halo.outer.V, halo.outer.T, outer_to_halo, halo.boundary_triangles, std::max(1, o.outer_rings)),
                                    make_shell(heart.V, heart.T, heart_to_halo, hF, o.heart_rings)};
    RemeshCandidate cand = named(r.method + " + cgal");
    try {
      RegionMesh c = improve_halo(best, int(nb), boundary, HF, SF, shells, io);
      const QualitySummary q = summarize_quality(tet_quality(c.V, c.T));
      cand.tets = c.T.rows(), cand.min_dihedral = q.min_dihedral;
      if (q.min_dihedral >= best_min) best = std::move(c), best_min = q.min_dihedral, r.method = cand.name;
    } catch (const AlgorithmError& e) {
      cand.note = e.what();
    }
    r.seconds_cgal = cand.seconds = since(t);
    r.candidates.push_back(cand);
  }
  optimize(best, best_min, r.method);
  if (best_min < o.min_dihedral_goal) {
    t = std::chrono::steady_clock::now();
    FillOptions other = o.fill;
    other.algorithm = o.fill.algorithm == 10 ? 1 : 10;
    RemeshCandidate cand = named("gmsh " + alg_name(other.algorithm));
    RegionMesh h;
    try {
      h = fill_region(P, SF, {HF}, other);
      const QualitySummary q = summarize_quality(tet_quality(h.V, h.T));
      cand.tets = h.T.rows(), cand.min_dihedral = q.min_dihedral;
    } catch (const AlgorithmError& e) {
      cand.note = e.what();
    }
    cand.seconds = since(t);
    r.candidates.push_back(cand);
    if (cand.note.empty()) {
      double h_min = cand.min_dihedral;
      std::string h_name = cand.name;
      optimize(h, h_min, h_name);
      if (h_min > best_min) best = std::move(h), best_min = h_min, r.method = h_name;
    }
  }
  if (best_min < o.min_dihedral) {
    std::string tried;
    for (const auto& c : r.candidates) tried += (tried.empty() ? "" : ", ") + c.name + " " + std::to_string(c.min_dihedral);
    throw AlgorithmError("remesh: the best halo mesh has a minimum dihedral angle of " + std::to_string(best_min) +
                         " deg, below --min-dihedral " + std::to_string(o.min_dihedral) + " deg (tried: " + tried +
                         "); nothing written");
  }
  // Assemble.
  const long no = halo.outer.V.rows(), nho = heart.V.rows(), nto = halo.outer.T.rows(), nth = heart.T.rows();
  TetMesh m;
  m.V.resize(no + nho, 3);
  m.V << halo.outer.V, heart.V;
  m.T.resize(nto + nth, 4);
  m.T << halo.outer.T, (heart.T.array() + int(no)).matrix();
  m.tag.resize(nto + nth);
  m.tag << halo.outer.tag, heart.tag;
  m.fibre = merge_vectors(halo.outer.fibre, nto, heart.fibre, nth);
  m.sheet = merge_vectors(halo.outer.sheet, nto, heart.sheet, nth);
  merge_arrays(m.point_data, halo.outer.point_data, no, heart.point_data, nho);
  merge_arrays(m.cell_data, halo.outer.cell_data, nto, heart.cell_data, nth);
  std::vector<int> id(size_t(best.V.rows()));
  for (long i = 0; i < ns; ++i) id[size_t(i)] = halo.boundary_points(i);
  for (long i = 0; i < nh; ++i) id[size_t(ns + i)] = int(no) + hpts[size_t(i)];
  for (long i = nb; i < best.V.rows(); ++i) id[size_t(i)] = int(no + nho + i - nb);
  Tets HT(best.T.rows(), 4);
  for (long e = 0; e < best.T.rows(); ++e)
    for (int k = 0; k < 4; ++k) HT(e, k) = id[size_t(best.T(e, k))];
  append_region(m, best.V.bottomRows(best.V.rows() - nb), HT, halo.halo_tag);
  r.final = summarize_quality(tet_quality(best.V, best.T));
  r.halo_tets = best.T.rows(), r.halo_points = best.V.rows() - nb;
  r.outer_points = no, r.heart_points = nho, r.outer_tets = nto, r.heart_tets = nth;
  r.seconds_total = since(t0);
  return m;
}

nlohmann::ordered_json quality_summary_json(const QualitySummary& s) {
  nlohmann::ordered_json j;
  j["tets"] = s.tets;
  j["min_dihedral_deg"] = s.min_dihedral;
  j["max_dihedral_deg"] = s.max_dihedral;
  j["min_volume_mm3"] = s.min_volume;
  j["max_volume_mm3"] = s.max_volume;
  j["total_volume_mm3"] = s.total_volume;
  j["radius_edge_max"] = s.radius_edge_max;
  nlohmann::ordered_json p;
  for (size_t i = 0; i < s.percentiles.size() && i < s.radius_edge_percentiles.size(); ++i)
    p["p" + std::to_string(int(s.percentiles[i]))] = s.radius_edge_percentiles[i];
  j["radius_edge_percentiles"] = p;
  j["min_dihedral_histogram"] = {{"bin_deg", s.min_dihedral_histogram.empty() ? 0.0 : 180.0 / double(s.min_dihedral_histogram.size())},
                                 {"counts", s.min_dihedral_histogram}};
  return j;
}

nlohmann::ordered_json report_json(const RemeshReport& r) {
  const auto q = quality_summary_json;
  nlohmann::ordered_json j;
  j["units"] = {{"length", "mm"}, {"volume", "mm^3"}, {"angle", "deg"}, {"time", "s"}};
  j["method"] = r.method;
  nlohmann::ordered_json cands = nlohmann::ordered_json::array();
  for (const auto& c : r.candidates) {
    nlohmann::ordered_json e{{"name", c.name}, {"tets", c.tets}, {"min_dihedral_deg", c.min_dihedral}, {"seconds", c.seconds}};
    if (!c.note.empty()) e["failed"] = c.note;
    if (c.optimized) {
      const OptimizeReport& p = c.optimizer;
      e["optimizer"] = {{"min_dihedral_before_deg", p.before_min_deg}, {"min_dihedral_after_deg", p.after_min_deg},
                        {"below_target_before", p.below_target_before}, {"below_target_after", p.below_target_after},
                        {"flips23", p.flips23}, {"flips32", p.flips32}, {"edge_removals", p.edge_removals},
                        {"smooths", p.smooths}, {"insertions", p.insertions}, {"passes", p.passes}, {"seconds", p.seconds}};
    }
    cands.push_back(e);
  }
  j["candidates"] = cands;
  j["clearance"] = {{"distance", r.clearance.distance}, {"minimum", r.minimum_clearance},
                    {"heart_point", {r.clearance.heart_point.x(), r.clearance.heart_point.y(), r.clearance.heart_point.z()}}};
  j["halo"] = q(r.final);
  j["gmsh"] = q(r.gmsh);
  j["layout"] = {{"points", {{"outer", {0, r.outer_points}}, {"heart", {r.outer_points, r.outer_points + r.heart_points}},
                             {"halo", {r.outer_points + r.heart_points, r.outer_points + r.heart_points + r.halo_points}}}},
                 {"cells", {{"outer", {0, r.outer_tets}}, {"heart", {r.outer_tets, r.outer_tets + r.heart_tets}},
                            {"halo", {r.outer_tets + r.heart_tets, r.outer_tets + r.heart_tets + r.halo_tets}}}}};
  j["seconds"] = {{"gmsh", r.seconds_gmsh}, {"cgal", r.seconds_cgal}, {"optimize", r.seconds_optimize}, {"total", r.seconds_total}};
  return j;
}

} // namespace ecgtwin
