#pragma once
// The solver's state between steps that the public header keeps hidden (Solver::Impl): the
// neighbour lists and the record of their build, the threads' balance of each pair pass, the
// implicit viscous step's matrix and scratch, and the live walls; and StepFn, the step that the
// solver runs.
#include <cstddef>
#include <cstdint>
#include <vector>

#include "pierflow/sph/neighbour_list.hpp"
#include "pierflow/sph/particles.hpp"
#include "pierflow/sph/solver.hpp"
#include "pierflow/sph/task_balance.hpp"
#include "viscous_solve.hpp"

namespace pierflow::sph {

using StepFn = void (*)(Solver&);

struct Solver::Impl {
  StepFn step = nullptr;
  Field<double> scratch;
  Field<double> acc;          // per-fluid accumulators of the pair passes
  Field<double> eta_wall;     // with a yield stress: per fluid particle, the viscosity of its
                              // wall pairs (eq. 6b), set by the strain-rate pass, Pa s
  std::vector<float> repels;  // 1 for a boundary particle of a repulsive group (eq. 19), else 0
  NeighbourList list;
  TaskBalance shepard_balance, strain_rate_balance, forces_balance;  // per pass: its costs differ
  // the implicit viscous step: its matrix (assembled by the momentum pass), scratch and balance
  ViscousMatrix viscous_matrix;
  ViscousSolveWork viscous_work;
  TaskBalance solve_balance;
  Field<double> bx, by, bz;  // right-hand side of the solve, m/s
  Field<double> wx, wy, wz;  // its solution, m/s
  // positions when the lists were built (boundary particles: their fixed positions), m
  Field<double> xb, yb, zb;
  double list_radius_m = 0.0;  // pairs listed: closer than support + skin, m
  double max_move2 = 0.0;      // largest squared displacement of a fluid particle since, m^2
  bool rebuild = true;         // the lists must be rebuilt before the next pass
  bool keep_listed = false;    // rebuild from xb (a loaded checkpoint) rather than the positions
  long rebuilds = 0;
  // The boundary particles whose density can change until the next rebuild (live walls, see
  // StepKernel::mark_live_walls), as index runs the threads share; every boundary particle is
  // live in the first step after the solver is built or a checkpoint loaded.
  std::vector<std::uint32_t> wall_cells;  // the cells holding boundary particles, in order
  std::vector<std::uint8_t> wet_cells;    // per wall cell: bit 0 fluid within a cell at this
                                          // build, bit 1 at the build before
  std::vector<NeighbourList::Run> live_walls;
  bool all_walls_live = true;
  // The inflow section (inlet.hpp, inlet.cpp); untouched without one.
  struct Inlet {
    double rear_s_m = 0.0;         // stream coordinate of the buffer's rear layer
    std::uint64_t entered = 0;     // particles that crossed the section
    std::uint64_t in_buffer = 0;   // particles in the buffer
    std::size_t layer_points = 1;  // N of the step under way (Solver::inlet_before_kick)
    double velocity_m_s = 0.0;     // V of the step under way
    struct Kept {
      std::size_t index;
      double rho, rho_half;
    };
    std::vector<Kept> kept;  // the buffer's densities through a Shepard filter
  } inlet;
};

}  // namespace pierflow::sph
