#pragma once
// The limits of the explicit time step (docs/theory.md §4; Monaghan 1992, Morris et al. 1997).
// The step takes the smallest of them from the fluid's state, the solver's estimate takes them
// at rest, and the scene inverts the viscous one to choose the viscous scheme and the default
// regularisation cap (docs/scenes.md); all three read them here, so they cannot drift apart.
#include <cmath>

#include "pierflow/sph/settings.hpp"

namespace pierflow::sph {

struct TimeStepLimits {
  explicit TimeStepLimits(const SolverSettings& s)
      : h_m(s.h_over_dx * s.dx_m),
        c0_m_s(s.c0_m_s),
        rho0_kg_m3(s.rho0_kg_m3),
        cfl_acoustic(s.cfl_acoustic),
        cfl_force(s.cfl_force),
        cfl_viscous(s.cfl_viscous) {}

  // C h / (c0 + |v|max), s.
  double acoustic_s(double v_max_m_s) const { return cfl_acoustic * h_m / (c0_m_s + v_max_m_s); }
  // C sqrt(h / |a|max), s; for |a|max > 0.
  double force_s(double a_max_m_s2) const { return cfl_force * std::sqrt(h_m / a_max_m_s2); }
  // C rho0 h^2 / eta_max, s; for eta_max > 0 and the explicit viscous step only.
  double viscous_s(double eta_max_Pa_s) const {
    return cfl_viscous * rho0_kg_m3 * h_m * h_m / eta_max_Pa_s;
  }
  // The viscosity whose viscous limit equals the acoustic limit at rest, Pa s: viscous_s(eta) =
  // acoustic_s(0) solved for eta. Above it the viscosity, not the sound speed, sets the step.
  double viscosity_at_acoustic_limit_Pa_s() const {
    return cfl_viscous / cfl_acoustic * rho0_kg_m3 * h_m * c0_m_s;
  }

  double h_m;  // smoothing length
  double c0_m_s;
  double rho0_kg_m3;
  double cfl_acoustic, cfl_force, cfl_viscous;
};

}  // namespace pierflow::sph
