// ecgtwin beats: R peaks, beat matrix, mean/median beat, envelope and variability of a
// recording (WFDB .hea or ECG CSV). See docs/analysis.md.
#include "analysis/beats.h"
#include "analysis/beats_io.h"
#include "analysis/ecg_csv.h"
#include "common.h"
#include "core/atomic_file.h"
#include "core/errors.h"
#include "core/parse_number.h"

#include <iostream>
#include <map>
#include <optional>

namespace ecgtwin::cli {

namespace {
/// A filter cut-off: 0 (no filter) or a positive finite frequency in Hz.
CLI::Validator cut_off(const std::string& name) {
  return CLI::Validator(
      [name](std::string& v) {
        const std::optional<double> hz = parse_double(v);
        if (!hz || !(*hz >= 0) || !(*hz < 1e6)) return name + " " + v + ": give 0 (no filter) or a cut-off in Hz > 0";
        return std::string();
      },
      "", "cut-off");
}

analysis::BeatAnalysis analyse(const analysis::Ecg& raw, const analysis::BeatOptions& opt) {
  try {
    return analysis::analyse_beats(raw, opt);
  } catch (const analysis::BaselineWindowError& e) {
    throw UsageError(std::string(e.what()) + " (lengthen --before or use --no-baseline)");
  }
}
} // namespace

void verb_beats(CLI::App& app) {
  auto c = std::make_shared<Common>();
  auto in = std::make_shared<std::string>();
  auto opt = std::make_shared<analysis::BeatOptions>();
  struct Extra {
    std::string mean, median, envelope, matrix, filtered;
  };
  auto x = std::make_shared<Extra>();
  auto* sub = app.add_subcommand("beats", "R peaks, beat matrix, mean/median beat, envelope and variability of an ECG");
  add_input(sub, *in, "RECORD", "WFDB header (.hea; formats 16, 212, 16x1+24) or ECG CSV");
  add_output(sub, *c, "Summary JSON (R peaks, variability, notes, warnings)", false);
  add_json(sub, *c);
  add_quiet(sub, *c);
  sub->add_option("--mean", x->mean, "Mean beat, ECG CSV (time_ms relative to the R, mV)")->check(output_file());
  sub->add_option("--median", x->median, "Median beat, ECG CSV")->check(output_file());
  sub->add_option("--envelope", x->envelope, "Envelope CSV: time_ms,lead,min,p5,p25,median,p75,p95,max")->check(output_file());
  sub->add_option("--matrix", x->matrix, "Beat matrix CSV: beat,time_ms,<leads>")->check(output_file());
  sub->add_option("--filtered", x->filtered, "The filtered recording, ECG CSV")->check(output_file());
  sub->add_option("--mains", opt->filter.mains_hz, "Mains frequency of the band-stop (50, 60; 0 = none)")
      ->check(CLI::IsMember({0.0, 50.0, 60.0}))->capture_default_str();
  sub->add_option("--highpass", opt->filter.highpass_hz, "High-pass cut-off, Hz (0 = none)")
      ->check(cut_off("--highpass"))->capture_default_str();
  sub->add_option("--lowpass", opt->filter.lowpass_hz, "Low-pass cut-off, Hz (0 = none)")
      ->check(cut_off("--lowpass"))->capture_default_str();
  sub->add_option("--before", opt->before_ms, "Beat window before the R, ms")->check(CLI::NonNegativeNumber)->capture_default_str();
  sub->add_option("--after", opt->after_ms, "Beat window after the R, ms")->check(CLI::NonNegativeNumber)->capture_default_str();
  sub->add_flag("--no-baseline", [opt](std::int64_t) { opt->baseline = false; },
                "Do not subtract each beat's isoelectric (PR-segment) level");
  const std::map<std::string, analysis::RFiducial> fiducials{{"r", analysis::RFiducial::r_wave},
                                                             {"dominant", analysis::RFiducial::dominant}};
  sub->add_option("--fiducial", opt->peaks.fiducial,
                  "Each lead's R: r = apex of the positive R/r wave (LUDB's rule), dominant = largest |deflection|")
      ->transform(CLI::CheckedTransformer(fiducials, CLI::ignore_case))->default_str("r");
  sub->add_option("--reference-lead", opt->reference_lead, "Lead whose R times the beats (default: the most prominent R)");
  sub->callback([c, in, opt, x] {
    const analysis::Ecg raw = analysis::read_ecg(*in);
    const analysis::BeatAnalysis a = analyse(raw, *opt);
    for (const auto& n : a.notes) log(*c, "beats", "note: " + n);
    for (const auto& w : a.warnings) log(*c, "beats", "warning: " + w);
    const nlohmann::json j = analysis::beats_summary(a);
    if (!c->output.empty()) write_atomically(c->output, [&](std::ostream& out) { out << j.dump(2) << '\n'; });
    if (!x->mean.empty()) write_atomically(x->mean, [&](std::ostream& out) { analysis::write_ecg_csv(out, a.mean); });
    if (!x->median.empty()) write_atomically(x->median, [&](std::ostream& out) { analysis::write_ecg_csv(out, a.median); });
    if (!x->filtered.empty())
      write_atomically(x->filtered, [&](std::ostream& out) { analysis::write_ecg_csv(out, a.filtered); });
    if (!x->envelope.empty()) analysis::write_envelope_csv(x->envelope, a);
    if (!x->matrix.empty()) analysis::write_beat_matrix_csv(x->matrix, a);
    if (c->json) std::cout << j.dump(2) << '\n';
    log(*c, "beats", std::to_string(a.peaks.beats.size()) + " beats detected, " + std::to_string(a.used_beats.size()) +
                         " used, reference lead " + a.filtered.leads[a.peaks.reference_lead]);
  });
}

} // namespace ecgtwin::cli
