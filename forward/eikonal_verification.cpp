#include "forward/eikonal_verification.h"

#include <cmath>
#include <limits>

namespace ecgtwin {
namespace {

Eigen::Matrix3d inverse_tensor(const PointSource& p) {
  const auto m = metric_from_velocities(p.fibre, p.sheet, p.vf, p.vs, p.vn);
  Eigen::Matrix3d M;
  M << m(0), m(1), m(2), m(1), m(3), m(4), m(2), m(4), m(5);
  return M;
}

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

} // namespace ecgtwin
