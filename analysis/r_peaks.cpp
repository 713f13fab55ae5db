#include "analysis/r_peaks.h"

#include "analysis/sos_filter.h"
#include "core/errors.h"

#include <algorithm>
#include <cmath>
#include <numeric>

namespace ecgtwin::analysis {
namespace {

// The q-quantile (lower, by nth_element) of p[0..n), using `scratch` as work space.
double percentile(const double* p, long n, double q, std::vector<double>& scratch) {
  scratch.assign(p, p + n);
  const long k = std::clamp(static_cast<long>(q * (n - 1)), 0L, n - 1);
  std::nth_element(scratch.begin(), scratch.begin() + k, scratch.end());
  return scratch[static_cast<size_t>(k)];
}

// Centred moving average of odd width w (shorter at the ends) of x[0..n) into y[0..n);
// c is work space.
void moving_average(const double* x, long n, long w, double* y, std::vector<double>& c) {
  const long h = w / 2;
  c.resize(static_cast<size_t>(n + 1));
  c[0] = 0;
  for (long i = 0; i < n; ++i) c[i + 1] = c[i] + x[i];
  for (long i = 0; i < n; ++i) {
    const long a = std::max(0L, i - h), b = std::min(n, i + h + 1);
    y[i] = (c[b] - c[a]) / static_cast<double>(w);
  }
}

struct Fused {
  Eigen::VectorXd energy, slope; // integrated and squared-slope signals, lead-normalised
};

Fused fuse(const Ecg& ecg, const std::vector<bool>& usable, const RPeakOptions& o, std::vector<double>& scratch) {
  const long n = ecg.samples();
  const double fs = ecg.fs_hz;
  const Sos bp = butter_bandpass(o.band_order, o.band_low_hz, std::min(o.band_high_hz, 0.45 * fs), fs);
  const long w = 2 * std::lround(o.integration_ms * fs / 2000.0) + 1;
  Fused f{Eigen::VectorXd::Zero(n), Eigen::VectorXd::Zero(n)};
  std::vector<long> cols;
  for (long j = 0; j < ecg.mv.cols(); ++j) if (usable[j]) cols.push_back(j);
  Eigen::MatrixXd yb;
  if (cols.size() == 1) {
    yb = sosfiltfilt(bp, ecg.mv.col(cols[0]));
  } else {
    Eigen::MatrixXd u(n, static_cast<long>(cols.size()));
    for (size_t k = 0; k < cols.size(); ++k) u.col(static_cast<long>(k)) = ecg.mv.col(cols[k]);
    yb = sosfiltfilt_columns(bp, u);
  }
  int used = 0;
  std::vector<double> sq(static_cast<size_t>(n), 0.0), m(static_cast<size_t>(n)), c;
  for (long k = 0; k < yb.cols(); ++k) {
    const double* y = yb.col(k).data();
    for (long i = 2; i + 2 < n; ++i) {
      const double d = (2 * y[i + 2] + y[i + 1] - y[i - 1] - 2 * y[i - 2]) * fs / 8.0;
      sq[i] = d * d;
    }
    moving_average(sq.data(), n, w, m.data(), c);
    const double scale = percentile(m.data(), n, 0.98, scratch);
    if (!(scale > 0)) continue;
    const double inv = 1.0 / scale;
    double* e = f.energy.data();
    double* sl = f.slope.data();
    for (long i = 0; i < n; ++i) {
      e[i] += m[i] * inv;
      sl[i] += sq[i] * inv;
    }
    ++used;
  }
  if (used > 1) { f.energy /= used; f.slope /= used; }
  return f;
}

// Pan-Tompkins decision over candidate peaks of the fused energy.
std::vector<long> decide(const Fused& f, double fs, const RPeakOptions& o, double median,
                         std::vector<double>& scratch) {
  const Eigen::VectorXd& e = f.energy;
  const long n = e.size(), refr = std::lround(o.refractory_ms * fs / 1000.0);
  const long tw = std::lround(o.t_wave_ms * fs / 1000.0), hw = std::lround(o.integration_ms * fs / 2000.0);
  std::vector<long> cand;
  const double floor = o.min_strength * median;
  for (long i = 1; i + 1 < n; ++i)
    if (e(i) > e(i - 1) && e(i) >= e(i + 1) && e(i) > 0 && e(i) >= floor) cand.push_back(i);
  // Non-maximum suppression within the refractory period (largest first, ties by time).
  std::vector<long> order(cand.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](long a, long b) { return e(cand[a]) > e(cand[b]); });
  std::vector<char> keep(cand.size(), 0);
  std::vector<long> kept;
  for (long k : order) {
    const long t = cand[k];
    const auto it = std::lower_bound(kept.begin(), kept.end(), t - refr + 1);
    if (it != kept.end() && *it < t + refr) continue;
    kept.insert(std::upper_bound(kept.begin(), kept.end(), t), t);
  }
  auto slope_at = [&](long t) {
    return std::sqrt(f.slope.segment(std::max(0L, t - hw), std::min(n, t + hw + 1) - std::max(0L, t - hw)).maxCoeff());
  };
  const long learn = std::min(n, std::lround(o.learning_s * fs));
  double spk = 0, npk = 0;
  for (long t : kept) if (t < learn) spk = std::max(spk, e(t));
  if (spk == 0) spk = e.maxCoeff();
  npk = percentile(e.data(), learn, 0.5, scratch);
  std::vector<long> beats, noise;
  std::vector<double> rr;
  double last_slope = 0;
  auto threshold = [&] { return npk + 0.25 * (spk - npk); };
  auto mean_rr = [&] {
    const size_t m = std::min<size_t>(8, rr.size());
    return m == 0 ? 0.0 : std::accumulate(rr.end() - m, rr.end(), 0.0) / m;
  };
  auto accept = [&](long t) {
    if (!beats.empty()) rr.push_back(static_cast<double>(t - beats.back()));
    beats.push_back(t);
    last_slope = slope_at(t);
  };
  auto search_back = [&](long now) {
    const double m = mean_rr();
    if (beats.empty() || m == 0 || now - beats.back() <= o.searchback_rr * m) return;
    long best = -1;
    for (long t : noise)
      if (t > beats.back() + refr && t < now - refr && e(t) > 0.5 * threshold() && (best < 0 || e(t) > e(best))) best = t;
    if (best >= 0) {
      spk = 0.25 * e(best) + 0.75 * spk;
      accept(best);
      noise.erase(std::remove_if(noise.begin(), noise.end(), [&](long t) { return t <= best; }), noise.end());
    }
  };
  for (long t : kept) {
    search_back(t);
    const double h = e(t);
    bool qrs = h > threshold();
    if (qrs && !beats.empty() && t - beats.back() < tw && slope_at(t) < 0.5 * last_slope) qrs = false;
    if (qrs) {
      spk = 0.125 * h + 0.875 * spk;
      accept(t);
      noise.clear();
    } else {
      npk = 0.125 * h + 0.875 * npk;
      noise.push_back(t);
    }
  }
  search_back(n);
  return beats;
}

// Sample of the largest interior local maximum of x in [a, b] (the window maximum if none).
long largest_local_max(const Eigen::Ref<const Eigen::VectorXd>& x, long a, long b) {
  long best = -1;
  for (long i = a + 1; i < b; ++i)
    if (x(i) >= x(i - 1) && x(i) >= x(i + 1) && (best < 0 || x(i) > x(best))) best = i;
  if (best < 0) x.segment(a, b - a + 1).maxCoeff(&best), best += a;
  return best;
}

// The R of one lead in the QRS extent [a, b]: its largest local maximum; when the complex
// is predominantly negative (QS, rS: the deepest point is more than twice as far below the
// median as the highest is above it), the largest maximum before the deepest point, i.e.
// the r wave that precedes the S.
long refine(const Eigen::Ref<const Eigen::VectorXd>& x, long a, long b, double median) {
  Eigen::Index lo, hi;
  const double mn = x.segment(a, b - a + 1).minCoeff(&lo), mx = x.segment(a, b - a + 1).maxCoeff(&hi);
  lo += a;
  if (median - mn > 2.0 * (mx - median) && lo - a >= 2) return largest_local_max(x, a, lo);
  return largest_local_max(x, a, b);
}

// The level of x just before a QRS extent starting at a: the mean of its flattest (least
// max - min) window of w samples among those starting in [a - span, a - w]; x(a) if none fits.
double pre_qrs_level(const Eigen::Ref<const Eigen::VectorXd>& x, long a, long w, long span) {
  double best = -1, level = x(a);
  for (long s = std::max(0L, a - span); s + w <= a; ++s) {
    const auto seg = x.segment(s, w);
    const double range = seg.maxCoeff() - seg.minCoeff();
    if (best < 0 || range < best) best = range, level = seg.mean();
  }
  return level;
}

// The sample of largest |x - level| in [a, b] (the first of equals).
long dominant_deflection(const Eigen::Ref<const Eigen::VectorXd>& x, long a, long b, double level) {
  Eigen::Index k;
  (x.segment(a, b - a + 1).array() - level).abs().maxCoeff(&k);
  return a + k;
}

} // namespace

RPeaks detect_r_peaks(const Ecg& ecg, const std::vector<bool>& usable, const RPeakOptions& o) {
  if (static_cast<long>(usable.size()) != ecg.mv.cols()) throw UsageError("detect_r_peaks: one usable flag per lead");
  RPeaks r;
  r.fiducial = o.fiducial;
  const long n = ecg.samples(), nl = ecg.mv.cols();
  if (n < 3 || std::none_of(usable.begin(), usable.end(), [](bool b) { return b; })) {
    r.lead_r.resize(0, nl);
    return r;
  }
  std::vector<double> scratch;
  const Fused f = fuse(ecg, usable, o, scratch);
  const double med = percentile(f.energy.data(), n, 0.5, scratch);
  r.fused = decide(f, ecg.fs_hz, o, med, scratch);
  for (long t : r.fused) r.strength.push_back(med > 0 ? f.energy(t) / med : 0.0);
  const long hw = std::lround(o.qrs_half_window_ms * ecg.fs_hz / 1000.0);
  const long nb = static_cast<long>(r.fused.size());
  // QRS extent of each beat: where the fused slope energy (smoothed over 20 ms) stays above
  // 5% of its peak near the fused peak, plus 10 ms each side, within +-qrs_half_window_ms.
  Eigen::VectorXd sm(n);
  std::vector<double> work;
  moving_average(f.slope.data(), n, 2 * std::lround(0.010 * ecg.fs_hz) + 1, sm.data(), work);
  const long margin = std::lround(0.010 * ecg.fs_hz);
  std::vector<long> qa(static_cast<size_t>(nb)), qb(static_cast<size_t>(nb));
  for (long b = 0; b < nb; ++b) {
    const long a = std::max(0L, r.fused[b] - hw), c = std::min(n - 1, r.fused[b] + hw);
    Eigen::Index pk;
    sm.segment(a, c - a + 1).maxCoeff(&pk);
    pk += a;
    const double lim = 0.05 * sm(pk);
    long on = pk, off = pk;
    while (on > a && sm(on - 1) >= lim) --on;
    while (off < c && sm(off + 1) >= lim) ++off;
    qa[b] = std::max(a, on - margin);
    qb[b] = std::min(c, off + margin);
  }
  // Pre-QRS level for the dominant fiducial: the flattest 20 ms in the 100 ms before the extent.
  const long iso_w = std::max(1L, std::lround(0.020 * ecg.fs_hz)), iso_span = std::lround(0.100 * ecg.fs_hz);
  r.lead_r = Eigen::MatrixXi::Constant(nb, nl, -1);
  Eigen::VectorXd prominence = Eigen::VectorXd::Constant(nl, -1.0);
  for (long j = 0; j < nl; ++j) {
    if (!usable[j]) continue;
    const Eigen::Ref<const Eigen::VectorXd> x = ecg.mv.col(j);
    std::vector<double> prom;
    for (long b = 0; b < nb; ++b) {
      const long a = qa[b], c = qb[b];
      if (o.fiducial == RFiducial::dominant) {
        const double level = pre_qrs_level(x, a, iso_w, iso_span);
        const long p = dominant_deflection(x, a, c, level);
        r.lead_r(b, j) = static_cast<int>(p);
        prom.push_back(std::abs(x(p) - level));
        continue;
      }
      const double med = percentile(x.data() + a, c - a + 1, 0.5, scratch);
      const long p = refine(x, a, c, med);
      r.lead_r(b, j) = static_cast<int>(p);
      prom.push_back(x(p) - med);
    }
    if (!prom.empty()) {
      std::nth_element(prom.begin(), prom.begin() + prom.size() / 2, prom.end());
      prominence(j) = prom[prom.size() / 2];
    }
  }
  r.reference_lead = o.reference_lead;
  if (r.reference_lead < 0 || r.reference_lead >= nl || !usable[r.reference_lead]) prominence.maxCoeff(&r.reference_lead);
  for (long b = 0; b < nb; ++b) r.beats.push_back(r.lead_r(b, r.reference_lead));
  return r;
}

} // namespace ecgtwin::analysis
