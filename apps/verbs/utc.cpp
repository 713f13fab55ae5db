// ecgtwin utc: universal torso coordinates on the skin of a model (or of a given surface).
#include "common.h"
#include "coords/skin.h"
#include "coords/utc.h"
#include "coords/utc_io.h"
#include "core/errors.h"

namespace ecgtwin::cli {

namespace {

Eigen::Vector3d vec3(const std::vector<double>& v) { return {v[0], v[1], v[2]}; }

} // namespace

void verb_utc(CLI::App& app) {
  auto c = std::make_shared<Common>();
  auto input = std::make_shared<std::string>();
  auto frame = std::make_shared<std::string>();
  auto si = std::make_shared<std::vector<double>>(std::vector<double>{0, 0, 1});
  auto ant = std::make_shared<std::vector<double>>(std::vector<double>{0, 1, 0});
  auto o = std::make_shared<coords::UtcOptions>();
  auto* sub = app.add_subcommand(
      "utc", "Universal torso coordinates (z, phi) on the skin: the outer boundary of a model "
             "(its skin-tagged faces) or a given surface; writes the surface with point data "
             "z, phi and the frame as a JSON sidecar");
  add_input(sub, *input, "MODEL_OR_SKIN", "Model (.vtu, .vtk, .msh, .mesh, openCARP) or skin surface");
  add_output(sub, *c, "Output surface with point data z, phi (.vtp, .vtk, ...)");
  sub->add_option("--frame", *frame, "Frame sidecar JSON (default: the output with extension .json)")->check(output_file());
  sub->add_option("--si", *si, "Superior direction x,y,z in the model frame")
      ->expected(3)->delimiter(',')->capture_default_str();
  sub->add_option("--anterior", *ant, "Anterior direction x,y,z (its part perpendicular to SI is used)")
      ->expected(3)->delimiter(',')->capture_default_str();
  sub->add_option("--sections", o->sections, "Cross-sections sampled for the centroid axis")
      ->check(CLI::Range(2, 100000))->capture_default_str();
  sub->add_option("--hole-fraction", o->hole_fraction,
                  "Open boundaries shorter than this fraction of the torso section's perimeter are "
                  "holes (refused inside the band); longer ones are cut ends")
      ->check(CLI::Range(0.0, 1.0))->capture_default_str();
  add_tags(sub, *c);
  add_threads(sub, *c);
  add_quiet(sub, *c);
  sub->callback([=] {
    const auto limit = apply_threads(*c);
    const std::string fpath = frame->empty() ? coords::frame_path_for(c->output) : *frame;
    if (fpath == c->output) throw UsageError("utc: the frame sidecar would overwrite the output " + fpath);
    const TagTable tags = c->tags.empty() ? default_tag_table() : read_tag_table(c->tags);
    SurfaceMesh skin = coords::load_skin(*input, tags);
    o->si = vec3(*si);
    o->anterior = vec3(*ant);
    const coords::Utc u = coords::compute_utc(skin, *o);
    skin.point_data["z"] = u.z;
    skin.point_data["phi"] = u.phi;
    write_surface(c->output, skin);
    write_utc_frame(fpath, u.frame,
                    {{"source", *input}, {"skin", c->output}, {"skin_points", skin.V.rows()},
                     {"skin_triangles", skin.F.rows()}});
    log(*c, "utc", "skin of " + std::to_string(skin.F.rows()) + " triangles, band " +
                       std::to_string(u.frame.h1 - u.frame.h0) + " mm; wrote " + c->output +
                       " and " + fpath);
  });
}

} // namespace ecgtwin::cli
