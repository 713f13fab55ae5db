// ecgtwin halo: chooses the ball around the heart and splits a model into the outer part
// (ending on a clean triangulated sphere), the heart and halo.json (docs/remesh.md).
#include "common.h"
#include "geometry/errors.h"
#include "geometry/io/read_mesh.h"
#include "remesh/halo.h"

#include <cstdio>
#include <iostream>

namespace ecgtwin::cli {

void verb_halo(CLI::App& app) {
  auto c = std::make_shared<Common>();
  auto input = std::make_shared<std::string>();
  auto o = std::make_shared<HaloOptions>();
  auto* sub = app.add_subcommand("halo", "Split a model into the outer part (cells outside a ball around the heart, ending on a triangulated sphere), the heart and halo.json");
  add_input(sub, *input, "MODEL", "Whole model (heart and torso)");
  add_tags(sub, *c);
  auto* r = sub->add_option("--radius", o->radius, "Sphere radius, mm (default: the study bound below + clearance + margin)");
  sub->add_option("--margin", o->margin, "Margin added to the study bound, mm (default 5)")->excludes(r);
  sub->add_option("--max-translation", o->max_translation, "Largest translation of the study, mm (default 30)");
  sub->add_option("--max-rotation", o->max_rotation, "Largest rotation of the study, deg (default 10)");
  sub->add_option("--max-scale", o->max_scale, "Largest scaling factor of the study (default 1.1)");
  sub->add_option("--clearance", o->clearance, "Minimum heart-to-sphere distance kept by remesh, mm (default: twice the heart surface's mean edge)");
  sub->add_option("--gap", o->gap, "Cut torso cells within radius + GAP x sphere edge; the layer to the sphere is meshed (default 0.5)");
  sub->add_option("--gmsh-seconds", o->fill.seconds, "Time bound of the layer's Gmsh run, s (default 60)");
  add_output(sub, *c, "Output folder (outer.vtu, heart.vtu, index maps, halo.json)");
  add_json(sub, *c);
  add_quiet(sub, *c);
  add_threads(sub, *c);
  sub->callback([c, input, o] {
    const auto threads = apply_threads(*c);
    const TagTable table = c->tags.empty() ? default_tag_table() : read_tag_table(c->tags);
    const TetMesh model = read_mesh(*input);
    const HaloParts p = carve_halo(model, table, *o);
    const auto j = write_halo(c->output, p, *input, table);
    if (c->json) std::cout << j.dump(2) << '\n';
    char line[300];
    std::snprintf(line, sizeof line, "sphere radius %.3f mm (inscribed %.3f), clearance %.3f mm; outer %ld tets (layer %ld, min dihedral %.1f deg), heart %ld tets",
                  p.vertex_radius, p.sphere.radius, p.clearance, long(p.outer.T.rows()), p.layer_tets, p.layer_quality.min_dihedral, long(p.heart.T.rows()));
    log(*c, "halo", line);
    log(*c, "halo", "radius: " + p.why);
    for (const auto& cut : p.cut) {
      std::snprintf(line, sizeof line, "the ball cuts %s (tag %d): %.1f mm^3 in %ld cells become halo", cut.tissue.empty() ? "?" : cut.tissue.c_str(), cut.tag, cut.volume, cut.cells);
      log(*c, "halo", line);
    }
  });
}

} // namespace ecgtwin::cli
