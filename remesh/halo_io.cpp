// halo.json and the files of a halo directory (docs/remesh.md).
#include "remesh/halo.h"

#include "core/atomic_file.h"
#include "core/errors.h"
#include "io/read_mesh.h"
#include "core/json_file.h"
#include "geometry/submesh.h"
#include "remesh/halo_cache.h"

#include <tbb/parallel_invoke.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <filesystem>

namespace ecgtwin::remesh {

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
  write_surface(join(dir, "boundary.vtp"), p.boundary);
  write_index_map(join(dir, "outer.nod"), p.outer_point_parent);
  write_index_map(join(dir, "outer.eidx"), p.outer_cell_parent);
  write_index_map(join(dir, "heart.nod"), p.heart_point_parent);
  write_index_map(join(dir, "heart.eidx"), p.heart_cell_parent);
  // Binary copies for remesh (remesh/halo_cache.h), made from the VTU files as read back.
  tbb::parallel_invoke(
      [&] { write_mesh_cache(join(dir, "outer.bin"), read_mesh(join(dir, "outer.vtu")), std::int64_t(std::filesystem::file_size(staged_name(join(dir, "outer.vtu"))))); },
      [&] { write_mesh_cache(join(dir, "heart.bin"), read_mesh(join(dir, "heart.vtu")), std::int64_t(std::filesystem::file_size(staged_name(join(dir, "heart.vtu"))))); });
  nlohmann::ordered_json j;
  j["units"] = {{"length", "mm"}, {"volume", "mm^3"}, {"angle", "deg"}};
  j["centre"] = {p.ball.centre.x(), p.ball.centre.y(), p.ball.centre.z()};
  j["radius"] = p.ball.radius;
  j["clearance"] = p.clearance;
  j["radius_choice"] = {{"radius", p.ball.radius}, {"needed_for_study", p.needed_radius}, {"heart_extent", p.heart_radius},
                        {"lv_offset", p.lv_offset}, {"why", p.why}};
  j["boundary"] = {{"file", "boundary.vtp"}, {"points", p.boundary.V.rows()}, {"triangles", p.boundary.F.rows()},
                   {"mean_edge", p.boundary_edge}, {"orientation", "out of the halo"},
                   {"point_ids", "point_data outer_id: the outer.vtu point of each boundary point"}};
  j["reference_clearance"] = {{"distance", p.reference.distance},
                              {"heart_point", {p.reference.heart_point.x(), p.reference.heart_point.y(), p.reference.heart_point.z()}},
                              {"boundary_point", {p.reference.obstacle_point.x(), p.reference.obstacle_point.y(), p.reference.obstacle_point.z()}}};
  nlohmann::ordered_json kept = nlohmann::ordered_json::array();
  for (int t : p.kept_tags) kept.push_back({{"tag", t}, {"tissue", table.name_of(t)}});
  j["kept_tissues"] = kept;
  nlohmann::ordered_json cut = nlohmann::ordered_json::array();
  for (const auto& c : p.cut) cut.push_back({{"tag", c.tag}, {"tissue", c.tissue}, {"cells", c.cells}, {"volume", c.volume}});
  j["halo_tissues"] = cut;
  j["carve"] = {{"rule", "model cells with a point in the ball, not heart, not kept; cleaned (remesh/carve.h)"},
                {"rounds", p.carve.rounds}, {"added", p.carve.added}, {"removed", p.carve.removed},
                {"detached", p.carve.detached}, {"enclosed", p.carve.enclosed}, {"min_wedge_deg", p.carve.min_wedge}};
  j["halo_tag"] = p.halo_tag;
  j["heart_tags"] = table.of(heart_tissues());
  j["model"] = model_path;
  j["files"] = {{"outer", "outer.vtu"}, {"heart", "heart.vtu"}, {"outer_cache", "outer.bin"}, {"heart_cache", "heart.bin"},
                {"cache_format", "ECGTWIN-TETMESH1: binary copies of outer.vtu and heart.vtu read by remesh (docs/remesh.md)"},
                {"boundary", "boundary.vtp"},
                {"outer_point_map", "outer.nod"}, {"outer_cell_map", "outer.eidx"},
                {"heart_point_map", "heart.nod"}, {"heart_cell_map", "heart.eidx"},
                {"index_map_format", "int32 little-endian, one per point/cell, model id (meshtool .nod/.eidx)"}};
  j["counts"] = {{"outer_points", p.outer.V.rows()}, {"outer_tets", p.outer.T.rows()},
                 {"heart_points", p.heart.V.rows()}, {"heart_tets", p.heart.T.rows()}, {"halo_cells", p.halo_cells}};
  write_atomically(join(dir, "halo.json"), [&](std::ostream& os) { os << j.dump(2) << '\n'; });
  return j;
}

namespace {

/// The keys of halo.json that write_halo and attach_reference write (the file is ours: any
/// other key is refused).
const std::vector<std::string> halo_json_keys = {
    "units", "centre", "radius", "clearance", "radius_choice", "boundary", "reference_clearance", "kept_tissues",
    "halo_tissues", "carve", "halo_tag", "heart_tags", "model", "files", "counts", "reference"};
const std::vector<std::string> halo_file_keys = {
    "outer", "heart", "outer_cache", "heart_cache", "cache_format", "boundary", "outer_point_map",
    "outer_cell_map", "heart_point_map", "heart_cell_map", "index_map_format", "reference"};

} // namespace

HaloDir read_halo_dir(const std::string& path) {
  const nlohmann::json j = read_json(path);
  const JsonNode root(path, j);
  root.require_object(halo_json_keys);
  HaloDir d;
  d.json_path = path;
  d.ball = read_halo(path);
  d.clearance = root.at("clearance").number(0, HUGE_VAL);
  d.halo_tag = int(root.at("halo_tag").integer(std::numeric_limits<int>::min(), std::numeric_limits<int>::max()));
  const JsonNode files = root.at("files");
  files.require_object(halo_file_keys);
  const auto dir = std::filesystem::path(path).parent_path();
  auto file = [&](const char* key) { return (dir / files.at(key).string()).string(); };
  // A part from its binary copy if the folder has one for the VTU file as it is now (the same
  // size), else from the VTU file; both parts at once (one after the other at --threads 1).
  auto part = [&](const char* key, const char* cache_key, TetMesh& out) {
    const std::string vtu = file(key);
    if (files.has(cache_key)) {
      const std::string bin = file(cache_key);
      std::error_code ec;
      const auto bytes = std::filesystem::file_size(staged_name(vtu), ec);
      if (std::filesystem::exists(staged_name(bin))) {
        std::int64_t source = -1;
        TetMesh m = read_mesh_cache(bin, source);
        if (!ec && source == std::int64_t(bytes)) {
          out = std::move(m);
          return;
        }
      }
    }
    out = read_mesh(vtu);
  };
  tbb::parallel_invoke([&] { part("outer", "outer_cache", d.outer); }, [&] { part("heart", "heart_cache", d.heart); });
  const auto surface = read_halo_surface(path);
  if (!surface) throw FormatError(path, "missing \"boundary\" (a halo.json of `ecgtwin halo` names its boundary surface)");
  d.boundary = *surface;
  const std::string bp = file("boundary");
  const auto ids = d.boundary.point_data.find("outer_id");
  if (ids == d.boundary.point_data.end() || ids->second.cols() != 1) throw FormatError(bp, "missing point_data \"outer_id\"");
  d.boundary_points.resize(d.boundary.V.rows());
  for (long v = 0; v < d.boundary.V.rows(); ++v) {
    const double id = ids->second(v, 0);
    if (!(id >= 0 && id < double(d.outer.V.rows())) || id != std::floor(id)) throw FormatError(bp, "outer_id out of range of the outer mesh");
    d.boundary_points(v) = int(id);
    if (std::memcmp(d.outer.V.row(long(id)).data(), d.boundary.V.row(v).data(), 3 * sizeof(double)) != 0)
      throw FormatError(bp, "boundary point " + std::to_string(v) + " is not outer point " + std::to_string(long(id)) + " bit for bit");
  }
  d.boundary_triangles.resize(d.boundary.F.rows(), 3);
  for (long f = 0; f < d.boundary.F.rows(); ++f)
    for (int k = 0; k < 3; ++k) d.boundary_triangles(f, k) = d.boundary_points(d.boundary.F(f, k));
  const JsonNode boundary = root.at("boundary");
  d.boundary_edge = boundary.has("mean_edge") ? boundary.at("mean_edge").number(0, HUGE_VAL) : 0.0;
  if (files.has("reference")) d.reference = file("reference");
  return d;
}

} // namespace ecgtwin::remesh
