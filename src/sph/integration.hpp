#pragma once
// The integration of a step: the leap-frog kick/drift of the fluid (eqs. 20-21) and the density
// of the walls, the health check of every particle, and the exclusion of fluid that left the
// domain.
#include <omp.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>

#include "equation_of_state.hpp"
#include "pierflow/sph/cell_grid.hpp"
#include "pierflow/sph/laws.hpp"
#include "pierflow/sph/particles.hpp"
#include "pierflow/sph/settings.hpp"
#include "pierflow/sph/solver.hpp"
#include "pierflow/sph/traversal.hpp"
#include "solver_state.hpp"
#include "step_kernel.hpp"

namespace pierflow::sph {

namespace detail {

// Whether all three values are finite (the health check).
inline bool finite_all(double a, double b, double c) {
  return std::isfinite(a) && std::isfinite(b) && std::isfinite(c);
}

}  // namespace detail

// The leap-frog kick/drift (eqs. 20-21) of the fluid and the density of the live walls over
// the step dt, with the health check. Fluid that left the domain is excluded at the next
// rebuild of the lists (list_rebuild.hpp).
template <class Shape, class EffectsT>
inline void StepKernel<Shape, EffectsT>::integrate(Solver& s, double dt) {
  ParticleStore& P = s.store_;
  const SolverSettings& st = s.settings_;
  const std::size_t n = P.size();
  const double rho0 = st.rho0_kg_m3;
  const double kick = 0.5 * (s.dt_s_ + dt);  // spacing of the half steps n-1/2 -> n+1/2
  const double half = 0.5 * dt;
  const double max_dev = st.max_density_deviation;
  const TaitEos eos(rho0, st.c0_m_s);
  const std::size_t wall_begin = P.wall_begin;
  const double* xb = s.impl_->xb.data();
  const double* yb = s.impl_->yb.data();
  const double* zb = s.impl_->zb.data();
  auto healthy = [&](double rho) {
    return std::isfinite(rho) && std::abs(rho / rho0 - 1.0) <= max_dev;
  };
  std::size_t bad = n;  // lowest index failing the health check
  double move2 = 0.0;   // largest squared displacement since the lists were built
  const Solver::Impl& im = *s.impl_;
#pragma omp parallel reduction(min : bad) reduction(max : move2)
  {
    // the fluid on the threads of the momentum pass just run (its shares)
    const std::array<double*, 11> written{
        P.rho_half.data(), P.rho.data(), P.vhx.data(), P.vhy.data(), P.vhz.data(), P.x.data(),
        P.y.data(),        P.z.data(),   P.vx.data(),  P.vy.data(),  P.vz.data()};
    auto kick_drift = [&](std::uint32_t i) {
      P.rho_half[i] += kick * P.drho[i];
      P.rho[i] = P.rho_half[i] + half * P.drho[i];
      P.vhx[i] += kick * P.ax[i], P.vhy[i] += kick * P.ay[i], P.vhz[i] += kick * P.az[i];
      P.x[i] += dt * P.vhx[i], P.y[i] += dt * P.vhy[i], P.z[i] += dt * P.vhz[i];
      P.vx[i] = P.vhx[i] + half * P.ax[i];
      P.vy[i] = P.vhy[i] + half * P.ay[i];
      P.vz[i] = P.vhz[i] + half * P.az[i];
      const double mx = P.x[i] - xb[i], my = P.y[i] - yb[i], mz = P.z[i] - zb[i];
      move2 = std::max(move2, mx * mx + my * my + mz * mz);
      const bool ok = detail::finite_all(P.x[i], P.y[i], P.z[i]) &&
                      detail::finite_all(P.vx[i], P.vy[i], P.vz[i]) && healthy(P.rho[i]);
      if (!ok) bad = std::min<std::size_t>(bad, i);
    };
    detail::for_each_owned(im.list, im.forces_balance, kick_drift, written);
    // boundary particles: only the density evolves (dynamic boundary, docs/theory.md §3), and only
    // that of live walls can; a wall's pressure follows its density
    for_each_live_wall(im, wall_begin, n, [&](std::size_t i) {
      P.rho_half[i] += kick * P.drho[i];
      P.rho[i] = P.rho_half[i] + half * P.drho[i];
      if (P.rho[i] < rho0) {
        // A wall never pulls fluid towards it: its density stays at or above rho0 [choice].
        P.rho_half[i] = std::max(P.rho_half[i], rho0);
        P.rho[i] = rho0;
      }
      if (!healthy(P.rho[i])) bad = std::min(bad, i);
      detail::set_pressure(P, eos, i);
    });
  }
  s.dt_s_ = dt;
  s.time_s_ += dt;
  ++s.steps_;
  s.impl_->max_move2 = move2;
  if (bad < n) s.report_instability(bad);
}

}  // namespace pierflow::sph
