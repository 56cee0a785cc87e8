#pragma once
// The SPH step, templated on the kernel shape and the effect policy (see solver.hpp). Every
// particle receives its pair terms in an order fixed by the neighbour lists and their colour
// schedule (or by the sorted cell ranges), so results are bitwise identical for any number of
// threads.
//
// Active fluid particles [0, nf) and boundary particles [wall_begin, n) are binned in two grids of
// the same geometry (an inflow section's reserve and the fluid that left the domain wait, inert,
// in between), so that a loop visits
// fluid and wall neighbours separately: wall-wall pairs (which change nothing, both particles
// being fixed) are never visited, and whether a pair involves a wall is known at compile time.
// The pair passes (Shepard of the fluid, strain rate, forces) walk Verlet half lists
// (neighbour_list.hpp), rebuilt with a re-sort only when a particle has moved half the skin: each
// pair is evaluated once and its equal and opposite parts go to both particles, in the colour
// schedule of the lists, so that no two threads add to one particle and every particle receives
// its terms in an order fixed by the lists alone. The Shepard filter of the walls and the probes
// walk the grids, whose cells are no smaller than support + skin, so they stay valid between
// rebuilds too.
//
// The step below reads as the algorithm, stage by stage. StepKernel (step_kernel.hpp) declares
// it with its passes, each defined in a header of its own: list_rebuild.hpp (stage 1),
// shepard_pass.hpp (2), equation_of_state.hpp (3), strain_rate_pass.hpp (4), forces_pass.hpp
// with the pair law of pair_terms.hpp, and probe_pass.hpp (5), viscous_kick.hpp and
// integration.hpp (7). The solver's hidden state is in solver_state.hpp; step_cubic.cpp and
// step_wendland.cpp instantiate the step for each kernel.
#include <omp.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <utility>

#include "effects.hpp"
#include "equation_of_state.hpp"
#include "forces_pass.hpp"
#include "integration.hpp"
#include "list_rebuild.hpp"
#include "pair_terms.hpp"
#include "pierflow/sph/cell_grid.hpp"
#include "pierflow/sph/kernels.hpp"
#include "pierflow/sph/laws.hpp"
#include "pierflow/sph/neighbour_list.hpp"
#include "pierflow/sph/settings.hpp"
#include "pierflow/sph/solver.hpp"
#include "pierflow/sph/time_step.hpp"
#include "pierflow/sph/traversal.hpp"
#include "probe_pass.hpp"
#include "shepard_pass.hpp"
#include "solver_state.hpp"
#include "step_kernel.hpp"
#include "strain_rate_pass.hpp"
#include "viscous_kick.hpp"

namespace pierflow::sph {

template <class Shape, class EffectsT>
inline void StepKernel<Shape, EffectsT>::step(Solver& s) {
  ParticleStore& P = s.store_;
  const SolverSettings& st = s.settings_;
  const Kernel<Shape> K(s.h_);
  const std::size_t n = P.size(), nf = P.fluid_count;
  const double rho0 = st.rho0_kg_m3;

  // 1. neighbour lists: re-sort the fluid by cell and rebuild once a particle has moved half
  // the skin (the walls were sorted once)
  double t0 = omp_get_wtime();
  Solver::Impl& im = *s.impl_;
  const double skin = im.list_radius_m - K.support;
  if (im.keep_listed) rebuild_lists(s, im.list_radius_m);  // a loaded checkpoint's own lists
  if (im.rebuild || im.max_move2 > 0.25 * skin * skin) rebuild_lists(s, im.list_radius_m);
  const CellGrid& wg = s.wall_grid_;
  const NeighbourList& list = im.list;
  double t1 = omp_get_wtime();
  s.times_.sort_s += t1 - t0;

  // 2. Shepard density re-initialisation (eq. 18), fluid and boundary particles
  // (an inflow section's buffer keeps the hydrostatic density it entered with)
  const bool inlet = st.inlet.enabled();
  if (st.shepard_interval > 0 && s.steps_ > 0 && s.steps_ % st.shepard_interval == 0) {
    if (inlet) s.inlet_keep_density();
    shepard_pass(P, im, s.fluid_grid_, wg, K, st);
    if (inlet) s.inlet_restore_density();
  }
  double t2 = omp_get_wtime();
  s.times_.shepard_s += t2 - t1;

  // 3. equation of state (eq. 5) and per-particle factors of the pair sums, of the fluid (the
  // excluded fluid included, which keeps its last); a boundary particle's are set wherever its
  // density changes (integrate, shepard_pass), and here in a step where every wall is live
  const TaitEos eos(rho0, st.c0_m_s);
  const std::size_t eos_end = im.all_walls_live ? n : P.wall_begin;
#pragma omp parallel
  detail::for_each_part(
      eos_end, [&](std::size_t i) { detail::set_pressure(P, eos, i); },
      std::array<double*, 3>{P.p.data(), P.p_rho2.data(), P.vol.data()});
  double t3 = omp_get_wtime();
  s.times_.eos_s += t3 - t2;

  // 4. strain rate and effective viscosity (eqs. 1-6); a Newtonian run needs no such pass
  if constexpr (EffectsT::yield) im.eta_wall.resize(nf);
  const Law law(P, st, K, im.repels.data(), im.eta_wall.data());
  double eta_max = EffectsT::viscous ? st.eta_b_Pa_s : 0.0;
  if constexpr (EffectsT::strain_rate)
    eta_max = strain_rate_pass(P, list, im.strain_rate_balance, law, K, st, im.acc, im.eta_wall);
  double t4 = omp_get_wtime();
  if constexpr (EffectsT::strain_rate)
    s.times_.rates_s += t4 - t3;  // compiled out without the pass

  // 5. continuity (15) and momentum (17)
  forces_pass(P, im, law, K, st);
  if (s.probe_requested_) {
    probe_pass(s, law, K);
    s.probe_requested_ = false;
  }
  double t5 = omp_get_wtime();  // the solve's time is moved out of the integration's below
  s.times_.forces_s += t5 - t4;

  // 6. time step (Monaghan 1992; Morris et al. 1997), from the fluid's largest speed and
  // acceleration and the largest effective viscosity
  double v2max = 0.0, a2max = 0.0;
#pragma omp parallel for schedule(static) reduction(max : v2max, a2max)
  for (std::size_t i = 0; i < nf; ++i) {
    v2max = std::max(v2max, P.vx[i] * P.vx[i] + P.vy[i] * P.vy[i] + P.vz[i] * P.vz[i]);
    a2max = std::max(a2max, P.ax[i] * P.ax[i] + P.ay[i] * P.ay[i] + P.az[i] * P.az[i]);
  }
  double dt;
  if (st.fixed_dt_s > 0.0) {
    dt = st.fixed_dt_s;
    s.dt_limit_ = DtLimit::fixed;
  } else {
    const TimeStepLimits limits(st);
    dt = limits.acoustic_s(std::sqrt(v2max));
    s.dt_limit_ = DtLimit::acoustic;
    if (a2max > 0.0) {
      const double dt_f = limits.force_s(std::sqrt(a2max));
      if (dt_f < dt) dt = dt_f, s.dt_limit_ = DtLimit::force;
    }
    if (!EffectsT::implicit && eta_max > 0.0) {
      const double dt_v = limits.viscous_s(eta_max);
      if (dt_v < dt) dt = dt_v, s.dt_limit_ = DtLimit::viscous;
    }
    // A step that collapses (two particles driven into each other, say) would let the run
    // crawl on without end: stop it, naming the particle with the largest acceleration.
    if (dt < st.min_dt_ratio * s.dt_estimate()) {
      std::size_t worst = 0;
      double a2 = -1.0;
      for (std::size_t i = 0; i < nf; ++i) {
        const double q = P.ax[i] * P.ax[i] + P.ay[i] * P.ay[i] + P.az[i] * P.az[i];
        if (q > a2) a2 = q, worst = i;
      }
      s.report_collapsed_step(dt, worst);
    }
  }

  // 7. the implicit viscous step, then the leap-frog kick/drift (eqs. 20-21) with the health
  // check; an inflow section's buffer moves at the section velocity with its density as it is,
  // and after the drift frees the particles past the section and takes new layers (inlet.cpp)
  if constexpr (EffectsT::implicit) {
    const double t6 = omp_get_wtime();
    viscous_kick(s, dt);
    s.times_.solve_s += omp_get_wtime() - t6;
    t5 += omp_get_wtime() - t6;
  }
  if (inlet) s.inlet_before_kick();
  integrate(s, dt);
  if (inlet) s.inlet_after_drift(dt);
  im.all_walls_live = false;  // from the next step on, the live walls only
  s.times_.integrate_s += omp_get_wtime() - t5;
}

// The step for the effect bits (implicit viscosity 32, viscous 16, yield 8, artificial
// viscosity 4, repulsion 2, closure 1); nullptr for a combination that cannot occur.
template <class Shape, int Bits>
constexpr StepFn step_for() {
  constexpr bool iv = Bits & 32, v = Bits & 16, y = Bits & 8, av = Bits & 4, r = Bits & 2,
                 t = Bits & 1;
  if constexpr ((y || t || iv) && !v) {
    return nullptr;  // a yield stress, an eddy viscosity or the implicit step need the viscous term
  } else {
    return &StepKernel<Shape, Effects<v, y, av, r, t, iv>>::step;
  }
}

template <class Shape, int... Bits>
constexpr std::array<StepFn, sizeof...(Bits)> step_table(std::integer_sequence<int, Bits...>) {
  return {step_for<Shape, Bits>()...};
}

// One instantiation of the step per valid effect combination, picked once per run.
template <class Shape>
StepFn pick_step(const EffectSet& e) {
  static constexpr auto table = step_table<Shape>(std::make_integer_sequence<int, 64>{});
  return table[(e.implicit_viscosity << 5) | (e.viscous_stress << 4) | (e.yield_stress << 3) |
               (e.artificial_viscosity << 2) | (e.repulsion << 1) | int(e.turbulence_closure)];
}

}  // namespace pierflow::sph
