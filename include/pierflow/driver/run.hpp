#pragma once
// `pierflow run`: one site from its file to a finished run directory (docs/running.md).
//
//   prepare_run()  site file -> site (overrides applied) -> material -> scene; writes nothing
//   execute_run()  solver -> plan printout -> run directory -> stepping with probes, snapshots
//                  and deposit maps -> summary.json (run_session.cpp, one function a step)
//
// Everything the program does lives here so that tests run a site without spawning a process;
// main.cpp only parses the command line, installs the signal handlers and maps the outcome to
// an exit code.
#include <atomic>
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <ostream>
#include <stdexcept>
#include <string>

#include "pierflow/assess/verdict.hpp"
#include "pierflow/material/material.hpp"
#include "pierflow/rundir/input_error.hpp"
#include "pierflow/scene/scene.hpp"
#include "pierflow/site/site.hpp"
#include "pierflow/site/site_error.hpp"
#include "pierflow/sph/solver.hpp"

namespace pierflow::driver {

// Exit codes of the program (docs/running.md).
inline constexpr int kExitOk = 0;
inline constexpr int kExitFailure = 1;        // output could not be written, or another failure
inline constexpr int kExitBadInput = 2;       // site file, options or run directory rejected
inline constexpr int kExitUnstable = 3;       // numerical instability (the health check stopped)
// The run completed (or `assess` ran) but its verdict is "not assessed": the flow did not reach
// the pier by the end of the run (docs/assessment.md §1 and §6, "The verdict").
inline constexpr int kExitNotAssessed = 4;
inline constexpr int kExitInterrupted = 130;  // SIGINT or SIGTERM

// A problem with what the user asked for, found before anything is written (other than the
// site file's own diagnostics, which come as site::SiteError): the run directory's checks throw
// it too.
using rundir::InputError;

struct RunRequest {
  std::filesystem::path site_file;
  std::optional<site::Preset> preset;              // overrides the site's preset and dx_m
  std::optional<double> dx_m;                      // overrides the preset and the site's dx_m, m
  std::optional<double> duration_s;                // overrides the site's duration, s
  std::optional<site::Kernel> kernel;              // overrides the site's kernel
  std::optional<double> h_over_dx;                 // overrides the site's h/dx; see kMaxHOverDx
  std::optional<double> eta_max_Pa_s;              // regularisation cap; default docs/scenes.md
  std::optional<sph::ViscousScheme> viscous_scheme;  // default: the scene's (docs/scenes.md)
  std::optional<double> implicit_tolerance;  // of the implicit viscous solve, in g; default 1e-3
  std::optional<site::TurbulenceClosure> closure;  // overrides the site's turbulence_closure
  // Overrides the site's artificial_viscosity_alpha, in [0, 1]; 0 = off.
  std::optional<double> artificial_viscosity_alpha;
  int threads = 0;                               // OpenMP threads; 0 = the OpenMP default
  std::optional<std::filesystem::path> out_dir;  // default: runs/<site>-<preset>
  // Wall-clock minutes between checkpoints; 0 = none (a signal still writes one). Default
  // kDefaultCheckpointInterval_min.
  std::optional<double> checkpoint_interval_min;
  // Replace a completed run in the run directory (--force); without it one is refused.
  bool force = false;
  // `--yes`: run even when the run is estimated to be long or large (guards.hpp).
  bool confirmed = false;
};

// A killed run loses at most this much, and the checkpoints cost little: the interval grows to
// kCheckpointCostFactor times the time the last checkpoint took to write, so that writing them
// takes at most about 2 % of the wall time of a large run (docs/running.md).
inline constexpr double kDefaultCheckpointInterval_min = 3.0;
inline constexpr double kCheckpointCostFactor = 50.0;

// `text` as one word of a POSIX shell: as it is when it needs no quoting, else in single quotes.
std::string shell_word(const std::string& text);
// `pierflow run --resume <run_dir>`, the directory a shell word.
std::string resume_command(const std::filesystem::path& run_dir);

struct RunCheckpoint;  // checkpoint.hpp

// Everything decided before the first file is written.
struct PreparedRun {
  RunRequest request;
  std::string site_text;  // the site file as read, copied to the run directory
  site::Site site;        // with the command-line overrides applied
  material::ResolvedMaterial material;
  scene::Scene scene;
  std::string resolution_label;  // the preset name, or `dx<dx_m>` for an explicit spacing
  std::filesystem::path run_dir;
  // Set by prepare_resume(): the run continues from this checkpoint in run_dir.
  std::shared_ptr<const RunCheckpoint> checkpoint;
};

// The scene options the request asks for (the regularisation cap, the viscous step and its
// solver's tolerance).
scene::SceneOptions run_scene_options(const RunRequest& request);

// `auto`, `on` or `off` as given to `option` (--closure); throws InputError naming the option
// and the accepted values otherwise.
site::TurbulenceClosure parse_closure(const std::string& text, const char* option);
// A preset's name (quick, standard, fine, paper) as given to `option` (--preset); throws
// InputError naming the option and the accepted values otherwise.
site::Preset parse_preset(const std::string& text, const char* option);
// `explicit` or `implicit` as given to `option` (--viscous-step); throws InputError otherwise.
sph::ViscousScheme parse_viscous_scheme(const std::string& text, const char* option);
std::string_view to_string(sph::ViscousScheme scheme);

class StageProgress;  // progress.hpp

// Reads and checks the site, applies the overrides, resolves the material and builds the scene.
// Throws site::SiteError for a bad site file and InputError for bad options; writes nothing.
// `progress` (may be null) shows the scene's build on a terminal.
PreparedRun prepare_run(const RunRequest& request, StageProgress* progress = nullptr);

// The name of the run directory prepare_run() makes for the request without --out:
// <site.name>-<resolution>. Reads the site file only; throws as prepare_run() does.
std::string default_run_dir_name(const RunRequest& request);
// The site of the request with its overrides applied (what prepare_run() builds the scene of,
// before the guards of guards.hpp). Reads the site file only; throws as prepare_run() does.
site::Site requested_site(const RunRequest& request);

// The run stopped in `run_dir`, to be continued from its checkpoint (docs/running.md): the site
// is read from the run directory's copy `site.yaml`, with the overrides the run was started with
// (physics included: kernel, h/dx, regularisation cap, closure, artificial viscosity). Of
// `overrides` only threads and checkpoint_interval_min count. Throws InputError when the
// directory holds no usable checkpoint or a complete run; writes nothing.
PreparedRun prepare_resume(const std::filesystem::path& run_dir, const RunRequest& overrides);

// How the run reports while it goes.
enum class ProgressStyle {
  terminal,  // one line refreshed in place
  lines,     // a plain line every 5 % of the simulated time or 30 s of wall time
  quiet,     // nothing
};

struct RunControl {
  std::ostream* out = nullptr;       // plan and final report; nullptr = silent
  std::ostream* progress = nullptr;  // progress lines and warnings; nullptr = silent
  ProgressStyle progress_style = ProgressStyle::quiet;
  // Non-zero (the signal number) asks the run to stop at the end of the current step.
  const std::atomic<int>* stop_signal = nullptr;
  // Called after every step with the solver's new state (for checks of a running simulation
  // and for embedding); may be empty.
  std::function<void(const sph::Solver&)> observer;
};

enum class RunStatus { complete, interrupted, unstable, failed };

struct RunOutcome {
  RunStatus status = RunStatus::failed;
  std::filesystem::path run_dir;
  std::filesystem::path summary_path;
  long steps = 0;
  double sim_time_s = 0.0;
  double wall_time_s = 0.0;
  std::string error;  // what stopped an unstable or failed run
  // The verdict of a completed run's assessment; none for a scene without piers, a run that did
  // not complete, or an assessment that failed.
  std::optional<assess::Outcome> verdict;
  std::string verdict_why;  // why it is not assessed
  // For a run that stopped before its end with its checkpoint on disk (interrupted, or failed
  // while writing its outputs): the command that continues it; empty otherwise.
  std::string resume_command;
};

int exit_code(RunStatus status);
// exit_code(status), and kExitNotAssessed for a completed run whose verdict is not assessed.
int exit_code(const RunOutcome& outcome);
// Prints how the run ended (complete, interrupted by `stop_signal`, or its error), its run
// directory and summary, and why it is not assessed where it is not: the lines for the outcome
// to `out`, the problems to `err`. Returns exit_code(outcome).
int report_outcome(const RunOutcome& outcome, int stop_signal, std::ostream& out,
                   std::ostream& err);

// Builds the solver, prints the plan, creates the run directory and runs to the duration (or
// until stopped). Throws InputError (before anything is written) when the run directory cannot
// be used (not a run directory, locked, or holding a completed run without request.force) or
// the scene is rejected by the solver. Once the run directory exists every outcome
// is returned, with summary.json saying how the run ended.
RunOutcome execute_run(const PreparedRun& prepared, const RunControl& control);

// prepare_run() then execute_run().
RunOutcome run_site(const RunRequest& request, const RunControl& control);

}  // namespace pierflow::driver
