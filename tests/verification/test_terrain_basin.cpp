// Water at rest in a basin of an elevation model (scene.type: terrain, docs/terrain.md): a pond
// in a round basin with a flat bottom and sides at 50 degrees, built and stepped with the
// settings the scene gives the material, settles to hydrostatic pressure, keeps still and stays
// above the ground. It checks the terrain's ground: its normals and depths on the sloping sides
// and the columns continued down the steps between them (each 1.2 spacings high).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "harness.hpp"
#include "terrain_site.hpp"

using namespace pierflow;

namespace {

constexpr double kX0 = 3000.0, kY0 = 8000.0;  // the grid's south-west corner, map coordinates
constexpr double kBottom = 50.0;              // basin floor elevation, m
constexpr double kSide = 1.2;                 // side slope (dz per m): 50 degrees
constexpr double kFlat = 0.08;                // radius of the flat bottom, m
constexpr double kRim = 0.22;                 // height of the rim above the floor, m
constexpr double kCentre = 0.3;               // basin centre, m from the grid's corner

// The ground in map coordinates: a round basin in a flat plain.
double basin(double x, double y) {
  const double r = std::hypot(x - kX0 - kCentre, y - kY0 - kCentre);
  return kBottom + std::clamp(kSide * (r - kFlat), 0.0, kRim);
}

}  // namespace

TEST(TerrainBasin, PondAtRestIsHydrostaticAndStaysAboveTheGround) {
  const double dx = 0.02, g = 9.81, pond = kBottom + 0.16;
  report::test::ScratchDir dir;
  // a 1 cm model, averaged to the 2 cm lattice by the resampling's box filter
  verification::write_grid(dir / "ground.asc", 60, 60, 0.01, kX0, kY0, basin);
  const std::string yaml =
      "site: {name: basin}\n"
      "debris: {class: low-viscous, unit_weight_kN_m3: 9.81}\n"
      "scene:\n  type: terrain\n  elevation_model: ground.asc\n" +
      test::area_keys("window", kX0 + 0.02, kX0 + 0.58, kY0 + 0.02, kY0 + 0.58) +
      "  pond_elevation_m: " + std::to_string(pond) +
      "\npiers: []\nsimulation: {dx_m: 0.02, duration_s: 2}\n";
  const verification::TerrainCase c = verification::build_terrain(dir, yaml);
  const double ox = c.scene.map_origin_m[0], oy = c.scene.map_origin_m[1];
  auto ground = [&](double x, double y) { return basin(ox + x, oy + y); };
  const sph::SolverSettings& s = c.scene.settings;
  const std::size_t fluid0 = c.scene.particles.count(sph::Kind::fluid);
  ASSERT_GT(fluid0, 500u);

  // The level the pond settles to: the pond fills only the lattice cells wholly below
  // pond_elevation_m, so its water stands up to a spacing lower in each column; at rest it is
  // level at L, where the columns below L hold its volume, sum (L - z_ground) dx^2 = N dx^3
  // (z_ground the column's ground, whose boundary particles lie (k + 1/2) dx below it).
  std::vector<double> columns;
  for (double y = 0.5 * dx; y < 0.56; y += dx)
    for (double x = 0.5 * dx; x < 0.56; x += dx) columns.push_back(ground(x, y));
  double lo = kBottom, hi = pond;
  for (int it = 0; it < 60; ++it) {
    const double mid = 0.5 * (lo + hi);
    double v = 0.0;
    for (double z : columns) v += std::max(0.0, mid - z) / dx;
    (v < static_cast<double>(fluid0) ? lo : hi) = mid;
  }
  const double level = 0.5 * (lo + hi), H = level - kBottom;
  std::printf(
      "basin: %zu fluid particles, pond_elevation_m %.4f m, level at rest %.4f m "
      "(depth %.4f m = %.2f dx); c0 %.3g m/s, alpha %g\n",
      fluid0, pond, level, H, H / dx, s.c0_m_s, s.artificial_viscosity_alpha);

  sph::Solver solver(s, c.scene.particles);
  // Settle for 1.2 s (the start-up from the pond's initial surface, up to a spacing above the
  // level, and its sloshing), then average each layer's pressure over 0.3 s, every 0.01 s.
  std::vector<double> ke;
  verification::run_until(solver, 1.2, 0.1, [&](const sph::Solver& sv) {
    ke.push_back(verification::specific_kinetic_energy(sv));
  });
  ASSERT_GE(ke.size(), 11u);
  const double ke_peak = *std::max_element(ke.begin(), ke.begin() + 4);
  std::printf("kinetic energy: start-up peak %.3g J/kg, at 1.2 s %.3g J/kg (g H = %.3g)\n", ke_peak,
              ke.back(), g * H);
  // The start-up's motion decays: at the end a fifth of its peak at most and, as in the tank,
  // below 1e-5 g H: a speed of 0.4 % of sqrt(g H).
  EXPECT_LT(ke.back(), 0.2 * ke_peak);
  EXPECT_LT(ke.back(), 1e-5 * g * H);

  const int layers = static_cast<int>(std::ceil(H / dx));
  std::vector<double> sum(layers, 0.0), zsum(layers, 0.0);
  std::vector<long> count(layers, 0);
  verification::run_until(solver, 1.5, 0.01, [&](const sph::Solver& sv) {
    const auto& P = sv.particles();
    for (std::size_t i = 0; i < P.fluid_count; ++i) {
      const int k = std::clamp(static_cast<int>((P.z[i] - kBottom) / dx), 0, layers - 1);
      sum[k] += P.p[i];
      zsum[k] += P.z[i];
      ++count[k];
    }
  });

  // Nothing leaks: every particle is still fluid in the domain, and above the ground.
  const auto& P = solver.particles();
  EXPECT_EQ(solver.excluded_count(), 0u);
  EXPECT_EQ(P.fluid_count, fluid0);
  double clearance = 1e300;
  for (std::size_t i = 0; i < P.fluid_count; ++i) {
    ASSERT_EQ(P.kind[i], sph::Kind::fluid);
    clearance = std::min(clearance, P.z[i] - ground(P.x[i], P.y[i]));
  }
  std::printf("lowest fluid particle above the ground surface below it: %.3f dx\n", clearance / dx);
  // A particle's centre stands about half a spacing above the ground at rest; one below the
  // surface of the model has passed through the ground's first layer.
  EXPECT_GT(clearance, 0.0);

  // The pressure of each layer against rho0 g (L - z). The tank's tolerances
  // (test_hydrostatic.cpp), 3 % of the bottom pressure and 3 % of the exact value from a quarter
  // depth down, hold for the layers deeper than a kernel support (2.6 dx); the layers cut the
  // basin's sides, so their particles stand on the slope's boundary as well as on the floor. The
  // layers within a support of the surface are held to rho0 g dx / 2: where the
  // fluid's kernel is cut by the free surface its pressure is known to the surface's position,
  // half a spacing (the tank at dx = 0.01 m has 15 layers and the same bound there is 1.7 % of
  // its bottom pressure, inside its 3 %; at 7.5 layers it is 6.7 %).
  const double p_scale = s.rho0_kg_m3 * g * H, support = 2.0 * s.h_over_dx * dx;
  double worst_rel = 0.0, worst_abs = 0.0, worst_surface = 0.0;
  for (int k = 0; k < layers; ++k) {
    ASSERT_GT(count[k], 0);
    const double z = zsum[k] / count[k], p = sum[k] / count[k];
    const double exact = s.rho0_kg_m3 * g * (level - z);
    std::printf("layer %d: z - floor = %.4f m, p = %8.2f Pa, rho0 g (L - z) = %8.2f Pa\n", k,
                z - kBottom, p, exact);
    if (level - z < support) {
      worst_surface = std::max(worst_surface, std::abs(p - exact) / (s.rho0_kg_m3 * g * dx));
      continue;
    }
    worst_abs = std::max(worst_abs, std::abs(p - exact) / p_scale);
    if (level - z >= 0.25 * H) worst_rel = std::max(worst_rel, std::abs(p - exact) / exact);
  }
  std::printf(
      "basin: below a support from the surface, worst |p - rho0 g (L - z)| / (rho0 g H) "
      "= %.4f, worst relative error (depth >= H/4) = %.4f; within it, worst error %.3f "
      "rho0 g dx\n",
      worst_abs, worst_rel, worst_surface);
  EXPECT_LT(worst_abs, 0.03);
  EXPECT_LT(worst_rel, 0.03);
  EXPECT_LT(worst_surface, 0.5);
}
