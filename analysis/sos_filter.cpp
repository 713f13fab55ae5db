#include "analysis/sos_filter.h"

#include "core/errors.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <complex>
#include <vector>

namespace ecgtwin::analysis {
namespace {

using cd = std::complex<double>;

struct Zpk {
  std::vector<cd> z, p;
  double k = 1.0;
};

Zpk buttap(int n) {
  Zpk f;
  for (int m = -n + 1; m < n; m += 2) f.p.push_back(-std::exp(cd(0, M_PI * m / (2.0 * n))));
  return f;
}

void check(int order, double f, double fs) {
  if (order < 1 || order > 12) throw UsageError("filter order must be 1..12, got " + std::to_string(order));
  if (!(f > 0) || !(f < fs / 2))
    throw UsageError("filter frequency " + std::to_string(f) + " Hz must lie in (0, " + std::to_string(fs / 2) + ") Hz");
}

double warp(double f, double fs) { return 4.0 * std::tan(M_PI * (2.0 * f / fs) / 2.0); }

cd prod_neg(const std::vector<cd>& v) {
  cd r = 1.0;
  for (const cd& x : v) r *= -x;
  return r;
}

// Analog -> digital on the normalised axis (fs = 2), zeros at -1 for the degree gap.
Zpk bilinear(const Zpk& a) {
  const double fs2 = 4.0;
  Zpk d;
  cd num = 1.0, den = 1.0;
  for (const cd& z : a.z) { d.z.push_back((fs2 + z) / (fs2 - z)); num *= fs2 - z; }
  for (const cd& p : a.p) { d.p.push_back((fs2 + p) / (fs2 - p)); den *= fs2 - p; }
  while (d.z.size() < d.p.size()) d.z.push_back(-1.0);
  d.k = a.k * (num / den).real();
  return d;
}

// Groups roots into real quadratics (1, c1, c2): conjugate pairs first, then real pairs.
std::vector<std::array<double, 2>> quadratics(const std::vector<cd>& roots) {
  std::vector<std::array<double, 2>> q;
  std::vector<double> reals;
  const double tol = 1e-12;
  for (const cd& r : roots) {
    if (std::abs(r.imag()) <= tol * std::max(1.0, std::abs(r))) reals.push_back(r.real());
    else if (r.imag() > 0) q.push_back({-2.0 * r.real(), std::norm(r)});
  }
  std::sort(reals.begin(), reals.end());
  for (size_t i = 0; i + 1 < reals.size(); i += 2) q.push_back({-(reals[i] + reals[i + 1]), reals[i] * reals[i + 1]});
  if (reals.size() % 2) q.push_back({-reals.back(), 0.0});
  return q;
}

Sos to_sos(const Zpk& d) {
  const auto zq = quadratics(d.z), pq = quadratics(d.p);
  if (zq.size() != pq.size()) throw AlgorithmError("filter design: zero and pole sections do not pair up");
  Sos s(static_cast<long>(pq.size()), 6);
  for (size_t i = 0; i < pq.size(); ++i) {
    const double g = i == 0 ? d.k : 1.0;
    s.row(static_cast<long>(i)) << g, g * zq[i][0], g * zq[i][1], 1.0, pq[i][0], pq[i][1];
  }
  return s;
}

} // namespace

Sos butter_lowpass(int order, double fc, double fs) {
  check(order, fc, fs);
  Zpk a = buttap(order);
  const double wo = warp(fc, fs);
  for (cd& p : a.p) p *= wo;
  a.k = std::pow(wo, order);
  return to_sos(bilinear(a));
}

Sos butter_highpass(int order, double fc, double fs) {
  check(order, fc, fs);
  Zpk a = buttap(order);
  const double wo = warp(fc, fs);
  a.k = (1.0 / prod_neg(a.p)).real();
  for (cd& p : a.p) p = wo / p;
  a.z.assign(a.p.size(), 0.0);
  return to_sos(bilinear(a));
}

static Sos band(int order, double f1, double f2, double fs, bool stop) {
  check(order, f1, fs);
  check(order, f2, fs);
  if (!(f1 < f2)) throw UsageError("band edges must satisfy f1 < f2");
  Zpk a = buttap(order);
  const double w1 = warp(f1, fs), w2 = warp(f2, fs), bw = w2 - w1, wo = std::sqrt(w1 * w2);
  Zpk b;
  if (stop) {
    b.k = (1.0 / prod_neg(a.p)).real();
    for (const cd& p : a.p) {
      const cd h = (bw / 2.0) / p, r = std::sqrt(h * h - wo * wo);
      b.p.push_back(h + r);
      b.p.push_back(h - r);
    }
    for (size_t i = 0; i < a.p.size(); ++i) { b.z.push_back(cd(0, wo)); b.z.push_back(cd(0, -wo)); }
  } else {
    b.k = std::pow(bw, order);
    for (const cd& p : a.p) {
      const cd h = p * (bw / 2.0), r = std::sqrt(h * h - wo * wo);
      b.p.push_back(h + r);
      b.p.push_back(h - r);
    }
    b.z.assign(a.p.size(), 0.0);
  }
  return to_sos(bilinear(b));
}

Sos butter_bandpass(int order, double f1, double f2, double fs) { return band(order, f1, f2, fs, false); }
Sos butter_bandstop(int order, double f1, double f2, double fs) { return band(order, f1, f2, fs, true); }

Sos concat(const Sos& a, const Sos& b) {
  Sos s(a.rows() + b.rows(), 6);
  s << a, b;
  return s;
}

} // namespace ecgtwin::analysis
