// ecgtwin bspm: body-surface potential maps on the skin at chosen instants (direct
// forward solves with the lead weights' conductivities and reference).
#include "common.h"
#include "forward/bspm.h"
#include "forward/ecg_simulation.h"
#include "io/read_mesh.h"

namespace ecgtwin::cli {

void verb_bspm(CLI::App& app) {
  auto c = std::make_shared<Common>();
  struct Opts {
    std::string model, weights, activation, map, ap, series;
    std::vector<std::string> at;
    std::string solver = "auto";
    double memory_gib = 0;
    forward::BspmOptions bspm;
  };
  auto o = std::make_shared<Opts>();
  auto* sub = app.add_subcommand("bspm", "Body-surface potential maps (VTP, mV) on the skin at chosen instants");
  add_input(sub, o->model, "MODEL", "Heart-torso model of the lead weights (same mesh, hash checked)");
  sub->add_option("--weights", o->weights, "lf.json from `ecgtwin leadfield` (conductivities, electrodes, reference)")
      ->required();
  sub->add_option("--activation", o->activation, "Mesh with point data 'activation' (ms), from `ecgtwin eikonal`")
      ->required();
  sub->add_option("--map", o->map, "Index map (.nod) from the activation mesh's nodes to the model's (submesh)");
  sub->add_option("--ap", o->ap, "ap.json (AP template and APD rule); defaults of docs/forward_eikonal.md");
  sub->add_option("--time", o->bspm.times_ms, "Instant (ms), repeatable");
  sub->add_option("--at", o->at, "Instant at an ECG extremum: LEAD:max|min[:FROM-TO] (ms window; default the QRS "
                                 "= first activation to last + 10 ms), e.g. II:max, V4:min; repeatable");
  sub->add_option("--reference", o->bspm.reference, "Potential reference: wct, mean (skin average) or ground")
      ->capture_default_str();
  sub->add_option("--series", o->series, "Also write the whole series on the skin as openCARP .igb");
  sub->add_option("--series-dt", o->bspm.series_dt_ms, "Series step (ms; default --dt when --series is given)");
  sub->add_option("--duration", o->bspm.ecg_duration_ms, "ECG/series duration (ms)")->capture_default_str();
  sub->add_option("--dt", o->bspm.ecg_dt_ms, "ECG step for the extremum search (ms)")->capture_default_str();
  sub->add_option("--solver", o->solver, "Linear solver: cholmod (direct), amg (hypre BoomerAMG + CG), auto (amg from "
                  "100000 nodes)")->check(CLI::IsMember({"auto", "cholmod", "amg"}))->capture_default_str();
  sub->add_option("--solver-tol", o->bspm.solver.rel_tol, "amg: relative residual per map")
      ->check(CLI::Range(1e-16, 1e-6))->capture_default_str();
  sub->add_option("--memory-limit", o->memory_gib, "GiB the solver may use (0: the memory available); exit 1 above")
      ->check(CLI::NonNegativeNumber);
  add_tags(sub, *c);
  add_output(sub, *c, "Skin surface with the maps (VTP); the instants go beside it as <stem>.json");
  add_threads(sub, *c);
  add_quiet(sub, *c);
  sub->callback([c, o] {
    const auto limit = apply_threads(*c);
    const TagTable tags = c->tags.empty() ? default_tag_table() : read_tag_table(c->tags);
    for (const auto& s : o->at) o->bspm.extrema.push_back(forward::parse_lead_extremum(s));
    if (!o->series.empty() && !(o->bspm.series_dt_ms > 0)) o->bspm.series_dt_ms = o->bspm.ecg_dt_ms;
    if (o->series.empty()) o->bspm.series_dt_ms = 0;
    o->bspm.solver.kind = forward::parse_solver_kind(o->solver);
    o->bspm.solver.memory_limit_bytes = o->memory_gib * 1073741824.0;
    const forward::LeadWeights lw = forward::read_lead_weights(o->weights);
    const forward::ApTemplate ap = o->ap.empty() ? forward::ApTemplate{} : forward::read_ap_template(o->ap);
    forward::ApdCoordinates coords; // transmural and apico-basal coordinates for the APD gradients
    const Eigen::VectorXd T = forward::read_model_activation(o->activation, o->map, lw, &coords);
    const TetMesh model = read_mesh(o->model);
    const forward::BodySurfacePotentials b = forward::body_surface_potentials(model, tags, lw, T, ap, o->bspm, coords);
    forward::write_body_surface_potentials(c->output, o->series, b, lw, o->bspm);
    for (const auto& in : b.instants)
      log(*c, "bspm", in.name + " at " + std::to_string(in.time_ms) + " ms: " +
                          std::to_string(b.maps.row(&in - b.instants.data()).minCoeff()) + " .. " +
                          std::to_string(b.maps.row(&in - b.instants.data()).maxCoeff()) + " mV");
    log(*c, "bspm", "wrote " + c->output + " (" + std::to_string(b.skin.V.rows()) + " skin nodes)");
  });
}

} // namespace ecgtwin::cli
