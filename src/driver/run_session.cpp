// execute_run() (run.hpp): a run's session as the steps it takes (docs/running.md): the solver
// started or resumed, the plan printed and guarded, the run directory opened, the inputs and the
// probes, the steps with their snapshots and checkpoints, the finish with the summary, and the
// assessment of a completed run.
#include <fmt/format.h>
#include <fmt/ostream.h>
#include <fmt/ranges.h>
#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <optional>
#include <sstream>
#include <utility>

#include <nlohmann/json.hpp>

#include "pierflow/driver/assess_dir.hpp"
#include "pierflow/driver/checkpoint.hpp"
#include "pierflow/driver/documents.hpp"
#include "pierflow/driver/guards.hpp"
#include "pierflow/driver/progress.hpp"
#include "pierflow/driver/run.hpp"
#include "pierflow/probe/deposit.hpp"
#include "pierflow/probe/pier_sampler.hpp"
#include "pierflow/probe/snapshot_writer.hpp"
#include "pierflow/report/atomic_file.hpp"
#include "pierflow/report/json.hpp"
#include "pierflow/rundir/layout.hpp"
#include "pierflow/rundir/run_dir.hpp"
#include "pierflow/rundir/run_dir_lock.hpp"
#include "pierflow/scene/pier.hpp"
#include "pierflow/sph/solver.hpp"
#include "pierflow/study/calibration.hpp"
#include "pierflow/study/plan.hpp"
#include "pierflow/version.hpp"

namespace pierflow::driver {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

// Copies a terrain scene's elevation model and its side files (the files beside it whose names
// start with its stem and a dot: .prj, .aux.xml, .tfw, ...) into `dir`, where the run directory's
// site.yaml finds it (site.hpp load_site).
void copy_elevation_model(const fs::path& model, const fs::path& dir) {
  fs::create_directories(dir);
  const std::string stem = model.stem().string() + ".";
  const fs::path from = model.parent_path().empty() ? fs::path(".") : model.parent_path();
  for (const fs::directory_entry& e : fs::directory_iterator(from)) {
    const std::string name = e.path().filename().string();
    if (e.is_regular_file() && (name == model.filename().string() || name.starts_with(stem))) {
      fs::copy_file(e.path(), dir / name, fs::copy_options::overwrite_existing);
    }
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
  fmt::print(out, "mapping: {}\n", material::mapping_text(m));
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
  if (const auto* t = std::get_if<site::TerrainScene>(&run.site.scene)) {
    const terrain::Raster& m = *t->raster;
    fmt::print(out,
               "terrain: {} ({}; {}, {:g} x {:g} m cells); window x {:.2f}..{:.2f} m, y "
               "{:.2f}..{:.2f} m, lowest ground {:.2f} m; output frame: map coordinates less "
               "({:.2f}, {:.2f}) m (docs/terrain.md)\n",
               t->elevation_model_path.string(), m.crs.empty() ? "no CRS, metres assumed" : m.crs,
               m.horizontal_unit.empty() ? "metre" : m.horizontal_unit, m.cell_x_m, m.cell_y_m,
               t->window.x_min_m, t->window.x_max_m, t->window.y_min_m, t->window.y_max_m,
               scene.floor_z_m, scene.map_origin_m[0], scene.map_origin_m[1]);
  }
  if (const sph::InletSettings& in = s.inlet; in.enabled()) {
    const sph::InletLayer peak =
        in.layer_for(std::max_element(in.discharge.begin(), in.discharge.end(),
                                      [](const auto& a, const auto& b) { return a[1] < b[1]; })
                         ->at(1),
                     s.dx_m);
    fmt::print(out,
               "inflow: {:g} m^3 over {:g} s through a section of {} points ({} fluid particles "
               "in reserve); at the peak {:.3g} m deep at {:.3g} m/s (docs/terrain.md)\n",
               in.total_volume_m3(), in.discharge.back()[0], in.points.size(),
               in.reserve_count(s.dx_m), peak.depth_m, peak.velocity_m_s);
  }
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

// parameters.json: the site, the material, the solver settings, the scene, the effects and what
// the probes and snapshots record (docs/output-format.md).
json parameters_json(const PreparedRun& run) {
  const scene::Scene& scene = run.scene;
  const site::Simulation& simulation = run.site.simulation;
  return {{"pierflow", build_json()},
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
            {"deposit_cell_m", probe::kDepositCellOverDx * scene.settings.dx_m}}}};
}

// One session of a run, a new run or one resumed from its checkpoint: execute_run() as the steps
// it takes, each one job. The members are the locals those steps share, declared in the order
// they come into being, so that they end in the reverse order (the probes before the lock).
class RunSession {
 public:
  RunSession(const PreparedRun& run, const RunControl& control)
      : run_(run),
        control_(control),
        scene_(run.scene),
        simulation_(run.site.simulation),
        resume_(run.checkpoint.get()),
        threads_(use_threads(run.request.threads)),
        // On a terminal, the set-up of a large scene shows what it is doing (progress.hpp).
        stages_(control.progress_style == ProgressStyle::terminal ? control.progress : nullptr),
        checkpoint_interval_s_(
            60.0 * run.request.checkpoint_interval_min.value_or(kDefaultCheckpointInterval_min)),
        next_checkpoint_s_(checkpoint_interval_s_) {}

  // Builds the solver and, for a resumed run, restores the checkpoint's state into it. Throws
  // InputError for a scene the solver rejects or a checkpoint that does not fit.
  void start_solver();
  // Prints the plan of what is left of the run, and refuses a long or large new run that is not
  // confirmed (InputError).
  void check_plan();
  // Locks the run directory and makes it ready: cleaned of what came after the checkpoint for a
  // resumed run, emptied of a previous run (or made) for a new one. Throws InputError when it
  // cannot be used.
  void open_run_dir();
  // From here on every outcome is returned, with summary.json saying how the run ended: the
  // outputs opened, the steps to the end, the finish and the assessment of a completed run.
  RunOutcome run();

 private:
  static int use_threads(int threads) {
    if (threads > 0) omp_set_num_threads(threads);
    return omp_get_max_threads();
  }
  double wall_time_s() const {
    return earlier_wall_s_ + std::chrono::duration<double>(Clock::now() - start_).count();
  }
  bool stop_requested() const {
    return control_.stop_signal && control_.stop_signal->load(std::memory_order_relaxed) != 0;
  }
  bool checkpoint_due() const {
    return checkpoint_interval_s_ > 0.0 &&
           std::chrono::duration<double>(Clock::now() - last_checkpoint_).count() >=
               next_checkpoint_s_;
  }

  // Writes site.yaml and parameters.json (a new run only: a resumed run keeps its first
  // session's), then the summary of a running run.
  void write_inputs();
  // The pier sampler (for a scene with piers) and the snapshot writer, continued from the
  // checkpoint or new, with the first snapshot.
  void open_probes();
  // Steps until the duration is reached, a stop is asked for or the solver stops the run;
  // sets the outcome's status (and error).
  void step_to_end();
  // One step with its probes, and the snapshot and checkpoint that come due after it.
  void step();
  // A checkpoint between two steps: the series on disk first, then the state that points into
  // it.
  void save_checkpoint();
  // The last snapshot of a completed run, the checkpoint of an interrupted one, the series
  // committed and the final summary; a completed run's checkpoint is removed.
  void finish();
  // A completed run ends with its assessment (summary.json keys and the reports).
  void assess_run();
  // summary.json; `stopped`: empty while running or when complete, else how the run ended.
  json summary(bool complete, const char* stopped) const;
  void write_summary(bool complete, const char* stopped) const {
    report::write_json_file(outcome_.summary_path, summary(complete, stopped));
  }

  using Clock = std::chrono::steady_clock;
  const PreparedRun& run_;
  const RunControl& control_;
  const scene::Scene& scene_;
  const site::Simulation& simulation_;
  const RunCheckpoint* resume_;
  const int threads_;
  StageProgress stages_;
  std::optional<sph::Solver> solver_;
  std::optional<rundir::RunDirLock> lock_;  // held to the end, the final assessment included
  RunOutcome outcome_;
  Clock::time_point start_;
  double earlier_wall_s_ = 0.0;  // of the sessions before this one
  std::optional<probe::PierSampler> sampler_;
  std::optional<probe::SnapshotWriter> snapshots_;
  std::optional<ProgressReporter> progress_;
  const double checkpoint_interval_s_;
  double next_checkpoint_s_;  // the interval, lengthened for a checkpoint slow to write
  Clock::time_point last_checkpoint_;
};

void RunSession::start_solver() {
  try {
    stages_.begin(fmt::format("setting up the solver ({} particles)", scene_.particles.size()));
    solver_.emplace(scene_.settings, scene_.particles);
    stages_.end();
  } catch (const std::invalid_argument& e) {
    throw InputError(fmt::format("{}: the solver rejects the scene: {}",
                                 run_.request.site_file.string(), e.what()));
  }
  if (!resume_) return;
  const fs::path checkpoint_file = run_.run_dir / rundir::kCheckpointFile;
  std::istringstream state(resume_->solver_state);
  try {
    solver_->load_state(state);
  } catch (const std::runtime_error& e) {
    throw InputError(fmt::format("{}: {}", checkpoint_file.string(), e.what()));
  }
  if (resume_->sampler.has_value() == scene_.piers.empty()) {
    throw InputError(fmt::format("{}: the checkpoint's pier series does not fit the site",
                                 checkpoint_file.string()));
  }
}

void RunSession::check_plan() {
  const std::optional<study::Calibration> calibration =
      study::stored_calibration(solver_->settings(), threads_);
  const study::RunPlan plan = remaining_plan(run_, *solver_, calibration);
  if (control_.out) print_plan(*control_.out, run_, *solver_, threads_, plan, calibration);
  // A long or large run starts only when confirmed; a resumed one was when it started.
  if (const std::optional<std::string> why = confirmation_reason(plan, threads_);
      why && !resume_ && !run_.request.confirmed) {
    throw InputError(confirmation_error(run_, *why));
  }
}

void RunSession::open_run_dir() {
  const fs::path& dir = run_.run_dir;
  try {
    // An existing directory is locked before anything in it changes; a new one once made.
    if (fs::is_directory(dir)) lock_.emplace(dir);
    if (resume_ && !fs::exists(dir / rundir::kCheckpointFile)) {
      // the run that held the directory completed (and removed its checkpoint) meanwhile
      throw InputError(fmt::format("{}: the run is complete; nothing to resume", dir.string()));
    }
    if (resume_) {
      if (control_.out) {
        fmt::print(*control_.out, "resuming at t = {:g} s (step {}) from {}\n", solver_->time(),
                   solver_->steps(), (dir / rundir::kCheckpointFile).string());
      }
      rundir::clean_for_resume(dir, resume_->snapshots.written.size());
    } else {
      rundir::prepare_for_new_run(dir, run_.request.force, control_.out);
    }
    if (!lock_) lock_.emplace(dir);
  } catch (const fs::filesystem_error& e) {
    throw InputError(
        fmt::format("{}: cannot prepare the run directory: {}", dir.string(), e.code().message()));
  }
}

RunOutcome RunSession::run() {
  outcome_.run_dir = run_.run_dir;
  outcome_.summary_path = run_.run_dir / rundir::kSummaryFile;
  start_ = Clock::now();
  earlier_wall_s_ = resume_ ? resume_->wall_time_s : 0.0;
  progress_.emplace(control_.progress, control_.progress_style, simulation_.duration_s,
                    solver_->time(), solver_->steps());
  last_checkpoint_ = start_;
  try {
    write_inputs();
    open_probes();
    step_to_end();
    finish();
  } catch (const std::exception& e) {
    outcome_.status = RunStatus::failed;
    outcome_.error = e.what();
    try {
      write_summary(false, "error");
    } catch (const std::exception& again) {
      outcome_.error += fmt::format(" (and summary.json could not be written: {})", again.what());
    }
  }
  if (outcome_.status == RunStatus::complete && !scene_.piers.empty()) assess_run();
  outcome_.steps = solver_->steps();
  outcome_.sim_time_s = solver_->time();
  outcome_.wall_time_s = wall_time_s();
  // (a completed run, assessed or not, has removed its checkpoint)
  const bool resumable =
      outcome_.status == RunStatus::interrupted || outcome_.status == RunStatus::failed;
  if (resumable && fs::exists(run_.run_dir / rundir::kCheckpointFile)) {
    outcome_.resume_command = resume_command(run_.run_dir);
  }
  return outcome_;
}

void RunSession::write_inputs() {
  if (!resume_) {
    if (const auto* t = std::get_if<site::TerrainScene>(&run_.site.scene)) {
      copy_elevation_model(t->elevation_model_path, run_.run_dir / rundir::kElevationModelDir);
    }
    report::write_file_atomic(run_.run_dir / rundir::kSiteFile, run_.site_text);
    report::write_json_file(run_.run_dir / rundir::kParametersFile, parameters_json(run_));
  }
  write_summary(false, "");
}

void RunSession::open_probes() {
  sph::Solver& solver = *solver_;
  if (!scene_.piers.empty()) {
    const fs::path series = run_.run_dir / rundir::kSeriesFile;
    if (resume_) {
      sampler_.emplace(solver, probe::probed_piers(scene_), series, *resume_->sampler);
    } else {
      sampler_.emplace(solver, probe::probed_piers(scene_), series, series_comments(run_));
    }
  }
  // Every snapshot holds the fluid and the piers; the walls and floors are written once.
  std::vector<std::uint16_t> pier_groups;
  for (const scene::PierRegion& p : scene_.piers) pier_groups.push_back(p.group);
  stages_.begin("writing the fixed boundary and the first snapshot");
  if (resume_) {
    snapshots_.emplace(run_.run_dir, simulation_.output_interval_s, deposit_region(scene_), solver,
                       pier_groups, resume_->snapshots);
  } else {
    snapshots_.emplace(run_.run_dir, simulation_.output_interval_s, deposit_region(scene_), solver,
                       pier_groups);
    snapshots_->write(solver);
  }
  stages_.end();
}

void RunSession::step_to_end() {
  outcome_.status = RunStatus::complete;
  try {
    while (solver_->time() < simulation_.duration_s) {
      if (stop_requested()) {
        outcome_.status = RunStatus::interrupted;
        break;
      }
      step();
    }
  } catch (const sph::SolveError& e) {
    // The solve stopped before the step changed anything: the state is the start of the
    // step, which a checkpoint keeps (docs/stability.md).
    outcome_.status = RunStatus::unstable;
    outcome_.error = e.what();
    save_checkpoint();
  } catch (const sph::InstabilityError& e) {
    outcome_.status = RunStatus::unstable;
    outcome_.error = e.what();
    // Without artificial viscosity nothing but the material damps two particles closing at
    // speed; in a low-viscous flow the spray of a splash is where that happens (docs/stability.md).
    if (solver_->settings().artificial_viscosity_alpha <= 0.0) {
      outcome_.error +=
          "; without artificial viscosity a spray of fast, sparse particles (the splash of a "
          "low-viscous flow) can do this: pierflow run --artificial-viscosity 0.01 damps it "
          "(docs/stability.md)";
    }
  }
}

void RunSession::step() {
  sph::Solver& solver = *solver_;
  if (sampler_) sampler_->before_step();
  solver.step();
  if (sampler_) sampler_->after_step();
  if (snapshots_->due(solver.time())) {
    snapshots_->write(solver);
    if (sampler_) sampler_->flush();
    write_summary(false, "");
  }
  progress_->update(solver);
  if (control_.observer) control_.observer(solver);
  if (checkpoint_due()) save_checkpoint();
}

void RunSession::save_checkpoint() {
  const Clock::time_point began = Clock::now();
  if (sampler_) sampler_->sync();
  RunCheckpoint c;
  c.request = run_.request;
  c.request.out_dir.reset();
  c.request.checkpoint_interval_min.reset();
  c.steps = solver_->steps();
  c.time_s = solver_->time();
  c.wall_time_s = wall_time_s();
  if (sampler_) c.sampler = sampler_->state();
  c.snapshots = snapshots_->state();
  std::ostringstream state;
  solver_->save_state(state);
  c.solver_state = std::move(state).str();
  write_checkpoint(run_.run_dir, c);
  last_checkpoint_ = Clock::now();
  const double written_s = std::chrono::duration<double>(last_checkpoint_ - began).count();
  next_checkpoint_s_ = std::max(checkpoint_interval_s_, kCheckpointCostFactor * written_s);
}

void RunSession::finish() {
  const sph::Solver& solver = *solver_;
  progress_->finish(solver);
  if (outcome_.status == RunStatus::complete && !(snapshots_->last_time_s() == solver.time())) {
    snapshots_->write(solver);
  }
  if (outcome_.status == RunStatus::interrupted) save_checkpoint();
  if (sampler_) sampler_->commit();
  const bool complete = outcome_.status == RunStatus::complete;
  write_summary(complete, complete                                    ? ""
                          : outcome_.status == RunStatus::interrupted ? "interrupted"
                                                                      : "instability");
  if (complete) fs::remove(run_.run_dir / rundir::kCheckpointFile);
}

void RunSession::assess_run() {
  try {
    const assess::Assessment a = assess_directory(run_.run_dir, control_.out, {}, &stages_);
    outcome_.verdict = a.verdict.outcome;
    outcome_.verdict_why = a.verdict.why;
  } catch (const std::exception& e) {
    outcome_.status = RunStatus::failed;
    outcome_.error = fmt::format("the run completed but its assessment failed: {}", e.what());
    // No report may stand for this run: one of an earlier assessment (before a --resume) or a
    // half-made one. The summary goes back to the run's own keys, with the error.
    try {
      rundir::remove_reports(run_.run_dir);
      write_summary(true, "error");
    } catch (const std::exception& again) {
      outcome_.error += fmt::format(" (and summary.json could not be rewritten: {})", again.what());
    }
  }
}

json RunSession::summary(bool complete, const char* stopped) const {
  const sph::Solver& solver = *solver_;
  json run_section = {
      {"dx_m", scene_.settings.dx_m},
      {"h_m", solver.smoothing_length()},
      {"c0_m_s", scene_.settings.c0_m_s},
      {"resolution", run_.resolution_label},
      {"particles_fluid", scene_.particles.count(sph::Kind::fluid)},
      {"particles_boundary", scene_.particles.count(sph::Kind::boundary)},
      {"particles_excluded", solver.excluded_count()},
      {"duration_s", simulation_.duration_s},
      {"dt_estimate_s", solver.dt_estimate()},
      {"steps", solver.steps()},
      {"sim_time_s", solver.time()},
      {"wall_time_s", wall_time_s()},
      {"threads", threads_},
      {"complete", complete},
  };
  if (const sph::Solver::ViscousStats& v = solver.viscous_stats(); v.solves > 0) {
    // the implicit viscous step in this session of the run (a resumed run counts anew)
    run_section["viscous_solve"] = {
        {"steps", v.solves},
        {"iterations", v.total_iterations},
        {"iterations_per_step",
         static_cast<double>(v.total_iterations) / static_cast<double>(v.solves)},
        {"iterations_max", v.max_iterations},
        {"tolerance_g", scene_.settings.implicit_tolerance},
    };
  }
  if (scene_.settings.inlet.enabled()) {
    // the mass balance of the inflow (docs/terrain.md): entered = in the domain + left, in
    // particles, exactly; the volume entered against the hydrograph's to this time
    const sph::InletStats in = solver.inlet_stats();
    const double v = std::pow(scene_.settings.dx_m, 3);
    const std::size_t in_domain = solver.particles().fluid_count - in.in_buffer;
    const std::size_t initial = scene_.particles.count(sph::Kind::fluid);
    const auto balance = static_cast<long long>(initial + in.entered) -
                         static_cast<long long>(in_domain + solver.excluded_count());
    run_section["inflow"] = {
        {"initial_particles", initial},
        {"entered_particles", in.entered},
        {"in_domain_particles", in_domain},
        {"left_particles", solver.excluded_count()},
        {"buffer_particles", in.in_buffer},
        {"reserve_particles", in.reserve_left},
        {"balance_particles", balance},
        {"entered_volume_m3", static_cast<double>(in.entered) * v},
        {"prescribed_volume_m3", in.prescribed_volume_m3},
        {"depth_m", in.depth_m},
        {"velocity_m_s", in.velocity_m_s},
    };
  }
  if (*stopped) run_section["stopped"] = stopped;
  if (!outcome_.error.empty()) run_section["error"] = outcome_.error;
  json outputs = {
      {"site", rundir::kSiteFile},
      {"parameters", rundir::kParametersFile},
      {"snapshots_pvd", rundir::kSnapshotsIndexFile},
      {"snapshots_boundary", snapshots_ && snapshots_->boundary_particles() > 0
                                 ? json(rundir::boundary_file().generic_string())
                                 : json(nullptr)},
      {"deposit_dir", rundir::kDepositDir},
      {"snapshots", snapshots_ ? snapshots_->count() : 0},
      {"series", nullptr},
  };
  if (sampler_) {
    outputs["series"] = {{"file", rundir::kSeriesFile},    {"format", probe::kSeriesFormat},
                         {"columns", sampler_->columns()}, {"rate_Hz", sampler_->rate_Hz()},
                         {"samples", sampler_->samples()}, {"piers", pier_loads_json(*sampler_)}};
  }
  return json{
      {"pierflow", build_json()},
      {"site",
       {{"name", run_.site.name},
        {"file", run_.request.site_file.string()},
        {"scene_type", site::kSceneTypeNames[static_cast<int>(run_.site.scene_type())]}}},
      {"material", material_json(run_.site.debris, run_.material)},
      {"run", run_section},
      {"effects", effects_json(scene_.effects)},
      {"piers", scene_json(scene_)["piers"]},
      {"outputs", outputs},
      {"pass_times_s", pass_times_json(solver.pass_times())},
  };
}

}  // namespace

RunOutcome execute_run(const PreparedRun& run, const RunControl& control) {
  RunSession session(run, control);
  session.start_solver();
  session.check_plan();
  session.open_run_dir();
  return session.run();
}

}  // namespace pierflow::driver
