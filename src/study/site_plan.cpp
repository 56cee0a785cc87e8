#include "pierflow/study/site_plan.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <string>
#include <string_view>
#include <vector>

#include <fmt/format.h>
#include <fmt/ostream.h>

#include "pierflow/driver/guards.hpp"
#include "pierflow/driver/progress.hpp"
#include "pierflow/driver/run.hpp"
#include "pierflow/site/resolution.hpp"
#include "pierflow/study/plan.hpp"

namespace pierflow::study {

namespace {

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
  ModelSource(const PlanRequest& request, int threads, std::ostream& out, std::ostream& err)
      : request_(request),
        out_(out),
        err_(err),
        machine_(this_machine(threads)),
        store_(calibration_store_path()) {
    try {
      stored_ = load_calibrations(store_);
    } catch (const std::exception& e) {
      fmt::print(err_, "pierflow: warning: {}; it is measured again\n", e.what());
    }
  }

  ThroughputModel model_for(const driver::PreparedRun& run, const std::string& scheme) {
    if (const auto it = measured_.find(scheme); it != measured_.end()) return it->second;
    std::optional<Calibration> c;
    if (!request_.calibrate) c = find_calibration(stored_, machine_, scheme);
    if (c) {
      fmt::print(out_, "throughput: calibration of {} for {}, threads: {}\n", c->measured_utc, scheme,
                 machine_.threads);
    } else {
      fmt::print(out_, "throughput: calibrating {} on {}, threads: {}\n", scheme, machine_.cpu,
                 machine_.threads);
      CalibrationOptions co;
      co.timed_steps = request_.calibration_steps;
      // The calibration scenes take the run's closure and artificial viscosity as decided for
      // its scene, so that they time its scheme.
      scene::SceneOptions scene_options = driver::run_scene_options(run.request);
      scene_options.closure = run.scene.settings.smagorinsky_cs > 0.0
                                  ? site::TurbulenceClosure::on
                                  : site::TurbulenceClosure::off;
      scene_options.artificial_viscosity_alpha = run.scene.settings.artificial_viscosity_alpha;
      c = calibrate(machine_, run.material, run.site.simulation, scene_options, co, &out_);
      try {
        save_calibration(store_, *c);
        fmt::print(out_, "  stored in {}\n", store_.string());
      } catch (const std::exception& e) {
        fmt::print(err_, "pierflow: warning: calibration not stored: {}\n", e.what());
      }
    }
    fmt::print(out_, "  {:.3g} s per fluid particle-step, {:.3g} s per boundary particle-step\n",
               c->model.fluid_s, c->model.boundary_s);
    if (c->cpu_share() < kBusyCpuShare) {
      fmt::print(
          out_,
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
  const PlanRequest& request_;
  std::ostream& out_;
  std::ostream& err_;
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

// One row of the table: the plan of a run, or why `pierflow run` refuses it.
struct PlanRow {
  RunPlan plan;
  bool scaled = false;  // scaled from the finest row built, not built
  // Why `pierflow run` refuses the row (guards.hpp and the scene and solver's own checks), and
  // why it would need --yes; empty when not.
  std::string refused, confirm;
};

double spacing_m(const driver::RunRequest& r, const driver::PreparedRun& own) {
  return r.preset ? site::kPresetSpacing_m[static_cast<std::size_t>(*r.preset)]
                  : own.site.simulation.dx_m;
}

// The site's own spacing when it is not a preset's, then the presets, coarse to fine.
std::vector<driver::RunRequest> plan_requests(const driver::RunRequest& base,
                                              const driver::PreparedRun& own) {
  std::vector<driver::RunRequest> requests;
  if (!own.site.simulation.dx_from_preset) requests.push_back(base);
  for (std::size_t k = 0; k < site::kPresetNames.size(); ++k) {
    driver::RunRequest r = base;
    r.preset = static_cast<site::Preset>(k);
    requests.push_back(r);
  }
  std::sort(requests.begin(), requests.end(),
            [&](const driver::RunRequest& a, const driver::RunRequest& b) {
              return spacing_m(a, own) > spacing_m(b, own);
            });
  return requests;
}

std::vector<PlanRow> plan_rows(const std::vector<driver::RunRequest>& requests,
                               const driver::PreparedRun& own, ModelSource& models, int threads) {
  const double volume = site::released_volume_m3(own.site);
  std::vector<PlanRow> rows;
  std::optional<RunPlan> finest_built;
  std::optional<ThroughputModel> model;
  for (const driver::RunRequest& r : requests) {
    const double dx = spacing_m(r, own);
    const std::string label =
        r.preset ? std::string(site::to_string(*r.preset)) : own.resolution_label;
    auto refuse = [&](std::string why) {
      PlanRow row;
      row.plan.label = label;
      row.plan.dx_m = dx;
      row.refused = std::move(why);
      rows.push_back(std::move(row));
    };
    // The run's own guard first, for rows built and scaled alike.
    if (const std::optional<driver::Refusal> refusal =
            driver::spacing_refusal(r, driver::requested_site(r))) {
      refuse(refusal->summary());
      continue;
    }
    PlanRow row;
    if (volume / (dx * dx * dx) > kMaxPlannedFluid && finest_built) {
      row.plan = scaled_plan(*finest_built, dx, label, model);
      row.scaled = true;
    } else {
      std::optional<driver::PreparedRun> prepared;
      try {
        prepared.emplace(driver::prepare_run(r));
      } catch (const driver::InputError& e) {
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
      row.plan = plan_run(prepared->scene, *solver, prepared->site.simulation.duration_s,
                          prepared->site.simulation.output_interval_s, model);
      row.plan.label = label;
      finest_built = row.plan;
    }
    row.confirm = driver::confirmation_reason(row.plan, threads).value_or("");
    rows.push_back(std::move(row));
  }
  return rows;
}

void print_plan_table(const std::vector<PlanRow>& rows, std::ostream& out) {
  fmt::print(out, "\n{:<10} {:>8} {:>11} {:>11} {:>10} {:>10} {:>10} {:>12} {:>9}\n",
             "resolution", "dx_m", "fluid", "boundary", "memory", "dt_s", "steps", "wall time",
             "disk");
  for (const PlanRow& row : rows) {
    const RunPlan& p = row.plan;
    if (!row.refused.empty()) {
      fmt::print(out, "{:<10} {:>8g}  refused: {}\n", p.label, p.dx_m, row.refused);
      continue;
    }
    std::string notes = row.scaled ? "  (scaled, not built)" : "";
    if (!row.confirm.empty()) notes += fmt::format("  needs --yes: {}", row.confirm);
    fmt::print(out, "{:<10} {:>8g} {:>11} {:>11} {:>10} {:>10.3g} {:>10.0f} {:>12} {:>9}{}\n",
               p.label, p.dx_m, p.fluid, p.boundary, mib(p.memory_bytes), p.dt_estimate_s,
               p.steps, p.wall_time_s ? driver::format_duration(*p.wall_time_s) : std::string("-"),
               driver::disk_size(p.disk.total_bytes()), notes);
  }
  fmt::print(
      out,
      "\nsteps = {:g} x duration / dt at rest; wall time = steps x (a_f fluid + a_b boundary), "
      "with the threads above on an otherwise idle machine; disk = what the run directory will "
      "hold (docs/accuracy.md); a run of more than {:g} h or {} starts only with --yes "
      "(docs/running.md)\n",
      kMeanStepFactor, driver::kConfirmWallTime_s / 3600.0,
      driver::disk_size(driver::kConfirmDisk_bytes));
}

}  // namespace

int run_plan(const PlanRequest& request, std::ostream& out, std::ostream& err) {
  if (request.threads > 0) omp_set_num_threads(request.threads);
  const int threads = omp_get_max_threads();
  driver::RunRequest base;
  base.site_file = request.site_file;
  base.duration_s = request.duration_s;
  base.closure = request.closure;
  base.artificial_viscosity_alpha = request.artificial_viscosity_alpha;
  base.threads = request.threads;
  const driver::PreparedRun own = driver::prepare_run(base);
  fmt::print(out, "pierflow plan: site {} ({}), {:g} s of flow, threads: {}\n", own.site.name,
             request.site_file.string(), own.site.simulation.duration_s, threads);
  ModelSource models(request, threads, out, err);
  print_plan_table(plan_rows(plan_requests(base, own), own, models, threads), out);
  return driver::kExitOk;
}

}  // namespace pierflow::study
