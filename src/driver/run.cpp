#include "pierflow/driver/run.hpp"

#include <fmt/format.h>
#include <fmt/ostream.h>
#include <fmt/ranges.h>
#include <omp.h>

#include <chrono>
#include <cmath>
#include <fstream>
#include <optional>
#include <sstream>
#include <utility>

#include <nlohmann/json.hpp>

#include "pierflow/driver/assess_dir.hpp"
#include "pierflow/driver/checkpoint.hpp"
#include "pierflow/driver/documents.hpp"
#include "pierflow/driver/guards.hpp"
#include "pierflow/driver/progress.hpp"
#include "pierflow/probe/deposit.hpp"
#include "pierflow/probe/pier_sampler.hpp"
#include "pierflow/probe/snapshot_writer.hpp"
#include "pierflow/report/atomic_file.hpp"
#include "pierflow/report/csv.hpp"
#include "pierflow/report/json.hpp"
#include "pierflow/rundir/layout.hpp"
#include "pierflow/rundir/run_dir.hpp"
#include "pierflow/rundir/run_dir_lock.hpp"
#include "pierflow/scene/pier.hpp"
#include "pierflow/site/resolution.hpp"
#include "pierflow/sph/solver.hpp"
#include "pierflow/study/calibration.hpp"
#include "pierflow/study/plan.hpp"
#include "pierflow/version.hpp"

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

std::string source_note(material::ValueSource source) {
  return source == material::ValueSource::site ? "site file" : "mapping";
}

// The plan of what is left of the run: all of it, or what a resumed run has still to do.
study::RunPlan remaining_plan(const PreparedRun& run, const sph::Solver& solver,
                       const std::optional<study::Calibration>& calibration) {
  return study::plan_run(run.scene, solver, run.site.simulation.duration_s - solver.time(),
                  run.site.simulation.output_interval_s,
                  calibration ? std::optional(calibration->model) : std::nullopt);
}

void print_plan(std::ostream& out, const PreparedRun& run, const sph::Solver& solver, int threads,
                const study::RunPlan& plan, const std::optional<study::Calibration>& calibration) {
  const material::ResolvedMaterial& m = run.material;
  const material::DebrisInput& in = run.site.debris;
  const scene::Scene& scene = run.scene;
  const sph::SolverSettings& s = scene.settings;
  fmt::print(out, "{}\n", build_text());
  fmt::print(out, "pierflow run: site {} ({}), {} scene\n", run.site.name,
             run.request.site_file.string(),
             site::kSceneTypeNames[static_cast<int>(run.site.scene_type())]);
  fmt::print(out,
             "material: {}, unit weight {:g} kN/m^3 -> density {:g} kg/m^3 ({}), Bingham "
             "viscosity {:g} Pa s ({}), friction {:g} ({}) on the effective pressure with a "
             "pore-pressure ratio {:.3g} ({}), so {:.4g} on the total pressure, cohesion {:g} Pa "
             "({})\n",
             material::to_string(in.debris_class), in.unit_weight_kN_m3, m.density_kg_m3,
             source_note(m.density_source), m.viscosity_Pa_s, source_note(m.viscosity_source),
             m.friction, source_note(m.friction_source), m.pore_pressure_ratio,
             source_note(m.pore_pressure_source), m.effective_friction(), m.cohesion_Pa,
             source_note(m.cohesion_source));
  if (m.extrapolated)
    fmt::print(out, "warning: extrapolated rheology: {}\n", m.extrapolation_reason);
  for (const std::string& w : m.warnings) fmt::print(out, "warning: {}\n", w);
  fmt::print(out, "effects:\n");
  for (const scene::EffectDecision& e : scene.effects) {
    fmt::print(out, "  {:<22} {:<3}  {}\n", e.name, e.on ? "on" : "off", e.reason);
  }
  const std::size_t n_fluid = scene.particles.count(sph::Kind::fluid);
  const std::size_t n_boundary = scene.particles.count(sph::Kind::boundary);
  const std::size_t n = scene.particles.size();
  fmt::print(out, "particles: {} fluid, {} boundary, {} in all\n", n_fluid, n_boundary, n);
  fmt::print(out, "resolution: dx = {:g} m ({}), h = {:g} m, kernel {}\n", s.dx_m,
             run.site.simulation.dx_from_preset
                 ? fmt::format("preset {}", site::to_string(run.site.simulation.preset))
                 : std::string("explicit spacing"),
             solver.smoothing_length(), sph::to_string(s.kernel));
  fmt::print(out, "speed of sound: c0 = {:g} m/s (expected flow speed up to {:g} m/s)\n", s.c0_m_s,
             scene.expected_max_speed_m_s);
  const double dt = solver.dt_estimate();
  // what is left to simulate: all of it, or what a resumed run has still to do
  const double duration = run.site.simulation.duration_s - solver.time();
  fmt::print(out,
             "time step: at most {:.3g} s (acoustic and viscous limits at rest); {:g} s of flow "
             "{} at least {:.0f} steps\n",
             dt, duration, solver.time() > 0.0 ? "left take" : "takes", std::ceil(duration / dt));
  const std::size_t per_particle = study::solver_bytes_per_particle(solver.particles());
  fmt::print(out,
             "memory: about {:.1f} MiB in the solver ({} particles x {} bytes, the cell grids "
             "and the neighbour lists)\n",
             static_cast<double>(plan.memory_bytes) / (1024.0 * 1024.0), n, per_particle);
  if (plan.wall_time_s) {
    fmt::print(out,
               "estimated wall time: {} on an otherwise idle machine ({:.0f} steps; throughput "
               "calibration of {}, threads: {}; docs/accuracy.md)\n",
               format_duration(*plan.wall_time_s), plan.steps, calibration->measured_utc, threads);
  } else {
    fmt::print(out,
               "estimated wall time: unknown, no throughput calibration for {} on this machine "
               "with threads: {} (pierflow plan measures one)\n",
               plan.scheme, threads);
  }
  const study::DiskEstimate& d = plan.disk;
  fmt::print(out,
             "disk: about {} ({} snapshots x {}, the fixed boundary {}, series {}, deposit maps "
             "{}; docs/running.md), and a checkpoint of {} while the run is not complete\n",
             disk_size(d.total_bytes()), d.snapshots, disk_size(d.snapshot_bytes()),
             disk_size(d.boundary_bytes()), disk_size(d.series_bytes()),
             disk_size(d.deposit_bytes()), disk_size(d.checkpoint_bytes()));
  fmt::print(out, "threads: {}\n", threads);
  fmt::print(out, "output: {} (snapshots every {:g} s{})\n", run.run_dir.string(),
             run.site.simulation.output_interval_s,
             scene.piers.empty() ? ", no pier to probe"
                                 : fmt::format(", pier series at {:g} Hz", probe::kSampleRate_Hz));
  out.flush();
}

// Cells of the deposit grid whose centre lies inside a pier.
probe::PlanRegion deposit_region(const scene::Scene& scene) {
  const double dx = scene.settings.dx_m;
  probe::PlanRegion region =
      probe::PlanRegion::covering({scene.platform_lo_m[0], scene.platform_lo_m[1]},
                                  {scene.platform_hi_m[0], scene.platform_hi_m[1]},
                                  probe::kDepositCellOverDx * dx, scene.floor_z_m - dx);
  if (scene.piers.empty()) return region;
  region.solid.assign(region.nx * region.ny, 0);
  for (std::size_t j = 0; j < region.ny; ++j) {
    for (std::size_t i = 0; i < region.nx; ++i) {
      const double x = region.x0_m + (static_cast<double>(i) + 0.5) * region.cell_m;
      const double y = region.y0_m + (static_cast<double>(j) + 0.5) * region.cell_m;
      for (const scene::PierRegion& pier : scene.piers) {
        if (scene::nearest_outline_point(pier.pier, x, y).distance_m < 0.0) {
          region.solid[j * region.nx + i] = 1;
        }
      }
    }
  }
  return region;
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

std::vector<std::string> series_comments(const PreparedRun& run) {
  std::vector<std::string> lines{
      fmt::format("pierflow pier series, site {}", run.site.name),
      fmt::format("series format {} (docs/output-format.md)", probe::kSeriesFormat),
      "F*_N: force of the debris on the pier (docs/theory.md eq. 22), N; x downstream "
      "(streamwise), z up",
      "v*_m_s: Shepard-weighted fluid velocity around the pier (eq. 23), m/s; v_impact_m_s its "
      "magnitude; nan = no fluid near the pier",
      "face_*: the same sum over the pier particles of the impact face (outline normal against "
      "the approach flow); face_F_N and F_N the streamwise components (impact face, whole pier), "
      "N; shear_N the base shear |(Fx, Fy)|, N",
      "M_N_m, face_M_N_m: moment of the streamwise forces about the horizontal axis normal to "
      "the flow through the pier base, N m; zR_m, face_zR_m = M / F, the resultant's height "
      "above the base, m (nan for no streamwise force)",
      "face_p<k>_Pa: streamwise force on the impact face in height band k (from the base up) "
      "over the band's projected face area, Pa",
      fmt::format("sampled at {:g} Hz: a row per first step starting at or after each due time; "
                  "t_s is that step's start",
                  probe::kSampleRate_Hz)};
  const std::vector<probe::PierLoadLayout> layouts = probe::pier_load_layouts(run.scene);
  for (std::size_t k = 0; k < run.scene.piers.size(); ++k) {
    const scene::PierRegion& p = run.scene.piers[k];
    const probe::PierLoadLayout& L = layouts[k];
    lines.push_back(fmt::format(
        "pier{} = piers[{}]: {} at x = {:g} m, y = {:g} m, boundary group {}; approach flow "
        "along ({:g}, {:g}); base at z = {:g} m; face width {:g} m; {} bands, edges z = {} m",
        k + 1, k, site::to_string(p.pier.shape), p.pier.x_m, p.pier.y_m, p.group, L.direction[0],
        L.direction[1], L.base_point_m[2], L.face_width_m, L.bands(),
        fmt::join(L.band_edges_z_m, " ")));
  }
  return lines;
}

}  // namespace

int exit_code(const RunOutcome& outcome) {
  if (outcome.status == RunStatus::complete && outcome.verdict == assess::Outcome::not_assessed) {
    return kExitNotAssessed;
  }
  return exit_code(outcome.status);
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

site::TurbulenceClosure parse_closure(const std::string& text, const char* option) {
  for (std::size_t k = 0; k < site::kTurbulenceClosureNames.size(); ++k) {
    if (site::kTurbulenceClosureNames[k] == text) return static_cast<site::TurbulenceClosure>(k);
  }
  throw InputError(fmt::format("{}: unknown value '{}'; use {}", option, text,
                               fmt::join(site::kTurbulenceClosureNames, ", ")));
}

namespace {

// prepare_run(), reading a site file without a `piers` section as `absent` says (site.hpp).
PreparedRun prepare(const RunRequest& request, site::AbsentPiers absent,
                    StageProgress* progress = nullptr) {
  PreparedRun run;
  run.request = request;
  run.site = site::load_site(request.site_file, absent);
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

PreparedRun prepare_resume(const fs::path& run_dir, const RunRequest& overrides) {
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
  PreparedRun run = prepare(request, site::AbsentPiers::earlier_default);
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

RunOutcome execute_run(const PreparedRun& run, const RunControl& control) {
  using Clock = std::chrono::steady_clock;
  const scene::Scene& scene = run.scene;
  const site::Simulation& simulation = run.site.simulation;
  if (run.request.threads > 0) omp_set_num_threads(run.request.threads);
  const int threads = omp_get_max_threads();

  // On a terminal, the set-up of a large scene shows what it is doing (progress.hpp).
  StageProgress stages(control.progress_style == ProgressStyle::terminal ? control.progress
                                                                         : nullptr);
  std::optional<sph::Solver> solver_storage;
  try {
    stages.begin(fmt::format("setting up the solver ({} particles)", scene.particles.size()));
    solver_storage.emplace(scene.settings, scene.particles);
    stages.end();
  } catch (const std::invalid_argument& e) {
    throw InputError(fmt::format("{}: the solver rejects the scene: {}",
                                 run.request.site_file.string(), e.what()));
  }
  sph::Solver& solver = *solver_storage;
  const RunCheckpoint* resume = run.checkpoint.get();
  if (resume) {
    std::istringstream state(resume->solver_state);
    try {
      solver.load_state(state);
    } catch (const std::runtime_error& e) {
      throw InputError(
          fmt::format("{}: {}", (run.run_dir / rundir::kCheckpointFile).string(), e.what()));
    }
    if (resume->sampler.has_value() == scene.piers.empty()) {
      throw InputError(fmt::format("{}: the checkpoint's pier series does not fit the site",
                                   (run.run_dir / rundir::kCheckpointFile).string()));
    }
  }
  const std::optional<study::Calibration> calibration = study::stored_calibration(solver.settings(), threads);
  const study::RunPlan plan = remaining_plan(run, solver, calibration);
  if (control.out) print_plan(*control.out, run, solver, threads, plan, calibration);
  // A long or large run starts only when confirmed; a resumed one was when it started.
  if (const std::optional<std::string> why = confirmation_reason(plan, threads);
      why && !resume && !run.request.confirmed) {
    throw InputError(confirmation_error(run, *why));
  }
  std::optional<rundir::RunDirLock> lock;  // held to the end, the final assessment included
  try {
    // An existing directory is locked before anything in it changes; a new one once made.
    if (fs::is_directory(run.run_dir)) lock.emplace(run.run_dir);
    if (resume && !fs::exists(run.run_dir / rundir::kCheckpointFile)) {
      // the run that held the directory completed (and removed its checkpoint) meanwhile
      throw InputError(
          fmt::format("{}: the run is complete; nothing to resume", run.run_dir.string()));
    }
    if (resume) {
      if (control.out) {
        fmt::print(*control.out, "resuming at t = {:g} s (step {}) from {}\n", solver.time(),
                   solver.steps(), (run.run_dir / rundir::kCheckpointFile).string());
      }
      rundir::clean_for_resume(run.run_dir, resume->snapshots.written.size());
    } else {
      rundir::prepare_for_new_run(run.run_dir, run.request.force, control.out);
    }
    if (!lock) lock.emplace(run.run_dir);
  } catch (const fs::filesystem_error& e) {
    throw InputError(fmt::format("{}: cannot prepare the run directory: {}", run.run_dir.string(),
                                 e.code().message()));
  }

  RunOutcome outcome;
  outcome.run_dir = run.run_dir;
  outcome.summary_path = run.run_dir / rundir::kSummaryFile;
  const Clock::time_point start = Clock::now();
  const double earlier_wall_s = resume ? resume->wall_time_s : 0.0;
  auto wall_time_s = [&] {
    return earlier_wall_s + std::chrono::duration<double>(Clock::now() - start).count();
  };
  std::optional<probe::PierSampler> sampler;
  std::optional<probe::SnapshotWriter> snapshots;

  // `stopped`: empty while running or when complete, else how the run ended.
  auto summary = [&](bool complete, const char* stopped) {
    json run_section = {
        {"dx_m", scene.settings.dx_m},
        {"h_m", solver.smoothing_length()},
        {"c0_m_s", scene.settings.c0_m_s},
        {"resolution", run.resolution_label},
        {"particles_fluid", scene.particles.count(sph::Kind::fluid)},
        {"particles_boundary", scene.particles.count(sph::Kind::boundary)},
        {"particles_excluded", solver.excluded_count()},
        {"duration_s", simulation.duration_s},
        {"dt_estimate_s", solver.dt_estimate()},
        {"steps", solver.steps()},
        {"sim_time_s", solver.time()},
        {"wall_time_s", wall_time_s()},
        {"threads", threads},
        {"complete", complete},
    };
    if (const sph::Solver::ViscousStats& v = solver.viscous_stats(); v.solves > 0) {
      // the implicit viscous step in this session of the run (a resumed run counts anew)
      run_section["viscous_solve"] = {
          {"steps", v.solves},
          {"iterations", v.total_iterations},
          {"iterations_per_step", static_cast<double>(v.total_iterations) /
                                      static_cast<double>(v.solves)},
          {"iterations_max", v.max_iterations},
          {"tolerance_g", scene.settings.implicit_tolerance},
      };
    }
    if (*stopped) run_section["stopped"] = stopped;
    if (!outcome.error.empty()) run_section["error"] = outcome.error;
    json outputs = {
        {"site", rundir::kSiteFile},
        {"parameters", rundir::kParametersFile},
        {"snapshots_pvd", rundir::kSnapshotsIndexFile},
        {"snapshots_boundary", snapshots && snapshots->boundary_particles() > 0
                                   ? json(rundir::boundary_file().generic_string())
                                   : json(nullptr)},
        {"deposit_dir", rundir::kDepositDir},
        {"snapshots", snapshots ? snapshots->count() : 0},
        {"series", nullptr},
    };
    if (sampler) {
      outputs["series"] = {{"file", rundir::kSeriesFile},   {"format", probe::kSeriesFormat},
                           {"columns", sampler->columns()}, {"rate_Hz", sampler->rate_Hz()},
                           {"samples", sampler->samples()}, {"piers", pier_loads_json(*sampler)}};
    }
    return json{
        {"pierflow", build_json()},
        {"site",
         {{"name", run.site.name},
          {"file", run.request.site_file.string()},
          {"scene_type", site::kSceneTypeNames[static_cast<int>(run.site.scene_type())]}}},
        {"material", material_json(run.site.debris, run.material)},
        {"run", run_section},
        {"effects", effects_json(scene.effects)},
        {"piers", scene_json(scene)["piers"]},
        {"outputs", outputs},
        {"pass_times_s", pass_times_json(solver.pass_times())},
    };
  };

  ProgressReporter progress(control.progress, control.progress_style, simulation.duration_s,
                            solver.time(), solver.steps());
  auto stop_requested = [&] {
    return control.stop_signal && control.stop_signal->load(std::memory_order_relaxed) != 0;
  };
  // A checkpoint between two steps: the series on disk first, then the state that points into it.
  const double checkpoint_interval_s =
      60.0 * run.request.checkpoint_interval_min.value_or(kDefaultCheckpointInterval_min);
  Clock::time_point last_checkpoint = start;
  auto write_run_checkpoint = [&] {
    if (sampler) sampler->sync();
    RunCheckpoint c;
    c.request = run.request;
    c.request.out_dir.reset();
    c.request.checkpoint_interval_min.reset();
    c.steps = solver.steps();
    c.time_s = solver.time();
    c.wall_time_s = wall_time_s();
    if (sampler) c.sampler = sampler->state();
    c.snapshots = snapshots->state();
    std::ostringstream state;
    solver.save_state(state);
    c.solver_state = std::move(state).str();
    write_checkpoint(run.run_dir, c);
    last_checkpoint = Clock::now();
  };
  auto checkpoint_due = [&] {
    return checkpoint_interval_s > 0.0 &&
           std::chrono::duration<double>(Clock::now() - last_checkpoint).count() >=
               checkpoint_interval_s;
  };
  try {
    if (!resume) {  // a resumed run keeps the inputs its first session wrote
      report::write_file_atomic(run.run_dir / rundir::kSiteFile, run.site_text);
      report::write_json_file(
          run.run_dir / rundir::kParametersFile,
          {{"pierflow", build_json()},
           {"site",
            {{"name", run.site.name},
             {"notes", run.site.notes},
             {"file", run.request.site_file.string()},
             {"simulation", simulation_json(simulation)}}},
           {"material", material_json(run.site.debris, run.material)},
           {"solver", settings_json(scene.settings)},
           {"scene", scene_json(scene)},
           {"effects", effects_json(scene.effects)},
           {"probes",
            {{"rate_Hz", probe::kSampleRate_Hz},
             {"format", probe::kSeriesFormat},
             {"columns", probe::series_columns(probe::pier_load_layouts(scene))},
             {"piers", pier_layouts_json(probe::pier_load_layouts(scene))}}},
           {"snapshots",
            {{"interval_s", simulation.output_interval_s},
             {"deposit_cell_m", probe::kDepositCellOverDx * scene.settings.dx_m}}}});
    }
    report::write_json_file(outcome.summary_path, summary(false, ""));

    if (!scene.piers.empty()) {
      if (resume) {
        sampler.emplace(solver, probe::probed_piers(scene), run.run_dir / rundir::kSeriesFile,
                        *resume->sampler);
      } else {
        sampler.emplace(solver, probe::probed_piers(scene), run.run_dir / rundir::kSeriesFile,
                        series_comments(run));
      }
    }
    // Every snapshot holds the fluid and the piers; the walls and floors are written once.
    std::vector<std::uint16_t> pier_groups;
    for (const scene::PierRegion& p : scene.piers) pier_groups.push_back(p.group);
    stages.begin("writing the fixed boundary and the first snapshot");
    if (resume) {
      snapshots.emplace(run.run_dir, simulation.output_interval_s, deposit_region(scene), solver,
                        pier_groups, resume->snapshots);
    } else {
      snapshots.emplace(run.run_dir, simulation.output_interval_s, deposit_region(scene), solver,
                        pier_groups);
      snapshots->write(solver);
    }
    stages.end();

    outcome.status = RunStatus::complete;
    try {
      while (solver.time() < simulation.duration_s) {
        if (stop_requested()) {
          outcome.status = RunStatus::interrupted;
          break;
        }
        if (sampler) sampler->before_step();
        solver.step();
        if (sampler) sampler->after_step();
        if (snapshots->due(solver.time())) {
          snapshots->write(solver);
          if (sampler) sampler->flush();
          report::write_json_file(outcome.summary_path, summary(false, ""));
        }
        progress.update(solver);
        if (control.observer) control.observer(solver);
        if (checkpoint_due()) write_run_checkpoint();
      }
    } catch (const sph::SolveError& e) {
      // The solve stopped before the step changed anything: the state is the start of the
      // step, which a checkpoint keeps (docs/stability.md).
      outcome.status = RunStatus::unstable;
      outcome.error = e.what();
      write_run_checkpoint();
    } catch (const sph::InstabilityError& e) {
      outcome.status = RunStatus::unstable;
      outcome.error = e.what();
    }
    progress.finish(solver);
    if (outcome.status == RunStatus::complete && !(snapshots->last_time_s() == solver.time())) {
      snapshots->write(solver);
    }
    if (outcome.status == RunStatus::interrupted) write_run_checkpoint();
    if (sampler) sampler->commit();
    const bool complete = outcome.status == RunStatus::complete;
    report::write_json_file(
        outcome.summary_path,
        summary(complete, complete                                   ? ""
                          : outcome.status == RunStatus::interrupted ? "interrupted"
                                                                     : "instability"));
    if (complete) fs::remove(run.run_dir / rundir::kCheckpointFile);
  } catch (const std::exception& e) {
    outcome.status = RunStatus::failed;
    outcome.error = e.what();
    try {
      report::write_json_file(outcome.summary_path, summary(false, "error"));
    } catch (const std::exception& again) {
      outcome.error += fmt::format(" (and summary.json could not be written: {})", again.what());
    }
  }
  // A completed run ends with its assessment (summary.json keys and the reports).
  if (outcome.status == RunStatus::complete && !scene.piers.empty()) {
    try {
      const assess::Assessment a = assess_directory(run.run_dir, control.out);
      outcome.verdict = a.verdict.outcome;
      outcome.verdict_why = a.verdict.why;
    } catch (const std::exception& e) {
      outcome.status = RunStatus::failed;
      outcome.error = fmt::format("the run completed but its assessment failed: {}", e.what());
      // No report may stand for this run: one of an earlier assessment (before a --resume) or a
      // half-made one. The summary goes back to the run's own keys, with the error.
      try {
        rundir::remove_reports(run.run_dir);
        report::write_json_file(outcome.summary_path, summary(true, "error"));
      } catch (const std::exception& again) {
        outcome.error +=
            fmt::format(" (and summary.json could not be rewritten: {})", again.what());
      }
    }
  }
  outcome.steps = solver.steps();
  outcome.sim_time_s = solver.time();
  outcome.wall_time_s = wall_time_s();
  return outcome;
}

RunOutcome run_site(const RunRequest& request, const RunControl& control) {
  return execute_run(prepare_run(request), control);
}

}  // namespace pierflow::driver
