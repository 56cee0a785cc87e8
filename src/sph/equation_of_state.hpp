#pragma once
// The equation of state (eq. 5) of one particle, with the per-particle factors of the pair sums
// that follow from its density: the step sets them for the fluid, and for a boundary particle
// wherever its density changes (the Shepard filter, the integration).
#include <cstddef>

#include "pierflow/sph/laws.hpp"
#include "pierflow/sph/particles.hpp"

namespace pierflow::sph::detail {

// The equation of state (eq. 5) of particle i and the per-particle factors of the pair sums.
inline void set_pressure(ParticleStore& P, const TaitEos& eos, std::size_t i) {
  const double rho = P.rho[i];
  const double p = eos.pressure(rho);
  P.p[i] = p;
  P.p_rho2[i] = p / (rho * rho);
  P.vol[i] = P.mass / rho;
}

}  // namespace pierflow::sph::detail
