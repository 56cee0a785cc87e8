#pragma once
// The implicit viscous step of a run with EffectSet::implicit_viscosity: the backward Euler
// solve (viscous_solve.hpp) of the half-step velocity, whose viscous acceleration the kick of
// the integration (integration.hpp) then applies.
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstddef>

#include "pierflow/sph/particles.hpp"
#include "pierflow/sph/settings.hpp"
#include "pierflow/sph/solver.hpp"
#include "solver_state.hpp"
#include "step_kernel.hpp"
#include "viscous_solve.hpp"

namespace pierflow::sph {

// The backward Euler viscous step (viscous_solve.hpp) over the kick of this step: with the
// explicit accelerations a (pressure, gravity and the other terms of the momentum pass) the
// half-step velocity w solves (I + kick C) w = v_half + kick a; a then takes the viscous
// acceleration (w - v_half - kick a) / kick the solve found, so that the kick of integrate()
// lands on w and the synchronised velocity (eq. 21) sees the same viscous force.
template <class Shape, class EffectsT>
inline void StepKernel<Shape, EffectsT>::viscous_kick(Solver& s, double dt) {
  ParticleStore& P = s.store_;
  Solver::Impl& im = *s.impl_;
  const SolverSettings& st = s.settings_;
  const std::size_t nf = P.fluid_count;
  const double kick = 0.5 * (s.dt_s_ + dt);
  for (Field<double>* f : {&im.bx, &im.by, &im.bz, &im.wx, &im.wy, &im.wz}) f->resize(nf);
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < nf; ++i) {
    im.bx[i] = P.vhx[i] + kick * P.ax[i];
    im.by[i] = P.vhy[i] + kick * P.ay[i];
    im.bz[i] = P.vhz[i] + kick * P.az[i];
    im.wx[i] = P.vhx[i], im.wy[i] = P.vhy[i], im.wz[i] = P.vhz[i];
  }
  const auto& g = st.gravity_m_s2;
  const double g_abs = std::sqrt(g[0] * g[0] + g[1] * g[1] + g[2] * g[2]);
  const double tolerance = st.implicit_tolerance * (g_abs > 0.0 ? g_abs : 9.81);
  const ViscousSolveResult r =
      solve_viscous(im.list, im.solve_balance, im.viscous_matrix, kick, nf, im.bx.data(),
                    im.by.data(), im.bz.data(), im.wx.data(), im.wy.data(), im.wz.data(), tolerance,
                    st.implicit_max_iterations, im.viscous_work);
  Solver::ViscousStats& stats = s.viscous_stats_;
  stats.last_iterations = r.iterations;
  stats.last_residual_m_s2 = r.residual_m_s2;
  stats.total_iterations += r.iterations;
  stats.max_iterations = std::max(stats.max_iterations, r.iterations);
  ++stats.solves;
  if (!r.converged) s.report_unconverged_solve(r.iterations, r.residual_m_s2, tolerance);
  const double inv_kick = 1.0 / kick;
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < nf; ++i) {
    P.ax[i] += (im.wx[i] - im.bx[i]) * inv_kick;
    P.ay[i] += (im.wy[i] - im.by[i]) * inv_kick;
    P.az[i] += (im.wz[i] - im.bz[i]) * inv_kick;
  }
}

}  // namespace pierflow::sph
