#pragma once
// Run checkpoints (docs/running.md, "Checkpoints and --resume"): everything a stopped run needs
// to continue bit for bit, in one file `checkpoint.bin` of its run directory, written atomically
// (a kill while it is written leaves the previous checkpoint whole).
//
// Layout (of rundir::kCheckpointFile): the line `pierflow run checkpoint 4`, then a little-endian
// u64 byte count and a JSON header (the request the run was started with, wall time so far, steps
// and time, the state of the pier sampler and of the snapshot writer), then a u64 byte count and
// the solver's Solver::save_state stream, then the FNV-1a 64-bit hash of all bytes before it.
#include <filesystem>
#include <optional>
#include <string>

#include "pierflow/driver/run.hpp"
#include "pierflow/probe/pier_sampler.hpp"
#include "pierflow/probe/snapshot_writer.hpp"

namespace pierflow::driver {

struct RunCheckpoint {
  RunRequest request;  // as the run was started (site file as given, overrides, threads)
  long steps = 0;
  double time_s = 0.0;
  double wall_time_s = 0.0;                          // of all sessions of the run so far
  std::optional<probe::PierSampler::State> sampler;  // none for a scene without piers
  probe::SnapshotWriter::State snapshots;
  std::string solver_state;  // Solver::save_state
};

// Writes `run_dir/checkpoint.bin` atomically, replacing the previous one.
void write_checkpoint(const std::filesystem::path& run_dir, const RunCheckpoint& checkpoint);
// Reads and verifies a checkpoint file; throws InputError naming the file when it is missing,
// truncated, corrupt or of another version.
RunCheckpoint read_checkpoint(const std::filesystem::path& file);

}  // namespace pierflow::driver
