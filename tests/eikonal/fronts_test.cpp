// Generated multi-stimulus cases with an exact solution (forward/eikonal_verification.h,
// fronts_case): homogeneous anisotropic Kuhn blocks, random fibre/sheet frames,
// fibre/normal ratios up to 5, 1-8 point stimuli with random onsets 0-40 ms, h = 1, 0.5
// and 0.25 mm. Exact T = min_i t0_i + sqrt((x - x0_i)ᵀ D⁻¹ (x - x0_i)).
#include "forward/eikonal_activation.h"
#include "forward/eikonal_verification.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace ecgtwin {
namespace {

// The indices 0 .. ns − 1: every stimulus of a case.
std::vector<int> every_stimulus(int ns) {
  std::vector<int> all(static_cast<std::size_t>(ns));
  for (int k = 0; k < ns; ++k) all[std::size_t(k)] = k;
  return all;
}

Eigen::VectorXd activate(const forward::FrontsCase& c, const std::vector<int>& which, bool factored) {
  return forward::activate_fronts_case(c, which, factored).time;
}

struct Level {
  Eigen::Vector3d size;
  double h;
  int first_seed, seeds;
};

// Block sizes scaled with h so that every level stays about 27k nodes or less.
const Level kLevels[] = {{{20, 15, 10}, 1.0, 1, 8}, {{20, 15, 10}, 0.5, 11, 3}, {{10, 7.5, 5}, 0.25, 21, 2}};

TEST(EikonalFronts, NoNodeEarlierThanExactForAnyNumberOfStimuli) {
  // Before the fronts were kept apart, a face with vertices of two fronts interpolated
  // across the kink of min(T_a, T_b) and undercut it: on 40 x 30 x 20 mm at h = 1 the
  // factored scheme had 360-3,540 early nodes (worst -20 %, -4.1 ms), the plain 7-406.
  for (const Level& L : kLevels)
    for (int seed = L.first_seed; seed < L.first_seed + L.seeds; ++seed) {
      const int ns = 1 + seed % 8;
      const forward::FrontsCase c = forward::fronts_case(std::uint64_t(seed), L.size, L.h, ns, 5);
      const forward::FrontsExact e = forward::fronts_exact(c);
      const std::vector<int> all = every_stimulus(ns);
      for (const bool factored : {true, false}) {
        const forward::FrontsScore s = forward::fronts_score(c, e, activate(c, all, factored));
        EXPECT_EQ(s.early, 0) << "h " << L.h << " seed " << seed << (factored ? " factored" : " plain")
                              << " worst " << s.worst_early_rel << " (" << s.worst_early_ms << " ms)";
      }
    }
}

TEST(EikonalFronts, FactoredBandsOneStimulusAndSeveral) {
  // <= 1e-3 in every band beyond 3 edge lengths, one stimulus or several (the goal is
  // 0.02; measured < 5e-5 at every level, ratios up to 5). Before the fronts were solved
  // again near the meeting lines, several stimuli reached 0.09 at h = 1 there.
  for (const Level& L : kLevels)
    for (int seed = L.first_seed; seed < L.first_seed + L.seeds; ++seed) {
      const int ns = 1 + seed % 8;
      const forward::FrontsCase c = forward::fronts_case(std::uint64_t(seed), L.size, L.h, ns, 5);
      const forward::FrontsExact e = forward::fronts_exact(c);
      const std::vector<int> all = every_stimulus(ns);
      const forward::FrontsScore s = forward::fronts_score(c, e, activate(c, all, true));
      for (std::size_t b = 0; b + 1 < s.bands.size(); ++b) {
        if (s.bands[b].count == 0) continue;
        EXPECT_LT(s.bands[b].max_rel, 1e-3) << "h " << L.h << " seed " << seed << " band " << s.bands[b].lo;
      }
      // One stimulus alone: the same with a single node stimulus at every seed.
      const forward::FrontsScore one = forward::fronts_score(c, {forward::fronts_exact_single(c, 0), std::vector<int>(c.mesh.V.rows(), 0)},
                                           activate(c, {0}, true));
      for (std::size_t b = 0; b + 1 < one.bands.size(); ++b)
        EXPECT_LT(one.bands[b].max_rel, 1e-3) << "h " << L.h << " seed " << seed << " single, band " << one.bands[b].lo;
    }
}

TEST(EikonalFronts, SeveralStimuliAreTheMinimumOfSingleRuns) {
  // T = min_i T_i (each single-stimulus run T_i) at every node, to a few times the
  // acceptance tolerance (1e-9·T + 1e-9 ms): the fronts are kept apart, then each is
  // solved again alone near the meeting lines (EikonalOptions::meeting_rings). Without
  // the second solve the meeting lines came out later, up to 3.8 ms at h = 1 mm.
  for (const Level& L : kLevels) {
    const int seed = L.first_seed + 1; // 2-4 stimuli
    const int ns = 1 + seed % 8;
    const forward::FrontsCase c = forward::fronts_case(std::uint64_t(seed), L.size, L.h, ns, 5);
    for (const bool factored : {true, false}) {
      const std::vector<int> all = every_stimulus(ns);
      const Eigen::VectorXd t = activate(c, all, factored);
      Eigen::VectorXd mn = Eigen::VectorXd::Constant(t.size(), std::numeric_limits<double>::infinity());
      for (int k = 0; k < ns; ++k) mn = mn.cwiseMin(activate(c, {k}, factored));
      double worst = 0;
      for (long i = 0; i < t.size(); ++i) worst = std::max(worst, std::abs(t[i] - mn[i]) / (mn[i] + 1));
      EXPECT_LT(worst, 1e-8) << "h " << L.h << (factored ? " factored" : " plain");
    }
  }
}

} // namespace
} // namespace ecgtwin
