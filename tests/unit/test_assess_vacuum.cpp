// The vacuum zone from synthetic thickness grids with a known wake.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "pierflow/assess/vacuum_zone.hpp"

using namespace pierflow;
using namespace pierflow::assess;

namespace {

constexpr double kCell = 0.1;

// A 40 x 21 grid (x 0..4 m, y -1.05..1.05 m), wet everywhere (0.05 m), a cylinder of 0.3 m at
// (1, 0) marked nan, and a dry wake of `length` x `half_width` behind it.
report::PlanGrid grid_with_wake(double length, double half_width) {
  report::PlanGrid g;
  g.quantity = "deposit_thickness_m";
  g.x0_m = 0.0;
  g.y0_m = -1.05;
  g.cell_m = kCell;
  g.nx = 40;
  g.ny = 21;
  g.values.assign(g.nx * g.ny, 0.05);
  for (std::size_t j = 0; j < g.ny; ++j) {
    for (std::size_t i = 0; i < g.nx; ++i) {
      const double x = g.cell_centre_x_m(i), y = g.cell_centre_y_m(j);
      if (std::hypot(x - 1.0, y) < 0.15) g.at(i, j) = std::numeric_limits<double>::quiet_NaN();
      if (x > 1.15 && x < 1.15 + length && std::abs(y) < half_width) g.at(i, j) = 0.0;
    }
  }
  return g;
}

PierFootprint cylinder() {
  PierFootprint p;
  p.label = "pier1";
  p.shape = site::PierShape::cylinder;
  p.width_m = p.length_m = 0.3;
  p.x_m = 1.0;
  p.y_m = 0.0;
  return p;
}

}  // namespace

TEST(VacuumZone, KnownWakeLengthAndWidth) {
  // Dry cells with centres x = 1.25 .. 1.75 (6 columns) and |y| < 0.25 (rows at -0.2 .. 0.2: 5
  // rows). The first station is the column at 1.25 (the first centre behind x = 1.15).
  const WakeExtent e = measure_wake(grid_with_wake(0.65, 0.25), cylinder(), 0.01, 1.0);
  EXPECT_NEAR(e.length_m, 1.8 - 1.15, 1e-9);
  EXPECT_NEAR(e.width_m, 0.5, 1e-9);
}

TEST(VacuumZone, NoWakeWhenFilledAndNoneWhenOpen) {
  EXPECT_EQ(measure_wake(grid_with_wake(0.0, 0.0), cylinder(), 0.01, 0.0).length_m, 0.0);
  // Everything dry (before the flow arrives): open on every side, no wake.
  report::PlanGrid dry = grid_with_wake(0.0, 0.0);
  for (double& v : dry.values) {
    if (std::isfinite(v)) v = 0.0;
  }
  EXPECT_EQ(measure_wake(dry, cylinder(), 0.01, 0.0).length_m, 0.0);
  // A dry strip open to one side of the grid is not a wake either.
  report::PlanGrid open = grid_with_wake(0.65, 0.2);
  for (std::size_t j = 0; j < open.ny / 2; ++j) open.at(14, j) = 0.0;
  const WakeExtent e = measure_wake(open, cylinder(), 0.01, 0.0);
  EXPECT_NEAR(e.length_m, 1.4 - 1.15, 1e-9);  // stops before the open column 14 (x 1.4-1.5)
}

TEST(VacuumZone, ThinFluidBelowTheThresholdIsDry) {
  report::PlanGrid g = grid_with_wake(0.65, 0.2);
  for (double& v : g.values) {
    if (v == 0.0) v = 0.004;  // a film thinner than the threshold
  }
  EXPECT_NEAR(measure_wake(g, cylinder(), 0.005, 0.0).length_m, 0.65, 1e-9);
  EXPECT_EQ(measure_wake(g, cylinder(), 0.004, 0.0).length_m, 0.0);
}

TEST(VacuumZone, AWideDryAreaOutsideTheCorridorIsNotTheWake) {
  // Dry |y| < 0.75 m: beyond +-2 D (0.6 m) of the axis.
  EXPECT_EQ(measure_wake(grid_with_wake(0.65, 0.75), cylinder(), 0.01, 0.0).length_m, 0.0);
  EXPECT_GT(measure_wake(grid_with_wake(0.65, 0.55), cylinder(), 0.01, 0.0).length_m, 0.0);
}

TEST(VacuumZone, HistoryOpensGrowsAndCloses) {
  std::vector<WakeExtent> h;
  const double lengths[] = {0.0, 0.25, 0.65, 0.35, 0.0, 0.0};
  for (int k = 0; k < 6; ++k) {
    h.push_back(measure_wake(grid_with_wake(lengths[k], 0.2), cylinder(), 0.01, 0.5 * k));
  }
  const VacuumZone z = summarise_wake(h, 0.01);
  ASSERT_TRUE(z.opens_at_s);
  EXPECT_EQ(*z.opens_at_s, 0.5);
  EXPECT_NEAR(z.max_length_m, 0.65, 1e-9);
  EXPECT_EQ(z.max_length_time_s, 1.0);
  ASSERT_TRUE(z.closes_at_s);
  EXPECT_EQ(*z.closes_at_s, 2.0);
  // Still open at the end: no closing time.
  h.back() = measure_wake(grid_with_wake(0.35, 0.2), cylinder(), 0.01, 2.5);
  EXPECT_FALSE(summarise_wake(h, 0.01).closes_at_s);
}
