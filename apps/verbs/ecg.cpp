// ecgtwin ecg: the 12-lead ECG (CSV, mV, 1 ms steps) from lead weights and activation.
#include "analysis/ecg_csv.h"
#include "common.h"
#include "forward/ecg_simulation.h"
#include "geometry/atomic_file.h"

namespace ecgtwin::cli {

void verb_ecg(CLI::App& app) {
  auto c = std::make_shared<Common>();
  struct Opts { std::string weights, activation, map, ap; EcgOptions ecg; };
  auto o = std::make_shared<Opts>();
  auto* sub = app.add_subcommand("ecg", "12-lead ECG (CSV, mV) from lead weights, activation and the AP template");
  sub->add_option("--weights", o->weights, "lf.json from `ecgtwin leadfield`")->required();
  sub->add_option("--activation", o->activation, "Mesh with point data 'activation' (ms), from `ecgtwin eikonal`")
      ->required();
  sub->add_option("--map", o->map, "Index map (.nod) from the activation mesh's nodes to the model's, when the "
                                   "activation was computed on a submesh");
  sub->add_option("--ap", o->ap, "ap.json (AP template and APD rule); defaults of docs/forward_eikonal.md");
  sub->add_option("--duration", o->ecg.duration_ms, "Duration (ms)")->capture_default_str();
  sub->add_option("--dt", o->ecg.dt_ms, "Time step (ms)")->capture_default_str();
  add_output(sub, *c, "ECG CSV: time_ms,I,II,III,aVR,aVL,aVF,V1..V6 (mV)");
  add_threads(sub, *c);
  add_quiet(sub, *c);
  sub->callback([c, o] {
    const auto limit = apply_threads(*c);
    const LeadWeights lw = read_lead_weights(o->weights);
    const ApTemplate ap = o->ap.empty() ? ApTemplate{} : read_ap_template(o->ap);
    ApdCoordinates coords; // transmural and apico-basal coordinates for the APD gradients
    const Eigen::VectorXd T = read_model_activation(o->activation, o->map, lw, &coords);
    const analysis::Ecg e = simulate_ecg(lw, T, ap, o->ecg, coords);
    write_atomically(c->output, [&](std::ostream& os) { analysis::write_ecg_csv(os, e); });
    log(*c, "ecg", "wrote " + c->output + " (" + std::to_string(e.samples()) + " samples)");
  });
}

} // namespace ecgtwin::cli
