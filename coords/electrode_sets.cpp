#include "coords/electrode_sets.h"

#include "core/atomic_file.h"
#include "core/errors.h"
#include "io/vtx.h"

#include <nlohmann/json.hpp>

namespace ecgtwin::coords {

using nlohmann::json;

ElectrodeSets place_electrode_sets(const SurfaceMesh& skin, const UtcFrame& frame,
                                   const std::vector<Site>& sites, const ElectrodeOptions& o) {
  if (o.grid < 0) throw UsageError("electrodes: the grid row count must not be negative, got " + std::to_string(o.grid));
  ElectrodeSets s;
  s.sites = sites;
  const SkinPlacer placer(skin, frame);
  for (const auto& e : sites) s.reference.push_back(placer.place(e.name, e.z, e.phi));
  if (o.perturb)
    for (const auto& p : study_perturbations(o.perturbation))
      s.perturbed.push_back(perturb(placer, sites, s.reference, p, o.perturbation.only, o.perturbation.clip,
                                   o.perturbation.clip_margin));
  if (o.grid > 0) s.grid = surface_grid(placer, o.grid);
  s.grid_rows = o.grid;
  return s;
}

std::string sibling_path(const std::string& path, const std::string& tag) {
  const auto slash = path.find_last_of('/');
  const auto dot = path.find_last_of('.');
  if (dot == std::string::npos || (slash != std::string::npos && dot < slash)) return path + "_" + tag;
  return path.substr(0, dot) + "_" + tag + path.substr(dot);
}

namespace {

json units() {
  return {{"xyz", "mm"},
          {"displacement_mm", "mm"},
          {"utc", "z: fraction of the torso height (0 lowest, 1 highest closed section); "
                  "phi: angle around SI / 180 degrees (0 anterior, +0.5 left)"}};
}

json placed_json(const Placed& p) {
  return {{"name", p.name},
          {"xyz", {p.xyz.x(), p.xyz.y(), p.xyz.z()}},
          {"node", p.node},
          {"surface_node", p.surface_node},
          {"utc", {{"z", p.z}, {"phi", p.phi}}}};
}

json set_json(const std::vector<Placed>& e, const std::vector<double>* disp, const ElectrodeOutputs& o) {
  json j;
  j["units"] = units();
  j["skin"] = o.source;
  j["layout"] = o.layout;
  json list = json::array();
  for (size_t i = 0; i < e.size(); ++i) {
    json p = placed_json(e[i]);
    if (disp) p["displacement_mm"] = (*disp)[i];
    list.push_back(p);
  }
  j["electrodes"] = list;
  return j;
}

void write_json(const std::string& path, const json& j) {
  write_atomically(path, [&](std::ostream& os) { os << j.dump(2) << '\n'; });
}

// The electrodes' nodes, in the extracellular domain the lead field is solved on.
void write_node_list(const std::string& path, const std::vector<Placed>& e) {
  VertexList list;
  for (const auto& p : e) list.ids.push_back(static_cast<int>(p.node));
  write_vtx(path, list);
}

} // namespace

void write_electrode_sets(const ElectrodeSets& s, const ElectrodeOutputs& o) {
  if (!o.json.empty()) write_json(o.json, set_json(s.reference, nullptr, o));
  if (!o.vtx.empty()) write_node_list(o.vtx, s.reference);
  json sets = json::array();
  for (const auto& p : s.perturbed) {
    const Perturbation& q = p.perturbation;
    json clipped = json::array();
    for (size_t i = 0; i < p.electrodes.size(); ++i)
      if (p.clipped[i]) clipped.push_back(p.electrodes[i].name);
    json m = {{"id", q.id}, {"dz", q.dz}, {"dphi", q.dphi}, {"moved", q.moved}, {"clipped", clipped}};
    json j = set_json(p.electrodes, &p.displacement, o);
    for (size_t i = 0; i < p.electrodes.size(); ++i) j["electrodes"][i]["clipped"] = bool(p.clipped[i]);
    j["perturbation"] = m;
    if (!o.json.empty()) {
      m["file"] = sibling_path(o.json, q.id);
      write_json(m["file"], j);
    }
    if (!o.vtx.empty()) {
      m["vtx"] = sibling_path(o.vtx, q.id);
      write_node_list(m["vtx"], p.electrodes);
    }
    json d = json::object();
    double mx = 0, sum = 0;
    for (size_t i = 0; i < p.electrodes.size(); ++i) {
      d[p.electrodes[i].name] = p.displacement[i];
      mx = std::max(mx, p.displacement[i]);
      sum += p.displacement[i];
    }
    m["displacement_mm"] = d;
    m["max_displacement_mm"] = mx;
    m["mean_displacement_mm"] = p.electrodes.empty() ? 0.0 : sum / double(p.electrodes.size());
    sets.push_back(m);
  }
  if (!o.manifest.empty()) {
    json j = {{"units", units()}, {"skin", o.source}, {"layout", o.layout},
              {"reference", o.json}, {"perturbations", sets}};
    write_json(o.manifest, j);
  }
  if (!o.grid.empty()) {
    json j = set_json(s.grid, nullptr, o);
    j["grid"] = {{"rows", s.grid_rows}, {"columns", 2 * s.grid_rows},
                 {"z", "(i + 0.5) / rows"}, {"phi", "-1 + j / rows, j < 2 rows"}};
    write_json(o.grid, j);
  }
}

} // namespace ecgtwin::coords
