// Cohort plans and quasi-random sampling. Verification: the Sobol points are a
// (0, m, s)-net in every single dimension (one point per interval of width 2^-m) and a
// (0, m, 2)-net in dimensions 1-2; Latin hypercube points fill every stratum once.
#include "heart_fixture.h"

#include "apps/cohort_makefile.h"
#include "cohort/cohort.h"
#include "cohort/sobol.h"
#include "core/errors.h"

#include <gtest/gtest.h>
#include <set>

using namespace ecgtwin;
using namespace ecgtwin::cohort;

namespace {

CardiacAxes test_axes() {
  const Eigen::Matrix3d R = Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  return compute_axes(test::make_ellipsoid_heart(50, 30, 20, R, {0, 0, 0}, 10), default_tag_table());
}

} // namespace

TEST(Sobol, EveryDimensionIsStratified) {
  for (std::uint64_t seed : {0ULL, 12345ULL}) {
    const int m = 8;
    const auto p = sobol_points(kSobolMaxDim, 1L << m, seed);
    for (int d = 0; d < kSobolMaxDim; ++d) {
      std::set<long> cells;
      for (const auto& x : p) {
        ASSERT_GE(x[size_t(d)], 0.0);
        ASSERT_LT(x[size_t(d)], 1.0);
        cells.insert(long(x[size_t(d)] * (1 << m)));
      }
      EXPECT_EQ(cells.size(), size_t(1) << m) << "dimension " << d << " seed " << seed;
    }
    // Dimensions 1 and 2 form a (0, m, 2)-net: every 2^-i × 2^-(m-i) box holds one point.
    for (int i = 0; i <= m; ++i) {
      std::set<std::pair<long, long>> boxes;
      for (const auto& x : p) boxes.insert({long(x[0] * (1 << i)), long(x[1] * (1 << (m - i)))});
      EXPECT_EQ(boxes.size(), size_t(1) << m) << "split " << i;
    }
  }
  EXPECT_THROW(sobol_points(kSobolMaxDim + 1, 4, 0), UsageError);
}

TEST(Sobol, ShiftIsReproducibleAndSeedDependent) {
  EXPECT_EQ(sobol_points(7, 16, 3), sobol_points(7, 16, 3));
  EXPECT_NE(sobol_points(7, 16, 3), sobol_points(7, 16, 4));
  EXPECT_EQ(sobol_points(7, 1, 0)[0], std::vector<double>(7, 0.0));  // unshifted starts at 0
}

TEST(Lhs, EveryStratumOnceAndReproducible) {
  const long n = 37;
  const auto p = latin_hypercube(7, n, 99);
  for (int d = 0; d < 7; ++d) {
    std::set<long> cells;
    for (const auto& x : p) cells.insert(long(x[size_t(d)] * n));
    EXPECT_EQ(long(cells.size()), n);
  }
  EXPECT_EQ(p, latin_hypercube(7, n, 99));
  EXPECT_NE(p, latin_hypercube(7, n, 100));
}

TEST(SplitMix64, ReferenceOutputAndUnbiasedRange) {
  SplitMix64 r(0);
  EXPECT_EQ(r.next(), 0xe220a8397b1dcdafULL);  // Vigna's splitmix64.c, seed 0
  SplitMix64 s(7);
  std::vector<int> count(6, 0);
  for (int i = 0; i < 60000; ++i) ++count[size_t(s.below(6))];
  for (int c : count) EXPECT_NEAR(c, 10000, 500);
}

TEST(Cohort, StudyPlanHasTheFourteenVariants) {
  const CardiacAxes axes = test_axes();
  const CohortPlan p = make_plan(axes, {});
  ASSERT_EQ(p.variants.size(), 14u);
  const std::vector<std::string> names = {"tra-rl+30", "tra-rl-30", "tra-si+30", "tra-si-30", "tra-pa+10",
                                          "tra-pa-10", "rot-ab+10", "rot-ab-10", "rot-rl+10", "rot-rl-10",
                                          "rot-pa+10", "rot-pa-10", "sca+10", "sca-10"};
  for (size_t i = 0; i < names.size(); ++i) {
    EXPECT_EQ(p.variants[i].name, names[i]);
    const bool scales = names[i].rfind("sca", 0) == 0;
    EXPECT_EQ(p.variants[i].sources, scales ? std::vector<std::string>({"activation", "cv"})
                                            : std::vector<std::string>({"activation"}));
    EXPECT_EQ(p.variants[i].matrix, compose(p.variants[i].steps, axes).matrix);
  }
  EXPECT_DOUBLE_EQ(p.variants[12].steps[0].value, 1.1);
  EXPECT_DOUBLE_EQ(p.variants[0].matrix(0, 3), 30 * axes.torso_rl.x());
}

TEST(Cohort, GridAndSampledPlans) {
  const CardiacAxes axes = test_axes();
  CohortOptions o;
  o.plan = PlanKind::grid;
  o.steps = 5;
  const CohortPlan g = make_plan(axes, o);
  EXPECT_EQ(g.variants.size(), 7u * 4);
  EXPECT_EQ(g.variants[0].name, "tra-rl-30");
  EXPECT_EQ(g.variants[1].name, "tra-rl-15");
  o.steps = 1;
  EXPECT_THROW(make_plan(axes, o), UsageError);

  for (PlanKind k : {PlanKind::sobol, PlanKind::lhs}) {
    o.plan = k;
    o.samples = 20;
    o.seed = 5;
    const CohortPlan s = make_plan(axes, o);
    ASSERT_EQ(s.variants.size(), 20u);
    for (const auto& v : s.variants) {
      ASSERT_EQ(v.steps.size(), 7u);
      EXPECT_EQ(v.steps[0].op, StepOp::scale);
      EXPECT_GE(v.steps[0].value, 0.9);
      EXPECT_LE(v.steps[0].value, 1.1);
      for (int i = 1; i <= 3; ++i) EXPECT_LE(std::abs(v.steps[size_t(i)].value), 10.0);
      EXPECT_LE(std::abs(v.steps[4].value), 30.0);
      EXPECT_LE(std::abs(v.steps[5].value), 10.0);
      EXPECT_EQ(v.sources.size(), 2u);
    }
    const CohortPlan again = make_plan(axes, o);
    EXPECT_EQ(again.variants[7].matrix, s.variants[7].matrix);
  }
}

TEST(Cohort, BoundsClearancesAndFiles) {
  CohortBounds b;
  set_bound(b, "tra-rl=20");
  EXPECT_EQ(b.translate_rl, 20);
  EXPECT_THROW(set_bound(b, "tra-ab=20"), UsageError);
  EXPECT_THROW(set_bound(b, "sca=nan"), UsageError);
  EXPECT_THROW(set_bound(b, "rot-pa=-1"), UsageError);

  const CardiacAxes axes = test_axes();
  CohortPlan p = make_plan(axes, {});
  // Clearance = 40 − |translation| (a made-up linear measure): ±30 mm variants fail at 15.
  auto measure = [](const Eigen::Matrix4d& m) {
    Clearance c;
    c.distance = 40 - m.topRightCorner<3, 1>().norm();
    c.heart_point = c.obstacle_point = Eigen::Vector3d::Zero();
    c.obstacle = "halo boundary";
    return c;
  };
  CohortPlan strict = p;
  EXPECT_THROW(add_clearances(strict, measure, 15, "halo", false), AlgorithmError);
  add_clearances(p, measure, 15, "halo", true);
  EXPECT_EQ(p.refused.size(), 4u);
  EXPECT_EQ(p.variants.size(), 10u);
  cli::MakeOptions mo;
  const std::string mk = cli::makefile_text(p, mo);
  size_t rules = 0;
  for (size_t at = mk.find("/heart.vtu: $(COHORT_HEART)"); at != std::string::npos;
       at = mk.find("/heart.vtu: $(COHORT_HEART)", at + 1))
    ++rules;
  EXPECT_EQ(rules, p.variants.size());
  EXPECT_NE(mk.find("--rotate ab=10"), std::string::npos);
  EXPECT_NE(mk.find("COHORT_SOURCES_sca+10 := activation cv"), std::string::npos);
  const std::string js = plan_json(p, "axes.json");
  EXPECT_NE(js.find("\"clearance_mm\""), std::string::npos);
  EXPECT_NE(js.find("\"refused\""), std::string::npos);
}
