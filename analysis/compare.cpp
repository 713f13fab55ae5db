#include "analysis/compare.h"

#include "core/errors.h"

#include <cmath>
#include <cstdio>
#include <limits>

namespace ecgtwin::analysis {
namespace {

const double nan = std::numeric_limits<double>::quiet_NaN();

// Sample range [a, b] of a time window; throws if empty.
void window(long n, double fs, double t0, double from, double to, long& a, long& b, const char* what) {
  a = std::max(0L, static_cast<long>(std::ceil((from - t0) * fs / 1000.0 - 1e-9)));
  b = std::min(n - 1, static_cast<long>(std::floor((to - t0) * fs / 1000.0 + 1e-9)));
  if (a > b) throw UsageError(std::string(what) + " window holds no sample of the signal");
}

double relvar(double abs, double ref) { return ref == 0 ? nan : abs / std::abs(ref); }

double pearson(const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  const Eigen::ArrayXd x = a.array() - a.mean(), y = b.array() - b.mean();
  const double d = std::sqrt((x * x).sum() * (y * y).sum());
  return d > 0 ? (x * y).sum() / d : nan;
}

} // namespace

WavePeaks wave_peaks(const Eigen::VectorXd& x, double fs, double t0, const CompareOptions& o) {
  WavePeaks p;
  const double dt = 1000.0 / fs;
  long a, b;
  window(x.size(), fs, t0, o.qrs_from_ms, o.qrs_to_ms, a, b, "QRS");
  long r = a;
  for (long i = a; i <= b; ++i) if (x(i) > x(r)) r = i;
  long s = r;
  for (long i = r; i <= b; ++i) if (x(i) < x(s)) s = i;
  long ta, tb;
  window(x.size(), fs, t0, o.t_from_ms, o.t_to_ms, ta, tb, "T");
  long t = ta;
  for (long i = ta; i <= tb; ++i) if (std::abs(x(i)) > std::abs(x(t))) t = i;
  p.r = x(r); p.r_ms = t0 + r * dt;
  p.s = x(s); p.s_ms = t0 + s * dt;
  p.t = x(t); p.t_ms = t0 + t * dt;
  return p;
}

Comparison compare_ecgs(const Ecg& ref, const std::vector<Ecg>& variants, const CompareOptions& o) {
  Comparison c;
  c.leads = ref.leads;
  const long nl = ref.mv.cols(), n = ref.samples();
  std::vector<WavePeaks> rp;
  for (long j = 0; j < nl; ++j) rp.push_back(wave_peaks(ref.mv.col(j), ref.fs_hz, ref.t0_ms, o));
  for (const Ecg& v : variants) {
    const std::string who = v.source.empty() ? "variant " + std::to_string(c.variants.size() + 1) : v.source;
    if (std::abs(v.fs_hz - ref.fs_hz) > 1e-9 * ref.fs_hz || v.samples() != n || std::abs(v.t0_ms - ref.t0_ms) > 1e-6)
      throw FormatError(who, "time grid differs from the reference (" + std::to_string(v.samples()) + " samples at " +
                                 std::to_string(v.fs_hz) + " Hz vs " + std::to_string(n) + " at " + std::to_string(ref.fs_hz) + ")");
    VariantMetrics vm;
    vm.name = who;
    for (long j = 0; j < nl; ++j) {
      const int k = v.lead_index(ref.leads[j]);
      if (k < 0) throw FormatError(who, "lead " + ref.leads[j] + " is missing");
      const Eigen::VectorXd r = ref.mv.col(j), x = v.mv.col(k);
      LeadMetrics m;
      m.ref = rp[j];
      m.var = wave_peaks(x, v.fs_hz, v.t0_ms, o);
      const double rv[3] = {m.ref.r, m.ref.s, m.ref.t}, vv[3] = {m.var.r, m.var.s, m.var.t};
      for (int w = 0; w < 3; ++w) {
        m.absvar[w] = std::abs(vv[w] - rv[w]);
        m.relvar[w] = relvar(m.absvar[w], rv[w]);
      }
      const double dn = (r - x).norm(), rn = r.norm();
      m.rmse = rn > 0 ? dn / rn : nan;
      m.cc = pearson(r, x);
      m.l2 = dn / std::sqrt(static_cast<double>(n));
      vm.leads.push_back(m);
    }
    c.variants.push_back(vm);
  }
  // Normalise l2 per lead by the largest in the set, then average over leads.
  for (long j = 0; j <= nl; ++j) {
    auto get = [&](VariantMetrics& vm) -> LeadMetrics& { return j < nl ? vm.leads[j] : vm.mean; };
    if (j == nl)
      for (VariantMetrics& vm : c.variants) {
        double* acc[9] = {&vm.mean.absvar[0], &vm.mean.absvar[1], &vm.mean.absvar[2], &vm.mean.relvar[0],
                           &vm.mean.relvar[1], &vm.mean.relvar[2], &vm.mean.rmse, &vm.mean.cc, &vm.mean.l2};
        for (int f = 0; f < 9; ++f) {
          double s = 0;
          int cnt = 0;
          for (const LeadMetrics& m : vm.leads) {
            const double vals[9] = {m.absvar[0], m.absvar[1], m.absvar[2], m.relvar[0], m.relvar[1], m.relvar[2], m.rmse, m.cc, m.l2};
            if (std::isfinite(vals[f])) { s += vals[f]; ++cnt; }
          }
          *acc[f] = cnt ? s / cnt : nan;
        }
      }
    double mx = 0;
    for (VariantMetrics& vm : c.variants) mx = std::max(mx, get(vm).l2);
    for (VariantMetrics& vm : c.variants) get(vm).l2_norm = mx > 0 ? get(vm).l2 / mx : 0.0;
  }
  return c;
}

void write_comparison_csv(std::ostream& out, const Comparison& c) {
  out << "variant,lead,R_ref_mv,R_var_mv,absvar_R_mv,relvar_R,S_ref_mv,S_var_mv,absvar_S_mv,relvar_S,"
         "T_ref_mv,T_var_mv,absvar_T_mv,relvar_T,rmse,cc,l2_mv,l2_norm\n";
  char buf[64];
  auto num = [&](double v) {
    std::snprintf(buf, sizeof buf, ",%.8g", v);
    out << (std::isfinite(v) ? buf : ",nan");
  };
  for (const VariantMetrics& vm : c.variants) {
    for (size_t j = 0; j <= c.leads.size(); ++j) {
      const bool mean = j == c.leads.size();
      const LeadMetrics& m = mean ? vm.mean : vm.leads[j];
      out << vm.name << ',' << (mean ? std::string("mean") : c.leads[j]);
      const double rv[3] = {m.ref.r, m.ref.s, m.ref.t}, vv[3] = {m.var.r, m.var.s, m.var.t};
      for (int w = 0; w < 3; ++w) {
        if (mean) out << ",,";
        else { num(rv[w]); num(vv[w]); }
        num(m.absvar[w]);
        num(m.relvar[w]);
      }
      num(m.rmse); num(m.cc); num(m.l2); num(m.l2_norm);
      out << '\n';
    }
  }
}

} // namespace ecgtwin::analysis
