// ecgtwin ecg: the 12-lead ECG (CSV, mV, 1 ms steps) from lead weights and activation.
#include "analysis/ecg_csv.h"
#include "common.h"
#include "forward/ecg_simulation.h"
#include "core/atomic_file.h"
#include "core/errors.h"

#include <cmath>
#include <tbb/info.h>

namespace ecgtwin::cli {

namespace {

/// Peak memory of simulate_ecg for n samples and E electrodes, bytes: it keeps 64
/// partial n x E sums (one per node group, so that the result does not depend on the
/// thread count) plus the total, one n x 64 block per thread, and the 12 leads with the
/// CSV text (~12 numbers of ~13 characters per sample). Measured: 1e6 ms at 1 ms with 9
/// electrodes peaked at 5.6 GB; this gives 5.3 GB.
double ecg_memory_bytes(double n, double electrodes, double threads) {
  return n * (8.0 * (electrodes * 66 + 64 * threads + 13) + 12 * 13);
}

} // namespace

void verb_ecg(CLI::App& app) {
  auto c = std::make_shared<Common>();
  struct Opts { std::string weights, activation, map, ap; forward::EcgOptions ecg; };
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
  auto max_gb = std::make_shared<double>(4.0);
  sub->add_option("--max-memory", *max_gb, "Refuse up front a run estimated to need more memory than this, GB")
      ->capture_default_str();
  add_output(sub, *c, "ECG CSV: time_ms,I,II,III,aVR,aVL,aVF,V1..V6 (mV)");
  add_threads(sub, *c);
  add_quiet(sub, *c);
  sub->callback([c, o, max_gb] {
    const auto limit = apply_threads(*c);
    if (!(o->ecg.duration_ms > 0) || !std::isfinite(o->ecg.duration_ms) || !(o->ecg.dt_ms > 0) || !std::isfinite(o->ecg.dt_ms))
      throw UsageError("--duration and --dt must be positive finite numbers of ms");
    const double samples = std::floor(o->ecg.duration_ms / o->ecg.dt_ms) + 1;
    const double threads = c->threads > 0 ? c->threads : tbb::info::default_concurrency();
    auto refuse_above_limit = [&](double electrodes) {
      const double need = ecg_memory_bytes(samples, electrodes, threads);
      if (need <= *max_gb * 1e9) return;
      char line[256];
      std::snprintf(line, sizeof line, "--duration %g ms at --dt %g ms (%.0f samples, %.0f electrodes) needs about %.1f GB of memory, above --max-memory %g GB",
                    o->ecg.duration_ms, o->ecg.dt_ms, samples, electrodes, need / 1e9, *max_gb);
      throw UsageError(line);
    };
    refuse_above_limit(9); // a 12-lead ECG needs at least 9 electrodes: refuse before reading anything
    const forward::LeadWeights lw = forward::read_lead_weights(o->weights);
    refuse_above_limit(double(lw.W.rows()));
    const forward::ApTemplate ap = o->ap.empty() ? forward::ApTemplate{} : forward::read_ap_template(o->ap);
    forward::ApdCoordinates coords; // transmural and apico-basal coordinates for the APD gradients
    const Eigen::VectorXd T = forward::read_model_activation(o->activation, o->map, lw, &coords);
    const analysis::Ecg e = forward::simulate_ecg(lw, T, ap, o->ecg, coords);
    write_atomically(c->output, [&](std::ostream& os) { analysis::write_ecg_csv(os, e); });
    log(*c, "ecg", "wrote " + c->output + " (" + std::to_string(e.samples()) + " samples)");
  });
}

} // namespace ecgtwin::cli
