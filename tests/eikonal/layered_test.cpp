// Heterogeneous verification against Fermat's principle (forward/eikonal_verification.h,
// layered_case): an isotropic fast layer (2.0 m/s, z < 2 mm) under slow tissue (0.6 m/s),
// a point stimulus inside the layer. The exact first arrival in the slow tissue is the
// refracted path through the interface, min over interface points p of
// |p − x0| / v_fast + |x − p| / v_slow, computed per node by a 1-D minimisation (not by
// the solver).
#include "forward/eikonal_verification.h"

#include <gtest/gtest.h>

#include <cmath>

namespace ecgtwin {
namespace {

const Eigen::Vector3d kSize(12, 8, 6), kSource(3, 4, 1);

TEST(EikonalLayered, FermatReferenceIsTheRefractedPath) {
  // Snell's law at the optimum: sin θ_fast / v_fast = sin θ_slow / v_slow, and a node
  // straight above the source is reached vertically.
  const forward::LayeredCase c = forward::layered_case(kSize, 1, 2, 2.0, 0.6, kSource);
  EXPECT_NEAR(forward::layered_exact_time(c, {3, 4, 5}), 1 / 2.0 + 3 / 0.6, 1e-12);
  const Eigen::Vector3d x(11, 6, 5);
  const double t = forward::layered_exact_time(c, x);
  // No interface point on a 2-D grid of 0.01 mm gives less, and the best is within the
  // grid's reach.
  double best = 1e300;
  for (double px = 0; px <= 12; px += 0.01)
    for (double py = 0; py <= 8; py += 0.01) {
      const Eigen::Vector3d p(px, py, 2);
      best = std::min(best, (p - kSource).norm() / 2.0 + (x - p).norm() / 0.6);
    }
  EXPECT_LE(t, best + 1e-12);
  EXPECT_GT(t, best - 1e-3);
  // Faster than the straight line through both media at their own speeds.
  const double frac = 1.0 / 4.0; // of the segment from z = 1 to z = 5 below the interface
  EXPECT_LT(t, frac * (x - kSource).norm() / 2.0 + (1 - frac) * (x - kSource).norm() / 0.6);
}

TEST(EikonalLayered, ErrorAndOrderAgainstFermat) {
  // Max |T − exact| over the nodes >= 1 mm from the source, h = 1 / 0.5 / 0.25 mm, measured
  // factored 0.094 / 0.054 / 0.029 ms (order 0.80, 0.90; max relative 0.014 / 0.0077 /
  // 0.0042, all in the slow tissue), plain 0.349 / 0.227 / 0.143 ms (order 0.62, 0.67).
  // The layer is direct (exact in the factored scheme); the slow tissue's error is the
  // refraction's kink and the head of the refracted front.
  struct Bound {
    double max_rel_h1, min_order;
  };
  const Bound bound[2] = {{0.5, 0.5}, {0.02, 0.7}}; // [plain, factored]
  double prev[2] = {0, 0}, fine_rel = 1;
  const double hs[] = {1.0, 0.5, 0.25};
  for (int level = 0; level < 3; ++level) {
    const double h = hs[level];
    const forward::LayeredCase c = forward::layered_case(kSize, h, 2, 2.0, 0.6, kSource);
    const Eigen::VectorXd exact = forward::layered_exact(c);
    for (const bool factored : {true, false}) {
      const forward::LayeredError e = forward::layered_error(c, forward::solve_layered_case(c, factored), exact);
      if (factored && level == 2) fine_rel = e.max_rel;
      const char* name = factored ? "factored" : "plain";
      ASSERT_GT(e.slow_nodes, 0);
      // Never earlier than the first arrival: the scheme's values are upper bounds.
      EXPECT_GT(e.min_signed, -1e-9) << "h " << h << " " << name;
      if (level == 0) {
        EXPECT_LT(e.max_rel, bound[factored].max_rel_h1) << name;
      }
      if (level > 0) {
        const double order = std::log2(prev[factored] / e.max_abs);
        EXPECT_GT(order, bound[factored].min_order) << "h " << h << " " << name << " max_abs " << e.max_abs;
      }
      prev[factored] = e.max_abs;
    }
  }
  // The factored error at h = 0.25 mm: a fraction of a percent of the slow tissue's times.
  EXPECT_LT(fine_rel, 0.006);
}

} // namespace
} // namespace ecgtwin
