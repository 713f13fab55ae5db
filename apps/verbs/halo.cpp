// ecgtwin halo: chooses the ball around the heart and splits a model into the outer part
// (the cells outside the halo, unchanged), the heart, the halo boundary and halo.json
// (docs/remesh.md).
#include "common.h"
#include "core/atomic_file.h"
#include "core/errors.h"
#include "io/read_mesh.h"
#include "remesh/halo.h"
#include "remesh/remesh.h"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <map>

namespace ecgtwin::cli {

namespace {
// carve_halo, its errors worded with this verb's flags.
remesh::HaloParts carve(const TetMesh& model, const TagTable& table, const remesh::HaloOptions& o) {
  static const std::map<std::string, std::string> flag{
      {"radius", "--radius"}, {"max_translation", "--max-translation"}, {"max_rotation", "--max-rotation"},
      {"max_scale", "--max-scale"}, {"margin", "--margin"}, {"clearance", "--clearance"},
      {"carve.min_wedge", "--min-wedge"}, {"keep_tissues", "--keep-tissues"}};
  try {
    return remesh::carve_halo(model, table, o);
  } catch (const remesh::HaloOptionError& e) {
    const auto f = flag.find(e.field);
    throw UsageError("halo: " + (f == flag.end() ? e.field : f->second) + " must be " + e.requirement);
  } catch (const remesh::CarveNotCleanError& e) {
    throw AlgorithmError(std::string(e.what()) + "; try another --radius or --min-wedge");
  }
}
} // namespace

void verb_halo(CLI::App& app) {
  auto c = std::make_shared<Common>();
  auto input = std::make_shared<std::string>();
  auto o = std::make_shared<remesh::HaloOptions>();
  auto no_reference = std::make_shared<bool>(false);
  auto* sub = app.add_subcommand("halo", "Split a model into the outer part, the heart and the halo (the non-kept cells in a ball around the heart, with a clean boundary) and write halo.json");
  add_input(sub, *input, "MODEL", "Whole model (heart and torso)");
  add_tags(sub, *c);
  auto* r = sub->add_option("--radius", o->radius, "Ball radius, mm (default: the study bound below + clearance + margin)");
  sub->add_option("--margin", o->margin, "Margin added to the study bound, mm (default 5)")->excludes(r);
  sub->add_option("--max-translation", o->max_translation, "Largest translation of the study, mm (default 30)");
  sub->add_option("--max-rotation", o->max_rotation, "Largest rotation of the study, deg (default 10)");
  sub->add_option("--max-scale", o->max_scale, "Largest scaling factor of the study (default 1.1)");
  sub->add_option("--clearance", o->clearance, "Minimum heart-to-halo-boundary distance kept by remesh, mm (default: twice the heart surface's mean edge)");
  sub->add_option("--keep-tissues", o->keep_tissues, "Tissues (names or tags, comma-separated) that never become halo tissue; \"\" for none (default skin,fat)")->delimiter(',');
  sub->add_option("--min-wedge", o->carve.min_wedge, "Smallest halo-side angle at a halo boundary edge, deg (default 60)");
  sub->add_flag("--no-reference", *no_reference, "Do not build the reference halo mesh (Gmsh + optimiser for the unmoved heart; reference.bin) that `remesh` morphs");
  add_output(sub, *c, "Output folder (outer.vtu, heart.vtu, index maps, reference.bin, halo.json)", true, true);
  add_json(sub, *c);
  add_quiet(sub, *c);
  add_threads(sub, *c);
  sub->callback([c, input, o, no_reference] {
    const auto threads = apply_threads(*c);
    o->keep_tissues.erase(std::remove(o->keep_tissues.begin(), o->keep_tissues.end(), std::string()), o->keep_tissues.end());
    const TagTable table = c->tags.empty() ? default_tag_table() : read_tag_table(c->tags);
    const TetMesh model = read_mesh(*input);
    const remesh::HaloParts p = carve(model, table, *o);
    auto j = remesh::write_halo(c->output, p, *input, table);
    char line[300];
    if (!*no_reference) {
      const std::string path = (std::filesystem::path(c->output) / "halo.json").string();
      remesh::RemeshReport r;
      try {  // the folder is complete without it: remesh then uses Gmsh
        const remesh::HaloReference ref = remesh::make_reference(remesh::read_halo_dir(path), table, remesh::RemeshOptions{}, r);
        j = remesh::attach_reference(path, ref, r);
        std::snprintf(line, sizeof line, "reference halo mesh: %ld tets, min dihedral %.2f deg (%s), %.1f s", long(ref.mesh.T.rows()), r.final.min_dihedral, r.method.c_str(), r.seconds_total);
        log(*c, "halo", line);
      } catch (const AlgorithmError& e) {
        std::cerr << "ecgtwin halo: no reference halo mesh (remesh will use Gmsh): " << e.what() << '\n';
      }
    }
    if (c->json) std::cout << j.dump(2) << '\n';
    std::snprintf(line, sizeof line, "ball radius %.3f mm, clearance %.3f mm (unmoved heart %.3f mm from the halo boundary); halo %ld cells, boundary %ld triangles (smallest wedge %.1f deg); outer %ld tets, heart %ld tets",
                  p.ball.radius, p.clearance, p.reference.distance, p.halo_cells, long(p.boundary.F.rows()), p.carve.min_wedge, long(p.outer.T.rows()), long(p.heart.T.rows()));
    log(*c, "halo", line);
    log(*c, "halo", "radius: " + p.why);
    for (const auto& cut : p.cut) {
      std::snprintf(line, sizeof line, "%s (tag %d) becomes halo tissue: %.1f mm^3 in %ld cells", cut.tissue.empty() ? "?" : cut.tissue.c_str(), cut.tag, cut.volume, cut.cells);
      log(*c, "halo", line);
    }
  });
}

} // namespace ecgtwin::cli
