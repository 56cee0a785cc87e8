#pragma once
// `pierflow batch`: a portfolio of sites run and assessed one after the other, with an index page.
#include <atomic>
#include <filesystem>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include "pierflow/driver/run.hpp"

namespace pierflow::driver {

struct Shard {
  std::size_t index = 1;  // 1-based
  std::size_t count = 1;
};

// Parses "i/n" with 1 <= i <= n; throws InputError naming the option otherwise.
Shard parse_shard(const std::string& text);

// The sites of shard `shard`: the site files sorted by path, the k-th (0-based) belonging to
// shard (k mod n) + 1, so that every site is in exactly one shard whatever the argument order.
std::vector<std::filesystem::path> shard_sites(std::vector<std::filesystem::path> sites,
                                               const Shard& shard);

// What a batch was asked to run, kept in its --out directory so that `pierflow batch --resume
// DIR` continues it (docs/running.md): batch.json, batch-<i>-of-<n>.json for a shard.
std::string batch_file_name(const std::optional<Shard>& shard);

struct BatchRequest {
  std::vector<std::filesystem::path> sites;
  std::filesystem::path out_dir;
  std::optional<Shard> shard;
  RunRequest overrides;  // preset, dx, duration, closure, artificial viscosity, threads, force
  // Set by resume_batch(): a relative site file is read against `base_dir`; a site whose run
  // directory holds a run this batch completed is taken as it is (assessed again if its
  // assessment had failed), one with a checkpoint is resumed, any other is run.
  bool resume = false;
  std::filesystem::path base_dir;
  // The run directories (names in out_dir) the batch has completed so far; with --force only
  // these are kept when it resumes.
  std::vector<std::string> completed;
};

// The batch (the shard `shard`, for a sharded one) that `dir` holds, as its batch file recorded
// it, to be continued, with `threads` OpenMP threads when not 0. Throws InputError when `dir`
// holds no such file or an unreadable one.
BatchRequest resume_batch(const std::filesystem::path& dir, const std::optional<Shard>& shard,
                          int threads);

// Runs and assesses every site of the shard into out_dir/<site>-<resolution>/ and writes
// out_dir/index.html (index-<i>-of-<n>.html for a shard). Sites whose site.name another site
// of the batch shares are refused (bad input) before they run, in every shard, so that no run
// directory is written twice. Returns the exit code: 0 when every site completed and was
// assessed, else the first non-zero code of a site (4 for one the flow did not reach, 2 for a
// site refused, such as one whose run directory holds a completed run without
// overrides.force; 130 when an interruption left sites not run). Before the first site it
// writes out_dir/batch.json (not when resuming); an interrupted batch ends by printing the
// command that continues it.
int run_batch(const BatchRequest& request, std::ostream& out, std::ostream& err,
              const std::atomic<int>* stop_signal);

}  // namespace pierflow::driver
