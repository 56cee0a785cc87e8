#pragma once
// The cost of a run before it is made (docs/accuracy.md): particle counts, memory, time step,
// steps and an estimated wall time from a throughput model calibrated on this machine.
//
//   wall time = steps x (a_fluid N_fluid + a_boundary N_boundary)
//   steps     = kMeanStepFactor x duration / dt_estimate
//
// a_fluid and a_boundary (s per particle-step) come from calibration.hpp.
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "pierflow/scene/scene.hpp"
#include "pierflow/sph/solver.hpp"

namespace pierflow::study {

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

// What a run writes to its directory (docs/running.md, "Disk"): the counts the sizes follow
// from, and the sizes by rule. The VTU files' sizes are exact (report::vtu_file_bytes of the
// snapshot writer's layouts); the text files' are estimates per value.
struct DiskEstimate {
  std::size_t snapshots = 0;           // outputs: ceil(duration / output interval) + 1
  std::size_t snapshot_particles = 0;  // per snapshot: the fluid and the piers' particles
  std::size_t boundary_particles = 0;  // the walls and floors, written once
  std::size_t series_rows = 0;         // pier samples, 1000 Hz (none without a pier)
  std::size_t series_columns = 0;
  std::size_t deposit_cells = 0;  // cells of one plan grid (two grids per output)
  std::size_t particles = 0;      // every particle, for the checkpoint
  std::size_t checkpoint_bytes_per_particle = 0;

  std::uintmax_t snapshot_bytes() const;    // one snapshot
  std::uintmax_t boundary_bytes() const;    // snapshots/boundary.vtu
  std::uintmax_t series_bytes() const;      // series.csv
  std::uintmax_t deposit_bytes() const;     // every deposit and occupancy grid
  std::uintmax_t other_bytes() const;       // index, inputs, summary, reports, figures
  std::uintmax_t total_bytes() const;       // all the run leaves
  std::uintmax_t checkpoint_bytes() const;  // checkpoint.bin, there while the run is not complete
};

// The rule's allowances for the text files (docs/running.md, "Disk"), from the run directories of
// the tiny regression tank and of flume case 4. A series value is the shortest decimal that
// reads back as the double, about 19 characters once fluid is at the pier and 1 ("0") before;
// a deposit cell about 20 characters wet and 1 dry, its occupancy 1.
inline constexpr double kSeriesBytesPerValue = 18.0;           // with its comma
inline constexpr double kDepositBytesPerCell = 12.0;           // both grids of one output
inline constexpr std::uintmax_t kDepositHeaderBytes = 1200;    // both grids' comment lines
inline constexpr std::uintmax_t kRunFilesBytes = 130'000;      // inputs, summary, reports, figures
inline constexpr std::uintmax_t kIndexBytesPerSnapshot = 190;  // two lines of snapshots.pvd

// The disk a run of `scene` over `duration_s` with an output every `output_interval_s` writes.
// `checkpoint_bytes_per_particle`: what a checkpoint keeps per particle (the solver's persistent
// fields).
DiskEstimate estimate_disk(const scene::Scene& scene, double duration_s, double output_interval_s,
                           std::size_t checkpoint_bytes_per_particle);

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
  DiskEstimate disk;
};

// The plan of a solver built for a scene (no step taken), for `duration_s` of flow with an output
// every `output_interval_s`.
RunPlan plan_run(const scene::Scene& scene, const sph::Solver& solver, double duration_s,
                 double output_interval_s, const std::optional<ThroughputModel>& model);

// What the cost per particle-step depends on besides the machine, as the calibration store keys
// it: the effect set, the kernel and h/dx ("viscous+yield+repulsion, cubic-spline, h/dx 1.3").
std::string scheme_key(const sph::SolverSettings& settings);

}  // namespace pierflow::study
