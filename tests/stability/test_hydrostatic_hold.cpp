// A long hydrostatic hold (docs/stability.md): clear water at rest in a closed tank for more than
// 10,000 steps, with the solver settings the scene stage gives the material. After the start-up
// settles, nothing may drift or creep.
#include <gtest/gtest.h>

#include <cmath>
#include <numeric>
#include <vector>

#include "pierflow/scene/lattice.hpp"
#include "stability_harness.hpp"

using namespace pierflow;

namespace {

struct HoldCase {
  const char* name;
  const char* debris;
};

class StabilityHold : public ::testing::TestWithParam<HoldCase> {};

}  // namespace

TEST_P(StabilityHold, LongHydrostaticHoldDoesNotCreep) {
  const double dx = 0.02, L = 0.2, H = 0.2, g = 9.81;
  // The settings of a dam-break site of the same depth: rho0, eta_b, mu, c0 = 10 sqrt(2 g H),
  // the regularisation and whatever artificial viscosity the scene chooses for the material.
  const std::string yaml = std::string("site: {name: hold}\ndebris: ") + GetParam().debris +
                           "\nscene: {type: tank, tank_length_m: 0.6, tank_width_m: 0.2, "
                           "tank_height_m: 0.3, column_length_m: 0.2, column_height_m: 0.2}\n"
                           "piers: []\nsimulation: {dx_m: 0.02, duration_s: 1}\n";
  const site::Site site = site::parse_site(yaml, "hold");
  sph::SolverSettings s =
      scene::build_scene(site, material::resolve_material(site.debris)).settings;
  s.domain.lo = {-3 * dx, -3 * dx, -3 * dx};
  s.domain.hi = {L + 3 * dx, L + 3 * dx, H + 5 * dx};
  s.repulsive_groups = 0;
  sph::ParticleSet set;
  scene::add_fluid_box(set, {0, 0, 0}, {L, L, H}, dx, [&](double z) {
    return scene::hydrostatic_density(s.rho0_kg_m3, s.c0_m_s, g, H, z);
  });
  scene::add_container(set, {0, 0, 0}, {L, L, H + 2 * dx}, dx, 2, true, {false, false, false}, 1,
                       s.rho0_kg_m3);
  sph::Solver solver(s, set);

  site::Site box;  // the tank's walls, for the containment check
  box.scene = site::TankScene{L, L, H + 2 * dx, 0.1 * L, L, H, 0.0};
  const scene::Scene no_piers;
  const stability::Container container(box, no_piers);
  // Still water: the density stays within the 1 % of weak compressibility (docs/theory.md
  // eq. 5), 2 % while the lattice settles.
  const stability::Bounds bounds{0.01, 1e-3, 0.5};
  const stability::Bounds start_up{0.02, 1e-3, 0.5};

  // Start-up: the lattice relaxes to the kernel's equilibrium spacing within ~0.3 s.
  const stability::Observed settle = stability::run_checked(solver, 0.3, container);
  stability::expect_within(settle, start_up, "hold-settle");
  std::vector<double> x0(set.size()), y0(set.size()), z0(set.size());
  const sph::ParticleStore& P = solver.particles();
  for (std::size_t i = 0; i < P.fluid_count; ++i) {
    x0[P.id[i]] = P.x[i], y0[P.id[i]] = P.y[i], z0[P.id[i]] = P.z[i];
  }

  // The hold: thousands of steps more, with the fluid's kinetic energy after each.
  std::vector<double> kinetic_J_kg;
  const stability::Observed hold =
      stability::run_checked(solver, 3.6, container, [&](const sph::Solver& sv) {
        double e = 0.0;
        for (std::size_t i = 0; i < P.fluid_count; ++i) {
          e += 0.5 * (P.vx[i] * P.vx[i] + P.vy[i] * P.vy[i] + P.vz[i] * P.vz[i]);
        }
        kinetic_J_kg.push_back(e / static_cast<double>(sv.particles().fluid_count));
      });
  stability::expect_within(hold, bounds, GetParam().name);
  EXPECT_GE(settle.steps + hold.steps, 10000);
  double drift = 0.0;
  for (std::size_t i = 0; i < P.fluid_count; ++i) {
    drift = std::max(drift,
                     std::hypot(P.x[i] - x0[P.id[i]], P.y[i] - y0[P.id[i]], P.z[i] - z0[P.id[i]]));
  }
  // Mean kinetic energy over the first and the last 1000 steps of the hold.
  ASSERT_GT(kinetic_J_kg.size(), 2000u);
  const auto mean = [](auto first, auto last) {
    return std::accumulate(first, last, 0.0) / static_cast<double>(last - first);
  };
  const double ke_first = mean(kinetic_J_kg.begin(), kinetic_J_kg.begin() + 1000);
  const double ke_last = mean(kinetic_J_kg.end() - 1000, kinetic_J_kg.end());
  std::printf(
      "%s: alpha %g; largest displacement over the hold %.3g dx, largest speed %.3g m/s "
      "(sqrt(g H) = %.3g m/s), kinetic energy %.3g J/kg over the first 1000 steps, %.3g "
      "over the last\n",
      GetParam().name, s.artificial_viscosity_alpha, drift / dx, hold.max_speed_m_s,
      std::sqrt(g * H), ke_first, ke_last);
  EXPECT_LT(ke_last, 2.0 * ke_first);  // the noise does not grow
  EXPECT_LT(drift, 1.0 * dx);          // no particle creeps a spacing
  // Nothing flows: no particle reaches 5 % of the speed of a wave on the tank, sqrt(g H).
  EXPECT_LT(hold.max_speed_m_s, 0.05 * std::sqrt(g * H));
}

INSTANTIATE_TEST_SUITE_P(
    Water, StabilityHold,
    ::testing::Values(
        // The mapping for 9.81 kN/m^3: eta_b = 1e-3 Pa s, mu = 0.08.
        HoldCase{"mapped", "{class: low-viscous, unit_weight_kN_m3: 9.81}"},
        // Newtonian water: no yield stress, so the scene adds the artificial viscosity.
        HoldCase{"newtonian", "{class: low-viscous, unit_weight_kN_m3: 9.81, friction: 0}"}),
    [](const ::testing::TestParamInfo<HoldCase>& info) { return info.param.name; });
