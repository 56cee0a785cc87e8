#include "pierflow/driver/run.hpp"

#include <fmt/format.h>
#include <fmt/ostream.h>
#include <fmt/ranges.h>

#include <cmath>
#include <fstream>
#include <optional>
#include <sstream>
#include <utility>

#include "pierflow/driver/checkpoint.hpp"
#include "pierflow/driver/guards.hpp"
#include "pierflow/driver/progress.hpp"
#include "pierflow/probe/pier_loads.hpp"
#include "pierflow/probe/pier_sampler.hpp"
#include "pierflow/report/atomic_file.hpp"
#include "pierflow/report/csv.hpp"
#include "pierflow/report/json.hpp"
#include "pierflow/rundir/layout.hpp"
#include "pierflow/rundir/run_dir.hpp"
#include "pierflow/rundir/run_dir_lock.hpp"
#include "pierflow/site/resolution.hpp"
#include "pierflow/site/site_error.hpp"

namespace pierflow::driver {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

std::string resolution_label(const site::Simulation& simulation) {
  if (simulation.dx_from_preset) return std::string(site::to_string(simulation.preset));
  return fmt::format("dx{:g}", simulation.dx_m);
}

// <site.name>-<resolution>, the run directory's default name.
std::string run_dir_name(const site::Site& site) {
  return site.name + "-" + resolution_label(site.simulation);
}

void apply_overrides(const RunRequest& request, site::Simulation& simulation) {
  auto check = [](const std::optional<double>& value, const char* option, double max) {
    if (value && !(std::isfinite(*value) && *value > 0.0 && *value <= max)) {
      throw InputError(fmt::format("{}: must lie in (0, {:g}], got {:g}", option, max, *value));
    }
  };
  check(request.dx_m, "--dx", 10.0);
  check(request.duration_s, "--duration", 3600.0);
  if (request.checkpoint_interval_min && !(std::isfinite(*request.checkpoint_interval_min) &&
                                           *request.checkpoint_interval_min >= 0.0)) {
    throw InputError(
        fmt::format("--checkpoint-every: must be 0 (none) or a positive number of "
                    "minutes, got {:g}",
                    *request.checkpoint_interval_min));
  }
  if (request.threads < 0) {
    throw InputError(fmt::format("--threads: must be positive, got {}", request.threads));
  }
  if (request.preset) {
    simulation.preset = *request.preset;
    const site::PresetSettings& preset = site::kPresets[static_cast<std::size_t>(*request.preset)];
    simulation.dx_m = preset.dx_m;
    simulation.shepard_interval = preset.shepard_interval;
    simulation.dx_from_preset = true;
  }
  if (request.dx_m) {
    simulation.dx_m = *request.dx_m;
    simulation.dx_from_preset = false;
  }
  if (request.h_over_dx &&
      !(*request.h_over_dx >= sph::kMinHOverDx && *request.h_over_dx <= sph::kMaxHOverDx)) {
    throw InputError(fmt::format("h/dx: must lie in [{:g}, {:g}], got {:g}", sph::kMinHOverDx,
                                 sph::kMaxHOverDx, *request.h_over_dx));
  }
  if (request.eta_max_Pa_s &&
      !(std::isfinite(*request.eta_max_Pa_s) && *request.eta_max_Pa_s > 0.0)) {
    throw InputError(
        fmt::format("regularisation cap: must be positive, got {:g} Pa s", *request.eta_max_Pa_s));
  }
  if (request.implicit_tolerance &&
      !(*request.implicit_tolerance >= sph::kMinImplicitTolerance_g &&
        *request.implicit_tolerance <= sph::kMaxImplicitTolerance_g)) {
    throw InputError(fmt::format("solver tolerance: must lie in [{:g}, {:g}] (of g), got {:g}",
                                 sph::kMinImplicitTolerance_g, sph::kMaxImplicitTolerance_g,
                                 *request.implicit_tolerance));
  }
  if (const std::optional<double>& alpha = request.artificial_viscosity_alpha;
      alpha && !(*alpha >= 0.0 && *alpha <= 1.0)) {
    throw InputError(fmt::format("--artificial-viscosity: must lie in [0, 1], got {:g}", *alpha));
  }
  if (request.kernel) simulation.kernel = *request.kernel;
  if (request.h_over_dx) simulation.h_over_dx = *request.h_over_dx;
  if (request.closure) simulation.turbulence_closure = *request.closure;
  if (request.artificial_viscosity_alpha) {
    simulation.artificial_viscosity_alpha = request.artificial_viscosity_alpha;
  }
  if (request.duration_s) {
    simulation.duration_s = *request.duration_s;
    simulation.output_interval_s = std::min(simulation.output_interval_s, *request.duration_s);
  }
}

// The resolution guard on a spacing given on the command line (guards.hpp); the site loader has
// checked the file's own.
void check_spacing_override(const RunRequest& request, const site::Site& site) {
  if (const std::optional<Refusal> refusal = spacing_refusal(request, site)) {
    throw InputError(refusal->message());
  }
}

// The column names of a series file: its first line that is not a comment.
std::vector<std::string> series_header(const fs::path& file) {
  std::ifstream in(file);
  std::string line;
  while (std::getline(in, line) && line.starts_with('#')) {
  }
  std::vector<std::string> names;
  std::istringstream fields(line);
  for (std::string name; std::getline(fields, name, ',');) names.push_back(name);
  return names;
}

}  // namespace

int exit_code(const RunOutcome& outcome) {
  if (outcome.status == RunStatus::complete && outcome.verdict == assess::Outcome::not_assessed) {
    return kExitNotAssessed;
  }
  return exit_code(outcome.status);
}

int report_outcome(const RunOutcome& outcome, int stop_signal, std::ostream& out,
                   std::ostream& err) {
  switch (outcome.status) {
    case RunStatus::complete:
      fmt::print(out, "run complete: {} steps, {:g} s simulated in {}\n", outcome.steps,
                 outcome.sim_time_s, format_duration(outcome.wall_time_s));
      break;
    case RunStatus::interrupted:
      fmt::print(err, "pierflow: interrupted by signal {} at t = {:g} s (step {})\n", stop_signal,
                 outcome.sim_time_s, outcome.steps);
      break;
    case RunStatus::unstable:
    case RunStatus::failed:
      fmt::print(err, "pierflow: error: {}\n", outcome.error);
      break;
  }
  fmt::print(out, "results: {}\nsummary: {}\n", outcome.run_dir.string(),
             outcome.summary_path.string());
  if (!outcome.resume_command.empty()) fmt::print(err, "to resume: {}\n", outcome.resume_command);
  if (outcome.verdict == assess::Outcome::not_assessed) {
    fmt::print(err, "pierflow: not assessed: {}\n", outcome.verdict_why);
  }
  return exit_code(outcome);
}

int exit_code(RunStatus status) {
  switch (status) {
    case RunStatus::complete:
      return kExitOk;
    case RunStatus::interrupted:
      return kExitInterrupted;
    case RunStatus::unstable:
      return kExitUnstable;
    case RunStatus::failed:
      break;
  }
  return kExitFailure;
}

scene::SceneOptions run_scene_options(const RunRequest& request) {
  scene::SceneOptions options;
  options.eta_max_Pa_s = request.eta_max_Pa_s;
  options.viscous_scheme = request.viscous_scheme;
  options.implicit_tolerance = request.implicit_tolerance;
  return options;
}

std::string_view to_string(sph::ViscousScheme scheme) {
  return scheme == sph::ViscousScheme::backward_euler ? "implicit" : "explicit";
}

sph::ViscousScheme parse_viscous_scheme(const std::string& text, const char* option) {
  for (const sph::ViscousScheme s :
       {sph::ViscousScheme::explicit_step, sph::ViscousScheme::backward_euler})
    if (text == to_string(s)) return s;
  throw InputError(
      fmt::format("{}: unknown viscous step '{}' (accepted: explicit, implicit)", option, text));
}

site::Preset parse_preset(const std::string& text, const char* option) {
  for (std::size_t k = 0; k < site::kPresetNames.size(); ++k) {
    if (site::kPresetNames[k] == text) return static_cast<site::Preset>(k);
  }
  throw InputError(fmt::format("{}: unknown value '{}'; use {}", option, text,
                               fmt::join(site::kPresetNames, ", ")));
}

site::TurbulenceClosure parse_closure(const std::string& text, const char* option) {
  for (std::size_t k = 0; k < site::kTurbulenceClosureNames.size(); ++k) {
    if (site::kTurbulenceClosureNames[k] == text) return static_cast<site::TurbulenceClosure>(k);
  }
  throw InputError(fmt::format("{}: unknown value '{}'; use {}", option, text,
                               fmt::join(site::kTurbulenceClosureNames, ", ")));
}

namespace {

// prepare_run(), reading a site file without a `piers` section as `absent` says and a terrain
// scene's elevation model from `model_dir` when given (site.hpp).
PreparedRun prepare(const RunRequest& request, site::AbsentPiers absent,
                    StageProgress* progress = nullptr, const fs::path& model_dir = {}) {
  PreparedRun run;
  run.request = request;
  run.site = site::load_site(request.site_file, absent, model_dir);
  run.site_text = report::read_file(request.site_file);
  apply_overrides(request, run.site.simulation);
  check_spacing_override(request, run.site);
  try {
    run.material = material::resolve_material(run.site.debris);
    scene::SceneOptions options = run_scene_options(request);
    if (progress) {
      progress->begin(fmt::format("building the scene of {} at dx = {:g} m", run.site.name,
                                  run.site.simulation.dx_m));
      options.on_stage = [progress](std::string_view stage) { progress->stage(stage); };
    }
    run.scene = scene::build_scene(run.site, run.material, options);
    if (progress) progress->end();
  } catch (const site::KeyError& e) {
    if (progress) progress->abandon();
    const site::KeyPosition at = run.site.key_positions.find(e.path());
    throw site::SiteError(
        {{request.site_file.string(), at.line, at.column, e.path(), e.message()}});
  } catch (const std::invalid_argument& e) {
    if (progress) progress->abandon();
    throw InputError(fmt::format("{}: {}", request.site_file.string(), e.what()));
  }
  run.resolution_label = resolution_label(run.site.simulation);
  run.run_dir = request.out_dir ? *request.out_dir : fs::path("runs") / run_dir_name(run.site);
  return run;
}

}  // namespace

PreparedRun prepare_run(const RunRequest& request, StageProgress* progress) {
  return prepare(request, site::AbsentPiers::rejected, progress);
}

std::string default_run_dir_name(const RunRequest& request) {
  return run_dir_name(requested_site(request));
}

site::Site requested_site(const RunRequest& request) {
  site::Site site = site::load_site(request.site_file);
  apply_overrides(request, site.simulation);
  return site;
}

std::string shell_word(const std::string& text) {
  if (!text.empty() && text.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ"
                                              "0123456789_-./+,:@%=") == std::string::npos) {
    return text;
  }
  std::string quoted = "'";
  for (const char c : text) quoted += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return quoted + "'";
}

std::string resume_command(const fs::path& run_dir) {
  return "pierflow run --resume " + shell_word(run_dir.string());
}

PreparedRun prepare_resume(const fs::path& run_dir, const RunRequest& overrides) {
  // A run still writing the directory holds its lock: say so, whatever it has written yet.
  if (fs::is_directory(run_dir)) {
    const rundir::RunDirLock probe(run_dir);  // throws when another process holds it
  }
  const fs::path checkpoint_file = run_dir / rundir::kCheckpointFile;
  if (!fs::exists(checkpoint_file)) {
    const bool complete = fs::exists(run_dir / rundir::kSummaryFile) &&
                          rundir::read_summary(run_dir)["run"].value("complete", false);
    throw InputError(
        complete ? fmt::format("{}: the run is complete; nothing to resume", run_dir.string())
                 : fmt::format("{}: holds no {}, so there is no run to resume", run_dir.string(),
                               rundir::kCheckpointFile));
  }
  auto checkpoint = std::make_shared<RunCheckpoint>(read_checkpoint(checkpoint_file));
  // What the checkpoint continues must be there, checked before anything changes.
  auto missing = [&](const std::string& what) {
    return InputError(fmt::format("{}: the checkpoint continues {}; start the run again",
                                  run_dir.string(), what));
  };
  if (checkpoint->sampler) {
    const std::optional<std::uintmax_t> size =
        report::CsvSeriesWriter::continuable_bytes(run_dir / rundir::kSeriesFile);
    if (!size || *size < checkpoint->sampler->position.bytes) {
      throw missing(fmt::format("{} bytes of {}, which {}", checkpoint->sampler->position.bytes,
                                rundir::kSeriesFile,
                                size ? fmt::format("holds only {}", *size) : "is missing"));
    }
  }
  for (const report::PvdEntry& e : checkpoint->snapshots.written) {
    if (!fs::exists(run_dir / e.file))
      throw missing(fmt::format("the output {}, which is missing", e.file.string()));
  }
  RunRequest request = checkpoint->request;
  request.site_file = run_dir / rundir::kSiteFile;
  if (overrides.threads > 0) request.threads = overrides.threads;
  request.checkpoint_interval_min = overrides.checkpoint_interval_min;
  // the run's own copy of its site, read as the pierflow that began the run read it
  PreparedRun run = prepare(request, site::AbsentPiers::earlier_default, nullptr,
                            run_dir / rundir::kElevationModelDir);
  if (checkpoint->sampler) {
    // A series begun by an older pierflow has other columns: it cannot be continued.
    const fs::path file = fs::exists(run_dir / rundir::kPartialSeriesFile)
                              ? run_dir / rundir::kPartialSeriesFile
                              : run_dir / rundir::kSeriesFile;
    const std::vector<std::string> columns =
        probe::series_columns(probe::pier_load_layouts(run.scene));
    if (series_header(file) != columns) {
      throw missing(fmt::format(
          "{}, whose columns are not those of series format {} (an older pierflow began it)",
          file.filename().string(), probe::kSeriesFormat));
    }
  }
  run.request.site_file = checkpoint->request.site_file;  // as the run reports it
  run.run_dir = run_dir;
  run.checkpoint = std::move(checkpoint);
  return run;
}

RunOutcome run_site(const RunRequest& request, const RunControl& control) {
  return execute_run(prepare_run(request), control);
}

}  // namespace pierflow::driver
