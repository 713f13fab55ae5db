// The Saltelli design of `cohort` (cohort/cohort.h): the block structure Sobol-index
// estimators rely on (A_B^i equals A except coordinate i, which is B's), the nesting of
// a plan of N rows in one of 2N rows, and the redrawing of rows refused by the clearance.
#include "cohort/cohort.h"
#include "core/errors.h"

#include <gtest/gtest.h>

#include <map>

using namespace ecgtwin;
using namespace ecgtwin::cohort;

namespace {

CardiacAxes unit_axes() {
  CardiacAxes a;
  a.origin = a.centre_of_mass = a.lv_centre = {0, 0, 0};
  a.rv_centre = {0, 1, 0};
  a.ab = {0, 0, -1}, a.rl = {1, 0, 0}, a.pa = a.ab.cross(a.rl);
  return a;
}

CohortOptions saltelli_options(long rows, std::uint64_t seed) {
  CohortOptions o;
  o.plan = PlanKind::saltelli;
  o.samples = rows;
  o.seed = seed;
  return o;
}

// Variant name -> its unit point, and (row, block) -> point.
std::map<std::pair<long, std::string>, std::vector<double>> by_row(const CohortPlan& p) {
  std::map<std::pair<long, std::string>, std::vector<double>> m;
  for (const auto& v : p.variants) m[{v.row, v.block}] = v.unit;
  return m;
}

} // namespace

TEST(SaltelliPlan, BlocksFollowTheEstimatorsLayout) {
  const long n = 16;
  const CohortPlan p = make_plan(unit_axes(), saltelli_options(n, 7));
  ASSERT_EQ(long(p.variants.size()), 9 * n);
  const char* blocks[] = {"a", "b", "ab1", "ab2", "ab3", "ab4", "ab5", "ab6", "ab7"};
  for (long i = 0; i < 9 * n; ++i) {  // block order: A rows, then B rows, then A_B^1 ...
    EXPECT_EQ(p.variants[size_t(i)].block, blocks[i / n]);
    EXPECT_EQ(p.variants[size_t(i)].row, i % n);
    EXPECT_EQ(p.variants[size_t(i)].steps.size(), 7u);
  }
  const auto m = by_row(p);
  for (long r = 0; r < n; ++r) {
    const auto& a = m.at({r, "a"});
    const auto& b = m.at({r, "b"});
    for (int i = 0; i < 7; ++i) {
      const auto& ab = m.at({r, "ab" + std::to_string(i + 1)});
      for (int k = 0; k < 7; ++k) EXPECT_EQ(ab[size_t(k)], k == i ? b[size_t(k)] : a[size_t(k)]);
    }
    for (int k = 0; k < 7; ++k) {
      EXPECT_GE(a[size_t(k)], -1.0);
      EXPECT_LT(a[size_t(k)], 1.0);
      EXPECT_NE(a[size_t(k)], b[size_t(k)]);
    }
  }
  // The scale step is 1 + u * 0.1 and the translation along si is u * 30 mm.
  const Variant& v = p.variants[3];
  EXPECT_DOUBLE_EQ(v.steps[0].value, 1.0 + 0.1 * v.unit[0]);
  EXPECT_DOUBLE_EQ(v.steps[6].value, 30.0 * v.unit[6]);
  EXPECT_EQ(v.sources, (std::vector<std::string>{"activation", "cv"}));
}

TEST(SaltelliPlan, RowsAreIndependentUniforms) {
  // Mean 0 and variance 1/3 of u in [-1, 1], no correlation between a and b (Monte Carlo
  // rows: 4 standard errors).
  const long n = 2000;
  const auto m = by_row(make_plan(unit_axes(), saltelli_options(n, 3)));
  for (int k = 0; k < 7; ++k) {
    double mean = 0, var = 0, cross = 0;
    for (long r = 0; r < n; ++r) {
      const double x = m.at({r, "a"})[size_t(k)], y = m.at({r, "b"})[size_t(k)];
      mean += x / n, var += x * x / n, cross += x * y / n;
    }
    EXPECT_NEAR(mean, 0.0, 4 * std::sqrt(1.0 / 3 / n)) << k;
    EXPECT_NEAR(var, 1.0 / 3, 4 * std::sqrt(4.0 / 45 / n)) << k;
    EXPECT_NEAR(cross, 0.0, 4 * std::sqrt(1.0 / 9 / n)) << k;
  }
}

TEST(SaltelliPlan, PlanOfNRowsIsTheStartOfOneOf2N) {
  const auto small = by_row(make_plan(unit_axes(), saltelli_options(8, 11)));
  const auto big = by_row(make_plan(unit_axes(), saltelli_options(16, 11)));
  for (const auto& [key, u] : small) EXPECT_EQ(big.at(key), u);
  EXPECT_NE(by_row(make_plan(unit_axes(), saltelli_options(8, 12))), small);
}

TEST(SaltelliPlan, RefusedRowsAreRedrawnWhole) {
  // A clearance that refuses every heart translated right by more than 15 mm: about a
  // quarter of the points, so most rows hold one; every kept row must be complete and clear.
  const ClearanceMeasure measure = [](const Eigen::Matrix4d& m) {
    Clearance c;
    c.distance = 20.0 - m(0, 3);
    c.obstacle = "wall";
    c.heart_point = c.obstacle_point = Eigen::Vector3d::Zero();
    return c;
  };
  const long n = 12;
  const CohortPlan p = make_saltelli_plan(unit_axes(), saltelli_options(n, 5), &measure, 5.0, "wall");
  ASSERT_EQ(long(p.variants.size()), 9 * n);
  EXPECT_GT(p.candidate_rows, n);
  EXPECT_FALSE(p.refused.empty());
  for (const auto& v : p.variants) {
    EXPECT_TRUE(v.has_clearance);
    EXPECT_GE(v.clearance.distance, 5.0) << v.name;
  }
  for (const auto& v : p.refused) EXPECT_LT(v.clearance.distance, 5.0) << v.name;
  const auto m = by_row(p);
  for (long r = 0; r < n; ++r)
    for (int i = 0; i < 7; ++i)
      for (int k = 0; k < 7; ++k)
        EXPECT_EQ(m.at({r, "ab" + std::to_string(i + 1)})[size_t(k)],
                  (k == i ? m.at({r, "b"}) : m.at({r, "a"}))[size_t(k)]);
  // Nesting holds with refusals too.
  const auto longer = by_row(make_saltelli_plan(unit_axes(), saltelli_options(2 * n, 5), &measure, 5.0, "wall"));
  for (const auto& [key, u] : m) EXPECT_EQ(longer.at(key), u);
  // A clearance no row can meet is an AlgorithmError, not an endless loop.
  EXPECT_THROW(make_saltelli_plan(unit_axes(), saltelli_options(n, 5), &measure, 100.0, "wall"), AlgorithmError);
  EXPECT_THROW(make_plan(unit_axes(), saltelli_options(1, 5)), UsageError);
}
