#pragma once
// The cost of a run before it is made (docs/accuracy.md): particle counts, memory, time step,
// steps and an estimated wall time from a throughput model calibrated on this machine.
//
//   wall time = steps x (a_fluid N_fluid + a_boundary N_boundary)
//   steps     = kMeanStepFactor x duration / dt_estimate
//
// a_fluid and a_boundary (s per particle-step) come from calibration.hpp.
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "pierflow/scene/scene.hpp"
#include "pierflow/sph/solver.hpp"

namespace pierflow::app {

// Steps a run takes over duration / dt_estimate(): dt_estimate() is the step at rest, an upper
// bound, and the flow's speed and accelerations shorten the mean step a little. Observed on the
// quick and standard runs of flume cases 1 and 4 (docs/accuracy.md): 1.038 to 1.061.
inline constexpr double kMeanStepFactor = 1.05;

// Seconds per particle-step on one machine at one thread count, for one effect set.
struct ThroughputModel {
  double fluid_s = 0.0;     // s per fluid particle-step
  double boundary_s = 0.0;  // s per boundary particle-step
  // Wall seconds of one step of a scene with these counts.
  double step_s(std::size_t fluid, std::size_t boundary) const {
    return fluid_s * static_cast<double>(fluid) + boundary_s * static_cast<double>(boundary);
  }
};

// Bytes per particle of the solver's per-particle arrays: the particle store, the cell lists'
// cell and sort order of each particle (2 x 4 bytes), the sort's scratch array and the
// boundary repulsion flag (4 bytes).
std::size_t solver_bytes_per_particle(const sph::ParticleStore& particles);
// Bytes per cell of the solver's two cell grids (fluid and walls): prefix offsets and fill
// counters, 2 x 2 x 4 bytes.
inline constexpr std::size_t kSolverBytesPerCell = 16;

// What one run will cost.
struct RunPlan {
  std::string label;  // preset name or dx<spacing>
  double dx_m = 0.0;
  std::size_t fluid = 0, boundary = 0;
  std::size_t memory_bytes = 0;  // particle arrays and cell grids of the solver
  double dt_estimate_s = 0.0;    // Solver::dt_estimate()
  double duration_s = 0.0;
  double steps = 0.0;                 // kMeanStepFactor x duration / dt_estimate
  std::optional<double> wall_time_s;  // with a calibration
  std::string scheme;                 // scheme_key() of the solver's settings
};

// The plan of a solver built for a scene (no step taken).
RunPlan plan_run(const scene::Scene& scene, const sph::Solver& solver, double duration_s,
                 const std::optional<ThroughputModel>& model);

// What the cost per particle-step depends on besides the machine, as the calibration store keys
// it: the effect set, the kernel and h/dx ("viscous+yield+repulsion, cubic-spline, h/dx 1.3").
std::string scheme_key(const sph::SolverSettings& settings);

}  // namespace pierflow::app
