// ecgtwin info: counts, bounding box, tags, quality and every defect of a mesh or surface.
#include "common.h"
#include "core/errors.h"
#include "io/read_mesh.h"
#include "geometry/mesh_report.h"
#include "geometry/tag_table.h"

#include <iostream>
#include <nlohmann/json.hpp>

namespace ecgtwin::cli {
namespace {

nlohmann::json report_of(const std::string& path, const ReadOptions& ro, const TagTable& tags) {
  const ModelOrSurface read = read_model_or_surface(path, ro);
  return read.model ? mesh_report(*read.model, tags) : surface_report(*read.surface, tags);
}

} // namespace

void verb_info(CLI::App& app) {
  auto c = std::make_shared<Common>();
  auto path = std::make_shared<std::string>();
  auto units = std::make_shared<std::string>();
  auto* sub = app.add_subcommand(
      "info", "Counts, bounding box, tags (cells, volume, tissue), quality and every defect of a "
              "mesh or surface; exit 1 if a defect is found");
  // Not add_input: its existence check fails at parse time (exit 2); a missing file must be
  // exit 3 (an input error), which the reader reports with the file name.
  sub->add_option("MESH", *path, "Volume mesh (.vtu .vtk .msh .mesh .elem ...) or surface (.vtp .stl .obj .ply .off)")
      ->required();
  sub->add_option("--units", *units, "Unit of the file's coordinates (mm, um, cm, m); default: the format's own");
  add_json(sub, *c);
  add_tags(sub, *c);
  add_threads(sub, *c);
  add_quiet(sub, *c);
  sub->callback([c, path, units] {
    const auto threads = apply_threads(*c);
    const TagTable tags = c->tags.empty() ? default_tag_table() : read_tag_table(c->tags);
    ReadOptions ro;
    ro.units = *units;
    if (!units->empty()) mm_per_unit(*units);  // unknown unit -> UsageError before reading
    nlohmann::json r = report_of(*path, ro, tags);
    r["file"] = *path;
    if (c->json) std::cout << r.dump(2) << '\n';
    else std::cout << *path << '\n' << format_report(r);
    std::cout.flush();
    if (!r.at("valid").get<bool>())
      throw AlgorithmError(*path + ": " + r.at("first_defect").get<std::string>());
  });
}

} // namespace ecgtwin::cli
