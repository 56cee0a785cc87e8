#pragma once
// `pierflow study` (docs/accuracy.md): a ladder of runs of one site over spacings (and,
// optionally, kernels, h/dx, regularisation caps, closures and the implicit solve's tolerance), each a normal run directory, and a
// table of what each figure does as the spacing shrinks: the change against the finest run and, for
// a monotone sequence of three or more, the Richardson-extrapolated value and observed order
// (richardson.hpp).
#include <atomic>
#include <filesystem>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include "pierflow/driver/run.hpp"
#include "pierflow/study/richardson.hpp"
#include "pierflow/study/study_figures.hpp"

namespace pierflow::study {

struct StudyRequest {
  std::filesystem::path site_file;
  std::vector<double> dx_m;                       // at least 2
  std::vector<site::Kernel> kernels;              // empty: the site's
  std::vector<double> h_over_dx;                  // empty: the site's
  std::vector<double> eta_max_Pa_s;               // empty: the default cap
  std::vector<site::TurbulenceClosure> closures;  // empty: the site's
  std::vector<double> implicit_tolerance;         // of the implicit viscous solve; empty: 1e-3
  std::optional<double> duration_s;
  int threads = 0;
  std::filesystem::path out_dir;
  bool force = false;  // replace the completed runs of the rungs (refused without it)
  bool confirmed = false;  // --yes: run rungs estimated to be long or large (guards.hpp)
};

// One finished (or failed) rung.
struct StudyRun {
  // The settings other than dx, "cubic-spline, h/dx 1.3, eta_max 318.32 Pa s" (study_group_name,
  // its numbers in full).
  std::string group;
  std::string kernel;
  double h_over_dx = 0.0;
  std::optional<double> eta_max_Pa_s;  // the regularisation cap the run used
  // The implicit viscous solve's tolerance (in g), when the run took the implicit step.
  std::optional<double> implicit_tolerance_g;
  double dx_m = 0.0;
  std::size_t fluid = 0, boundary = 0;
  long steps = 0;
  double wall_time_s = 0.0;
  // Processor time of the run over its thread count: its wall time on an otherwise idle machine
  // (the wall time of a run that shared the cores is longer; calibration.hpp).
  double cpu_time_s = 0.0;
  bool complete = false;
  std::string run_dir;  // relative to the study directory
  std::vector<std::optional<double>> figures;
  std::string pier;  // whose figures they are: the run's governing pier (label)
};

// Convergence of one figure within one group.
struct StudyConvergence {
  std::string group;
  std::size_t figure = 0;  // index into StudyTable::figures
  std::size_t points = 0;  // finite values
  std::optional<double> finest_dx_m, finest_value;
  Extrapolation extrapolation;
};

struct StudyTable {
  std::string site;
  double duration_s = 0.0;
  int threads = 0;
  std::vector<StudyFigure> figures;
  std::vector<StudyRun> runs;  // grouped, each group coarse to fine

  // The finest complete run of `group` with a value of figure `f`.
  const StudyRun* finest(const std::string& group, std::size_t f) const;
  std::vector<StudyConvergence> convergence() const;
  std::vector<std::string> groups() const;  // in order of first appearance
};

// The reference a run's error is measured against: the extrapolated value when the group's
// sequence is monotone, else the finest run's value.
struct ErrorReference {
  double value = 0.0;
  bool extrapolated = false;
};
std::optional<ErrorReference> error_reference(const StudyConvergence& c);

// The runs of the ladder, in order: every combination of the settings, coarse to fine within
// each group, each with its run directory out_dir/<label> (`dx0.04`, `dx0.04-wendland-c2-h1.5`,
// ... naming the settings that were given). Throws InputError for a ladder that cannot be run
// (fewer than 2 spacings, a repeated spacing, a bad value).
std::vector<driver::RunRequest> study_rungs(const StudyRequest& request);

// Without --regularisation, sets the cap of every rung of a group (`rungs` as study_rungs gives
// them) to the default cap of the group's finest spacing (docs/accuracy.md). Builds the scene of
// each group's finest rung; writes nothing.
void hold_caps_within_groups(const StudyRequest& request, std::vector<driver::RunRequest>& rungs);

// The group of a prepared rung: its settings other than dx, "cubic-spline, h/dx 1.3, eta_max
// 318.2 Pa s", with ", closure on" (auto, off) when the study compares closures and ", solver
// tolerance 0.0001 g" when it compares tolerances.
std::string study_group_name(const StudyRequest& request, const driver::PreparedRun& rung);

struct StudyControl {
  std::ostream* out = nullptr;       // each run's plan and outcome; nullptr = silent
  std::ostream* progress = nullptr;  // progress lines of each run
  driver::ProgressStyle progress_style = driver::ProgressStyle::quiet;
  const std::atomic<int>* stop_signal = nullptr;  // stops the current run and the study
};

struct StudyOutcome {
  StudyTable table;
  bool all_complete = false;
  bool interrupted = false;
  std::vector<std::filesystem::path> files;  // what was written
};

// Runs every rung into out_dir/<label>, reads the figures of each and writes study.csv,
// study_convergence.csv, study.md and study.svg (atomically). Throws InputError (before any
// run) for a bad request or a site file that cannot be read (site::SiteError).
StudyOutcome run_study(const StudyRequest& request, const FigureSource& figures,
                       const StudyControl& control);
// Prints how many of the study's runs completed and the files written to `out`; returns the exit
// code: kExitInterrupted when a signal stopped the study, kExitOk when every run completed, else
// kExitFailure.
int report_study_outcome(const StudyRequest& request, const StudyOutcome& outcome,
                         std::ostream& out);

// The table files, from a table (used by run_study; tested on its own).
std::vector<std::filesystem::path> write_study_tables(const StudyTable& table,
                                                      const std::filesystem::path& dir);
// An SVG plot of each figure's error against wall time, one line per group and figure.
std::string study_plot_svg(const StudyTable& table);

}  // namespace pierflow::study
