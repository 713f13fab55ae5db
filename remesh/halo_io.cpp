// halo.json and the files of a halo directory (docs/remesh.md).
#include "remesh/halo.h"

#include "geometry/atomic_file.h"
#include "geometry/boundary.h"
#include "geometry/errors.h"
#include "geometry/io/read_mesh.h"
#include "geometry/json_file.h"
#include "geometry/submesh.h"
#include "remesh/remesh.h"

#include <algorithm>
#include <filesystem>

namespace ecgtwin {

namespace {
std::string join(const std::string& dir, const std::string& name) { return (std::filesystem::path(dir) / name).string(); }
} // namespace

nlohmann::ordered_json write_halo(const std::string& dir, const HaloParts& p, const std::string& model_path,
                                  const TagTable& table) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw IoError(dir + ": cannot create the folder: " + ec.message());
  write_mesh(join(dir, "outer.vtu"), p.outer);
  write_mesh(join(dir, "heart.vtu"), p.heart);
  write_index_map(join(dir, "outer.nod"), p.outer_point_parent);
  write_index_map(join(dir, "outer.eidx"), p.outer_cell_parent);
  write_index_map(join(dir, "heart.nod"), p.heart_point_parent);
  write_index_map(join(dir, "heart.eidx"), p.heart_cell_parent);
  write_index_map(join(dir, "sphere.nod"), p.sphere_points);
  nlohmann::ordered_json j;
  j["units"] = {{"length", "mm"}, {"volume", "mm^3"}, {"angle", "deg"}};
  j["centre"] = {p.sphere.centre.x(), p.sphere.centre.y(), p.sphere.centre.z()};
  j["radius"] = p.sphere.radius;
  j["clearance"] = p.clearance;
  j["radius_choice"] = {{"vertex_radius", p.vertex_radius}, {"inscribed_radius", p.sphere.radius},
                        {"needed_for_study", p.needed_radius}, {"heart_extent", p.heart_radius},
                        {"lv_offset", p.lv_offset}, {"why", p.why}};
  j["sphere"] = {{"points", p.sphere_points.size()}, {"triangles", p.sphere_triangles.rows()},
                 {"mean_edge", p.sphere_edge}, {"point_map", "sphere.nod"}};
  j["carve_radius"] = p.carve_radius;
  nlohmann::ordered_json cut = nlohmann::ordered_json::array();
  for (const auto& c : p.cut) cut.push_back({{"tag", c.tag}, {"tissue", c.tissue}, {"cells", c.cells}, {"volume", c.volume}});
  j["cut_tissues"] = cut;
  j["halo_tag"] = p.halo_tag;
  j["heart_tags"] = table.of(heart_tissues());
  j["layer"] = quality_summary_json(p.layer_quality);
  j["model"] = model_path;
  j["files"] = {{"outer", "outer.vtu"}, {"heart", "heart.vtu"},
                {"outer_point_map", "outer.nod"}, {"outer_cell_map", "outer.eidx"},
                {"heart_point_map", "heart.nod"}, {"heart_cell_map", "heart.eidx"},
                {"index_map_format", "int32 little-endian, one per point/cell, model id or -1 (meshtool .nod/.eidx)"}};
  j["counts"] = {{"outer_points", p.outer.V.rows()}, {"outer_tets", p.outer.T.rows()},
                 {"heart_points", p.heart.V.rows()}, {"heart_tets", p.heart.T.rows()}, {"layer_tets", p.layer_tets}};
  write_atomically(join(dir, "halo.json"), [&](std::ostream& os) { os << j.dump(2) << '\n'; });
  return j;
}

HaloDir read_halo_dir(const std::string& path) {
  const nlohmann::json j = read_json(path);
  HaloDir d;
  d.json_path = path;
  const HaloSphere s = read_halo(path);
  d.sphere = s;
  auto num = [&](const char* key) {
    if (!j.contains(key) || !j[key].is_number()) throw FormatError(path, std::string("missing or non-numeric \"") + key + "\"");
    return j[key].get<double>();
  };
  d.clearance = num("clearance");
  d.halo_tag = int(num("halo_tag"));
  if (!j.contains("files") || !j["files"].is_object()) throw FormatError(path, "missing \"files\"");
  const auto dir = std::filesystem::path(path).parent_path();
  auto file = [&](const char* key) {
    if (!j["files"].contains(key) || !j["files"][key].is_string()) throw FormatError(path, std::string("missing \"files\".\"") + key + "\"");
    return (dir / j["files"][key].get<std::string>()).string();
  };
  d.outer = read_mesh(file("outer"));
  d.heart = read_mesh(file("heart"));
  if (!j.contains("sphere") || !j["sphere"].contains("point_map")) throw FormatError(path, "missing \"sphere\".\"point_map\"");
  const std::string sp = (dir / j["sphere"]["point_map"].get<std::string>()).string();
  d.sphere_points = read_index_map(sp);
  std::vector<char> on(size_t(d.outer.V.rows()), 0);
  for (long i = 0; i < d.sphere_points.size(); ++i) {
    if (d.sphere_points(i) < 0 || d.sphere_points(i) >= d.outer.V.rows()) throw FormatError(sp, "point id out of range of the outer mesh");
    on[size_t(d.sphere_points(i))] = 1;
  }
  std::vector<int> all(size_t(d.outer.tag.size()));
  for (long t = 0; t < d.outer.tag.size(); ++t) all[size_t(t)] = d.outer.tag(t);
  std::sort(all.begin(), all.end());
  all.erase(std::unique(all.begin(), all.end()), all.end());
  const Boundary b = boundary_of(d.outer, all);
  std::vector<long> rows;
  for (long f = 0; f < b.F.rows(); ++f)
    if (on[size_t(b.F(f, 0))] && on[size_t(b.F(f, 1))] && on[size_t(b.F(f, 2))]) rows.push_back(f);
  d.sphere_triangles.resize(long(rows.size()), 3);
  for (size_t i = 0; i < rows.size(); ++i) d.sphere_triangles.row(long(i)) = b.F.row(rows[i]);
  if (d.sphere_triangles.rows() == 0 || 2 * d.sphere_triangles.rows() != 4 * d.sphere_points.size() - 8)
    throw FormatError(path, "the outer mesh's sphere boundary does not match sphere.nod (" + std::to_string(d.sphere_triangles.rows()) + " triangles for " + std::to_string(d.sphere_points.size()) + " points)");
  d.sphere_edge = j["sphere"].value("mean_edge", 0.0);
  return d;
}

} // namespace ecgtwin
