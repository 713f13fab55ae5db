// quality.json of `ecgtwin remesh`, and the reference entry of halo.json (docs/remesh.md).
#include "remesh/remesh.h"

#include "core/atomic_file.h"
#include "core/json_file.h"

#include <filesystem>

namespace ecgtwin::remesh {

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
  j["gmsh"] = q(r.initial);
  j["layout"] = {{"points", {{"outer", {0, r.outer_points}}, {"heart", {r.outer_points, r.outer_points + r.heart_points}},
                             {"halo", {r.outer_points + r.heart_points, r.outer_points + r.heart_points + r.halo_points}}}},
                 {"cells", {{"outer", {0, r.outer_tets}}, {"heart", {r.outer_tets, r.outer_tets + r.heart_tets}},
                            {"halo", {r.outer_tets + r.heart_tets, r.outer_tets + r.heart_tets + r.halo_tets}}}}};
  if (r.morphed) {
    const MorphReport& m = r.morph;
    j["morph"] = {{"solves", m.solves}, {"steps", m.steps}, {"cg_iterations_max", m.cg_iterations}, {"fractions", m.fractions}, {"step_min_dihedral_deg", m.step_min_deg},
                  {"seconds_solve", m.seconds_solve}, {"seconds_matrix", m.seconds_matrix}, {"seconds_cg", m.seconds_cg}, {"seconds_step_optimize", m.seconds_optimize},
                  {"step_insertions", m.optimizer_insertions}, {"seconds", m.seconds}};
  }
  j["seconds"] = {{"read", r.seconds_read}, {"gmsh", r.seconds_gmsh}, {"morph", r.seconds_morph}, {"cgal", r.seconds_cgal},
                  {"optimize", r.seconds_optimize}, {"assemble", r.seconds_assemble}, {"total", r.seconds_total},
                  {"write", r.seconds_write}, {"total_note", "total: the meshing call (clearance, morph/Gmsh, optimiser, checks, assembly), without read and write"}};
  return j;
}

nlohmann::ordered_json attach_reference(const std::string& halo_json, const HaloReference& ref,
                                        const RemeshReport& r) {
  const auto dir = std::filesystem::path(halo_json).parent_path();
  write_reference((dir / "reference.bin").string(), ref);
  // read_halo_dir has checked the file; it is re-read in its key order, only two entries added.
  nlohmann::ordered_json j = read_json_ordered(halo_json);
  j["files"]["reference"] = "reference.bin";
  j["reference"] = {{"file", "reference.bin"},
                    {"what", "the halo mesh of the unmoved heart, which remesh morphs (docs/remesh.md)"},
                    {"format", "ECGTWIN-HALOREF2: int64 ns, nh, points, tets, heart tags, heart triangles; int32 outer ids (ns), heart ids (nh); "
                               "float64 points; int32 tets; int32 heart tags; int32 heart surface triangles (heart ids)"},
                    {"boundary_points", ref.boundary_points.size()}, {"heart_surface_points", ref.heart_points.size()},
                    {"heart_tags", ref.heart_tags.size()}, {"heart_triangles", ref.heart_triangles.rows()},
                    {"points", ref.mesh.V.rows()}, {"tets", ref.mesh.T.rows()}, {"min_dihedral_deg", r.final.min_dihedral},
                    {"method", r.method}, {"seconds", r.seconds_total}};
  write_atomically(halo_json, [&](std::ostream& os) { os << j.dump(2) << '\n'; });
  return j;
}

} // namespace ecgtwin::remesh
