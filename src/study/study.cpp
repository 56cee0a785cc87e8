#include "pierflow/study/study.hpp"

#include <algorithm>
#include <cmath>

#include <omp.h>

#include <fmt/format.h>
#include <fmt/ostream.h>

#include "pierflow/driver/guards.hpp"
#include "pierflow/driver/progress.hpp"
#include "pierflow/rundir/run_dir.hpp"
#include "pierflow/study/calibration.hpp"

namespace pierflow::study {

namespace fs = std::filesystem;

namespace {

std::string rung_label(const StudyRequest& study, const driver::RunRequest& rung) {
  std::string label = fmt::format("dx{:g}", *rung.dx_m);
  if (!study.kernels.empty()) label += fmt::format("-{}", site::to_string(*rung.kernel));
  if (!study.h_over_dx.empty()) label += fmt::format("-h{:g}", *rung.h_over_dx);
  if (!study.eta_max_Pa_s.empty()) label += fmt::format("-etamax{:g}", *rung.eta_max_Pa_s);
  if (!study.closures.empty()) label += fmt::format("-closure-{}", site::to_string(*rung.closure));
  if (!study.implicit_tolerance.empty()) label += fmt::format("-tol{:g}", *rung.implicit_tolerance);
  return label;
}

template <class T>
std::vector<std::optional<T>> or_unset(const std::vector<T>& values) {
  if (values.empty()) return {std::nullopt};
  return {values.begin(), values.end()};
}

bool is_study_dir(const fs::path& dir) {
  return fs::exists(dir / "study.csv") || fs::exists(dir / "study.md");
}

}  // namespace

const StudyRun* StudyTable::finest(const std::string& group, std::size_t f) const {
  const StudyRun* best = nullptr;
  for (const StudyRun& r : runs) {
    if (r.group != group || !r.complete || !r.figures[f] || !std::isfinite(*r.figures[f])) continue;
    if (!best || r.dx_m < best->dx_m) best = &r;
  }
  return best;
}

std::vector<std::string> StudyTable::groups() const {
  std::vector<std::string> out;
  for (const StudyRun& r : runs) {
    if (std::find(out.begin(), out.end(), r.group) == out.end()) out.push_back(r.group);
  }
  return out;
}

std::vector<StudyConvergence> StudyTable::convergence() const {
  std::vector<StudyConvergence> out;
  for (const std::string& g : groups()) {
    for (std::size_t f = 0; f < figures.size(); ++f) {
      StudyConvergence c;
      c.group = g;
      c.figure = f;
      std::vector<LadderPoint> points;
      const StudyRun* first = nullptr;  // of the points
      bool mixed_piers = false;         // the points' figures are of more than one pier
      for (const StudyRun& r : runs) {
        if (r.group == g && r.complete && r.figures[f] && std::isfinite(*r.figures[f])) {
          points.push_back({r.dx_m, *r.figures[f]});
          if (!first) first = &r;
          mixed_piers = mixed_piers || r.pier != first->pier;
        }
      }
      c.points = points.size();
      if (const StudyRun* fine = finest(g, f)) {
        c.finest_dx_m = fine->dx_m;
        c.finest_value = *fine->figures[f];
      }
      // figures of different piers (the governing pier changed with the spacing) are no sequence
      c.extrapolation =
          mixed_piers ? Extrapolation{ConvergenceStatus::mixed_piers, {}, {}} : richardson(points);
      out.push_back(c);
    }
  }
  return out;
}

std::optional<ErrorReference> error_reference(const StudyConvergence& c) {
  if (c.extrapolation.status == ConvergenceStatus::monotone && c.extrapolation.extrapolated) {
    return ErrorReference{*c.extrapolation.extrapolated, true};
  }
  if (c.finest_value) return ErrorReference{*c.finest_value, false};
  return std::nullopt;
}

std::vector<driver::RunRequest> study_rungs(const StudyRequest& study) {
  if (study.dx_m.size() < 2) {
    throw driver::InputError(
        fmt::format("--dx: a study needs at least 2 spacings, got {}", study.dx_m.size()));
  }
  std::vector<double> dx = study.dx_m;
  std::sort(dx.begin(), dx.end(), std::greater<>());
  for (std::size_t k = 0; k < dx.size(); ++k) {
    if (!(std::isfinite(dx[k]) && dx[k] > 0.0 && dx[k] <= 10.0)) {
      throw driver::InputError(fmt::format("--dx: every spacing must lie in (0, 10] m, got {:g}", dx[k]));
    }
    if (k > 0 && dx[k] == dx[k - 1]) {
      throw driver::InputError(fmt::format("--dx: the spacing {:g} m is given twice", dx[k]));
    }
  }
  auto unique = [](const auto& values, const char* option) {
    for (std::size_t i = 0; i < values.size(); ++i) {
      for (std::size_t j = 0; j < i; ++j) {
        if (values[i] == values[j])
          throw driver::InputError(fmt::format("{}: a value is given twice", option));
      }
    }
  };
  unique(study.kernels, "--kernel");
  unique(study.h_over_dx, "--h-over-dx");
  unique(study.eta_max_Pa_s, "--regularisation");
  unique(study.closures, "--closure");
  unique(study.implicit_tolerance, "--solver-tolerance");
  std::vector<driver::RunRequest> rungs;
  for (const auto& kernel : or_unset(study.kernels)) {
    for (const auto& h : or_unset(study.h_over_dx)) {
      for (const auto& eta : or_unset(study.eta_max_Pa_s)) {
        for (const auto& closure : or_unset(study.closures)) {
          for (const auto& tolerance : or_unset(study.implicit_tolerance)) {
          for (double d : dx) {
            driver::RunRequest r;
            r.site_file = study.site_file;
            r.dx_m = d;
            r.kernel = kernel;
            r.h_over_dx = h;
            r.eta_max_Pa_s = eta;
            r.closure = closure;
            r.implicit_tolerance = tolerance;
            r.duration_s = study.duration_s;
            r.threads = study.threads;
            r.confirmed = study.confirmed;
            r.out_dir = study.out_dir / rung_label(study, r);
            r.force = study.force;
            rungs.push_back(r);
          }
          }
        }
      }
    }
  }
  return rungs;
}

void hold_caps_within_groups(const StudyRequest& request, std::vector<driver::RunRequest>& rungs) {
  // The default cap shrinks with h (docs/scenes.md), and a ladder that let it change would
  // compare plug stiffness as well as resolution. The finest rung's cap is the smallest, so no
  // rung's viscous step limit falls below its acoustic one.
  const std::size_t per_group = request.dx_m.size();
  for (std::size_t first = 0; first + per_group <= rungs.size(); first += per_group) {
    driver::RunRequest& finest = rungs[first + per_group - 1];
    if (finest.eta_max_Pa_s) continue;
    const double cap = driver::prepare_run(finest).scene.settings.eta_max_Pa_s;
    for (std::size_t k = first; k < first + per_group; ++k) rungs[k].eta_max_Pa_s = cap;
  }
}

std::string study_group_name(const StudyRequest& request, const driver::PreparedRun& rung) {
  const site::Simulation& sim = rung.site.simulation;
  // shortest round-trip numbers: two groups that differ in a setting never share a name
  std::string name = fmt::format("{}, h/dx {}, eta_max {} Pa s", site::to_string(sim.kernel),
                                 sim.h_over_dx, rung.scene.settings.eta_max_Pa_s);
  if (!request.closures.empty()) {
    name += fmt::format(", closure {}", site::to_string(sim.turbulence_closure));
  }
  if (!request.implicit_tolerance.empty()) {
    name += fmt::format(", solver tolerance {} g", rung.scene.settings.implicit_tolerance);
  }
  return name;
}

StudyOutcome run_study(const StudyRequest& request, const FigureSource& source,
                       const StudyControl& control) {
  std::vector<driver::RunRequest> rungs = study_rungs(request);
  const fs::path& dir = request.out_dir;
  if (fs::exists(dir) && !(fs::is_directory(dir) && (fs::is_empty(dir) || is_study_dir(dir)))) {
    throw driver::InputError(fmt::format(
        "{}: exists, and is neither empty nor a pierflow study directory; give another --out",
        dir.string()));
  }
  // Without --regularisation every rung of a group runs with the default cap of its finest
  // spacing.
  hold_caps_within_groups(request, rungs);
  // Every rung is set up once before anything runs, so a bad value stops the study at once.
  std::vector<std::string> labels;
  StudyOutcome outcome;
  StudyTable& table = outcome.table;
  for (const driver::RunRequest& r : rungs) {
    const driver::PreparedRun prepared = driver::prepare_run(r);
    labels.push_back(r.out_dir->filename().string());
    if (std::find(labels.begin(), labels.end() - 1, labels.back()) != labels.end() - 1) {
      throw driver::InputError(fmt::format(
          "two rungs of the study would share the run directory {} (spacings or settings that "
          "print alike); make them differ more",
          (dir / labels.back()).string()));
    }
    table.site = prepared.site.name;
    table.duration_s = prepared.site.simulation.duration_s;
    // a rung's completed run is refused before any rung runs, not when its turn comes
    if (!request.force && rundir::holds_completed_run(*r.out_dir)) {
      throw driver::InputError(fmt::format(
          "{}: holds a completed run of an earlier study; it is kept. --force replaces the "
          "study's runs, or give another --out",
          r.out_dir->string()));
    }
    // A rung that `pierflow run` would start only with --yes stops the study before it starts.
    if (!r.confirmed) {
      if (r.threads > 0) omp_set_num_threads(r.threads);
      if (const std::optional<std::string> why =
              driver::confirmation_reason(prepared, omp_get_max_threads())) {
        throw driver::InputError(
            fmt::format("study run {}: {}", labels.back(), driver::confirmation_error(prepared, *why)));
      }
    }
  }
  table.figures = source.figures();
  fs::create_directories(dir);
  outcome.files = write_study_tables(table, dir);

  outcome.all_complete = true;
  for (std::size_t k = 0; k < rungs.size(); ++k) {
    const driver::PreparedRun prepared = driver::prepare_run(rungs[k]);
    if (control.out) {
      fmt::print(*control.out, "\nstudy run {} of {}: {}\n", k + 1, rungs.size(), labels[k]);
    }
    driver::RunControl rc;
    rc.out = control.out;
    rc.progress = control.progress;
    rc.progress_style = control.progress_style;
    rc.stop_signal = control.stop_signal;
    const double cpu_start = process_cpu_s();
    const driver::RunOutcome ran = driver::execute_run(prepared, rc);
    const double cpu_s = process_cpu_s() - cpu_start;

    StudyRun run;
    const site::Simulation& sim = prepared.site.simulation;
    run.kernel = std::string(site::to_string(sim.kernel));
    run.h_over_dx = sim.h_over_dx;
    run.eta_max_Pa_s = prepared.scene.settings.eta_max_Pa_s;
    if (prepared.scene.settings.viscous_scheme == sph::ViscousScheme::backward_euler) {
      run.implicit_tolerance_g = prepared.scene.settings.implicit_tolerance;
    }
    run.group = study_group_name(request, prepared);
    run.dx_m = sim.dx_m;
    run.fluid = prepared.scene.particles.count(sph::Kind::fluid);
    run.boundary = prepared.scene.particles.count(sph::Kind::boundary);
    run.steps = ran.steps;
    run.wall_time_s = ran.wall_time_s;
    run.cpu_time_s = cpu_s / omp_get_max_threads();
    run.complete = ran.status == driver::RunStatus::complete;
    run.run_dir = labels[k];
    run.figures.assign(table.figures.size(), std::nullopt);
    if (run.complete) {
      FigureSource::Read read = source.read(ran.run_dir);
      run.figures = std::move(read.values);
      run.pier = std::move(read.pier);
    }
    table.threads = omp_get_max_threads();
    table.runs.push_back(run);
    outcome.all_complete = outcome.all_complete && run.complete;
    if (control.out && run.complete) {
      fmt::print(*control.out, "study run {} complete: {} steps in {}\n", labels[k], run.steps,
                 driver::format_duration(run.wall_time_s));
    } else if (control.out) {
      fmt::print(*control.out, "study run {} did not complete: {}\n", labels[k],
                 ran.error.empty() ? std::string("interrupted") : ran.error);
    }
    outcome.files = write_study_tables(table, dir);
    if (ran.status == driver::RunStatus::interrupted) {
      outcome.interrupted = true;
      break;
    }
  }
  return outcome;
}

int report_study_outcome(const StudyRequest& request, const StudyOutcome& outcome,
                         std::ostream& out) {
  const auto complete = std::count_if(outcome.table.runs.begin(), outcome.table.runs.end(),
                                      [](const StudyRun& run) { return run.complete; });
  fmt::print(out, "\nstudy: {} of {} runs complete\n", complete, study_rungs(request).size());
  for (const fs::path& f : outcome.files) fmt::print(out, "written: {}\n", f.string());
  if (outcome.interrupted) return driver::kExitInterrupted;
  return outcome.all_complete ? driver::kExitOk : driver::kExitFailure;
}

}  // namespace pierflow::study
