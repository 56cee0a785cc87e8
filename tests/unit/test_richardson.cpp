// Richardson extrapolation and observed order over refinement ladders
// (pierflow/study/richardson.hpp), against analytic sequences f(dx) = f0 + C dx^p with equal and
// unequal refinement ratios, and the sequences that have no order.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "pierflow/study/richardson.hpp"

using namespace pierflow::study;

namespace {

std::vector<LadderPoint> sample(double f0, double c, double p, std::vector<double> dx) {
  std::vector<LadderPoint> out;
  for (double h : dx) out.push_back({h, f0 + c * std::pow(h, p)});
  return out;
}

void expect_exact(const std::vector<LadderPoint>& ladder, double f0, double p) {
  const Extrapolation e = richardson(ladder);
  ASSERT_EQ(e.status, ConvergenceStatus::monotone);
  ASSERT_TRUE(e.order && e.extrapolated);
  EXPECT_NEAR(*e.order, p, 1e-8 * p);
  EXPECT_NEAR(*e.extrapolated, f0, 1e-10 * std::abs(f0));
}

}  // namespace

TEST(Richardson, QuadraticWithRatioTwo) {
  expect_exact(sample(1.0, 1.0, 2.0, {0.01, 0.02, 0.04}), 1.0, 2.0);
}

TEST(Richardson, QuadraticWithRatioOneAndAHalf) {
  expect_exact(sample(1.0, 1.0, 2.0, {0.02, 0.03, 0.045}), 1.0, 2.0);
}

TEST(Richardson, UnequalRatiosTwoThenOneAndAHalf) {
  // dx 0.01 -> 0.02 (ratio 2) -> 0.03 (ratio 1.5): e32 / e21 = 5/3, exactly the p = 2 value.
  expect_exact(sample(1.0, 1.0, 2.0, {0.01, 0.02, 0.03}), 1.0, 2.0);
  expect_exact(sample(1.0, 1.0, 2.0, {0.02, 0.03, 0.06}), 1.0, 2.0);
}

TEST(Richardson, OtherOrdersSignsAndOffsets) {
  expect_exact(sample(250.0, -900.0, 1.0, {0.02, 0.03, 0.04}), 250.0, 1.0);
  expect_exact(sample(-3.0, 40.0, 0.5, {0.01, 0.025, 0.04}), -3.0, 0.5);
  expect_exact(sample(7.0, 1e4, 3.3, {0.01, 0.013, 0.02}), 7.0, 3.3);
}

TEST(Richardson, OrderOfInputAndExtraPointsDoNotMatter) {
  // Unsorted, with a coarse fourth point that is not on the curve: only the finest three count.
  std::vector<LadderPoint> ladder = sample(1.0, 1.0, 2.0, {0.03, 0.01, 0.02});
  ladder.push_back({0.08, 123.0});
  expect_exact(ladder, 1.0, 2.0);
}

TEST(Richardson, AlternatingChangesAreNotMonotone) {
  const std::vector<LadderPoint> ladder{{0.01, 1.0}, {0.02, 1.1}, {0.04, 0.95}};
  const Extrapolation e = richardson(ladder);
  EXPECT_EQ(e.status, ConvergenceStatus::not_monotone);
  EXPECT_FALSE(e.order);
  EXPECT_FALSE(e.extrapolated);
  EXPECT_EQ(to_string(e.status), "not monotone");
}

TEST(Richardson, ChangesThatGrowUnderRefinementHaveNoPositiveOrder) {
  // Equal ratios: e32 / e21 = 0.2 < 1 = r^0.
  const Extrapolation a =
      richardson(std::vector<LadderPoint>{{0.01, 1.0}, {0.02, 1.5}, {0.04, 1.6}});
  EXPECT_EQ(a.status, ConvergenceStatus::diverging);
  EXPECT_FALSE(a.extrapolated);
  // Unequal ratios 2 and 1.5: the bound is ln 1.5 / ln 2 = 0.585; a ratio of 0.5 lies below it.
  const Extrapolation b =
      richardson(std::vector<LadderPoint>{{0.01, 1.0}, {0.02, 2.0}, {0.03, 2.5}});
  EXPECT_EQ(b.status, ConvergenceStatus::diverging);
  // ... and 0.6 just above it: a small positive order, exact for its own sequence.
  const Extrapolation c =
      richardson(std::vector<LadderPoint>{{0.01, 1.0}, {0.02, 2.0}, {0.03, 2.6}});
  ASSERT_EQ(c.status, ConvergenceStatus::monotone);
  EXPECT_GT(*c.order, 0.0);
  EXPECT_LT(*c.order, 0.2);
  const double p = *c.order, f0 = *c.extrapolated,
               C = (2.0 - 1.0) / (std::pow(0.02, p) - std::pow(0.01, p));
  EXPECT_NEAR(f0 + C * std::pow(0.03, p), 2.6, 1e-9);
}

TEST(Richardson, DegenerateLadders) {
  const Extrapolation same =
      richardson(std::vector<LadderPoint>{{0.01, 2.0}, {0.02, 2.0}, {0.04, 2.0}});
  EXPECT_EQ(same.status, ConvergenceStatus::converged);
  EXPECT_EQ(same.extrapolated, 2.0);
  EXPECT_FALSE(same.order);
  EXPECT_EQ(richardson(std::vector<LadderPoint>{{0.01, 2.0}, {0.02, 2.0}, {0.04, 3.0}}).status,
            ConvergenceStatus::degenerate);
  EXPECT_EQ(richardson(std::vector<LadderPoint>{{0.01, 2.0}, {0.02, 2.5}, {0.04, 2.5}}).status,
            ConvergenceStatus::degenerate);
  EXPECT_EQ(richardson(std::vector<LadderPoint>{{0.01, 1.0}, {0.01, 1.2}, {0.04, 2.0}}).status,
            ConvergenceStatus::degenerate);
  EXPECT_EQ(richardson(std::vector<LadderPoint>{{0.01, 1.0}, {0.02, 1.2}}).status,
            ConvergenceStatus::too_few_points);
  EXPECT_EQ(richardson(std::vector<LadderPoint>{}).status, ConvergenceStatus::too_few_points);
  // A non-finite value is left out, leaving two points.
  EXPECT_EQ(richardson(std::vector<LadderPoint>{{0.01, NAN}, {0.02, 1.2}, {0.04, 2.0}}).status,
            ConvergenceStatus::too_few_points);
}

TEST(Richardson, RelativeChange) {
  EXPECT_DOUBLE_EQ(*relative_change(1.5, 1.0), 0.5);
  EXPECT_DOUBLE_EQ(*relative_change(0.5, 2.0), -0.75);
  EXPECT_DOUBLE_EQ(*relative_change(-3.0, -2.0), -0.5);
  EXPECT_FALSE(relative_change(1.0, 0.0));
  EXPECT_FALSE(relative_change(NAN, 1.0));
  EXPECT_FALSE(relative_change(1.0, INFINITY));
}
