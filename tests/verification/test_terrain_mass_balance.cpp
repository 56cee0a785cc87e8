// Mass balance of a terrain scene end to end (docs/theory.md §3, inflow sections): a channel of
// an elevation model with a pond at rest and an inflow section whose triangular hydrograph rises
// and falls, open at its downstream end. At every step of sph::Solver no particle is made or
// lost: the pond's fluid plus what entered through the section is the free fluid in the domain
// plus what left it, exactly, and the volume that entered follows the hydrograph to within the
// one layer that crosses the section at once.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "pierflow/sph/solver.hpp"
#include "terrain_site.hpp"

using namespace pierflow;

namespace {

constexpr double kX0 = 2000.0, kY0 = 6000.0;  // the grid's south-west corner, map coordinates

// A trapezoidal channel falling east at 0.1: bed 0.2 m wide on y = 0.3 m, banks rising 1:1 to
// 0.15 m above it.
double channel(double x, double y) {
  const double off = std::abs(y - kY0 - 0.3);
  return 20.0 - 0.1 * (x - kX0) + std::clamp(off - 0.1, 0.0, 0.15);
}

}  // namespace

TEST(TerrainMassBalance, PondPlusInflowIsFluidPlusOutflowAtEveryStep) {
  const double dx = 0.02;
  report::test::ScratchDir dir;
  // the model reaches a cell past the window on every side: the window lies within its centres
  verification::write_grid(dir / "ground.asc", 82, 32, 0.02, kX0 - 0.02, kY0 - 0.02, channel);
  // Q rises to 6 l/s at 1 s and falls back to zero at 2 V / Q_p = 4 s; at V0 = 1 m/s the peak's
  // layer is ceil(Q_p / (V0 dx^2)) = 15 points. The pond is a wedge of debris on the bed 0.4 m
  // downstream of the section, which starts to run at once.
  const std::string yaml =
      "site: {name: channel}\n"
      "debris: {class: low-viscous, unit_weight_kN_m3: 14}\n"
      "scene:\n  type: terrain\n  elevation_model: ground.asc\n" +
      test::area_keys("window", kX0, kX0 + 1.6, kY0, kY0 + 0.6) + "  pond_elevation_m: 19.965\n" +
      test::area_keys("pond_area", kX0 + 0.6, kX0 + 0.8, kY0, kY0 + 0.6) +
      test::inflow_keys(kX0 + 0.2, kY0 + 0.12, kX0 + 0.2, kY0 + 0.48, 1.0,
                        "{peak_discharge_m3_s: 0.006, volume_m3: 0.012, time_to_peak_s: 1}") +
      "piers: []\nsimulation: {dx_m: 0.02, duration_s: 3}\n";
  const verification::TerrainCase c = verification::build_terrain(dir, yaml);
  const sph::SolverSettings& s = c.scene.settings;
  ASSERT_TRUE(s.inlet.enabled());
  const std::size_t pond = c.scene.particles.count(sph::Kind::fluid);
  const std::size_t layer = s.inlet.points.size();  // the peak's layer, the largest
  const double particle = dx * dx * dx;
  ASSERT_GT(pond, 50u);
  ASSERT_EQ(layer, 15u);
  sph::Solver solver(s, c.scene.particles);
  const std::size_t reserve = s.inlet.reserve_count(dx);
  std::printf("channel: pond of %zu particles, layer of %zu points at the peak, reserve %zu\n",
              pond, layer, reserve);

  double worst = 0.0, q_max = 0.0, q_last = 0.0;
  long steps_rising = 0, steps_falling = 0;
  while (solver.time() < 3.0) {
    solver.step();
    const auto& P = solver.particles();
    std::size_t free = 0, buffer = 0, held = 0, excluded = 0;
    for (std::size_t i = 0; i < P.fluid_count; ++i)
      (P.kind[i] == sph::Kind::fluid ? free : buffer) += 1;
    for (std::size_t i = P.fluid_count; i < P.reserve_end; ++i)
      held += P.kind[i] == sph::Kind::reserve;
    for (std::size_t i = P.reserve_end; i < P.wall_begin; ++i)
      excluded += P.kind[i] == sph::Kind::excluded;
    const sph::InletStats st = solver.inlet_stats();
    const std::string when =
        "at step " + std::to_string(solver.steps()) + ", t = " + std::to_string(solver.time());
    // integers: exact
    ASSERT_EQ(pond + st.entered, free + excluded) << when;
    ASSERT_EQ(excluded, solver.excluded_count()) << when;
    ASSERT_EQ(buffer, st.in_buffer) << when;
    ASSERT_EQ(held, st.reserve_left) << when;
    ASSERT_EQ(free + buffer + held + excluded, pond + reserve) << when;
    // A layer of the velocity rule crosses the section at once, so the entered volume lags or
    // leads the integral of Q by less than one layer; the layer of the peak is the largest.
    const double gap =
        std::abs(static_cast<double>(st.entered) * particle - st.prescribed_volume_m3);
    worst = std::max(worst, gap);
    ASSERT_LE(gap, layer * particle * (1.0 + 1e-9)) << when;
    const double q = s.inlet.discharge_at(solver.time());
    (q >= q_last ? steps_rising : steps_falling) += 1;
    q_max = std::max(q_max, q), q_last = q;
  }
  const sph::InletStats st = solver.inlet_stats();
  const auto& P = solver.particles();
  std::printf(
      "after %ld steps (%.2f s): entered %zu (%.5g m^3, prescribed %.5g m^3), %zu in "
      "the domain, %zu left it; largest gap %.3g of a layer\n",
      solver.steps(), solver.time(), st.entered, st.entered * particle, st.prescribed_volume_m3,
      P.fluid_count - st.in_buffer, solver.excluded_count(), worst / (layer * particle));
  // The hydrograph rose and fell over the run, and the flow ran off the open downstream end
  EXPECT_GT(steps_rising, 100);
  EXPECT_GT(steps_falling, 100);
  EXPECT_GT(solver.excluded_count(), 5 * layer);
  EXPECT_GT(st.entered, 0.8 * s.inlet.volume_until_m3(3.0) / particle);
  // ... over it, not through the ground or the banks: every excluded particle left the window's
  // east side.
  for (std::size_t i = P.reserve_end; i < P.wall_begin; ++i)
    ASSERT_GT(P.x[i], s.domain.hi[0])
        << "an excluded particle at (" << P.x[i] << ", " << P.y[i] << ", " << P.z[i] << ")";
}
