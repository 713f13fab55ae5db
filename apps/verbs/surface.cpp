// ecgtwin surface: the boundary surface of a tag set, or the interface between two sets,
// with the parent point ids ("parent_id" point data and a meshtool-style .nod map).
#include "common.h"
#include "core/atomic_file.h"
#include "geometry/boundary.h"
#include "core/errors.h"
#include "io/read_mesh.h"
#include "geometry/submesh.h"

namespace ecgtwin::cli {

void verb_surface(CLI::App& app) {
  struct Args {
    std::string mesh;
    std::vector<std::string> keep, tissues, with;
  };
  auto c = std::make_shared<Common>();
  auto a = std::make_shared<Args>();
  auto* sub = app.add_subcommand(
      "surface", "Boundary surface of a tag set (outward), or with --interface-with the faces "
                 "it shares with a second set (oriented into it); writes OUT and OUT-base.nod");
  // Not add_input: a missing MESH must be exit 3 (reader), not a parse error (exit 2).
  sub->add_option("MESH", a->mesh, "Volume mesh")->required();
  auto* keep = sub->add_option("--tags-keep", a->keep, "The tag set: numbers or tissue names, comma-separated")
                   ->delimiter(',');
  auto* tis = sub->add_option("--tissues", a->tissues, "The tag set: tissue names, comma-separated")
                  ->delimiter(',');
  keep->excludes(tis);
  sub->add_option("--interface-with", a->with,
                  "Second set (tissue names or tag numbers): write the interface instead of the boundary")
      ->delimiter(',');
  add_tags(sub, *c);
  add_output(sub, *c, "Output surface (.vtp, .vtk, .stl, .obj, .ply, .off)");
  add_threads(sub, *c);
  add_quiet(sub, *c);
  sub->callback([c, a] {
    if (a->keep.empty() && a->tissues.empty()) throw UsageError("surface: give --tags-keep or --tissues");
    const auto threads = apply_threads(*c);
    const TagTable table = c->tags.empty() ? default_tag_table() : read_tag_table(c->tags);
    const std::vector<int> tags = resolve_tags(a->keep.empty() ? a->tissues : a->keep, table);
    const std::vector<int> other = resolve_tags(a->with, table);
    if (!is_surface_format(c->output)) throw UsageError(c->output + ": not a surface format");
    const TetMesh m = read_mesh(a->mesh);
    const Boundary b = a->with.empty() ? boundary_of(m, tags) : interface_between(m, tags, other);
    if (b.F.rows() == 0)
      throw AlgorithmError(a->mesh + ": " + (a->with.empty() ? "the tag set has no cells"
                                                             : "the two tag sets share no face"));
    Eigen::VectorXi parent;
    const SurfaceMesh s = to_surface(m, b, &parent);
    const std::string ext = extension_of(c->output);
    write_surface(c->output, s);
    write_index_map(c->output.substr(0, c->output.size() - ext.size() - 1) + ".nod", parent);
    log(*c, "surface", "wrote " + c->output + ": " + std::to_string(s.F.rows()) + " triangles, " +
                           std::to_string(s.V.rows()) + " points");
  });
}

} // namespace ecgtwin::cli
