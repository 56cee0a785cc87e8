// Hydrostatic tank in 3-D with dynamic-boundary walls (docs/theory.md §3): after settling the
// pressure follows rho0 g depth, no particle leaves the tank and the kinetic energy decays.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "harness.hpp"
#include "pierflow/scene/lattice.hpp"

using namespace pierflow;

TEST(Hydrostatic, PressureProfileAfterSettling) {
  const double dx = 0.01, L = 0.15, H = 0.15, g = 9.81;
  sph::SolverSettings s;
  s.dx_m = dx;
  s.rho0_kg_m3 = 1000.0;
  s.c0_m_s = 20.0;
  s.eta_b_Pa_s = 1.0;  // a viscous liquid, so that sloshing from the start-up damps within 1 s
  s.domain.lo = {-3 * dx, -3 * dx, -3 * dx};
  s.domain.hi = {L + 3 * dx, L + 3 * dx, H + 5 * dx};
  sph::ParticleSet set;
  scene::add_fluid_box(set, {0, 0, 0}, {L, L, H}, dx, [&](double z) {
    return scene::hydrostatic_density(s.rho0_kg_m3, s.c0_m_s, g, H, z);
  });
  scene::add_container(set, {0, 0, 0}, {L, L, H + 2 * dx}, dx, 2, true, {false, false, false}, 1,
                       s.rho0_kg_m3);
  sph::Solver solver(s, set);

  // Settle for 1 s, then average the pressure of each layer (thickness dx) over 0.3 s, sampled
  // every 0.01 s: single-particle pressures carry the acoustic noise of weak compressibility.
  std::vector<double> ke;
  verification::run_until(solver, 1.0, 0.1, [&](const sph::Solver& sv) {
    ke.push_back(verification::specific_kinetic_energy(sv));
  });
  ASSERT_GE(ke.size(), 9u);
  // kinetic energy decays: the end is quieter than the start-up, and small against g H
  EXPECT_LT(ke.back(), 0.2 * *std::max_element(ke.begin(), ke.begin() + 3));
  EXPECT_LT(ke.back(), 1e-5 * g * H);

  const int layers = static_cast<int>(H / dx);
  std::vector<double> sum(layers, 0.0), zsum(layers, 0.0);
  std::vector<long> count(layers, 0);
  verification::run_until(solver, 1.3, 0.01, [&](const sph::Solver& sv) {
    const auto& P = sv.particles();
    for (std::size_t i = 0; i < P.size(); ++i) {
      if (P.kind[i] != sph::Kind::fluid) continue;
      const int k = std::clamp(static_cast<int>(P.z[i] / dx), 0, layers - 1);
      sum[k] += P.p[i];
      zsum[k] += P.z[i];
      ++count[k];
    }
  });
  // The force of the fluid on the tank (eq. 22) carries its weight, and nothing sideways.
  solver.set_probe_groups({1});
  solver.request_probe();
  solver.step();
  const sph::BoundaryProbe probe = solver.probes().at(0);
  const double weight = solver.particles().mass * set.count(sph::Kind::fluid) * g;
  std::printf("tank force (%.3f, %.3f, %.3f) N, fluid weight %.3f N\n", probe.force_N[0],
              probe.force_N[1], probe.force_N[2], weight);
  EXPECT_NEAR(-probe.force_N[2], weight, 0.02 * weight);
  EXPECT_NEAR(probe.force_N[0], 0.0, 0.01 * weight);
  EXPECT_NEAR(probe.force_N[1], 0.0, 0.01 * weight);
  EXPECT_LT(std::hypot(probe.velocity_m_s[0], probe.velocity_m_s[1], probe.velocity_m_s[2]),
            0.01 * std::sqrt(g * H));

  // no particle leaves the tank
  const auto& P = solver.particles();
  for (std::size_t i = 0; i < P.size(); ++i) {
    if (P.kind[i] != sph::Kind::fluid) continue;
    ASSERT_GE(P.x[i], 0.0);
    ASSERT_LT(P.x[i], L);
    ASSERT_GE(P.y[i], 0.0);
    ASSERT_LT(P.y[i], L);
    ASSERT_GE(P.z[i], 0.0);
    ASSERT_LT(P.z[i], H + dx);
  }
  const double p_scale = s.rho0_kg_m3 * g * H;
  double worst_rel = 0.0, worst_abs = 0.0;
  for (int k = 0; k < layers; ++k) {
    ASSERT_GT(count[k], 0);
    const double z = zsum[k] / count[k], p = sum[k] / count[k];
    const double exact = s.rho0_kg_m3 * g * (H - z);
    std::printf("layer %2d: z = %.4f m, p = %8.2f Pa, rho0 g (H - z) = %8.2f Pa\n", k, z, p, exact);
    worst_abs = std::max(worst_abs, std::abs(p - exact) / p_scale);
    if (H - z >= 0.25 * H) worst_rel = std::max(worst_rel, std::abs(p - exact) / exact);
  }
  std::printf(
      "hydrostatic: worst |p - rho0 g d| / (rho0 g H) = %.4f, worst relative error "
      "(depth >= H/4) = %.4f\n",
      worst_abs, worst_rel);
  EXPECT_LT(worst_abs, 0.03);  // every layer within 3 % of the bottom pressure
  EXPECT_LT(worst_rel, 0.03);  // and within 3 % of its own exact value from a quarter depth down
}

TEST(Hydrostatic, CompressedFluidPushesWithTheTaitPressure) {
  // Fluid held at 10 % above its reference density between two walls (periodic along y and z,
  // no gravity), its particles and the walls' on the lattice of that density, spacing
  // dx / 1.1^(1/3): at rest, at the Tait pressure p = c0^2 rho0 / 7 (1.1^7 - 1) = 0.1349 rho0 c0^2
  // (eq. 5) everywhere, the force on each wall (eq. 22) is p A, and stays so. The exponent
  // decides it: 6 would give 0.1286 rho0 c0^2, 4.7 % less.
  const double dx = 0.01, rho0 = 1000.0, c0 = 5.0, ratio = 1.1;
  const double spacing = dx / std::cbrt(ratio), rho = ratio * rho0;
  const int nx = 8, ny = 10, layers = 3;  // fluid layers across, particles along y and z, walls
  const double side = ny * spacing, gap = nx * spacing;
  sph::SolverSettings s;
  s.dx_m = dx;
  s.rho0_kg_m3 = rho0;
  s.c0_m_s = c0;
  s.eta_b_Pa_s = 1e-3;
  s.gravity_m_s2 = {0.0, 0.0, 0.0};
  s.domain.lo = {-(layers + 1) * spacing, 0.0, 0.0};
  s.domain.hi = {gap + (layers + 1) * spacing, side, side};
  s.domain.periodic = {false, true, true};
  sph::ParticleSet set;
  for (int i = -layers; i < nx + layers; ++i)
    for (int j = 0; j < ny; ++j)
      for (int k = 0; k < ny; ++k) {
        const double x = (i + 0.5) * spacing, y = (j + 0.5) * spacing, z = (k + 0.5) * spacing;
        if (i < 0)  // wall at x = 0, group 1, normal +x
          set.add_boundary(x, y, z, 1, rho, 1.0, 0.0, 0.0, -x);
        else if (i >= nx)  // wall at x = gap, group 2, normal -x
          set.add_boundary(x, y, z, 2, rho, -1.0, 0.0, 0.0, x - gap);
        else
          set.add_fluid(x, y, z, rho);
      }
  sph::Solver solver(s, set);
  verification::run_until(solver, 0.05);
  solver.set_probe_groups({1, 2});
  solver.request_probe();
  solver.step();
  const double p = c0 * c0 * rho0 / 7.0 * (std::pow(ratio, 7) - 1.0);
  const double force = p * side * side;
  const sph::BoundaryProbe& left = solver.probes().at(0);
  const sph::BoundaryProbe& right = solver.probes().at(1);
  std::printf(
      "compressed fluid after %ld steps: force on the walls %.4f N and %.4f N, p A = %.4f N "
      "(%+.3f %%, %+.3f %%); largest speed %.2e m/s\n",
      solver.steps(), -left.force_N[0], right.force_N[0], force,
      100.0 * (-left.force_N[0] / force - 1.0), 100.0 * (right.force_N[0] / force - 1.0),
      std::sqrt(2.0 * verification::specific_kinetic_energy(solver)));
  EXPECT_NEAR(-left.force_N[0], force, 0.02 * force);
  EXPECT_NEAR(right.force_N[0], force, 0.02 * force);
  for (int k = 1; k < 3; ++k) {
    EXPECT_NEAR(left.force_N[k], 0.0, 1e-6 * force);
    EXPECT_NEAR(right.force_N[k], 0.0, 1e-6 * force);
  }
  // at rest, the density where it was put
  const auto& P = solver.particles();
  for (std::size_t i = 0; i < P.fluid_count; ++i) ASSERT_NEAR(P.rho[i], rho, 1e-3 * rho);
}
