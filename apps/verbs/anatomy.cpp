// ecgtwin anatomy: generates the sample heart–torso model (docs/anatomy.md).
#include "anatomy/generate_anatomy.h"
#include "cohort/cohort.h"
#include "common.h"
#include "core/errors.h"

#include <algorithm>
#include <chrono>
#include <sstream>

namespace ecgtwin::cli {

void verb_anatomy(CLI::App& app) {
  auto c = std::make_shared<Common>();
  auto preset = std::make_shared<std::string>("tiny");
  auto scale = std::make_shared<double>(1.0);
  auto heart_surface = std::make_shared<std::string>();
  auto skin = std::make_shared<double>(-1.0);         // < 0: the preset's
  auto boundary_size = std::make_shared<double>(-1.0);
  auto fat_prisms = std::make_shared<bool>(false);
  auto fit = std::make_shared<anatomy::AnatomyOptions>(); // torso fit flags only
  auto* sub = app.add_subcommand(
      "anatomy", "Generate the sample heart-torso model (tissues, fibres, stimuli, electrode targets)");
  sub->add_option("--preset", *preset, "tiny (<= 30k tets), small (demo), paper (heart edge ~1.2 mm)")
      ->capture_default_str();
  sub->add_option("--heart-scale", *scale, "Scale the heart about its base centre (1 = the analytic adult heart, or a --heart-surface heart at its own size)")
      ->check(CLI::PositiveNumber)->capture_default_str();
  sub->add_option("--heart-surface", *heart_surface, "Build the heart from a real biventricular surface (.vtp etc., mm; point data 'class': 1 base, 2 epicardium, 3 LV, 4 RV endocardium); an adult heart (wall 80-350 ml, long axis up to 140 mm), the torso fitted around it");
  sub->add_option("--skin-thickness", *skin, "Skin as a prism layer of this thickness (mm) on the outer surface; 0 = the outermost tet layer (default: the preset's, docs/anatomy.md)")
      ->check(CLI::NonNegativeNumber);
  sub->add_flag("--fat-prisms", *fat_prisms, "With --skin-thickness: the fat as a second prism layer instead of a Mesh_3 subdomain");
  sub->add_option("--boundary-size", *boundary_size, "With a skin layer: size bound (mm) near the layers' base surface; 0 = none (default: the preset's)")
      ->check(CLI::NonNegativeNumber);
  sub->add_flag("!--no-torso-fit", fit->fit_torso, "With --heart-surface: keep the adult default torso (refuse a heart that does not fit) instead of scaling the torso to the heart");
  sub->add_option("--heart-margin", fit->heart_margin, "With --heart-surface: mm every heart vertex keeps from bone, fat and skin when the torso is fitted")
      ->check(CLI::NonNegativeNumber)->capture_default_str();
  sub->add_option("--variant-clearance", fit->variants.clearance, "With --heart-surface: mm every heart moved by the study's variants (cohort's bounds) keeps from fat and skin when the torso is fitted (default: 3 x the heart size)")
      ->check(CLI::NonNegativeNumber);
  add_output(sub, *c, "Output mesh (.vtu); sidecars <prefix>.json, <prefix>_stimuli.json, <prefix>_landmarks.json");
  add_seed(sub, *c);
  add_threads(sub, *c);
  add_quiet(sub, *c);
  sub->callback([c, preset, scale, heart_surface, skin, boundary_size, fat_prisms, fit] {
    const auto limit = apply_threads(*c);
    anatomy::AnatomyOptions o;
    o.preset = anatomy::preset_by_name(*preset);
    o.dims.heart_scale = *scale;
    if (*skin >= 0) o.preset.skin = *skin;
    if (*fat_prisms) o.preset.fat_prisms = true;
    if (*boundary_size >= 0) o.preset.boundary_size = *boundary_size;
    if (o.preset.skin <= 0 && (o.preset.fat_prisms || o.preset.boundary_size > 0))
      throw UsageError("--fat-prisms and --boundary-size need --skin-thickness > 0");
    if (o.preset.skin >= o.dims.skin + o.dims.fat)
      throw UsageError("--skin-thickness must be below the skin + fat thickness (" +
                       std::to_string(o.dims.skin + o.dims.fat) + " mm)");
    o.seed = c->seed;
    o.heart_surface = *heart_surface;
    o.fit_torso = fit->fit_torso;
    o.heart_margin = fit->heart_margin;
    // The room the fit makes for the study's variants: the study plan's own bounds.
    const cohort::CohortBounds b;
    o.variants = {b.translate_rl, b.translate_pa, b.translate_si, std::max({b.rotate_ab, b.rotate_rl, b.rotate_pa}),
                  b.scale, fit->variants.clearance};
    o.progress = [c](const std::string& s) { log(*c, "anatomy", s); };
    const auto t0 = std::chrono::steady_clock::now();
    const anatomy::Anatomy a = anatomy::generate_anatomy(o);
    anatomy::write_anatomy(c->output, a);
    std::ostringstream os;
    os << "wrote " << c->output << " (" << a.mesh.V.rows() << " nodes, " << a.mesh.T.rows()
       << " tets, min dihedral " << a.sidecar["quality"]["min_dihedral"].get<double>() << " deg) in "
       << std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() << " s";
    log(*c, "anatomy", os.str());
  });
}

} // namespace ecgtwin::cli
