// Fiducial points of an ECG and the fit of a model's ECG to a beat (calibration.h).
#include "forward/calibration.h"

#include "core/atomic_file.h"
#include "core/errors.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>

namespace ecgtwin::forward {
namespace {

/// Centred moving average over n samples, per lead (shorter at the ends).
Eigen::MatrixXd smooth(const Eigen::MatrixXd& x, long n) {
  if (n <= 1) return x;
  Eigen::MatrixXd y(x.rows(), x.cols());
  for (long k = 0; k < x.rows(); ++k) {
    const long a = std::max(0L, k - n / 2), b = std::min(long(x.rows()) - 1, k + (n - 1) / 2);
    y.row(k) = x.middleRows(a, b - a + 1).colwise().mean();
  }
  return y;
}

/// Centred difference per sample (one-sided at the ends), per column, divided by dt.
Eigen::MatrixXd derivative(const Eigen::MatrixXd& x, double dt) {
  Eigen::MatrixXd d(x.rows(), x.cols());
  const long n = x.rows();
  for (long k = 0; k < n; ++k) {
    const long a = std::max(0L, k - 1), b = std::min(n - 1, k + 1);
    d.row(k) = (x.row(b) - x.row(a)) / (double(b - a) * dt);
  }
  return d;
}

} // namespace

Ecg resample_12_leads(const Ecg& in, double fs_hz) {
  const Ecg e = standard_12_leads(in);
  if (e.samples() < 2) throw AlgorithmError(e.source + ": fewer than two samples");
  const double step_in = 1000.0 / e.fs_hz, step = 1000.0 / fs_hz;
  const double duration = double(e.samples() - 1) * step_in;
  const long n = long(std::floor(duration / step + 1e-9)) + 1;
  Ecg out = e;
  out.fs_hz = fs_hz;
  out.mv.resize(n, 12);
  for (long k = 0; k < n; ++k) {
    const double x = double(k) * step / step_in;
    const long i = std::min(long(x), e.samples() - 2);
    const double w = x - double(i);
    out.mv.row(k) = (1 - w) * e.mv.row(i) + w * e.mv.row(i + 1);
  }
  return out;
}

Delineation delineate(const Ecg& ecg) {
  const double dt = 1000.0 / ecg.fs_hz;
  const long n = ecg.samples(), gap = long(std::lround(20 / dt)), after = long(std::lround(60 / dt));
  if (n < 3 * after) throw AlgorithmError(ecg.source + ": too short for a QRS and a T wave");
  const Eigen::MatrixXd x = smooth(ecg.mv, std::lround(4 / dt));
  const Eigen::VectorXd s = derivative(x, dt).rowwise().norm();
  long peak;
  const double thr = 0.06 * s.maxCoeff(&peak);
  auto above = [&](long a, long b) { // any s > thr in [a, b)
    for (long k = std::max(0L, a); k < std::min(n, b); ++k)
      if (s[k] > thr) return true;
    return false;
  };
  long on = peak, off = peak;
  while (on > 0 && above(on - gap, on)) --on;
  while (off < n - 1 && above(off + 1, off + 1 + gap)) ++off;
  Delineation d;
  const long b0 = std::max(0L, on - long(std::lround(10 / dt)));
  d.baseline = x.middleRows(b0, on - b0 + 1).colwise().mean().transpose();
  const Eigen::VectorXd m = (x.rowwise() - d.baseline.transpose()).rowwise().norm();
  const long lo = std::min(n - 2, off + after);
  long tp;
  m.segment(lo, n - lo).maxCoeff(&tp);
  tp += lo;
  const Eigen::VectorXd dm = derivative(m, dt);
  long fall, rise;
  dm.segment(tp, n - tp).minCoeff(&fall);
  fall += tp;
  const double end_level = m.segment(tp, n - tp).minCoeff();
  const long rise_from = std::min(tp, off + long(std::lround(20 / dt)));
  dm.segment(rise_from, tp - rise_from + 1).maxCoeff(&rise);
  rise += rise_from;
  const double st_level = m.segment(off, rise - off + 1).minCoeff();
  auto time = [&](long k) { return ecg.t0_ms + double(k) * dt; };
  d.qrs_on = time(on), d.qrs_off = time(off), d.t_peak = time(tp);
  d.t_end = std::min(time(n - 1), time(fall) + (m[fall] - end_level) / std::max(-dm[fall], 1e-12));
  d.t_on = std::max(d.qrs_off, time(rise) - (m[rise] - st_level) / std::max(dm[rise], 1e-12));
  for (int lead = 0; lead < int(ecg.mv.cols()); ++lead) {
    double area = 0;
    for (long k = 0; k < n; ++k)
      if (time(k) >= d.t_on && time(k) <= d.t_end) area += x(k, lead) - d.baseline[lead];
    d.t_polarity.push_back(area >= 0 ? 1 : -1);
    d.t_area.push_back(area * dt);
  }
  return d;
}

namespace {

double pearson(const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  const Eigen::ArrayXd x = a.array() - a.mean(), y = b.array() - b.mean();
  const double den = std::sqrt((x * x).sum() * (y * y).sum());
  return den > 0 ? (x * y).sum() / den : 0;
}

/// Rows of `e` (minus `level`) at beat times from..to shifted by `lag_ms` (model time =
/// beat time + lag); samples outside the record repeat its end rows.
Eigen::MatrixXd window_rows(const Ecg& e, const double window[2], double lag_ms,
                            const Eigen::VectorXd& level, double t0_beat) {
  const double dt = 1000.0 / e.fs_hz;
  const long first = std::lround((window[0] - t0_beat) / dt), last = std::lround((window[1] - t0_beat) / dt);
  Eigen::MatrixXd w(std::max(1L, last - first + 1), e.mv.cols());
  for (long k = 0; k < w.rows(); ++k) {
    const double t = t0_beat + double(first + k) * dt + lag_ms;
    const long i = std::min(e.samples() - 1, std::max(0L, std::lround((t - e.t0_ms) / dt)));
    w.row(k) = e.mv.row(i) - level.transpose();
  }
  return w;
}

} // namespace

BeatComparison::BeatComparison(const Ecg& beat_in, double fs_hz)
    : beat(resample_12_leads(beat_in, fs_hz)), fiducials(delineate(beat)) {
  qrs_window[0] = fiducials.qrs_on - 10, qrs_window[1] = fiducials.qrs_off + 10;
  t_window[0] = fiducials.qrs_off + 40, t_window[1] = fiducials.t_end + 20;
  beat_qrs = window_rows(beat, qrs_window, 0, fiducials.baseline, beat.t0_ms);
  beat_t = window_rows(beat, t_window, 0, fiducials.baseline, beat.t0_ms);
}

FitReport BeatComparison::compare(const Ecg& model_in) const {
  const Ecg model = resample_12_leads(model_in, beat.fs_hz);
  const Delineation dm = delineate(model);
  FitReport r;
  r.qrs_beat_ms = fiducials.qrs_ms(), r.qt_beat_ms = fiducials.qt_ms();
  r.qrs_model_ms = dm.qrs_ms(), r.qt_model_ms = dm.qt_ms();
  std::copy(qrs_window, qrs_window + 2, r.qrs_window), std::copy(t_window, t_window + 2, r.t_window);
  // The lag: the integer step within ±40 ms of the QRS onsets' offset maximising the QRS product.
  const double dt = 1000.0 / beat.fs_hz, lag0 = std::round((dm.qrs_on - fiducials.qrs_on) / dt) * dt;
  double best = -INFINITY;
  for (double lag = lag0 - 40; lag <= lag0 + 40 + 1e-9; lag += dt) {
    const double dot = (window_rows(model, qrs_window, lag, dm.baseline, beat.t0_ms).array() * beat_qrs.array()).sum();
    if (dot > best) best = dot, r.lag_ms = lag;
  }
  const Eigen::MatrixXd mq = window_rows(model, qrs_window, r.lag_ms, dm.baseline, beat.t0_ms);
  const Eigen::MatrixXd mt = window_rows(model, t_window, r.lag_ms, dm.baseline, beat.t0_ms);
  const double mm = mq.squaredNorm() + mt.squaredNorm();
  r.gain = mm > 0 ? ((mq.array() * beat_qrs.array()).sum() + (mt.array() * beat_t.array()).sum()) / mm : 1;
  const double rows_q = double(mq.rows()), rows_t = double(mt.rows());
  for (int l = 0; l < 12; ++l) {
    FitLead f;
    f.lead = beat.leads[size_t(l)];
    f.cc_qrs = pearson(mq.col(l), beat_qrs.col(l)), f.cc_t = pearson(mt.col(l), beat_t.col(l));
    f.rmse_qrs = std::sqrt((r.gain * mq.col(l) - beat_qrs.col(l)).squaredNorm() / rows_q);
    f.rmse_t = std::sqrt((r.gain * mt.col(l) - beat_t.col(l)).squaredNorm() / rows_t);
    f.t_polarity_model = dm.t_polarity[size_t(l)], f.t_polarity_beat = fiducials.t_polarity[size_t(l)];
    f.t_area_model = r.gain * dm.t_area[size_t(l)], f.t_area_beat = fiducials.t_area[size_t(l)];
    r.leads.push_back(f);
  }
  r.relative_residual_qrs = (r.gain * mq - beat_qrs).squaredNorm() / std::max(beat_qrs.squaredNorm(), 1e-30);
  r.relative_residual_t = (r.gain * mt - beat_t).squaredNorm() / std::max(beat_t.squaredNorm(), 1e-30);
  return r;
}

double FitReport::median_cc(bool t_wave) const {
  std::vector<double> c;
  for (const auto& l : leads) c.push_back(t_wave ? l.cc_t : l.cc_qrs);
  if (c.empty()) return 0;
  std::sort(c.begin(), c.end());
  return c.size() % 2 ? c[c.size() / 2] : (c[c.size() / 2 - 1] + c[c.size() / 2]) / 2;
}

void write_fit_report(const std::string& path, const FitReport& r) {
  nlohmann::ordered_json j;
  j["units"] = {{"cc", "1"}, {"rmse", "mV"}, {"durations", "ms"}, {"gain", "1"}};
  j["qrs_ms"] = {{"model", r.qrs_model_ms}, {"beat", r.qrs_beat_ms}};
  j["qt_ms"] = {{"model", r.qt_model_ms}, {"beat", r.qt_beat_ms}};
  j["median_cc"] = {{"qrs", r.median_cc(false)}, {"t", r.median_cc(true)}};
  int right = 0;
  for (const auto& l : r.leads) right += l.t_polarity_model == l.t_polarity_beat;
  j["t_polarity_right"] = right;
  j["gain"] = r.gain, j["lag_ms"] = r.lag_ms;
  j["qrs_window_ms"] = {r.qrs_window[0], r.qrs_window[1]}, j["t_window_ms"] = {r.t_window[0], r.t_window[1]};
  j["evaluations"] = {{"activation_and_ecg", r.evaluations}, {"ecg_only", r.ecg_only_evaluations}};
  j["objective"] = r.objective;
  for (const auto& l : r.leads)
    j["leads"].push_back({{"lead", l.lead}, {"cc_qrs", l.cc_qrs}, {"cc_t", l.cc_t}, {"rmse_qrs", l.rmse_qrs},
                          {"rmse_t", l.rmse_t}, {"t_polarity_model", l.t_polarity_model},
                          {"t_polarity_beat", l.t_polarity_beat}, {"t_area_model", l.t_area_model},
                          {"t_area_beat", l.t_area_beat}});
  write_atomically(path, [&](std::ostream& os) { os << j.dump(1) << '\n'; });
}

} // namespace ecgtwin::forward
