#include "analysis/beats_io.h"

#include "core/atomic_file.h"

#include <cmath>
#include <cstdio>

namespace ecgtwin::analysis {
namespace {

double round_to(double v, double q) { return std::round(v / q) * q; }

} // namespace

nlohmann::json beats_summary(const BeatAnalysis& a) {
  using nlohmann::json;
  const Ecg& e = a.filtered;
  const double ms = 1000.0 / e.fs_hz;
  json j;
  j["units"] = {{"time", "ms"}, {"amplitude", "mV"}, {"variability", "uV"}, {"fs", "Hz"}, {"mean_cc", "none"}};
  j["record"] = e.source;
  j["fs_hz"] = e.fs_hz;
  j["samples"] = e.samples();
  j["leads"] = e.leads;
  j["notes"] = a.notes;
  j["warnings"] = a.warnings;
  j["window_ms"] = {-a.before * ms, a.after * ms};
  if (!a.iso_start_ms.empty()) {
    json level = json::object();
    for (size_t l = 0; l < e.leads.size(); ++l) {
      json v = json::array();
      for (long b = 0; b < a.baseline_mv.rows(); ++b) v.push_back(round_to(a.baseline_mv(b, static_cast<long>(l)), 1e-6));
      level[e.leads[l]] = v;
    }
    json starts = json::array();
    for (double t : a.iso_start_ms) starts.push_back(round_to(t, 1e-6));
    j["baseline"] = {{"method", "per beat: mean of the flattest PR-segment window, subtracted"},
                     {"iso_start_ms", starts}, {"level_mv", level}};
  } else {
    j["baseline"] = nullptr;
  }
  j["reference_lead"] = e.leads[a.peaks.reference_lead];
  j["r_fiducial"] = a.peaks.fiducial == RFiducial::dominant ? "dominant" : "r_wave";
  json beats = json::array();
  std::vector<bool> used(a.peaks.beats.size(), false);
  for (long b : a.used_beats) used[b] = true;
  for (size_t b = 0; b < a.peaks.beats.size(); ++b)
    beats.push_back({{"sample", a.peaks.beats[b]}, {"time_ms", round_to(e.t0_ms + a.peaks.beats[b] * ms, 1e-6)},
                     {"used", static_cast<bool>(used[b])}});
  j["beats"] = beats;
  j["beats_detected"] = a.peaks.beats.size();
  j["beats_used"] = a.used_beats.size();
  json per_lead = json::object(), var = json::object();
  LeadVariability mean;
  int usable = 0;
  for (size_t l = 0; l < e.leads.size(); ++l) {
    json r = json::array();
    for (long b = 0; b < a.peaks.lead_r.rows(); ++b) r.push_back(a.peaks.lead_r(b, static_cast<long>(l)));
    per_lead[e.leads[l]] = r;
    if (!a.usable[l]) { var[e.leads[l]] = nullptr; continue; }
    const LeadVariability& v = a.variability[l];
    var[e.leads[l]] = {{"rms_deviation_uv", round_to(v.rms_deviation_uv, 1e-4)}, {"mean_cc", round_to(v.mean_cc, 1e-6)},
                       {"envelope_width_mean_uv", round_to(v.envelope_width_mean_uv, 1e-4)},
                       {"envelope_width_max_uv", round_to(v.envelope_width_max_uv, 1e-4)},
                       {"p5_p95_width_mean_uv", round_to(v.p5_p95_width_mean_uv, 1e-4)}};
    mean.rms_deviation_uv += v.rms_deviation_uv;
    mean.mean_cc += v.mean_cc;
    mean.envelope_width_mean_uv += v.envelope_width_mean_uv;
    mean.envelope_width_max_uv += v.envelope_width_max_uv;
    mean.p5_p95_width_mean_uv += v.p5_p95_width_mean_uv;
    ++usable;
  }
  j["lead_r_samples"] = per_lead;
  j["variability"] = var;
  j["variability_mean"] = {{"rms_deviation_uv", round_to(mean.rms_deviation_uv / usable, 1e-4)},
                           {"mean_cc", round_to(mean.mean_cc / usable, 1e-6)},
                           {"envelope_width_mean_uv", round_to(mean.envelope_width_mean_uv / usable, 1e-4)},
                           {"envelope_width_max_uv", round_to(mean.envelope_width_max_uv / usable, 1e-4)},
                           {"p5_p95_width_mean_uv", round_to(mean.p5_p95_width_mean_uv / usable, 1e-4)}};
  return j;
}

void write_beat_matrix_csv(const std::string& path, const BeatAnalysis& a) {
  write_atomically(path, [&](std::ostream& out) {
    out << "beat,time_ms";
    for (const auto& l : a.filtered.leads) out << ',' << l;
    out << '\n';
    char buf[64];
    for (size_t b = 0; b < a.matrix.size(); ++b)
      for (long t = 0; t < a.matrix[b].rows(); ++t) {
        std::snprintf(buf, sizeof buf, "%zu,%.10g", b, (t - a.before) * 1000.0 / a.filtered.fs_hz);
        out << buf;
        for (long l = 0; l < a.matrix[b].cols(); ++l) {
          std::snprintf(buf, sizeof buf, ",%.10g", a.matrix[b](t, l));
          out << buf;
        }
        out << '\n';
      }
  });
}

void write_envelope_csv(const std::string& path, const BeatAnalysis& a) {
  write_atomically(path, [&](std::ostream& out) {
    out << "time_ms,lead,min,p5,p25,median,p75,p95,max\n";
    char buf[256];
    for (long l = 0; l < a.env_min.cols(); ++l)
      for (long t = 0; t < a.env_min.rows(); ++t) {
        std::snprintf(buf, sizeof buf, "%.10g,%s,%.10g,%.10g,%.10g,%.10g,%.10g,%.10g,%.10g\n",
                      (t - a.before) * 1000.0 / a.filtered.fs_hz, a.filtered.leads[l].c_str(), a.env_min(t, l),
                      a.env_p5(t, l), a.env_p25(t, l), a.median.mv(t, l), a.env_p75(t, l), a.env_p95(t, l),
                      a.env_max(t, l));
        out << buf;
      }
  });
}

} // namespace ecgtwin::analysis
