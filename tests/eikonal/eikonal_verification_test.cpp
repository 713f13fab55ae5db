// Verification of the Eikonal solver against exact solutions:
//  - a point source in a homogeneous anisotropic medium, T(x) = sqrt((x−x0)ᵀ D⁻¹ (x−x0)),
//    fibres at an arbitrary angle, 0.6/0.4/0.2 m/s, on a Kuhn-split block (make_block),
//    nodes within 2.5 edge lengths of x0 initialised with the exact time;
//    with the plain scheme (linear interpolation of T) and the factored one (T = T0 + u,
//    T0 the exact distance from x0 in the medium's metric, u interpolated);
//  - a plane wave T(x) = n·x / sqrt(nᵀ D n), which linear interpolation represents
//    exactly, so the exact local solver must reproduce it to rounding;
//  - a stimulated face through compute_activation (every stimulated node a factor source,
//    as `ecgtwin eikonal` makes them): the plane wave T = x / sqrt(D_xx) from x = 0.
#include "forward/eikonal_activation.h"
#include "forward/eikonal_verification.h"
#include "geometry/make_block.h"
#include "geometry/tag_table.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace ecgtwin {
namespace {

forward::PointSource oblique_source(double size) {
  forward::PointSource p;
  p.x0 = Eigen::Vector3d::Constant(size / 2);
  p.fibre = Eigen::Vector3d(1, 2, 3).normalized();
  p.sheet = Eigen::Vector3d(-2, 1, 0.5);
  return p;
}

TetMesh block(int n, double size) {
  BlockOptions o;
  o.nx = o.ny = o.nz = n;
  o.size = Eigen::Vector3d::Constant(size);
  return make_block(o);
}

Eigen::VectorXd solve_point(const TetMesh& m, const forward::PointSource& p, double h, bool factored = false) {
  const Eigen::VectorXd init = forward::point_source_initial(m.V, p, 2.5 * h);
  const forward::EikonalOptions o = factored ? forward::point_source_factored(p, init) : forward::EikonalOptions{};
  return forward::solve_eikonal(m.V, m.T, forward::uniform_metrics(m.T.rows(), p), init, o);
}

TEST(EikonalVerification, PointSourceBandsBeatFimPythonAndOverestimate) {
  const int n = 24;
  const double size = 20, h = size / n;
  const TetMesh m = block(n, size);
  const forward::PointSource p = oblique_source(size);
  const Eigen::VectorXd t = solve_point(m, p, h);
  const auto b = forward::band_errors(m.V, t, forward::exact_point_source(m.V, p), p.x0, h);
  // fim-python's max relative errors on the same problem (issue 7): 0.46, 0.36, 0.25.
  const double fim[3] = {0.46, 0.36, 0.25};
  for (int k = 0; k < 3; ++k) {
    ASSERT_GT(b[k].count, 100) << "band " << b[k].lo;
    EXPECT_LT(b[k].max_rel, fim[k]) << "band " << b[k].lo;
    EXPECT_LT(b[k].max_rel, 0.13) << "band " << b[k].lo; // measured 0.117 / 0.121 / 0.100
    EXPECT_LT(b[k].mean_rel, 0.035) << "band " << b[k].lo;
    // Linear interpolation of a convex T overestimates: the scheme never undershoots.
    EXPECT_GT(b[k].min_signed_rel, -1e-9) << "band " << b[k].lo;
  }
}

TEST(EikonalVerification, FactoredPointSourceIsWithinTwoPercentBeyond24Edges) {
  const int n = 40; // h = 0.5 mm; the corners are 34.6 edge lengths from x0
  const double size = 20, h = size / n;
  const TetMesh m = block(n, size);
  const forward::PointSource p = oblique_source(size);
  const Eigen::VectorXd ex = forward::exact_point_source(m.V, p);
  const auto f = forward::band_errors(m.V, solve_point(m, p, h, true), ex, p.x0, h);
  const auto plain = forward::band_errors(m.V, solve_point(m, p, h, false), ex, p.x0, h);
  // Measured (factored): max 0.035 / 0.019 / 0.013 / 0.0059, mean 0.0027 / 0.0020 /
  // 0.0012 / 0.0009; plain: max 0.117 / 0.121 / 0.100 / 0.073.
  const double max_rel[4] = {0.05, 0.03, 0.02, 0.01};
  for (int k = 0; k < 4; ++k) {
    ASSERT_GT(f[k].count, 100) << "band " << f[k].lo;
    EXPECT_LT(f[k].max_rel, max_rel[k]) << "band " << f[k].lo;
    EXPECT_LT(f[k].max_rel, plain[k].max_rel / 3) << "band " << f[k].lo;
    EXPECT_LT(f[k].mean_rel, 0.004) << "band " << f[k].lo;
    EXPECT_GT(f[k].min_signed_rel, -1e-9) << "band " << f[k].lo; // T0 + u with u >= 0
  }
  EXPECT_LT(f[3].max_rel, 0.02); // the goal beyond 24 edge lengths
}

TEST(EikonalVerification, FactoredErrorAtFixedDistanceIsFarBelowPlain) {
  // Mean relative error over nodes 4-5 mm from x0 (10 mm block), n = 16 and 32. Measured
  // (bench/eikonal/eikonal_order): factored 2.0e-5 -> 1.4e-5 (the ray candidate makes the
  // update exact for u = 0 wherever the ray from the source crosses a face of one source;
  // the rest is a few nodes the height bound prunes), plain 0.0312 -> 0.0239.
  const double size = 10;
  const forward::PointSource p = oblique_source(size);
  double err[2][2]; // [level][factored]
  for (int level = 0; level < 2; ++level) {
    const int n = 16 << level;
    const double h = size / n;
    const TetMesh m = block(n, size);
    const Eigen::VectorXd ex = forward::exact_point_source(m.V, p);
    for (int f = 0; f < 2; ++f) {
      const Eigen::VectorXd t = solve_point(m, p, h, f == 1);
      double sum = 0;
      long count = 0;
      for (long i = 0; i < m.V.rows(); ++i) {
        const double d = (m.V.row(i).transpose() - p.x0).norm();
        if (d >= 4 && d < 5) sum += std::abs(t[i] - ex[i]) / ex[i], ++count;
      }
      ASSERT_GT(count, 10);
      err[level][f] = sum / double(count);
    }
  }
  for (int level = 0; level < 2; ++level) {
    EXPECT_LT(err[level][1], err[level][0] / 300) << "level " << level;
    EXPECT_LT(err[level][1], 1e-4) << "level " << level;
  }
  EXPECT_LT(err[1][0], err[0][0]); // plain: first order at best
}

TEST(EikonalVerification, ErrorAtFixedDistanceDecreasesUnderRefinement) {
  const double size = 10;
  const forward::PointSource p = oblique_source(size);
  double previous = 1, order_sum = 0;
  int levels = 0;
  for (int n : {16, 32}) {
    const double h = size / n;
    const TetMesh m = block(n, size);
    const Eigen::VectorXd t = solve_point(m, p, h), ex = forward::exact_point_source(m.V, p);
    double sum = 0;
    long count = 0;
    for (long i = 0; i < m.V.rows(); ++i) {
      const double d = (m.V.row(i).transpose() - p.x0).norm();
      if (d >= 4 && d < 5) sum += (t[i] - ex[i]) / ex[i], ++count; // 6.4-8 and 12.8-16 edges
    }
    ASSERT_GT(count, 10);
    const double err = sum / double(count);
    EXPECT_LT(err, previous) << "n = " << n;
    if (levels > 0) order_sum += std::log2(previous / err);
    previous = err;
    ++levels;
  }
  EXPECT_GT(order_sum / (levels - 1), 0.2); // slow: ~(h/r)·log(r/h); bench/eikonal reports it
}

TEST(EikonalVerification, PlaneWaveIsExact) {
  const int n = 10;
  const TetMesh m = block(n, 10);
  forward::PointSource p = oblique_source(10);
  const forward::TetMetrics metrics = forward::uniform_metrics(m.T.rows(), p);
  // D from the metric; the plane wave normal n has speed sqrt(nᵀ D n).
  Eigen::Matrix3d M;
  M << metrics(0, 0), metrics(0, 1), metrics(0, 2), metrics(0, 1), metrics(0, 3), metrics(0, 4),
      metrics(0, 2), metrics(0, 4), metrics(0, 5);
  const Eigen::Vector3d dir = Eigen::Vector3d(0.3, 0.5, 0.8).normalized();
  const double c = std::sqrt(dir.dot(M.inverse() * dir));
  Eigen::VectorXd exact(m.V.rows()), init(m.V.rows());
  for (long i = 0; i < m.V.rows(); ++i) {
    exact[i] = dir.dot(m.V.row(i).transpose()) / c;
    const bool boundary = m.V.row(i).minCoeff() < 1e-9 || m.V.row(i).maxCoeff() > 10 - 1e-9;
    init[i] = boundary ? exact[i] : std::numeric_limits<double>::infinity();
  }
  const Eigen::VectorXd t = forward::solve_eikonal(m.V, m.T, metrics, init);
  EXPECT_LT((t - exact).cwiseAbs().maxCoeff(), 1e-7);
}

TEST(EikonalVerification, StimulatedFaceGivesThePlaneWaveWithTheFactoredScheme) {
  // Every node of the face x = 0 stimulated at 0 ms; homogeneous fibres at an oblique
  // angle, 0.6/0.4/0.2 m/s. Exact: T(x) = x / sqrt(D_xx) where the foot of x's metric
  // perpendicular on the plane, x − (x/D_xx)·D e_x, lies inside the face (nearer the
  // side walls the discrete front is later, the stencil being cut there).
  const double size = 12;
  TetMesh m = block(12, size);
  const forward::PointSource p = oblique_source(size);
  m.fibre = p.fibre.transpose().replicate(m.T.rows(), 1);
  m.sheet = p.sheet.transpose().replicate(m.T.rows(), 1);
  forward::CvTable cv;
  cv.tissues["myocardium"] = {p.vf, p.vs, p.vn};
  forward::StimulusSite face;
  face.name = "face";
  for (long i = 0; i < m.V.rows(); ++i)
    if (m.V(i, 0) < 1e-9) face.nodes.push_back(i);
  const Eigen::Matrix<double, 1, 6> mt = forward::metric_from_velocities(p.fibre, p.sheet, p.vf, p.vs, p.vn);
  Eigen::Matrix3d M;
  M << mt(0), mt(1), mt(2), mt(1), mt(3), mt(4), mt(2), mt(4), mt(5);
  const Eigen::Matrix3d D = M.inverse();
  Eigen::VectorXd t[2];
  for (const bool factored : {true, false}) {
    forward::ActivationOptions o;
    o.factored = factored;
    t[factored] = forward::compute_activation(m, default_tag_table(), cv, {face}, o).time;
    double lowest = 0;
    long n = 0;
    for (long i = 0; i < m.V.rows(); ++i) {
      const Eigen::Vector3d x = m.V.row(i).transpose();
      const Eigen::Vector3d foot = x - x.x() / D(0, 0) * D.col(0);
      if (foot.y() < 0 || foot.y() > size || foot.z() < 0 || foot.z() > size) continue;
      lowest = std::min(lowest, t[factored][i] - x.x() / std::sqrt(D(0, 0))), ++n;
    }
    ASSERT_GT(n, m.V.rows() / 4);
    // Never early (mixing the face's point sources in one correction made the factored
    // front 1.3 ms early on a 20 mm block).
    EXPECT_GT(lowest, -1e-9) << (factored ? "factored" : "plain");
  }
  // A plane front keeps the plain update (exact for linear T, PlaneWaveIsExact): the
  // factored scheme corrects nowhere here.
  EXPECT_LT((t[1] - t[0]).cwiseAbs().maxCoeff(), 1e-9);
}

} // namespace
} // namespace ecgtwin
