#include "analysis/beats.h"

#include "core/errors.h"

#include <algorithm>
#include <cmath>

namespace ecgtwin::analysis {
namespace {

// Linear-interpolated percentile of sorted values (numpy's default).
double pct(const std::vector<double>& s, double q) {
  const double pos = q * (s.size() - 1);
  const size_t i = static_cast<size_t>(pos);
  if (i + 1 >= s.size()) return s.back();
  return s[i] + (pos - i) * (s[i + 1] - s[i]);
}

double pearson(const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  const Eigen::ArrayXd x = a.array() - a.mean(), y = b.array() - b.mean();
  const double d = std::sqrt((x * x).sum() * (y * y).sum());
  return d > 0 ? (x * y).sum() / d : 0.0;
}

// The isoelectric level of one beat (window block m, R at row `r`): per lead, the mean of
// the `width` samples, starting in [r - from, r - to - width + 1], of least summed range
// over the usable leads. Returns the start row (or -1 when the search range is empty).
long isoelectric(const Eigen::MatrixXd& m, long r, long from, long to, long width,
                 const std::vector<bool>& usable, Eigen::RowVectorXd& level) {
  level = Eigen::RowVectorXd::Zero(m.cols());
  const long lo = std::max(0L, r - from), hi = r - to - width + 1;
  long best = -1;
  double best_range = 0;
  for (long s = lo; s <= hi; ++s) {
    double range = 0;
    for (long j = 0; j < m.cols(); ++j)
      if (usable[j]) range += m.col(j).segment(s, width).maxCoeff() - m.col(j).segment(s, width).minCoeff();
    if (best < 0 || range < best_range) { best = s; best_range = range; }
  }
  if (best >= 0) level = m.middleRows(best, width).colwise().mean();
  return best;
}

// Which leads are usable; a warning per excluded or doubtful lead.
void check_usable(const Ecg& raw, const LeadCheckOptions& checks, const std::string& who, BeatAnalysis& r) {
  const auto status = check_leads(raw, checks);
  for (long j = 0; j < raw.mv.cols(); ++j) {
    r.usable.push_back(status[j].usable);
    if (!status[j].usable) r.warnings.push_back("lead " + raw.leads[j] + " " + status[j].problem + ": excluded");
    if (!status[j].warning.empty()) r.warnings.push_back("lead " + raw.leads[j] + " " + status[j].warning);
  }
  if (std::none_of(r.usable.begin(), r.usable.end(), [](bool b) { return b; }))
    throw AlgorithmError(who + ": no usable lead (" + (r.warnings.empty() ? "none" : r.warnings.front()) + ")");
}

// The beat matrix: the window [R - before, R + after] of every beat that fits the record.
void cut_beats(const Ecg& raw, const BeatOptions& o, const std::string& who, BeatAnalysis& r) {
  const double fs = raw.fs_hz;
  r.before = std::lround(o.before_ms * fs / 1000.0);
  r.after = std::lround(o.after_ms * fs / 1000.0);
  const long n = raw.samples(), w = r.before + r.after + 1;
  for (size_t b = 0; b < r.peaks.beats.size(); ++b) {
    const long c = r.peaks.beats[b];
    if (c - r.before < 0 || c + r.after >= n) continue;
    r.used_beats.push_back(static_cast<long>(b));
    r.matrix.push_back(r.filtered.mv.block(c - r.before, 0, w, raw.mv.cols()));
  }
  if (r.matrix.empty())
    throw AlgorithmError(who + ": " + std::to_string(r.peaks.beats.size()) +
                         " beat(s) detected but no beat window fits the record");
}

// Per-beat baseline correction (BeatOptions::baseline).
void subtract_baselines(const Ecg& raw, const BeatOptions& o, BeatAnalysis& r) {
  const double fs = raw.fs_hz;
  const long nb = static_cast<long>(r.matrix.size());
  r.baseline_mv = Eigen::MatrixXd::Zero(nb, raw.mv.cols());
  if (!o.baseline) return;
  auto samples = [&](double ms) { return std::lround(ms * fs / 1000.0); };
  const long width = std::max(1L, samples(o.iso_width_ms));
  for (long b = 0; b < nb; ++b) {
    Eigen::RowVectorXd level;
    const long s = isoelectric(r.matrix[b], r.before, samples(o.iso_from_ms), samples(o.iso_to_ms), width, r.usable, level);
    if (s < 0)
      throw BaselineWindowError("baseline window [R - " + std::to_string(o.iso_from_ms) + ", R - " +
                                std::to_string(o.iso_to_ms) + "] ms does not fit the beat window");
    r.matrix[b].rowwise() -= level;
    r.baseline_mv.row(b) = level;
    r.iso_start_ms.push_back((s - r.before) * 1000.0 / fs);
  }
}

// The mean and median beats and the envelope percentiles, sample by sample.
void summarise_beats(const Ecg& raw, BeatAnalysis& r) {
  const double fs = raw.fs_hz;
  const long nl = raw.mv.cols(), nb = static_cast<long>(r.matrix.size()), w = r.before + r.after + 1;
  for (Ecg* e : {&r.mean, &r.median}) {
    e->fs_hz = fs;
    e->t0_ms = -r.before * 1000.0 / fs;
    e->leads = raw.leads;
    e->source = raw.source;
    e->mv = Eigen::MatrixXd::Zero(w, nl);
  }
  for (Eigen::MatrixXd* m : {&r.env_min, &r.env_p5, &r.env_p25, &r.env_p75, &r.env_p95, &r.env_max})
    *m = Eigen::MatrixXd::Zero(w, nl);
  for (const auto& m : r.matrix) r.mean.mv += m / static_cast<double>(nb);
  std::vector<double> s(static_cast<size_t>(nb));
  for (long j = 0; j < nl; ++j)
    for (long t = 0; t < w; ++t) {
      for (long b = 0; b < nb; ++b) s[b] = r.matrix[b](t, j);
      std::sort(s.begin(), s.end());
      r.env_min(t, j) = s.front();
      r.env_max(t, j) = s.back();
      r.env_p5(t, j) = pct(s, 0.05);
      r.env_p25(t, j) = pct(s, 0.25);
      r.median.mv(t, j) = pct(s, 0.5);
      r.env_p75(t, j) = pct(s, 0.75);
      r.env_p95(t, j) = pct(s, 0.95);
    }
}

void measure_variability(BeatAnalysis& r) {
  const long nl = r.mean.mv.cols(), nb = static_cast<long>(r.matrix.size()), w = r.mean.mv.rows();
  r.variability.assign(static_cast<size_t>(nl), LeadVariability{});
  for (long j = 0; j < nl; ++j) {
    if (!r.usable[j]) continue;
    LeadVariability& v = r.variability[j];
    double ss = 0, cc = 0;
    for (const auto& m : r.matrix) {
      ss += (m.col(j) - r.mean.mv.col(j)).squaredNorm();
      cc += pearson(m.col(j), r.mean.mv.col(j));
    }
    v.rms_deviation_uv = 1000.0 * std::sqrt(ss / (static_cast<double>(nb) * w));
    v.mean_cc = cc / nb;
    const Eigen::VectorXd width = r.env_max.col(j) - r.env_min.col(j);
    v.envelope_width_mean_uv = 1000.0 * width.mean();
    v.envelope_width_max_uv = 1000.0 * width.maxCoeff();
    v.p5_p95_width_mean_uv = 1000.0 * (r.env_p95.col(j) - r.env_p5.col(j)).mean();
  }
}

} // namespace

BeatAnalysis analyse_beats(const Ecg& raw_in, const BeatOptions& o) {
  bool all12 = true;
  for (const auto& l : standard_leads()) all12 = all12 && raw_in.lead_index(l) >= 0;
  const Ecg raw = all12 ? standard_12_leads(raw_in) : raw_in;
  const std::string who = raw.source.empty() ? std::string("the recording") : raw.source;
  BeatAnalysis r;
  check_usable(raw, o.checks, who, r);
  const Sos sos = design_study_filter(raw.fs_hz, o.filter, r.notes);
  r.filtered = filter_ecg(raw, sos);
  RPeakOptions po = o.peaks;
  if (!o.reference_lead.empty()) {
    po.reference_lead = raw.lead_index(o.reference_lead);
    if (po.reference_lead < 0 || !r.usable[po.reference_lead])
      throw UsageError("reference lead '" + o.reference_lead + "' is not a usable lead of " + who);
  }
  r.peaks = detect_r_peaks(r.filtered, r.usable, po);
  if (r.peaks.beats.empty()) throw AlgorithmError(who + ": no detectable beat");
  cut_beats(raw, o, who, r);
  subtract_baselines(raw, o, r);
  summarise_beats(raw, r);
  measure_variability(r);
  return r;
}

} // namespace ecgtwin::analysis
