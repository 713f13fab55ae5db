// ecgtwin extract: the submesh of a tag set, with meshtool-style index maps to the parent.
#include "common.h"
#include "core/atomic_file.h"
#include "core/errors.h"
#include "io/read_mesh.h"
#include "geometry/submesh.h"

#include <iostream>
#include <nlohmann/json.hpp>

namespace ecgtwin::cli {

/// "sub.vtu" -> "sub" (the base beside which .nod/.eidx/.json go).
static std::string base_of(const std::string& path) {
  const std::string ext = extension_of(path);
  return ext.empty() ? path : path.substr(0, path.size() - ext.size() - 1);
}

void verb_extract(CLI::App& app) {
  struct Args {
    std::string mesh;
    std::vector<std::string> keep, tissues;
  };
  auto c = std::make_shared<Common>();
  auto a = std::make_shared<Args>();
  auto* sub = app.add_subcommand(
      "extract", "Extract the cells of a tag set; writes OUT and, beside it with OUT's extension "
                 "replaced, .nod (parent point ids), .eidx (parent cell ids) and .json (e.g. -o sub.vtu: "
                 "sub.nod, sub.eidx, sub.json)");
  // Not add_input: a missing MESH must be exit 3 (reader), not a parse error (exit 2).
  sub->add_option("MESH", a->mesh, "Parent volume mesh")->required();
  auto* keep = sub->add_option("--tags-keep", a->keep, "Tags to keep (numbers or tissue names), comma-separated")
                   ->delimiter(',');
  auto* tis = sub->add_option("--tissues", a->tissues, "Tissues to keep (names of the tag table), comma-separated")
                  ->delimiter(',');
  keep->excludes(tis);
  add_tags(sub, *c);
  add_output(sub, *c, "Output submesh (.vtu, .vtk, .msh, .mesh, .elem ...)");
  add_threads(sub, *c);
  add_quiet(sub, *c);
  add_unused_shared_flags(sub, *c, false, true, true);
  sub->callback([c, a] {
    if (a->keep.empty() && a->tissues.empty()) throw UsageError("extract: give --tags-keep or --tissues");
    const auto threads = apply_threads(*c);
    const TagTable table = c->tags.empty() ? default_tag_table() : read_tag_table(c->tags);
    const std::vector<int> tags = resolve_tags(a->keep.empty() ? a->tissues : a->keep, table);
    if (!is_volume_format(c->output)) throw UsageError(c->output + ": not a volume mesh format");
    const TetMesh parent = read_mesh(a->mesh);
    const Submesh s = extract_submesh(parent, tags);
    const std::string base = base_of(c->output);
    write_mesh(c->output, s.mesh);
    write_index_map(base + ".nod", s.point_parent);
    write_index_map(base + ".eidx", s.cell_parent);
    nlohmann::json j = {{"units", "mm"},
                        {"parent", a->mesh},
                        {"mesh", c->output},
                        {"tags", tags},
                        {"points", s.mesh.V.rows()},
                        {"cells", s.mesh.T.rows()},
                        {"parent_points", parent.V.rows()},
                        {"parent_cells", parent.T.rows()},
                        {"point_map", base + ".nod"},
                        {"cell_map", base + ".eidx"},
                        {"map_format", "int32 little-endian, no header (meshtool .nod/.eidx)"}};
    if (!a->tissues.empty()) j["tissues"] = a->tissues;
    write_atomically(base + ".json", [&](std::ostream& os) { os << j.dump(2) << '\n'; });
    if (c->json) std::cout << j.dump(2) << '\n';
    log(*c, "extract", "wrote " + c->output + ": " + std::to_string(s.mesh.T.rows()) + " of " +
                           std::to_string(parent.T.rows()) + " cells, " +
                           std::to_string(s.mesh.V.rows()) + " points");
  });
}

} // namespace ecgtwin::cli
