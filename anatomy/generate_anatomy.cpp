#include "anatomy/generate_anatomy.h"
#include "anatomy/tissue_tags.h"

#include "anatomy/fibres.h"
#include "anatomy/heart_surface.h"
#include "anatomy/improve_slivers.h"
#include "anatomy/mesh_labelled_domain.h"
#include "anatomy/mesh_statistics.h"
#include "anatomy/outer_layers.h"
#include "anatomy/sites.h"
#include "anatomy/skin_layer.h"
#include "anatomy/tissue_repair.h"
#include "anatomy/torso_fit.h"
#include "anatomy/transmural.h"
#include "anatomy/wall_islands.h"
#include "core/atomic_file.h"
#include "core/errors.h"
#include "io/read_mesh.h"
#include "geometry/tag_table.h"

#include <Eigen/Geometry>

#include <algorithm>
#include <map>
#include <optional>
#include <cmath>

namespace ecgtwin::anatomy {
namespace {

using namespace tissue_tags;

// The torso fit (torso_fit.cpp) and the outer layers (outer_layers.cpp).
using detail::add_outer_layers;
using detail::centroid;
using detail::envelope_clearance;
using detail::envelope_probe;
using detail::fit_torso_scale;
using detail::OuterLayers;
using detail::say;
using detail::TorsoFit;

nlohmann::json xyz(const Eigen::Vector3d& x) { return {x.x(), x.y(), x.z()}; }

nlohmann::json dims_json(const TorsoDims& d) {
  return {{"torso_semi_axes", {d.a, d.b, d.c}}, {"skin", d.skin}, {"fat", d.fat},
          {"lung_left", {{"centre", xyz(d.lung_left.c)}, {"semi_axes", xyz(d.lung_left.r)}}},
          {"liver", {{"centre", xyz(d.liver.c)}, {"semi_axes", xyz(d.liver.r)}}},
          {"spine", {{"radius", d.spine_radius}, {"y", d.spine_y}, {"z", {d.spine_z0, d.spine_z1}}}},
          {"sternum", {{"centre", xyz(d.sternum_c)}, {"semi_axes", xyz(d.sternum_r)}}},
          {"ribs", {{"count", d.rib_count}, {"z0", d.rib_z0}, {"dz", d.rib_dz}, {"inset", d.rib_inset},
                    {"semi_radial", d.rib_half_radial}, {"semi_height", d.rib_half_height}}},
          {"lv", {{"endo_radius", d.lv_endo_r}, {"endo_length", d.lv_endo_l},
                  {"epi_radius", d.lv_epi_r}, {"epi_length", d.lv_epi_l}, {"base_above_equator", d.base}}},
          {"rv", {{"shift", d.rv_shift}, {"endo_semi_axes", {d.rv_endo_p, d.rv_endo_q, d.rv_endo_l}},
                  {"wall", d.rv_wall}}},
          {"blend", d.blend}, {"heart_scale", d.heart_scale}};
}

} // namespace

AnatomyPreset preset_by_name(const std::string& name) {
  AnatomyPreset p;
  if (name == "micro") p = {"micro", 8, 70, 20, 6, 70, false, false};
  else if (name == "tiny") p = {"tiny", 5.5, 60, 15, 3, 60, true, false, 1.0, 3.5};
  else if (name == "small") p = {"small", 2.2, 12, 40, 1.5, 5, true, true};
  else if (name == "paper") p = {"paper", 0.95, 2.7, 40, 0.5, 2.7, true, true};
  else throw UsageError("unknown preset '" + name + "' (use tiny, small or paper; micro for tests)");
  // The skin as a prism layer, as thin as keeps every tet >= 10 deg (docs/anatomy.md):
  // tiny 5 mm over <= 16 mm-bounded boundary triangles, the fat by volume fraction (a
  // 12 mm fat subdomain would cost ~20k tets); small 3.5 mm; paper the anatomical 2 mm.
  // A real heart on tiny: the fat as a subdomain after all (tagged by volume fraction it
  // leaves a jagged fat/torso interface, which halo's carve eats into by up to 3 tets, so
  // that the study's moved hearts come within its clearance; docs/anatomy.md).
  if (name == "tiny") { p.skin = 5; p.boundary_size = 16; p.conforming_fat = false; p.surface_conforming_fat = true; }
  if (name == "small") p.skin = 3.5;
  if (name == "paper") p.skin = 2;
  return p;
}

TorsoDims preset_dims(const AnatomyPreset& preset, TorsoDims d) {
  if (preset.skin <= 0) return d;
  d.fat += d.skin - preset.skin;
  d.skin = preset.skin;
  return d;
}

namespace {

// The submeshes that are repaired and checked: the heart (what `halo` cuts out and the
// Eikonal runs on) and, around a real heart, the organs (the blood pools, lungs and liver:
// organ_groups). The other tissues are counted in the sidecar: on the real heart the wall
// is one to three tets thick and pinches everywhere, and tiny tags fat and bone by volume
// fraction (blocky by design). The analytic heart's organs are counted only, so that the
// committed sample meshes stay reproducible (its tiny model would change by 21 lung tets).
std::vector<TissueGroup> tissue_groups(bool with_endo, bool real) {
  std::vector<TissueGroup> g{{"heart", {kMyo, kLv, kRv}}};
  if (with_endo) g[0].tags.push_back(kEndo);
  if (real)
    for (const TissueGroup& organ : organ_groups()) g.push_back(organ);
  return g;
}

std::vector<TissueGroup> counted_groups(bool real) {
  std::vector<TissueGroup> g{{"heart wall", {kMyo, kEndo}}};
  if (!real) g.insert(g.end(), {{"lv_blood", {kLv}}, {"rv_blood", {kRv}}, {"lungs", {kLungs}}, {"liver", {kLiver}}});
  g.insert(g.end(), {{"bone", {kBone}}, {"fat", {kFat}}, {"skin", {kSkin}}, {"torso", {kTorso}}});
  return g;
}

std::string join(const std::vector<std::string>& items) {
  std::string s;
  for (const auto& x : items) s += (s.empty() ? "" : "; ") + x;
  return s;
}

nlohmann::json repair_json(const TissueRepairReport& r) {
  return {{"rounds", r.rounds}, {"retagged_tets", r.retagged}, {"nonmanifold_edges", r.edges},
          {"nonmanifold_vertices", r.vertices}, {"groups", r.repaired}};
}

/// The wall's transmural coordinate (point_data "transmural"), the endocardial layer
/// (wall tets on the blood or below o.endo_fraction, tagged endocardium) and the fibres.
struct HeartWall {
  std::vector<bool> wall;      ///< per tet: myocardium before the endocardial layer
  std::vector<bool> wall_node; ///< per node: on a myocardium tet
  std::vector<bool> skin_node; ///< per node: on the outer surface
};

HeartWall transmural_endocardium_fibres(TetMesh& m, const std::vector<Eigen::Index>& outer_nodes, const TorsoDims& d,
                                        const HeartFrame& hf, const AnatomyOptions& o) {
  const Eigen::Index nv = m.V.rows(), nt = m.T.rows();
  HeartWall w;
  std::vector<bool>& wall = w.wall;
  std::vector<bool>& wall_node = w.wall_node;
  std::vector<bool>& skin_node = w.skin_node;
  wall.resize(static_cast<size_t>(nt));
  wall_node.resize(static_cast<size_t>(nv));
  skin_node.resize(static_cast<size_t>(nv));
  std::vector<bool> endo(static_cast<size_t>(nv)), epi(static_cast<size_t>(nv));
  std::vector<bool> touches_blood(static_cast<size_t>(nv)), touches_other(static_cast<size_t>(nv));
  for (Eigen::Index t = 0; t < nt; ++t) {
    const int tag = m.tag(t);
    wall[static_cast<size_t>(t)] = tag == kMyo;
    for (int k = 0; k < 4; ++k) {
      const auto v = static_cast<size_t>(m.T(t, k));
      if (tag == kMyo) wall_node[v] = true;
      else if (tag == kLv || tag == kRv) touches_blood[v] = true;
      else touches_other[v] = true;
    }
  }
  for (Eigen::Index v : outer_nodes) skin_node[static_cast<size_t>(v)] = true;
  for (Eigen::Index v = 0; v < nv; ++v) {
    const auto i = static_cast<size_t>(v);
    if (!wall_node[i]) continue;
    const Eigen::Vector3d u = (m.V.row(v).transpose() - hf.origin) / d.heart_scale;
    const bool at_base = u.dot(hf.l) < -d.base + 1.5 * d.blend;
    endo[i] = touches_blood[i];
    epi[i] = touches_other[i] && !at_base;
  }
  say(o, "transmural Laplace solve (CHOLMOD)");
  const Eigen::VectorXd phi = transmural_coordinate(m, wall, endo, epi);
  m.point_data["transmural"] = phi;
  for (Eigen::Index t = 0; t < nt; ++t) {
    if (!wall[static_cast<size_t>(t)]) continue;
    int on_endo = 0;
    double mean = 0;
    for (int k = 0; k < 4; ++k) {
      on_endo += endo[static_cast<size_t>(m.T(t, k))] ? 1 : 0;
      mean += phi(m.T(t, k)) / 4.0;
    }
    if (on_endo >= 3 || mean < o.endo_fraction) m.tag(t) = kEndo;
  }
  rule_based_fibres(m, wall, phi, hf.l);
  return w;
}

/// The sidecar's "volumes_ml": measured against the analytic volumes of the documented
/// dimensions, per tissue.
nlohmann::json volumes_json(const MeshStatistics& st, const std::map<int, double>& expected,
                            const std::optional<SkinLayerReport>& skin, double skin_mm) {
  auto measured = [&](std::initializer_list<int> tags) {
    double s = 0;
    for (int t : tags) s += st.volume.count(t) ? st.volume.at(t) : 0.0;
    return s / 1000.0;
  };
  auto exp_ml = [&](std::initializer_list<int> tags) {
    double s = 0;
    for (int t : tags) s += expected.count(t) ? expected.at(t) : 0.0;
    return s / 1000.0;
  };
  nlohmann::json vols;
  auto entry = [&](const std::string& name, std::initializer_list<int> tags) {
    const double e = exp_ml(tags), me = measured(tags);
    vols[name] = {{"expected", e}, {"measured", me}, {"relative_error", (me - e) / e}};
  };
  entry("heart_wall", {kMyo, kEndo});
  entry("lv_blood", {kLv});
  entry("rv_blood", {kRv});
  entry("lungs", {kLungs});
  entry("liver", {kLiver});
  entry("bone", {kBone});
  entry("subcutaneous", {kFat, kSkin});
  entry("torso", {kTorso});
  if (skin) {
    entry("skin", {kSkin});
    entry("fat", {kFat});
    vols["skin"]["outer_area_times_thickness"] = skin->outer_area * skin_mm / 1000.0;
  } else {
    vols["skin"] = {{"expected", exp_ml({kSkin})}, {"measured", measured({kSkin})},
                    {"note", "one-tet outer layer; its thickness is the local mesh size"}};
    vols["fat"] = {{"measured", measured({kFat})}};
  }
  vols["myocardium"] = {{"measured", measured({kMyo})}};
  vols["endocardium"] = {{"measured", measured({kEndo})}};
  return vols;
}

/// The labelled domain meshed by CGAL Mesh_3: sizes graded from the heart (or the real
/// heart surface) to the torso; the skin is not meshed when it is a prism layer.
TetMesh mesh_domain(const TorsoDims& d, const AnatomyPreset& pr, const std::optional<PlacedHeart>& real,
                    const HeartLabel& heart, const AnatomyOptions& o) {
  LabelledMeshingOptions mo;
  mo.lo = -Eigen::Vector3d(d.a + 2, d.b + 2, d.c + 2);
  mo.hi = -mo.lo;
  mo.size = [&](const Eigen::Vector3d& x) {
    const double r = real ? heart_surface_distance(*real, x) : heart_distance(d, x);
    double s = pr.heart_size + (pr.torso_size - pr.heart_size) * std::clamp(r / pr.ramp, 0.0, 1.0);
    if (pr.blood_growth > 0 && r < 0) {
      const double depth = real ? (heart_surface_label(*real, x) >= 2 ? -r : 0.0) : blood_depth(d, x);
      s = std::min(pr.blood_cap * pr.heart_size, pr.heart_size + pr.blood_growth * std::max(0.0, depth - pr.heart_size));
    }
    if (pr.boundary_size > 0 && near_torso_surface(d, x, pr.fat_prisms ? d.skin + d.fat : d.skin, 6.0))
      s = std::min(s, pr.boundary_size);
    return pr.conforming_bone && near_bone(d, x, 4.0) ? std::min(s, pr.bone_size) : s;
  };
  mo.facet_distance = pr.facet_distance;
  mo.seed = static_cast<unsigned int>(o.seed);
  auto label = [&](const Eigen::Vector3d& x) {
    const int t = real ? label_at(d, x, pr.conforming_bone, heart) : label_at(d, x, pr.conforming_bone);
    // The skin is not meshed: Mesh_3's outer boundary is the skin/fat interface.
    if (pr.skin <= 0) // the skin is the outermost tet layer of the skin+fat subdomain
      return (!pr.conforming_fat && (t == kFat || t == kSkin)) ? kTorso : (t == kSkin ? kFat : t);
    if (t == kSkin || (pr.fat_prisms && t == kFat)) return 0;
    return (!pr.conforming_fat && t == kFat) ? kTorso : t;
  };
  return mesh_labelled_domain(label, mo);
}

/// The sidecar's "tissues": per tag, its name, tets, nodes and mean edge.
nlohmann::json tissues_json(const TetMesh& m, const MeshStatistics& st, const TagTable& tt) {
  const Eigen::Index nv = m.V.rows(), nt = m.T.rows();
  nlohmann::json tissues;
  std::map<int, std::vector<bool>> node_in;
  for (Eigen::Index t = 0; t < nt; ++t) {
    auto& mask = node_in[m.tag(t)];
    if (mask.empty()) mask.assign(static_cast<size_t>(nv), false);
    for (int k = 0; k < 4; ++k) mask[static_cast<size_t>(m.T(t, k))] = true;
  }
  for (const auto& [tag, n] : st.tets)
    tissues[tt.name_of(tag)] = {{"tag", tag}, {"tets", n},
                                {"nodes", std::count(node_in[tag].begin(), node_in[tag].end(), true)},
                                {"mean_edge", st.mean_edge_by_tag.at(tag)}};
  return tissues;
}

/// The sidecar's "skin_layer" (and "fat_layer") of a prism skin layer.
void add_layer_sidecar(nlohmann::json& sidecar, const OuterLayers& layers, double skin_mm) {
  auto layer_json = [](const SkinLayerReport& r) {
    return nlohmann::json{{"prisms", r.prisms}, {"tets", 3 * r.prisms}, {"outer_nodes", r.boundary_nodes},
                          {"outer_area_mm2", r.outer_area}, {"inner_area_mm2", r.inner_area},
                          {"height", {{"min", r.min_height}, {"mean", r.mean_height}, {"max", r.max_height}}},
                          {"min_dihedral_before_pass", r.min_dihedral_deg}};
  };
  nlohmann::json& sl = sidecar["skin_layer"];
  sl = layer_json(*layers.skin);
  sl["thickness"] = skin_mm;
  sl["method"] = "prisms from the meshed skin/fat interface to the outer surface along the analytic normal, "
                 "3 tets each (Dompierre et al. 1999 global-index rule); then the sliver pass on interface nodes";
  sl["sliver_pass"] = {{"min_before", layers.layer_sliver->min_before_deg}, {"min_after", layers.layer_sliver->min_after_deg},
                       {"bad_after", layers.layer_sliver->bad_after}, {"max_displacement", layers.layer_sliver->max_displacement}};
  if (layers.fat_layer) sidecar["fat_layer"] = layer_json(*layers.fat_layer);
}

/// The sidecar's "heart_surface": how the real heart surface was placed and the torso fitted.
nlohmann::json heart_surface_json(const PlacedHeart& real, const AnatomyOptions& o, const AnatomyPreset& pr,
                                  const TorsoFit& fit) {
  const VariantEnvelope& e = o.variants;
  nlohmann::json env = nlohmann::json::object();
  if (!e.empty())
    env = {{"translate_mm", {{"rl", e.translate_rl}, {"pa", e.translate_pa}, {"si", e.translate_si}}},
           {"rotate_deg", e.rotate_deg}, {"scale", e.scale}, {"clearance", envelope_clearance(o, pr)},
           {"probe_radius", envelope_probe(o, pr)},
           {"probed_clearance", fit.variant_clearance}, {"closest_variant", fit.closest_variant},
           {"rule", "every heart of the study's single-parameter moves (translations along the torso axes, "
                    "rotations about the heart frame's axes and scaling through the vertex centroid) keeps the "
                    "clearance from fat, skin and the outside (the tissues the halo keeps), probed at (clearance + "
                    "facet_distance) / 0.886 in 26 directions"}};
  nlohmann::json rot = nlohmann::json::array();
  for (int i = 0; i < 3; ++i) rot.push_back(xyz(real.rotation.row(i).transpose()));
  return {
      {"file", o.heart_surface}, {"heart_size", pr.heart_size}, {"rotation", rot}, {"offset", xyz(real.offset)}, {"scale", real.scale},
      {"placement", "x_torso = offset + scale * rotation * x_file; LV base rim centre at base_centre - base * l"},
      {"enclosed_ml", {{"wall", real.wall_ml}, {"lv_blood", real.lv_ml}, {"rv_blood", real.rv_ml}}},
      {"long_axis_mm", real.long_axis_mm},
      {"adult_range", {{"wall_ml", {AdultHeartRange{}.wall_min_ml, AdultHeartRange{}.wall_max_ml}},
                       {"long_axis_mm_max", AdultHeartRange{}.long_axis_max_mm}}},
      {"rim_vertices", {{"lv", real.rim_lv}, {"rv", real.rim_rv}}},
      {"torso_fit", {{"enabled", o.fit_torso}, {"torso_scale", fit.scale}, {"margin", o.heart_margin},
                     {"clearance", fit.clearance}, {"variants", env},
                     {"rule", "smallest torso scale (steps of 0.01 from 1) at which every heart vertex keeps the "
                              "margin from bone, fat, skin and the outside; skin, fat and the heart keep their size"}}},
      {"note", "dims.lv and dims.rv describe the analytic heart, which is not used"}};
}

} // namespace

Anatomy generate_anatomy(const AnatomyOptions& o) {
  TorsoDims d = preset_dims(o.preset, o.dims);
  TorsoFit fit;
  AnatomyPreset pr = o.preset;
  if (!o.heart_surface.empty() && pr.surface_conforming_fat) pr.conforming_fat = true;
  if (!o.heart_surface.empty() && pr.surface_heart_size > 0) pr.heart_size = pr.surface_heart_size;
  if (!o.heart_surface.empty() && pr.surface_ramp > 0) pr.ramp = pr.surface_ramp;
  std::optional<PlacedHeart> real;
  HeartLabel heart; // empty: the analytic heart
  if (!o.heart_surface.empty()) {
    say(o, "reading and placing the heart surface " + o.heart_surface);
    real = place_heart_surface(o.heart_surface, d);
    check_adult_heart(*real, o.heart_surface);
    if (o.fit_torso) {
      fit = fit_torso_scale(d, *real, o, pr);
      if (fit.scale != 1) {
        say(o, "torso scaled by " + std::to_string(fit.scale) + " to fit the heart and its variants");
        d = scale_torso(d, fit.scale);
        real = place_heart_surface(o.heart_surface, d);
      }
    }
    heart = [&r = *real](const Eigen::Vector3d& x) { return heart_surface_label(r, x); };
    check_heart_fits(d, 1.5, heart, real->lo, real->hi, o.heart_surface);
  } else {
    check_heart_fits(d, 1.5);
  }
  const HeartFrame hf = heart_frame(d);

  say(o, "meshing the labelled domain with CGAL Mesh_3 (preset " + pr.name + ")");
  Anatomy out;
  TetMesh& m = out.mesh;
  m = mesh_domain(d, pr, real, heart, o);
  const SliverReport sliver = improve_slivers(m);
  say(o, "mesh: " + std::to_string(m.V.rows()) + " nodes, " + std::to_string(m.T.rows()) +
             " tets; min dihedral " + std::to_string(sliver.min_before_deg) + " -> " +
             std::to_string(sliver.min_after_deg) + " deg");

  // Myocardium cut off from the wall (reachable by no stimulus) goes to the tissue around it.
  const IslandReport islands = remove_wall_islands(m, kMyo, kLv);
  if (islands.removed_tets > 0 || islands.kept_large > 0)
    say(o, "myocardium: " + std::to_string(islands.components) + " node-connected pieces; " +
               std::to_string(islands.removed_tets) + " tets of the small ones given to the tissue around them" +
               (islands.kept_large ? ", " + std::to_string(islands.kept_large) + " large ones kept" : ""));

  OuterLayers layers = add_outer_layers(m, d, pr, o);
  const std::optional<SkinLayerReport>& skin = layers.skin;

  // Every tissue submesh and the heart manifold (repaired by re-tagging a few tets).
  const TissueRepairReport repair = repair_tissue_submeshes(m, tissue_groups(false, bool(real)));
  if (repair.retagged > 0) say(o, "tissue submeshes: " + std::to_string(repair.retagged) + " tets re-tagged (" +
                                      std::to_string(repair.edges) + " non-manifold edges, " +
                                      std::to_string(repair.vertices) + " vertices; " + join(repair.repaired) + ")");

  const HeartWall hw = transmural_endocardium_fibres(m, layers.outer_nodes, d, hf, o);
  const std::vector<bool>& wall_node = hw.wall_node;
  const std::vector<bool>& skin_node = hw.skin_node;
  const Eigen::Index nv = m.V.rows(), nt = m.T.rows();
  // The heart again with its endocardial layer (which only re-tags wall tets: no change to
  // the heart's submesh), then refused if anything is left.
  const TissueRepairReport endo_repair = repair_tissue_submeshes(m, tissue_groups(true, bool(real)), {kMyo, kEndo});
  check_tissue_submeshes(m, tissue_groups(true, bool(real)));
  const std::vector<std::string> counted = count_tissue_defects(m, counted_groups(bool(real)));

  std::vector<Site> sites = fascicle_sites(d);
  if (real) // the analytic sites moved onto the nearest point of the real endocardium
    for (Site& st : sites) st.centre = nearest_endocardium(*real, st.name.rfind("rv", 0) == 0, st.centre);
  out.stimuli = stimuli_json(d, m, wall_node, o.site_radius, sites);
  out.landmarks = landmarks_json(d, m, skin_node);

  // Sidecar: what was made, and how well it matches the documented dimensions.
  const MeshStatistics st = mesh_statistics(m);
  const auto expected = real ? analytic_volumes(d, 1.5, heart) : analytic_volumes(d, 1.5);
  const TagTable tt = default_tag_table();
  const nlohmann::json vols = volumes_json(st, expected, skin, pr.skin);
  const nlohmann::json tissues = tissues_json(m, st, tt);
  Eigen::Vector3d lvc = Eigen::Vector3d::Zero(), rvc = Eigen::Vector3d::Zero();
  double lvv = 0, rvv = 0;
  for (Eigen::Index t = 0; t < nt; ++t) {
    const double v = std::abs((m.V.row(m.T(t, 1)) - m.V.row(m.T(t, 0)))
                                  .dot((m.V.row(m.T(t, 2)) - m.V.row(m.T(t, 0)))
                                           .cross(m.V.row(m.T(t, 3)) - m.V.row(m.T(t, 0))))) / 6.0;
    if (m.tag(t) == kLv) { lvc += v * centroid(m, t); lvv += v; }
    if (m.tag(t) == kRv) { rvc += v * centroid(m, t); rvv += v; }
  }
  nlohmann::json hist = nlohmann::json::array();
  for (size_t i = 0; i < st.min_dihedral_histogram.size(); ++i)
    hist.push_back({{"from_deg", 5 * i}, {"to_deg", 5 * (i + 1)}, {"tets", st.min_dihedral_histogram[i]}});
  out.sidecar = {
      {"units", {{"length", "mm"}, {"volume", "ml"}, {"angle", "deg"}}},
      {"generator", "ecgtwin anatomy"},
      {"preset", {{"name", pr.name}, {"heart_size", pr.heart_size}, {"torso_size", pr.torso_size},
                  {"ramp", pr.ramp}, {"bone_size", pr.bone_size}, {"facet_distance", pr.facet_distance},
                  {"conforming_fat", pr.conforming_fat}, {"conforming_bone", pr.conforming_bone},
                  {"blood_growth", pr.blood_growth}, {"blood_cap", pr.blood_cap}, {"skin", pr.skin},
                  {"fat_prisms", pr.fat_prisms}, {"boundary_size", pr.boundary_size}}},
      {"seed", o.seed},
      {"frame", {{"x", "subject's left (right -> left)"}, {"y", "anterior (posterior -> anterior)"},
                 {"z", "superior (inferior -> superior)"}, {"origin", "torso centre"},
                 {"rl", {1, 0, 0}}, {"pa", {0, 1, 0}}, {"si", {0, 0, 1}}}},
      {"dims", dims_json(d)},
      {"heart", {{"long_axis", xyz(hf.l)}, {"long_axis_meaning", "base -> apex (unit)"},
                 {"rv_direction", xyz(hf.p)}, {"base_centre", xyz(hf.origin)},
                 {"apex", xyz(real ? real->apex : Eigen::Vector3d(hf.origin + d.heart_scale * d.lv_epi_l * hf.l))},
                 {"lv_blood_centroid", xyz(lvc / std::max(lvv, 1e-30))},
                 {"rv_blood_centroid", xyz(rvc / std::max(rvv, 1e-30))}}},
      {"counts", {{"nodes", nv}, {"tets", nt}}},
      {"tissues", tissues},
      {"volumes_ml", vols},
      {"quality", {{"min_dihedral", st.min_dihedral_deg}, {"max_dihedral", st.max_dihedral_deg},
                   {"min_volume_mm3", st.min_volume}, {"inverted_or_degenerate", st.inverted_or_degenerate},
                   {"mean_edge", st.mean_edge}, {"min_dihedral_histogram", hist},
                   {"sliver_pass", {{"min_before", sliver.min_before_deg}, {"bad_before", sliver.bad_before},
                                    {"min_after", sliver.min_after_deg}, {"bad_after", sliver.bad_after},
                                    {"max_displacement", sliver.max_displacement}}}}},
      {"fibres", {{"helix_endo_deg", 60}, {"helix_epi_deg", -60}, {"endo_fraction", o.endo_fraction},
                  {"on_tags", {kMyo, kEndo}}, {"elsewhere", "zero vectors"}}},
  };
  if (skin) add_layer_sidecar(out.sidecar, layers, pr.skin);
  out.sidecar["tissue_repair"] = {{"before_fibres", repair_json(repair)}, {"endocardium", repair_json(endo_repair)},
                                  {"checked", real ? "the model, the heart submesh and the organs (lv_blood, rv_blood, lungs, liver): "
                                                   "manifold edges and vertices, no defect"
                                                 : "the model and the heart submesh: manifold edges and vertices, no defect"},
                                  {"counted_only", counted}};
  if (real) out.sidecar["heart_surface"] = heart_surface_json(*real, o, pr, fit);
  return out;
}

void write_anatomy(const std::string& mesh_path, const Anatomy& a) {
  const std::string ext = extension_of(mesh_path);
  const std::string prefix = ext.empty() ? mesh_path : mesh_path.substr(0, mesh_path.size() - ext.size() - 1);
  write_mesh(mesh_path, a.mesh);
  auto put = [](const std::string& path, const nlohmann::json& j) {
    write_atomically(path, [&](std::ostream& os) { os << j.dump(2) << '\n'; });
  };
  put(prefix + ".json", a.sidecar);
  put(prefix + "_stimuli.json", a.stimuli);
  put(prefix + "_landmarks.json", a.landmarks);
}

} // namespace ecgtwin::anatomy
