// Running second-order-section cascades (declared in sos_filter.h): causal filtering,
// steady-state initial conditions and zero-phase forward-backward filtering.
//
// The kernel runs every section on a sample before reading the next one (sample-major),
// so the data is touched once per direction and the sections' recursions overlap in the
// pipeline; its states stay in registers (the section count is a template parameter).
// Columns are filtered two at a time in SIMD lanes (GCC/Clang vector extension), each
// lane doing exactly the scalar arithmetic, so sosfiltfilt and sosfiltfilt_columns give
// bit-identical results. For forward-backward filtering every section is divided by its
// b0 and the product of the b0 applied to the input of each pass: one multiplication less
// per section and sample, off the recursion's critical path (the filtered signal differs
// from the unnormalised cascade by rounding, ~1e-11 mV). Buffers are per call and small
// (one padded column pair), never the whole matrix.
#include "analysis/sos_filter.h"

#include "core/errors.h"

#include <algorithm>
#include <string>
#include <vector>

namespace ecgtwin::analysis {
namespace {

typedef double Pair __attribute__((vector_size(16))); // two columns in lock-step

template <class T> T splat(double v) { return T{} + v; }
inline void put(double& t, int, double v) { t = v; }
inline void put(Pair& t, int l, double v) { t[l] = v; }
inline double get(const double& t, int) { return t; }
inline double get(const Pair& t, int l) { return t[l]; }

// One direction of a cascade over x[0], x[step], ... (n samples of type T); z holds the
// 2 states per section (z0, z1), updated. Direct form II transposed per section.
template <int S, class T, bool UnitB0 = false>
void cascade_fixed(const Sos& sos, T* x, long n, long step, T* z) {
  T b0[S], b1[S], b2[S], a1[S], a2[S], z0[S], z1[S];
  for (int s = 0; s < S; ++s) {
    b0[s] = splat<T>(sos(s, 0)); b1[s] = splat<T>(sos(s, 1)); b2[s] = splat<T>(sos(s, 2));
    a1[s] = splat<T>(sos(s, 4)); a2[s] = splat<T>(sos(s, 5));
    z0[s] = z[2 * s]; z1[s] = z[2 * s + 1];
  }
  for (long i = 0; i < n; ++i, x += step) {
    T v = *x;
    for (int s = 0; s < S; ++s) {
      const T y = (UnitB0 ? v : b0[s] * v) + z0[s];
      z0[s] = b1[s] * v - a1[s] * y + z1[s];
      z1[s] = b2[s] * v - a2[s] * y;
      v = y;
    }
    *x = v;
  }
  for (int s = 0; s < S; ++s) { z[2 * s] = z0[s]; z[2 * s + 1] = z1[s]; }
}

template <class T, bool U = false>
void cascade(const Sos& sos, T* x, long n, long step, T* z) {
  switch (sos.rows()) {
  case 0: return;
  case 1: return cascade_fixed<1, T, U>(sos, x, n, step, z);
  case 2: return cascade_fixed<2, T, U>(sos, x, n, step, z);
  case 3: return cascade_fixed<3, T, U>(sos, x, n, step, z);
  case 4: return cascade_fixed<4, T, U>(sos, x, n, step, z);
  case 5: return cascade_fixed<5, T, U>(sos, x, n, step, z);
  case 6: return cascade_fixed<6, T, U>(sos, x, n, step, z);
  default: break;
  }
  // Longer cascades: the first six sections over all samples, then the rest (a section's
  // output does not depend on the order of the loops, only on its input).
  const Sos head = sos.topRows(6), tail = sos.bottomRows(sos.rows() - 6);
  cascade_fixed<6, T, U>(head, x, n, step, z);
  cascade<T, U>(tail, x, n, step, z + 12);
}

// The cascade with every section divided by its b0 (so b0 = 1, one multiplication less
// per section and sample) and the product of the b0 as one gain on the input.
struct Normalised {
  Sos sos;
  double gain = 1.0;
};
Normalised normalise(const Sos& sos) {
  Normalised r{sos, 1.0};
  for (long s = 0; s < sos.rows(); ++s) {
    const double b0 = sos(s, 0);
    if (b0 == 0) return {sos, 0.0}; // not normalisable: gain 0 marks "run as is"
    r.gain *= b0;
    r.sos(s, 0) = 1.0;
    r.sos(s, 1) = sos(s, 1) / b0;
    r.sos(s, 2) = sos(s, 2) / b0;
  }
  return r;
}

long default_padlen(const Sos& sos, long padlen, long n) {
  if (padlen < 0) {
    long ntaps = 2 * sos.rows() + 1;
    long zb = 0, za = 0;
    for (long s = 0; s < sos.rows(); ++s) { zb += sos(s, 2) == 0; za += sos(s, 5) == 0; }
    ntaps -= std::min(zb, za);
    padlen = 3 * ntaps;
  }
  if (n <= padlen)
    throw UsageError("signal of " + std::to_string(n) + " samples is too short for the filter padding (" +
                     std::to_string(padlen) + ")");
  return padlen;
}

// sosfiltfilt of `lanes` (1 or 2) columns cols[0..lanes) of length n into out[0..lanes),
// using buf (of T = double or Pair, at least n + 2 padlen entries).
template <class T>
void filtfilt(const Sos& sos_in, const double* const* cols, double* const* out, long n, long padlen,
              std::vector<T>& buf) {
  constexpr int L = sizeof(T) / sizeof(double);
  const Normalised nz = normalise(sos_in);
  const bool unit = nz.gain != 0.0;
  const Sos& sos = unit ? nz.sos : sos_in;
  const double g = unit ? nz.gain : 1.0;
  const Eigen::MatrixX2d zi = sosfilt_zi(sos);
  const long ne = n + 2 * padlen, ns = sos.rows();
  buf.resize(static_cast<size_t>(ne));
  for (int l = 0; l < L; ++l) {
    const double* x = cols[l];
    for (long i = 0; i < padlen; ++i) {
      put(buf[i], l, g * (2.0 * x[0] - x[padlen - i]));
      put(buf[padlen + n + i], l, g * (2.0 * x[n - 1] - x[n - 2 - i]));
    }
    for (long i = 0; i < n; ++i) put(buf[padlen + i], l, g * x[i]);
  }
  std::vector<T> z(static_cast<size_t>(2 * ns));
  auto init = [&](const T& first) {
    for (long s = 0; s < ns; ++s) { z[2 * s] = splat<T>(zi(s, 0)) * first; z[2 * s + 1] = splat<T>(zi(s, 1)) * first; }
  };
  auto run = [&](T* x, long step) { unit ? cascade<T, true>(sos, x, ne, step, z.data()) : cascade<T, false>(sos, x, ne, step, z.data()); };
  init(buf[0]);
  run(buf.data(), 1);
  // The backward pass: its input is already scaled by g once; scale by g again.
  if (unit && g != 1.0) for (long i = 0; i < ne; ++i) buf[i] = buf[i] * splat<T>(g);
  init(buf[ne - 1]);
  run(buf.data() + ne - 1, -1);
  for (int l = 0; l < L; ++l)
    for (long i = 0; i < n; ++i) out[l][i] = get(buf[padlen + i], l);
}

} // namespace

void sosfilt(const Sos& sos, Eigen::Ref<Eigen::VectorXd> x, Eigen::MatrixX2d& zi) {
  std::vector<double> z(static_cast<size_t>(2 * sos.rows()));
  for (long s = 0; s < sos.rows(); ++s) { z[2 * s] = zi(s, 0); z[2 * s + 1] = zi(s, 1); }
  cascade(sos, x.data(), x.size(), x.innerStride(), z.data());
  for (long s = 0; s < sos.rows(); ++s) { zi(s, 0) = z[2 * s]; zi(s, 1) = z[2 * s + 1]; }
}

Eigen::MatrixX2d sosfilt_zi(const Sos& sos) {
  Eigen::MatrixX2d zi(sos.rows(), 2);
  double scale = 1.0;
  for (long s = 0; s < sos.rows(); ++s) {
    const double b0 = sos(s, 0), b1 = sos(s, 1), b2 = sos(s, 2), a1 = sos(s, 4), a2 = sos(s, 5);
    const double B0 = b1 - a1 * b0, B1 = b2 - a2 * b0;
    const double z0 = (B0 + B1) / (1.0 + a1 + a2);
    zi(s, 0) = scale * z0;
    zi(s, 1) = scale * (B1 - a2 * z0);
    scale *= (b0 + b1 + b2) / (1.0 + a1 + a2);
  }
  return zi;
}

Eigen::MatrixXd sosfiltfilt_columns(const Sos& sos, const Eigen::MatrixXd& X, long padlen) {
  const long n = X.rows(), m = X.cols();
  padlen = default_padlen(sos, padlen, n);
  Eigen::MatrixXd Y(n, m);
  std::vector<Pair> pairs;
  std::vector<double> single;
  long j = 0;
  for (; j + 1 < m; j += 2) {
    const double* in[2] = {X.col(j).data(), X.col(j + 1).data()};
    double* out[2] = {Y.col(j).data(), Y.col(j + 1).data()};
    filtfilt(sos, in, out, n, padlen, pairs);
  }
  if (j < m) {
    const double* in[1] = {X.col(j).data()};
    double* out[1] = {Y.col(j).data()};
    filtfilt(sos, in, out, n, padlen, single);
  }
  return Y;
}

Eigen::VectorXd sosfiltfilt(const Sos& sos, const Eigen::VectorXd& x, long padlen) {
  const long n = x.size();
  padlen = default_padlen(sos, padlen, n);
  Eigen::VectorXd y(n);
  std::vector<double> buf;
  const double* in[1] = {x.data()};
  double* out[1] = {y.data()};
  filtfilt(sos, in, out, n, padlen, buf);
  return y;
}

} // namespace ecgtwin::analysis
