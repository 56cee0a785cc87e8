#pragma once
// What `pierflow run` refuses, or asks to have confirmed, before it starts (docs/running.md). One
// function per decision, so that `pierflow plan` marks its rows by the very rule the run applies
// (docs/accuracy.md) and `batch` and `study` refuse what `run` would.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "pierflow/driver/run.hpp"
#include "pierflow/study/plan.hpp"

namespace pierflow::driver {

// The resolution guard (pierflow/site/resolution.hpp: every size the spacing must resolve) and
// the particle limit on a spacing given on the command line (--dx, --preset); the site loader
// has applied both to the file's own spacing.
struct Refusal {
  std::string option;                 // "--dx 0.025", "--preset quick (dx = 0.04 m)"
  std::string site;                   // site.name
  std::vector<std::string> problems;  // one per size not resolved, or the particle limit
  bool particle_limit = false;        // the problem is the particle limit
  std::string remedy;                 // "the largest spacing accepted is 0.0333 m"
  // The run's error: the option, then a line per problem, then the remedy.
  std::string message() const;
  // One line, for a row of the plan: the problems and the remedy.
  std::string summary() const;
};
// The refusal of `request` on `site` (its overrides applied, requested_site()), or nothing when
// the run may go on.
std::optional<Refusal> spacing_refusal(const RunRequest& request, const site::Site& site);

// A run estimated to take longer than this, or to write more than this, starts only when
// confirmed (`--yes`).
inline constexpr double kConfirmWallTime_s = 6.0 * 3600.0;
inline constexpr std::uintmax_t kConfirmDisk_bytes = 10'000'000'000;  // 10 GB
// Without a throughput calibration, the time rule takes this cost per fluid particle-step at one
// thread, divided by the thread count: about the fastest one-thread cost measured on the
// project's machines (docs/accuracy.md), so that the rule asks about runs that are long even
// there, and never about ones that are not.
inline constexpr double kUncalibratedFluid_s = 1e-6;

// The wall time the confirmation rule takes for `plan`: the calibrated estimate, else
// kUncalibratedFluid_s per fluid particle-step over `threads`.
double confirmation_wall_time_s(const study::RunPlan& plan, int threads);
// Why a run of `plan` at `threads` threads needs `--yes` ("estimated at 7h12m, more than 6 h;
// and 12 GB of output, more than 10 GB"), or nothing.
std::optional<std::string> confirmation_reason(const study::RunPlan& plan, int threads);

// confirmation_reason() of a prepared run not yet started, at `threads` threads: builds its
// solver (no step) and plans it with the stored calibration, as `pierflow run` does before it
// starts. For `study`, which sets up every rung before the first runs.
std::optional<std::string> confirmation_reason(const PreparedRun& run, int threads);
// The error of a run refused for want of --yes, `why` as confirmation_reason() gives it.
std::string confirmation_error(const PreparedRun& run, const std::string& why);

// "26 MB", "8.1 GB" (decimal units, as disk sizes are sold and shown).
std::string disk_size(std::uintmax_t bytes);

}  // namespace pierflow::driver
