// ecgtwin cohort: a plan of heart variants (plan.json and a Makefile fragment), each
// variant's clearance measured when a heart and a halo (or model) are given.
#include "common.h"
#include "cohort_makefile.h"
#include "cohort/cohort.h"
#include "core/atomic_file.h"
#include "core/errors.h"
#include "io/read_mesh.h"

#include <cmath>
#include <cstdio>

namespace ecgtwin::cli {

namespace {
struct Args {
  std::string axes, plan = "study", make, dir = "cohort", heart;
  ClearanceFlags clear;
  std::vector<std::string> bounds;
  bool drop = false;
  cohort::CohortOptions options;
};

// The plan options from the flags; the library's refusals are reworded with the flag names.
void apply_plan_flags(Args& a, std::uint64_t seed) {
  a.options.plan = cohort::parse_plan_kind(a.plan);
  a.options.seed = seed;
  for (const auto& b : a.bounds) try {
      cohort::set_bound(a.options.bounds, b);
    } catch (const UsageError& e) {
      throw UsageError(std::string("--") + e.what());
    }
  if (a.options.plan == cohort::PlanKind::grid && a.options.steps < 2)
    throw UsageError("--steps must be at least 2 for a grid");
  if ((a.options.plan == cohort::PlanKind::sobol || a.options.plan == cohort::PlanKind::lhs) && a.options.samples < 1)
    throw UsageError("--samples must be at least 1");
  if (a.options.plan == cohort::PlanKind::saltelli && a.options.samples < 2)
    throw UsageError("--samples must be at least 2 for a saltelli plan (rows)");
  if (!std::isfinite(a.clear.clearance) || !std::isfinite(a.clear.halo_radius))
    throw UsageError("--clearance and --halo-radius must be finite");
}

bool wants_clearance(const Args& a) {
  return !a.clear.halo.empty() || !a.clear.halo_centre.empty() || !a.clear.against.empty();
}

// The clearance options from the flags, and the same flags for `ecgtwin transform` in the
// Makefile (appended to `flags`), so that every variant is checked again when it is made.
ClearanceOptions clearance_options(const Args& a, std::string& flags) {
  ClearanceOptions co;
  co.minimum = a.clear.clearance;
  if (!a.clear.halo.empty()) {
    co.use_halo = true, co.halo = read_halo(a.clear.halo), co.halo_surface = read_halo_surface(a.clear.halo);
    flags += " --halo " + a.clear.halo;
  }
  if (!a.clear.halo_centre.empty()) {
    co.use_halo = true, co.halo = {parse_point(a.clear.halo_centre, "--halo-centre"), a.clear.halo_radius};
    char r[64];
    std::snprintf(r, sizeof r, "%.17g", a.clear.halo_radius);
    flags += " --halo-centre " + a.clear.halo_centre + " --halo-radius " + r;
  }
  return co;
}

// The plan with every variant's clearance (a Saltelli row with a refused point is redrawn).
cohort::CohortPlan plan_with_clearance(const Args& a, const TagTable& table, const CardiacAxes& axes,
                                       std::string& flags) {
  ClearanceOptions co = clearance_options(a, flags);
  const TetMesh heart = read_mesh(a.heart);
  TetMesh against;
  if (!a.clear.against.empty()) against = read_mesh(a.clear.against), co.against = &against, flags += " --against " + a.clear.against;
  const ClearanceCheck check(heart, table, co);
  if (a.clear.clearance >= 0) flags += " --clearance " + std::to_string(a.clear.clearance);
  const cohort::ClearanceMeasure measure = [&](const Eigen::Matrix4d& m) { return check.measure(m); };
  if (a.options.plan == cohort::PlanKind::saltelli)
    return cohort::make_saltelli_plan(axes, a.options, &measure, check.minimum(), check.against());
  cohort::CohortPlan plan = cohort::make_plan(axes, a.options);
  cohort::add_clearances(plan, measure, check.minimum(), check.against(), a.drop);
  return plan;
}

void write_text(const std::string& path, const std::string& text) {
  write_atomically(path, [&](std::ostream& os) { os << text; });
}

void run(const Common& c, Args& a) {
  apply_plan_flags(a, c.seed);
  if (wants_clearance(a) && a.heart.empty()) throw UsageError("a clearance check needs the reference heart (--heart)");
  const TagTable table = c.tags.empty() ? default_tag_table() : read_tag_table(c.tags);
  const CardiacAxes axes = read_axes(a.axes);
  std::string flags = c.tags.empty() ? "" : "--tags " + c.tags;
  const cohort::CohortPlan plan =
      wants_clearance(a) ? plan_with_clearance(a, table, axes, flags) : cohort::make_plan(axes, a.options);
  write_text(c.output, cohort::plan_json(plan, a.axes));
  if (!a.make.empty()) {
    MakeOptions mo;
    mo.axes = a.axes;
    if (!a.heart.empty()) mo.heart = a.heart;
    mo.dir = a.dir;
    mo.flags = flags.size() && flags[0] == ' ' ? flags.substr(1) : flags;
    write_text(a.make, makefile_text(plan, mo));
  }
  log(c, "cohort", std::to_string(plan.variants.size()) + " variants" +
                       (plan.refused.empty() ? "" : ", " + std::to_string(plan.refused.size()) + " refused (clearance)") +
                       "; wrote " + c.output + (a.make.empty() ? "" : " and " + a.make));
}
} // namespace

void verb_cohort(CLI::App& app) {
  auto c = std::make_shared<Common>();
  auto a = std::make_shared<Args>();
  auto* sub = app.add_subcommand("cohort", "Plan a cohort of heart variants (study, grid, sobol, lhs, saltelli) as plan.json and a Makefile fragment");
  sub->add_option("--axes", a->axes, "axes.json of the reference heart")->required()->check(CLI::ExistingFile);
  sub->add_option("--plan", a->plan, "study (the 14), grid (N steps per parameter), sobol or lhs (combined samples), "
                                     "saltelli (Sobol-index design: --samples rows of blocks A, B, A_B^1..A_B^7; "
                                     "rows with a point below the clearance are redrawn)")
      ->check(CLI::IsMember({"study", "grid", "sobol", "lhs", "saltelli"}))->capture_default_str();
  sub->add_option("--steps", a->options.steps, "grid: values per parameter")->capture_default_str();
  sub->add_option("--samples", a->options.samples, "sobol/lhs: number of variants; saltelli: rows (9 variants each)")->capture_default_str();
  sub->add_option("--bound", a->bounds, "Half-range NAME=VALUE: tra-rl, tra-pa, tra-si (mm), rot-ab, rot-rl, rot-pa (deg), sca (0.1 = 10%)");
  add_seed(sub, *c);
  add_output(sub, *c, "Output plan.json");
  sub->add_option("--make", a->make, "Also write a Makefile fragment (one target per variant)")->check(output_file());
  sub->add_option("--make-dir", a->dir, "Directory of the variants in the Makefile fragment")->capture_default_str();
  sub->add_option("--heart", a->heart, "Reference heart mesh: its variants' clearances go into the plan")->check(CLI::ExistingFile);
  add_clearance_flags(sub, a->clear);
  sub->add_flag("--drop-refused", a->drop, "Leave variants below the clearance out (listed under \"refused\") instead of failing");
  add_tags(sub, *c);
  add_quiet(sub, *c);
  add_threads(sub, *c);
  sub->callback([c, a] {
    const auto threads = apply_threads(*c);
    run(*c, *a);
  });
}

} // namespace ecgtwin::cli
