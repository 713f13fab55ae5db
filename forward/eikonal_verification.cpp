#include "forward/eikonal_verification.h"
#include "core/errors.h"
#include "geometry/make_block.h"
#include "geometry/tag_table.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

namespace ecgtwin::forward {
namespace {

// D⁻¹ of a fibre/sheet frame and its velocities, as a full symmetric matrix.
Eigen::Matrix3d metric_matrix(const Eigen::Vector3d& fibre, const Eigen::Vector3d& sheet, double vf, double vs,
                              double vn) {
  const auto m = metric_from_velocities(fibre, sheet, vf, vs, vn);
  Eigen::Matrix3d M;
  M << m(0), m(1), m(2), m(1), m(3), m(4), m(2), m(4), m(5);
  return M;
}

Eigen::Matrix3d inverse_tensor(const PointSource& p) { return metric_matrix(p.fibre, p.sheet, p.vf, p.vs, p.vn); }

} // namespace

Eigen::VectorXd exact_point_source(const Points& V, const PointSource& p) {
  const Eigen::Matrix3d M = inverse_tensor(p);
  Eigen::VectorXd t(V.rows());
  for (long i = 0; i < V.rows(); ++i) {
    const Eigen::Vector3d d = V.row(i).transpose() - p.x0;
    t[i] = p.t0 + std::sqrt(d.dot(M * d));
  }
  return t;
}

TetMetrics uniform_metrics(long tets, const PointSource& p) {
  const auto m = metric_from_velocities(p.fibre, p.sheet, p.vf, p.vs, p.vn);
  return m.replicate(tets, 1);
}

Eigen::VectorXd point_source_initial(const Points& V, const PointSource& p, double ball) {
  const Eigen::VectorXd exact = exact_point_source(V, p);
  Eigen::VectorXd t = Eigen::VectorXd::Constant(V.rows(), std::numeric_limits<double>::infinity());
  long nearest = 0;
  double dmin = std::numeric_limits<double>::infinity();
  for (long i = 0; i < V.rows(); ++i) {
    const double d = (V.row(i).transpose() - p.x0).norm();
    if (d <= ball) t[i] = exact[i];
    if (d < dmin) dmin = d, nearest = i;
  }
  if (V.rows() > 0) t[nearest] = exact[nearest];
  return t;
}

EikonalOptions point_source_factored(const PointSource& p, const Eigen::VectorXd& initial) {
  EikonalOptions o;
  const auto m = metric_from_velocities(p.fibre, p.sheet, p.vf, p.vs, p.vn);
  FactorSource f;
  f.x0 = p.x0;
  f.t = p.t0;
  for (int k = 0; k < 6; ++k) f.metric[k] = m(k);
  o.sources = {f};
  o.initial_source.assign(initial.size(), -1);
  for (long i = 0; i < initial.size(); ++i)
    if (std::isfinite(initial[i])) o.initial_source[i] = 0;
  return o;
}

std::vector<BandError> band_errors(const Points& V, const Eigen::VectorXd& computed,
                                   const Eigen::VectorXd& exact, const Eigen::Vector3d& x0,
                                   double h, double skip) {
  const double inf = std::numeric_limits<double>::infinity();
  std::vector<BandError> b = {{3, 6}, {6, 12}, {12, 24}, {24, inf}, {skip, -1}};
  for (auto& x : b) x.min_signed_rel = inf, x.max_signed_rel = -inf;
  for (long i = 0; i < V.rows(); ++i) {
    const double r = (V.row(i).transpose() - x0).norm() / h;
    const double err = std::isfinite(computed[i]) ? computed[i] - exact[i] : inf;
    const double rel = err / exact[i];
    for (auto& x : b) {
      const bool in = x.hi < 0 ? r >= x.lo : (r >= x.lo && r < x.hi);
      if (!in) continue;
      ++x.count;
      x.max_rel = std::max(x.max_rel, std::abs(rel));
      x.mean_rel += std::abs(rel);
      x.max_abs = std::max(x.max_abs, std::abs(err));
      x.min_signed_rel = std::min(x.min_signed_rel, rel);
      x.max_signed_rel = std::max(x.max_signed_rel, rel);
    }
  }
  for (auto& x : b)
    if (x.count > 0) x.mean_rel /= double(x.count);
  return b;
}

} // namespace ecgtwin::forward

namespace ecgtwin::forward {
namespace {

/// splitmix64: a small generator whose sequence is fixed by its definition.
struct Mix {
  std::uint64_t s;
  double uniform() { // [0, 1)
    std::uint64_t z = (s += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return double((z ^ (z >> 31)) >> 11) * 0x1.0p-53;
  }
};

Eigen::Vector3d unit_vector(Mix& g) {
  for (;;) {
    const Eigen::Vector3d v(2 * g.uniform() - 1, 2 * g.uniform() - 1, 2 * g.uniform() - 1);
    if (v.norm() > 0.1 && v.norm() <= 1) return v.normalized();
  }
}

Eigen::Matrix3d case_metric(const FrontsCase& c) { return metric_matrix(c.fibre, c.sheet, c.vf, c.vs, c.vn); }

} // namespace

FrontsCase fronts_case(std::uint64_t seed, const Eigen::Vector3d& size, double h, int stimuli,
                       double max_ratio, double max_onset) {
  Mix g{seed * 0x2545F4914F6CDD1Dull + 1};
  FrontsCase c;
  c.h = h;
  BlockOptions bo;
  bo.nx = int(std::lround(size.x() / h)), bo.ny = int(std::lround(size.y() / h)), bo.nz = int(std::lround(size.z() / h));
  bo.size = size;
  c.mesh = make_block(bo);
  c.fibre = unit_vector(g);
  Eigen::Vector3d s = unit_vector(g);
  while (std::abs(s.dot(c.fibre)) > 0.95) s = unit_vector(g);
  c.sheet = (s - s.dot(c.fibre) * c.fibre).normalized();
  const double ratio = 1 + (max_ratio - 1) * g.uniform();
  c.vn = 0.2;
  c.vf = ratio * c.vn;
  c.vs = c.vn + (c.vf - c.vn) * g.uniform();
  c.mesh.fibre = c.fibre.transpose().replicate(c.mesh.T.rows(), 1);
  c.mesh.sheet = c.sheet.transpose().replicate(c.mesh.T.rows(), 1);
  for (int k = 0; k < stimuli; ++k) {
    long id[3];
    const int n[3] = {bo.nx, bo.ny, bo.nz};
    for (int d = 0; d < 3; ++d) id[d] = std::min<long>(n[d], std::lround(g.uniform() * size[d] / h));
    c.nodes.push_back(id[0] + long(bo.nx + 1) * (id[1] + long(bo.ny + 1) * id[2]));
    c.onsets.push_back(max_onset * g.uniform());
  }
  return c;
}

FrontsExact fronts_exact(const FrontsCase& c) {
  const Eigen::Matrix3d M = case_metric(c);
  FrontsExact e;
  e.time = Eigen::VectorXd::Constant(c.mesh.V.rows(), std::numeric_limits<double>::infinity());
  e.first.assign(c.mesh.V.rows(), -1);
  for (std::size_t k = 0; k < c.nodes.size(); ++k) {
    const Eigen::Vector3d x0 = c.mesh.V.row(c.nodes[k]).transpose();
    for (long i = 0; i < c.mesh.V.rows(); ++i) {
      const Eigen::Vector3d d = c.mesh.V.row(i).transpose() - x0;
      const double t = c.onsets[k] + std::sqrt(d.dot(M * d));
      if (t < e.time[i]) e.time[i] = t, e.first[i] = int(k);
    }
  }
  return e;
}

Eigen::VectorXd fronts_exact_single(const FrontsCase& c, int k) {
  FrontsCase one;
  one.fibre = c.fibre, one.sheet = c.sheet, one.vf = c.vf, one.vs = c.vs, one.vn = c.vn;
  one.mesh.V = c.mesh.V;
  one.nodes = {c.nodes[k]};
  one.onsets = {c.onsets[k]};
  return fronts_exact(one).time;
}

FrontsScore fronts_score(const FrontsCase& c, const FrontsExact& e, const Eigen::VectorXd& computed) {
  const double inf = std::numeric_limits<double>::infinity();
  FrontsScore s;
  s.nodes = c.mesh.V.rows();
  s.bands = {{3, 6}, {6, 12}, {12, 24}, {24, inf}, {3, -1}};
  for (auto& b : s.bands) b.min_signed_rel = inf, b.max_signed_rel = -inf;
  for (long i = 0; i < s.nodes; ++i) {
    const int k = e.first[i];
    const double tau = e.time[i] - c.onsets[k];
    const double err = std::isfinite(computed[i]) ? computed[i] - e.time[i] : inf;
    const double rel = tau > 0 ? err / tau : (err < -1e-9 ? -inf : 0.0);
    if (rel < -1e-6) {
      ++s.early;
      s.worst_early_rel = std::min(s.worst_early_rel, rel);
      s.worst_early_ms = std::min(s.worst_early_ms, err);
    }
    const double r = (c.mesh.V.row(i) - c.mesh.V.row(c.nodes[k])).norm() / c.h;
    if (r >= 3) s.max_abs = std::max(s.max_abs, std::abs(err));
    for (auto& b : s.bands) {
      if (!(b.hi < 0 ? r >= b.lo : (r >= b.lo && r < b.hi))) continue;
      ++b.count;
      b.max_rel = std::max(b.max_rel, std::abs(rel));
      b.mean_rel += std::abs(rel);
      b.max_abs = std::max(b.max_abs, std::abs(err));
      b.min_signed_rel = std::min(b.min_signed_rel, rel);
      b.max_signed_rel = std::max(b.max_signed_rel, rel);
    }
  }
  for (auto& b : s.bands)
    if (b.count > 0) b.mean_rel /= double(b.count);
  return s;
}

Activation activate_fronts_case(const FrontsCase& c, const std::vector<int>& which, bool factored) {
  CvTable cv;
  cv.tissues["myocardium"] = {c.vf, c.vs, c.vn};
  std::vector<StimulusSite> sites;
  for (int k : which) {
    StimulusSite s;
    s.name = "s" + std::to_string(k);
    s.onset_ms = c.onsets[size_t(k)];
    s.nodes = {c.nodes[size_t(k)]};
    sites.push_back(s);
  }
  ActivationOptions o;
  o.factored = factored;
  return compute_activation(c.mesh, default_tag_table(), cv, sites, o);
}

} // namespace ecgtwin::forward

namespace ecgtwin::forward {
namespace {

bool on_grid(double x, double h) { return std::abs(x / h - std::round(x / h)) < 1e-9; }

} // namespace

LayeredCase layered_case(const Eigen::Vector3d& size, double h, double depth, double v_fast, double v_slow,
                         const Eigen::Vector3d& x0) {
  if (!(h > 0) || !on_grid(depth, h) || !on_grid(x0.x(), h) || !on_grid(x0.y(), h) || !on_grid(x0.z(), h))
    throw UsageError("layered_case: the interface and the stimulus must lie on the grid of h = " + std::to_string(h));
  if (!(x0.z() >= 0 && x0.z() < depth && depth < size.z()) || !(v_fast > 0 && v_slow > 0))
    throw UsageError("layered_case: the stimulus must lie in the fast layer, under the slow tissue");
  LayeredCase c;
  c.h = h, c.depth = depth, c.v_fast = v_fast, c.v_slow = v_slow, c.x0 = x0;
  BlockOptions bo;
  bo.nx = int(std::lround(size.x() / h)), bo.ny = int(std::lround(size.y() / h)), bo.nz = int(std::lround(size.z() / h));
  bo.size = size;
  c.mesh = make_block(bo);
  const Eigen::Vector3d f(1, 0, 0), s(0, 1, 0);
  const auto fast = metric_from_velocities(f, s, v_fast, v_fast, v_fast);
  const auto slow = metric_from_velocities(f, s, v_slow, v_slow, v_slow);
  c.metrics.resize(c.mesh.T.rows(), 6);
  for (long t = 0; t < c.mesh.T.rows(); ++t) {
    double z = 0;
    for (int k = 0; k < 4; ++k) z += c.mesh.V(c.mesh.T(t, k), 2) / 4;
    c.metrics.row(t) = z < depth ? fast : slow;
  }
  const long i = std::lround(x0.x() / h), j = std::lround(x0.y() / h), k = std::lround(x0.z() / h);
  c.source = i + long(bo.nx + 1) * (j + long(bo.ny + 1) * k);
  return c;
}

double layered_exact_time(const LayeredCase& c, const Eigen::Vector3d& x) {
  const Eigen::Vector3d d = x - c.x0;
  if (x.z() <= c.depth) return d.norm() / c.v_fast;
  // Along the horizontal line from x0's projection to x's: p at distance s from x0's.
  const double D = std::hypot(d.x(), d.y()), a = c.depth - c.x0.z(), b = x.z() - c.depth;
  auto time = [&](double s) { return std::hypot(s, a) / c.v_fast + std::hypot(D - s, b) / c.v_slow; };
  auto slope = [&](double s) { return s / (c.v_fast * std::hypot(s, a)) - (D - s) / (c.v_slow * std::hypot(D - s, b)); };
  double lo = 0, hi = D;
  for (int it = 0; it < 200 && hi - lo > 1e-15 * (D + 1); ++it) {
    const double m = 0.5 * (lo + hi);
    (slope(m) < 0 ? lo : hi) = m;
  }
  return std::min({time(0.5 * (lo + hi)), time(0), time(D)});
}

Eigen::VectorXd layered_exact(const LayeredCase& c) {
  Eigen::VectorXd t(c.mesh.V.rows());
  for (long i = 0; i < t.size(); ++i) t[i] = layered_exact_time(c, c.mesh.V.row(i).transpose());
  return t;
}

Eigen::VectorXd solve_layered_case(const LayeredCase& c, bool factored, EikonalStats* stats) {
  Eigen::VectorXd init = Eigen::VectorXd::Constant(c.mesh.V.rows(), std::numeric_limits<double>::infinity());
  init[c.source] = 0;
  PointSource p;
  p.x0 = c.x0, p.vf = p.vs = p.vn = c.v_fast;
  EikonalOptions o = point_source_factored(p, init);
  o.factor_correction = factored;
  return solve_eikonal(c.mesh.V, c.mesh.T, c.metrics, init, o, stats);
}

LayeredError layered_error(const LayeredCase& c, const Eigen::VectorXd& computed, const Eigen::VectorXd& exact,
                           double skip) {
  LayeredError e;
  e.min_signed = std::numeric_limits<double>::infinity();
  for (long i = 0; i < computed.size(); ++i) {
    const Eigen::Vector3d x = c.mesh.V.row(i).transpose();
    if ((x - c.x0).norm() < skip) continue;
    const double err = std::isfinite(computed[i]) ? computed[i] - exact[i] : std::numeric_limits<double>::infinity();
    const double a = std::abs(err), r = a / exact[i];
    ++e.nodes;
    e.max_abs = std::max(e.max_abs, a), e.max_rel = std::max(e.max_rel, r);
    e.min_signed = std::min(e.min_signed, err);
    if (x.z() > c.depth) ++e.slow_nodes, e.slow_max_abs = std::max(e.slow_max_abs, a), e.slow_max_rel = std::max(e.slow_max_rel, r);
  }
  return e;
}

} // namespace ecgtwin::forward
