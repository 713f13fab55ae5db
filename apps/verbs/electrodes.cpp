// ecgtwin electrodes: a 12-lead layout in UTC placed on the skin by ray casting, with the
// study's perturbed sets and a body-surface grid.
#include "common.h"
#include "coords/electrode_sets.h"
#include "coords/utc_io.h"
#include "core/errors.h"
#include "io/read_mesh.h"

namespace ecgtwin::cli {

void verb_electrodes(CLI::App& app) {
  auto c = std::make_shared<Common>();
  auto input = std::make_shared<std::string>();
  auto frame = std::make_shared<std::string>();
  auto layout = std::make_shared<std::string>("standard");
  auto out = std::make_shared<coords::ElectrodeOutputs>();
  auto o = std::make_shared<coords::ElectrodeOptions>();
  auto* sub = app.add_subcommand(
      "electrodes", "Place electrodes given in UTC on the skin (Embree ray casting from the SI "
                    "axis, outermost hit) and write xyz, nearest skin node and UTC as JSON; "
                    "optionally the study's perturbed sets and a body-surface grid");
  add_input(sub, *input, "UTC_SURFACE", "Skin surface written by `ecgtwin utc`");
  add_output(sub, *c, "Output electrodes JSON");
  sub->add_option("--frame", *frame, "UTC frame JSON (default: UTC_SURFACE with extension .json)");
  sub->add_option("--layout", *layout, "standard, or a layout FILE.json, FILE.vtx or FILE.pts")
      ->capture_default_str();
  sub->add_option("--vtx", out->vtx, "Also write the electrode nodes as an openCARP .vtx");
  auto* perturb = sub->add_flag("--perturb", o->perturb,
      "Also write one set per perturbation: all electrodes ±20% SI and ±10% circumferential, "
      "V1-V4 up by 10%, each in --steps steps");
  sub->add_option("--steps", o->perturbation.steps, "Steps per perturbation direction")
      ->check(CLI::PositiveNumber)->needs(perturb)->capture_default_str();
  sub->add_option("--perturb-only", o->perturbation.only,
                  "Move only these electrodes (comma-separated, e.g. V1,V2,V3,V4,V5,V6)")
      ->delimiter(',')->needs(perturb);
  sub->add_flag("--no-clip", [o](std::int64_t) { o->perturbation.clip = false; },
                "Refuse a perturbation that moves an electrode off the closed band (default: "
                "place it at the band end with a warning naming it)")->needs(perturb);
  sub->add_option("--manifest", out->manifest,
                  "Manifest of the perturbed sets (default: OUTPUT_manifest.json)")->needs(perturb)->check(output_file());
  sub->add_option("--grid", o->grid, "Also write a body-surface grid of N x 2N skin points")
      ->check(CLI::PositiveNumber);
  sub->add_option("--grid-output", out->grid, "Grid JSON (default: OUTPUT_grid.json)")->check(output_file());
  add_threads(sub, *c);
  add_quiet(sub, *c);
  sub->callback([=] {
    const auto limit = apply_threads(*c);
    const SurfaceMesh skin = read_surface(*input);
    const coords::UtcFrame f =
        coords::read_utc_frame(frame->empty() ? coords::frame_path_for(*input) : *frame);
    if (!coords::is_layout_spec(*layout))
      throw UsageError("--layout must be \"standard\" or a .json, .vtx or .pts file: " + *layout);
    const auto sites = coords::read_layout(*layout, skin, f);
    const coords::ElectrodeSets sets = coords::place_electrode_sets(skin, f, sites, *o);
    out->json = c->output;
    out->source = *input;
    out->layout = *layout;
    if (o->perturb && out->manifest.empty()) out->manifest = coords::sibling_path(c->output, "manifest");
    if (o->grid > 0 && out->grid.empty()) out->grid = coords::sibling_path(c->output, "grid");
    if (o->grid == 0) out->grid.clear();
    coords::write_electrode_sets(sets, *out);
    for (const auto& p : sets.perturbed)
      for (const auto& w : p.warnings) log(*c, "electrodes", "warning: " + w);
    double worst = 0;
    for (const auto& p : sets.perturbed)
      for (double d : p.displacement) worst = std::max(worst, d);
    log(*c, "electrodes", std::to_string(sets.reference.size()) + " electrodes, " +
                              std::to_string(sets.perturbed.size()) + " perturbed sets (largest move " +
                              std::to_string(worst) + " mm), " + std::to_string(sets.grid.size()) +
                              " grid points; wrote " + c->output);
  });
}

} // namespace ecgtwin::cli
