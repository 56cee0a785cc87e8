#pragma once
// A layer on an incline for the verification and validation tiers: periodic along and across
// the slope, a free surface on top, a 3-layer floor below, gravity tilted by the slope angle
// about y (so the lattice stays axis-aligned and x runs down the slope).
#include <cmath>

#include "pierflow/scene/lattice.hpp"
#include "pierflow/sph/particles.hpp"
#include "pierflow/sph/settings.hpp"

namespace pierflow::verification {

struct InclineLayer {
  sph::SolverSettings settings;
  sph::ParticleSet particles;
};

// `layers` particle layers over `depth_m` of fluid of density rho and Bingham viscosity eta_b,
// eight spacings along and across, at rest with hydrostatic densities, on a slope of theta_rad.
inline InclineLayer make_incline_layer(int layers, double c0_m_s, double depth_m, double rho,
                                       double theta_rad, double eta_b_Pa_s, double g = 9.81) {
  InclineLayer L;
  const double dx = depth_m / layers, side = 8 * dx;
  sph::SolverSettings& s = L.settings;
  s.dx_m = dx;
  s.rho0_kg_m3 = rho;
  s.eta_b_Pa_s = eta_b_Pa_s;
  s.c0_m_s = c0_m_s;
  s.gravity_m_s2 = {g * std::sin(theta_rad), 0.0, -g * std::cos(theta_rad)};
  s.domain.lo = {0.0, 0.0, -4 * dx};
  s.domain.hi = {side, side, depth_m + 6 * dx};
  s.domain.periodic = {true, true, false};
  const double g_normal = g * std::cos(theta_rad);
  scene::add_fluid_box(L.particles, {0, 0, 0}, {side, side, depth_m}, dx, [&](double z) {
    return scene::hydrostatic_density(rho, c0_m_s, g_normal, depth_m, z);
  });
  scene::add_container(L.particles, {0, 0, 0}, {side, side, depth_m}, dx, 3, true,
                       s.domain.periodic, 1, rho);
  return L;
}

}  // namespace pierflow::verification
