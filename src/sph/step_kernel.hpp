#pragma once
// The step of one kernel shape and effect policy (Effects, effects.hpp), the solver's friend
// (solver.hpp): the step and its passes, declared here and each defined in the header named
// beside it (step.hpp defines the step and includes them all), with the loop over the live walls
// that the passes share.
#include <cstddef>
#include <vector>

#include "pair_terms.hpp"
#include "pierflow/sph/cell_grid.hpp"
#include "pierflow/sph/kernels.hpp"
#include "pierflow/sph/neighbour_list.hpp"
#include "pierflow/sph/particles.hpp"
#include "pierflow/sph/settings.hpp"
#include "pierflow/sph/solver.hpp"
#include "pierflow/sph/task_balance.hpp"
#include "solver_state.hpp"

namespace pierflow::sph {

template <class Shape, class EffectsT>
struct StepKernel {
  using Law = PairLaw<Shape, EffectsT>;

  // One step of the solver, its stages in order (step.hpp).
  static void step(Solver& s);

  // Stage 1: the re-sort of the fluid and the rebuild of the neighbour lists, and the live walls
  // of the lists just built (list_rebuild.hpp).
  static void rebuild_lists(Solver& s, double radius_m);
  static void mark_live_walls(Solver& s);

  // Stage 2: the Shepard density re-initialisation (shepard_pass.hpp).
  static void shepard_pass(ParticleStore& P, Solver::Impl& im, const CellGrid& fg,
                           const CellGrid& wg, const Kernel<Shape>& K, const SolverSettings& st);

  // Stage 4: the strain rate and the effective viscosity (strain_rate_pass.hpp).
  static double strain_rate_pass(ParticleStore& P, const NeighbourList& L, TaskBalance& balance,
                                 const Law& pair, const Kernel<Shape>& K, const SolverSettings& st,
                                 Field<double>& acc, Field<double>& eta_wall);

  // Stage 5: continuity and momentum (forces_pass.hpp), and the boundary probes at the
  // start-of-step time (probe_pass.hpp).
  static void forces_pass(ParticleStore& P, Solver::Impl& im, const Law& law,
                          const Kernel<Shape>& K, const SolverSettings& st);
  static void probe_pass(Solver& s, const Law& law, const Kernel<Shape>& K);

  // Stage 7: the implicit viscous step over the kick to the step dt (viscous_kick.hpp), and the
  // leap-frog kick/drift with the health check (integration.hpp).
  static void viscous_kick(Solver& s, double dt);
  static void integrate(Solver& s, double dt);

  // Calls f(i) for the live boundary particles (Solver::Impl::live_walls; all of them while
  // all_walls_live), shared among the threads of the enclosing parallel region, with the loop's
  // closing barrier. A per-particle loop gives the same results on any partition.
  template <class F>
  static void for_each_live_wall(const Solver::Impl& im, std::size_t wall_begin, std::size_t n,
                                 F&& f) {
    if (im.all_walls_live) {
#pragma omp for schedule(static)
      for (std::size_t i = wall_begin; i < n; ++i) f(i);
    } else {
      const std::vector<NeighbourList::Run>& runs = im.live_walls;
#pragma omp for schedule(static)
      for (std::size_t r = 0; r < runs.size(); ++r)
        for (std::size_t i = runs[r].begin; i < runs[r].end; ++i) f(i);
    }
  }
};

}  // namespace pierflow::sph
