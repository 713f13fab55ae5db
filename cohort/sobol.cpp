#include "cohort/sobol.h"

#include "core/errors.h"

#include <string>

namespace ecgtwin::cohort {

std::uint64_t SplitMix64::next() {
  std::uint64_t z = (state += 0x9e3779b97f4a7c15ULL);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

double SplitMix64::uniform() { return double(next() >> 11) * 0x1.0p-53; }

std::uint64_t SplitMix64::below(std::uint64_t n) {
  // Reject the top partial block so that every residue is equally likely.
  const std::uint64_t limit = UINT64_MAX - UINT64_MAX % n;
  std::uint64_t x;
  do x = next(); while (x >= limit);
  return x % n;
}

namespace {

constexpr int kBits = 52;

// Joe & Kuo (2008), new-joe-kuo-6.21201, dimensions 2..10: degree s, coefficients a, m_1..m_s.
struct Primitive {
  int s, a, m[5];
};
constexpr Primitive kJoeKuo[kSobolMaxDim - 1] = {
    {1, 0, {1}},          {2, 1, {1, 3}},        {3, 1, {1, 3, 1}},
    {3, 2, {1, 1, 1}},    {4, 1, {1, 1, 3, 3}},  {4, 4, {1, 3, 5, 13}},
    {5, 2, {1, 1, 5, 5, 17}}, {5, 4, {1, 1, 5, 5, 5}}, {5, 7, {1, 1, 7, 11, 19}}};

// Direction numbers V_1..V_kBits of one dimension (0-based), scaled to kBits bits.
std::vector<std::uint64_t> directions(int dim) {
  std::vector<std::uint64_t> m(kBits + 1, 1); // m[1..kBits]; dimension 1: all m_k = 1
  if (dim > 0) {
    const Primitive& p = kJoeKuo[dim - 1];
    for (int k = 1; k <= p.s; ++k) m[size_t(k)] = std::uint64_t(p.m[k - 1]);
    for (int k = p.s + 1; k <= kBits; ++k) {
      std::uint64_t v = m[size_t(k - p.s)] ^ (m[size_t(k - p.s)] << p.s);
      for (int j = 1; j < p.s; ++j)
        if ((p.a >> (p.s - 1 - j)) & 1) v ^= m[size_t(k - j)] << j;
      m[size_t(k)] = v;
    }
  }
  std::vector<std::uint64_t> V(kBits + 1, 0);
  for (int k = 1; k <= kBits; ++k) V[size_t(k)] = m[size_t(k)] << (kBits - k);
  return V;
}

void check_dims(int d, long n, const char* what) {
  if (d < 1 || d > kSobolMaxDim)
    throw UsageError(std::string(what) + ": dimension " + std::to_string(d) + " is not in 1.." +
                     std::to_string(kSobolMaxDim));
  if (n < 0) throw UsageError(std::string(what) + ": negative sample count");
}

} // namespace

std::vector<std::vector<double>> sobol_points(int d, long n, std::uint64_t shift_seed) {
  check_dims(d, n, "sobol");
  std::vector<std::vector<std::uint64_t>> V;
  std::vector<std::uint64_t> shift(size_t(d), 0);
  SplitMix64 rng(shift_seed);
  for (int k = 0; k < d; ++k) {
    V.push_back(directions(k));
    if (shift_seed != 0) shift[size_t(k)] = rng.next() >> (64 - kBits);
  }
  std::vector<std::vector<double>> out(static_cast<size_t>(n), std::vector<double>(static_cast<size_t>(d)));
  for (long i = 0; i < n; ++i) {
    const std::uint64_t gray = std::uint64_t(i) ^ (std::uint64_t(i) >> 1);
    for (int k = 0; k < d; ++k) {
      std::uint64_t x = shift[size_t(k)];
      for (int b = 0; b < kBits; ++b)
        if ((gray >> b) & 1) x ^= V[size_t(k)][size_t(b + 1)];
      out[size_t(i)][size_t(k)] = double(x) * 0x1.0p-52;
    }
  }
  return out;
}

std::vector<std::vector<double>> latin_hypercube(int d, long n, std::uint64_t seed) {
  check_dims(d, n, "lhs");
  SplitMix64 rng(seed);
  std::vector<std::vector<double>> out(static_cast<size_t>(n), std::vector<double>(static_cast<size_t>(d)));
  std::vector<long> perm(static_cast<size_t>(n));
  for (int k = 0; k < d; ++k) {
    for (long i = 0; i < n; ++i) perm[size_t(i)] = i;
    for (long i = n - 1; i > 0; --i) std::swap(perm[size_t(i)], perm[rng.below(std::uint64_t(i + 1))]);
    for (long i = 0; i < n; ++i) out[size_t(i)][size_t(k)] = (double(perm[size_t(i)]) + rng.uniform()) / double(n);
  }
  return out;
}

} // namespace ecgtwin::cohort
