// ecgtwin transform: moves a heart (translate along torso axes, rotate about cardiac axes,
// scale about the centre of mass) after checking its clearance; writes transform.json.
#include "common.h"
#include "core/atomic_file.h"
#include "geometry/axes.h"
#include "geometry/clearance.h"
#include "core/errors.h"
#include "io/read_mesh.h"
#include "geometry/transform.h"

#include <cmath>
#include <cstdio>

namespace ecgtwin::cli {

namespace {
struct Args {
  std::string input, axes, apply, transform_json;
  ClearanceFlags clear;
  bool inverse = false, whole_model = false;
  std::vector<std::pair<StepOp, std::string>> steps; // in command-line order
};

// parse_step names the step ("scale: ..."); on the command line that step is the flag.
TransformStep parse_step_flag(StepOp op, const std::string& text) {
  try {
    return parse_step(op, text);
  } catch (const UsageError& e) {
    throw UsageError("--" + std::string(e.what()));
  }
}

void require_heart_tissue(const TetMesh& heart, const TagTable& table) {
  try {
    require_heart_only(heart, table);
  } catch (const UsageError& e) {
    throw UsageError(std::string(e.what()) + ": transform the heart submesh, or pass --whole-model to move every cell");
  }
}

std::string default_transform_json(const std::string& out) {
  const std::string ext = extension_of(out);
  return (ext.empty() ? out : out.substr(0, out.size() - ext.size() - 1)) + ".transform.json";
}
} // namespace

void verb_transform(CLI::App& app) {
  auto c = std::make_shared<Common>();
  auto a = std::make_shared<Args>();
  auto* sub = app.add_subcommand("transform", "Move a heart: translate (torso axes, mm), rotate (cardiac axes, deg), scale; writes the moved heart and transform.json");
  add_input(sub, a->input, "HEART", "Heart submesh (heart tissues only, unless --whole-model)");
  sub->add_option("--axes", a->axes, "axes.json of the heart (needed for steps)")->check(CLI::ExistingFile);
  for (const auto& [name, op, help] : {std::tuple{"--translate", StepOp::translate, "AXIS=MM along torso axis rl (left), pa (anterior), si (superior)"},
                                       std::tuple{"--rotate", StepOp::rotate, "AXIS=DEG about cardiac axis ab, rl, pa through the LV centre"},
                                       std::tuple{"--scale", StepOp::scale, "FACTOR about the heart's centre of mass"}}) {
    const StepOp o = op;
    sub->add_option_function<std::string>(name, [a, o](const std::string& v) { a->steps.push_back({o, v}); },
                                          std::string(help) + " (repeatable; applied in the given order)")
        ->trigger_on_parse()
        ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
  }
  auto* apply = sub->add_option("--apply", a->apply, "Apply the matrix of a transform.json")->check(CLI::ExistingFile);
  sub->add_flag("--inverse", a->inverse, "Apply the inverse transformation");
  sub->add_flag("--whole-model", a->whole_model, "Move every cell (a rigid move of a whole model)");
  sub->add_option("--transform-json", a->transform_json, "Where to write transform.json (default: OUTPUT stem + .transform.json)");
  add_clearance_flags(sub, a->clear);
  add_tags(sub, *c);
  add_output(sub, *c, "Output moved heart mesh");
  add_quiet(sub, *c);
  add_threads(sub, *c);
  sub->callback([c, a, apply] {
    const auto threads = apply_threads(*c);
    std::vector<TransformStep> steps;
    for (const auto& [op, text] : a->steps) steps.push_back(parse_step_flag(op, text));
    if (apply->count() && !steps.empty()) throw UsageError("--apply and steps (--translate/--rotate/--scale) exclude each other");
    if (!apply->count() && steps.empty()) throw UsageError("nothing to do: give --translate/--rotate/--scale or --apply");
    if (!apply->count() && a->axes.empty()) throw UsageError("--axes is required with --translate/--rotate/--scale");
    if (!std::isfinite(a->clear.clearance) || !std::isfinite(a->clear.halo_radius)) throw UsageError("--clearance and --halo-radius must be finite");
    const TagTable table = c->tags.empty() ? default_tag_table() : read_tag_table(c->tags);
    ClearanceOptions co;
    co.minimum = a->clear.clearance;
    if (!a->clear.halo.empty()) co.use_halo = true, co.halo = read_halo(a->clear.halo), co.halo_surface = read_halo_surface(a->clear.halo);
    if (!a->clear.halo_centre.empty()) co.use_halo = true, co.halo = {parse_point(a->clear.halo_centre, "--halo-centre"), a->clear.halo_radius};
    Transform t = apply->count() ? read_transform(a->apply) : compose(steps, read_axes(a->axes));
    if (a->inverse) t = inverse(t);
    TetMesh heart = read_mesh(a->input);
    if (!a->whole_model) require_heart_tissue(heart, table);
    TetMesh against;
    if (!a->clear.against.empty()) against = read_mesh(a->clear.against), co.against = &against;
    if (co.use_halo || co.against) {
      const ClearanceCheck check(heart, table, co);
      const Clearance cl = check.measure(t.matrix);
      require_clearance(cl, check.minimum(), "transform");
      char line[200];
      std::snprintf(line, sizeof line, "clearance %.3f mm to the %s (minimum %.3f mm)", cl.distance, cl.obstacle.c_str(), check.minimum());
      log(*c, "transform", line);
    } else {
      log(*c, "transform", "no clearance check (no --halo, --halo-centre or --against)");
    }
    transform_mesh(heart, t.matrix);
    const std::string tj = a->transform_json.empty() ? default_transform_json(c->output) : a->transform_json;
    write_mesh(c->output, heart);
    write_transform(tj, t);
    std::string what;
    for (const auto& s : t.steps) what += (what.empty() ? "" : ", ") + describe(s);
    log(*c, "transform", (t.inverse ? "inverse of " : "") + what + "; wrote " + c->output + " and " + tj);
  });
}

} // namespace ecgtwin::cli
