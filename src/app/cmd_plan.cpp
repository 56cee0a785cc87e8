// `pierflow plan SITE.yaml` (docs/accuracy.md): what each resolution preset of a site costs, from
// scenes built for real and a throughput model calibrated on this machine.
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <fmt/ostream.h>

#include "pierflow/driver/guards.hpp"
#include "pierflow/driver/progress.hpp"
#include "pierflow/driver/run.hpp"
#include "pierflow/site/resolution.hpp"
#include "pierflow/study/calibration.hpp"
#include "pierflow/study/plan.hpp"
#include "subcommand.hpp"

namespace pierflow::app {

namespace {

// Scenes with more fluid than this are not built by the plan: their counts and step are scaled
// from the finest row that was built (fluid as dx^-3, boundary as dx^-2, the step as dx).
constexpr double kMaxPlannedFluid = 2e6;

struct PlanOptions {
  std::string site_file;
  int threads = 0;
  std::optional<double> duration_s;
  std::optional<site::TurbulenceClosure> closure;
  std::optional<double> artificial_viscosity_alpha;
  bool calibrate = false;
  long calibration_steps = CalibrationOptions{}.timed_steps;
};

// The message of an error on one line: its lines joined by "; ".
std::string one_line(std::string text) {
  std::string out;
  std::size_t at = 0;
  for (std::size_t nl; (nl = text.find('\n', at)) != std::string::npos; at = nl + 1) {
    std::string_view line(text.data() + at, nl - at);
    while (!line.empty() && line.front() == ' ') line.remove_prefix(1);
    out += std::string(line) + (line.ends_with(':') ? " " : "; ");
  }
  return out + text.substr(at);
}

std::string mib(std::size_t bytes) {
  const double m = static_cast<double>(bytes) / (1024.0 * 1024.0);
  return m < 1024.0 ? fmt::format("{:.0f} MiB", m) : fmt::format("{:.1f} GiB", m / 1024.0);
}

// The model for `scheme`: stored, or measured now (and stored) when there is none or when asked.
class ModelSource {
 public:
  ModelSource(const PlanOptions& options, int threads)
      : options_(options), machine_(this_machine(threads)), store_(calibration_store_path()) {
    try {
      stored_ = load_calibrations(store_);
    } catch (const std::exception& e) {
      fmt::print(std::cerr, "pierflow: warning: {}; it is measured again\n", e.what());
    }
  }

  ThroughputModel model_for(const PreparedRun& run, const std::string& scheme) {
    if (const auto it = measured_.find(scheme); it != measured_.end()) return it->second;
    std::optional<Calibration> c;
    if (!options_.calibrate) c = find_calibration(stored_, machine_, scheme);
    if (c) {
      fmt::print("throughput: calibration of {} for {}, threads: {}\n", c->measured_utc, scheme,
                 machine_.threads);
    } else {
      fmt::print("throughput: calibrating {} on {}, threads: {}\n", scheme, machine_.cpu,
                 machine_.threads);
      CalibrationOptions co;
      co.timed_steps = options_.calibration_steps;
      // The calibration scenes take the run's closure and artificial viscosity as decided for
      // its scene, so that they time its scheme.
      scene::SceneOptions scene_options = run_scene_options(run.request);
      scene_options.closure = run.scene.settings.smagorinsky_cs > 0.0
                                  ? site::TurbulenceClosure::on
                                  : site::TurbulenceClosure::off;
      scene_options.artificial_viscosity_alpha = run.scene.settings.artificial_viscosity_alpha;
      c = calibrate(machine_, run.material, run.site.simulation, scene_options, co, &std::cout);
      try {
        save_calibration(store_, *c);
        fmt::print("  stored in {}\n", store_.string());
      } catch (const std::exception& e) {
        fmt::print(std::cerr, "pierflow: warning: calibration not stored: {}\n", e.what());
      }
    }
    fmt::print("  {:.3g} s per fluid particle-step, {:.3g} s per boundary particle-step\n",
               c->model.fluid_s, c->model.boundary_s);
    if (c->cpu_share() < kBusyCpuShare) {
      fmt::print(
          "  note: the machine was busy while calibrating (the scenes had {:.0f} % of the "
          "processors they asked for); {}; calibrate again on a quieter machine (--calibrate)\n",
          100.0 * c->cpu_share(),
          machine_.threads == 1
              ? "the fit uses processor time, which that hardly changes"
              : "with several threads that is no measure of an idle machine (a thread waiting "
                "for a descheduled one spins and counts), and the estimates are too high");
    }
    measured_[scheme] = c->model;
    return c->model;
  }

 private:
  const PlanOptions& options_;
  MachineKey machine_;
  std::filesystem::path store_;
  std::vector<Calibration> stored_;
  std::map<std::string, ThroughputModel> measured_;
};

RunPlan scaled_plan(const RunPlan& from, double dx_m, const std::string& label,
                    const std::optional<ThroughputModel>& model) {
  const double r = from.dx_m / dx_m;
  RunPlan p = from;
  p.label = label;
  p.dx_m = dx_m;
  p.fluid = static_cast<std::size_t>(std::llround(static_cast<double>(from.fluid) * r * r * r));
  p.boundary = static_cast<std::size_t>(std::llround(static_cast<double>(from.boundary) * r * r));
  const double per_particle =
      static_cast<double>(from.memory_bytes) /
      static_cast<double>(std::max<std::size_t>(1, from.fluid + from.boundary));
  p.memory_bytes =
      static_cast<std::size_t>(per_particle * static_cast<double>(p.fluid + p.boundary));
  p.dt_estimate_s = from.dt_estimate_s / r;
  p.steps = std::ceil(kMeanStepFactor * p.duration_s / p.dt_estimate_s);
  if (model) p.wall_time_s = p.steps * model->step_s(p.fluid, p.boundary);
  // What is written: the fluid of each snapshot as dx^-3, the piers' particles, the walls and
  // floors and the plan grids' cells as dx^-2; the series as the finest built row's (its rows do
  // not change, its face-pressure bands grow as dx^-1 but are a few columns).
  DiskEstimate& d = p.disk;
  const auto times = [](std::size_t n, double f) {
    return static_cast<std::size_t>(std::llround(static_cast<double>(n) * f));
  };
  const std::size_t pier_particles = from.disk.snapshot_particles - from.fluid;
  d.snapshot_particles = p.fluid + times(pier_particles, r * r);
  d.boundary_particles = times(from.disk.boundary_particles, r * r);
  d.deposit_cells = times(from.disk.deposit_cells, r * r);
  d.particles = p.fluid + p.boundary;
  return p;
}

int run_plan(const PlanOptions& options) {
  if (options.threads > 0) omp_set_num_threads(options.threads);
  const int threads = omp_get_max_threads();
  RunRequest base;
  base.site_file = options.site_file;
  base.duration_s = options.duration_s;
  base.closure = options.closure;
  base.artificial_viscosity_alpha = options.artificial_viscosity_alpha;
  base.threads = options.threads;
  const PreparedRun own = prepare_run(base);
  fmt::print("pierflow plan: site {} ({}), {:g} s of flow, threads: {}\n", own.site.name,
             options.site_file, own.site.simulation.duration_s, threads);

  // The site's own spacing when it is not a preset's, then the presets, coarse to fine.
  std::vector<RunRequest> requests;
  if (!own.site.simulation.dx_from_preset) requests.push_back(base);
  for (std::size_t k = 0; k < site::kPresetNames.size(); ++k) {
    RunRequest r = base;
    r.preset = static_cast<site::Preset>(k);
    requests.push_back(r);
  }
  std::sort(requests.begin(), requests.end(), [&](const RunRequest& a, const RunRequest& b) {
    auto dx = [&](const RunRequest& r) {
      return r.preset ? site::kPresetSpacing_m[static_cast<std::size_t>(*r.preset)]
                      : own.site.simulation.dx_m;
    };
    return dx(a) > dx(b);
  });

  ModelSource models(options, threads);
  const double volume = site::released_volume_m3(own.site);
  std::vector<RunPlan> plans;
  std::vector<bool> scaled;
  // per row: why `pierflow run` refuses it (guards.hpp and the scene and solver's own checks),
  // and why it would need --yes; empty when not
  std::vector<std::string> refused, confirm;
  std::optional<RunPlan> finest_built;
  std::optional<ThroughputModel> model;
  for (const RunRequest& r : requests) {
    const double dx = r.preset ? site::kPresetSpacing_m[static_cast<std::size_t>(*r.preset)]
                               : own.site.simulation.dx_m;
    const std::string label =
        r.preset ? std::string(site::to_string(*r.preset)) : own.resolution_label;
    auto refuse = [&](std::string why) {
      RunPlan p;
      p.label = label;
      p.dx_m = dx;
      plans.push_back(p);
      scaled.push_back(false);
      refused.push_back(std::move(why));
      confirm.emplace_back();
    };
    // The run's own guard first, for rows built and scaled alike.
    if (const std::optional<Refusal> refusal = spacing_refusal(r, requested_site(r))) {
      refuse(refusal->summary());
      continue;
    }
    std::optional<RunPlan> p;
    if (volume / (dx * dx * dx) > kMaxPlannedFluid && finest_built) {
      p = scaled_plan(*finest_built, dx, label, model);
      scaled.push_back(true);
    } else {
      std::optional<PreparedRun> prepared;
      try {
        prepared.emplace(prepare_run(r));
      } catch (const InputError& e) {
        if (!r.preset) throw;  // the site's own spacing was checked with the site
        refuse(one_line(e.what()));
        continue;
      }
      std::optional<sph::Solver> solver;
      try {
        solver.emplace(prepared->scene.settings, prepared->scene.particles);
      } catch (const std::invalid_argument& e) {
        refuse(fmt::format("the solver rejects the scene: {}", e.what()));
        continue;
      }
      model = models.model_for(*prepared, scheme_key(solver->settings()));
      p = plan_run(prepared->scene, *solver, prepared->site.simulation.duration_s,
                   prepared->site.simulation.output_interval_s, model);
      p->label = label;
      finest_built = p;
      scaled.push_back(false);
    }
    confirm.push_back(confirmation_reason(*p, threads).value_or(""));
    plans.push_back(std::move(*p));
    refused.emplace_back();
  }

  fmt::print("\n{:<10} {:>8} {:>11} {:>11} {:>10} {:>10} {:>10} {:>12} {:>9}\n", "resolution",
             "dx_m", "fluid", "boundary", "memory", "dt_s", "steps", "wall time", "disk");
  for (std::size_t k = 0; k < plans.size(); ++k) {
    const RunPlan& p = plans[k];
    if (!refused[k].empty()) {
      fmt::print("{:<10} {:>8g}  refused: {}\n", p.label, p.dx_m, refused[k]);
      continue;
    }
    std::string notes = scaled[k] ? "  (scaled, not built)" : "";
    if (!confirm[k].empty()) notes += fmt::format("  needs --yes: {}", confirm[k]);
    fmt::print("{:<10} {:>8g} {:>11} {:>11} {:>10} {:>10.3g} {:>10.0f} {:>12} {:>9}{}\n", p.label,
               p.dx_m, p.fluid, p.boundary, mib(p.memory_bytes), p.dt_estimate_s, p.steps,
               p.wall_time_s ? format_duration(*p.wall_time_s) : std::string("-"),
               disk_size(p.disk.total_bytes()), notes);
  }
  fmt::print(
      "\nsteps = {:g} x duration / dt at rest; wall time = steps x (a_f fluid + a_b boundary), "
      "with the threads above on an otherwise idle machine; disk = what the run directory will "
      "hold (docs/accuracy.md); a run of more than {:g} h or {} starts only with --yes "
      "(docs/running.md)\n",
      kMeanStepFactor, kConfirmWallTime_s / 3600.0, disk_size(kConfirmDisk_bytes));
  return kExitOk;
}

}  // namespace

Subcommand register_plan_command(CLI::App& cli) {
  auto options = std::make_shared<PlanOptions>();
  auto duration = std::make_shared<double>(0.0);
  auto alpha = std::make_shared<double>(0.0);
  auto closure = std::make_shared<std::string>();
  CLI::App* plan = cli.add_subcommand(
      "plan", "particles, memory, steps and estimated wall time of every resolution preset");
  plan->add_option("SITE", options->site_file, "site file (YAML, docs/site-format.md)")->required();
  plan->add_option("--threads", options->threads, "OpenMP threads the runs would use")
      ->check(positive());
  CLI::Option* duration_option =
      plan->add_option("--duration", *duration, "simulated time, s; overrides the site's")
          ->check(positive());
  CLI::Option* closure_option =
      plan->add_option("--closure", *closure,
                       "turbulence closure: auto, on or off; overrides the site's")
          ->check(CLI::IsMember({"auto", "on", "off"}));
  CLI::Option* alpha_option =
      plan->add_option("--artificial-viscosity", *alpha,
                       "Monaghan alpha in [0, 1], 0 = off; overrides the site's")
          ->check(in_range(0.0, 1.0));
  plan->add_flag("--calibrate", options->calibrate,
                 "measure the throughput of this machine again (else the stored calibration)");
  plan->add_option("--calibration-steps", options->calibration_steps,
                   "timed steps per calibration scene")
      ->check(positive());
  return {plan, [=] {
            if (*duration_option) options->duration_s = *duration;
            if (*alpha_option) options->artificial_viscosity_alpha = *alpha;
            return run_guarded([&] {
              if (*closure_option) options->closure = parse_closure(*closure, "--closure");
              return run_plan(*options);
            });
          }};
}

}  // namespace pierflow::app
