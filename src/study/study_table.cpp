// The study's tables (docs/accuracy.md): study.csv (one row per run), study_convergence.csv (one
// row per group and figure), study.md (both, for reading) and study.svg (study_plot.cpp).
#include <cmath>

#include <fmt/format.h>

#include "pierflow/report/atomic_file.hpp"
#include "pierflow/study/study.hpp"

namespace pierflow::study {

namespace fs = std::filesystem;

namespace {

std::string number(const std::optional<double>& v) {
  if (!v || !std::isfinite(*v)) return "";
  return fmt::format("{:.6g}", *v);
}

// A relative change; below 1e-12 it is the rounding of two equal figures computed apart (the
// wake length of two rungs, say), shown as 0.
std::string percent(const std::optional<double>& v) {
  if (!v || !std::isfinite(*v)) return "-";
  return fmt::format("{:+.3g} %", std::abs(*v) < 1e-12 ? 0.0 : 100.0 * *v);
}

// RFC 4180 field: quoted when it holds a comma, a quote or a line break.
std::string csv_field(const std::string& text) {
  if (text.find_first_of(",\"\n\r") == std::string::npos) return text;
  std::string out = "\"";
  for (char c : text) out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + '"';
}

std::string csv_line(const std::vector<std::string>& fields) {
  std::string line;
  for (std::size_t k = 0; k < fields.size(); ++k) {
    if (k > 0) line += ',';
    line += csv_field(fields[k]);
  }
  return line + '\n';
}

const StudyConvergence* find(const std::vector<StudyConvergence>& all, const std::string& group,
                             std::size_t figure) {
  for (const StudyConvergence& c : all) {
    if (c.group == group && c.figure == figure) return &c;
  }
  return nullptr;
}

struct RunErrors {
  std::optional<double> vs_finest, vs_extrapolated;
};

RunErrors run_errors(const StudyRun& run, const StudyConvergence& c) {
  RunErrors e;
  if (!run.figures[c.figure]) return e;
  const double v = *run.figures[c.figure];
  if (c.finest_value) e.vs_finest = relative_change(v, *c.finest_value);
  if (c.extrapolation.status == ConvergenceStatus::monotone && c.extrapolation.extrapolated) {
    e.vs_extrapolated = relative_change(v, *c.extrapolation.extrapolated);
  }
  return e;
}

std::string runs_csv(const StudyTable& t, const std::vector<StudyConvergence>& conv) {
  std::vector<std::string> header{
      "group",           "kernel",        "h_over_dx",       "eta_max_Pa_s",
      "solver_tolerance_g", "dx_m",      "particles_fluid", "particles_boundary",
      "steps",           "wall_time_s",   "cpu_time_s",      "complete",
      "run_dir"};
  for (const StudyFigure& f : t.figures) {
    header.push_back(f.name);
    header.push_back(f.name + "_change_vs_finest");
    header.push_back(f.name + "_error_vs_extrapolated");
  }
  std::string out = csv_line(header);
  for (const StudyRun& r : t.runs) {
    std::vector<std::string> row{r.group,
                                 r.kernel,
                                 fmt::format("{:g}", r.h_over_dx),
                                 r.eta_max_Pa_s ? fmt::format("{:g}", *r.eta_max_Pa_s) : "default",
                                 number(r.implicit_tolerance_g),
                                 fmt::format("{:g}", r.dx_m),
                                 std::to_string(r.fluid),
                                 std::to_string(r.boundary),
                                 std::to_string(r.steps),
                                 fmt::format("{:.3f}", r.wall_time_s),
                                 fmt::format("{:.3f}", r.cpu_time_s),
                                 r.complete ? "true" : "false",
                                 r.run_dir};
    for (std::size_t f = 0; f < t.figures.size(); ++f) {
      const RunErrors e = run_errors(r, *find(conv, r.group, f));
      row.push_back(number(r.figures[f]));
      row.push_back(number(e.vs_finest));
      row.push_back(number(e.vs_extrapolated));
    }
    out += csv_line(row);
  }
  return out;
}

std::string convergence_csv(const StudyTable& t, const std::vector<StudyConvergence>& conv) {
  std::string out = csv_line({"group", "figure", "points", "status", "order", "extrapolated",
                              "finest_dx_m", "finest_value", "finest_error_vs_extrapolated"});
  for (const StudyConvergence& c : conv) {
    std::optional<double> finest_error;
    if (c.finest_value && c.extrapolation.status == ConvergenceStatus::monotone) {
      finest_error = relative_change(*c.finest_value, *c.extrapolation.extrapolated);
    }
    out += csv_line({c.group, t.figures[c.figure].name, std::to_string(c.points),
                     std::string(to_string(c.extrapolation.status)), number(c.extrapolation.order),
                     number(c.extrapolation.extrapolated), number(c.finest_dx_m),
                     number(c.finest_value), number(finest_error)});
  }
  return out;
}

std::string markdown(const StudyTable& t, const std::vector<StudyConvergence>& conv) {
  std::string out = fmt::format(
      "# Resolution study: {}\n\n{:g} s of flow per run, OpenMP threads: {}. The idle-machine time "
      "is "
      "the run's processor time over its thread count.\n\n",
      t.site, t.duration_s, t.threads);
  for (const StudyFigure& f : t.figures) out += fmt::format("* `{}`: {}\n", f.name, f.meaning);
  out +=
      "\n## Runs\n\n| settings | dx (m) | fluid | boundary | steps | wall time (s) | idle-machine "
      "time (s) |";
  for (const StudyFigure& f : t.figures) {
    out += fmt::format(" {} | vs finest | vs extrapolated |", f.name);
  }
  out += "\n|---|---|---|---|---|---|---|";
  for (std::size_t f = 0; f < t.figures.size(); ++f) out += "---|---|---|";
  out += '\n';
  for (const StudyRun& r : t.runs) {
    out += fmt::format("| {} | {:g} | {} | {} | {} | {:.1f}{} | {:.1f} |", r.group, r.dx_m, r.fluid,
                       r.boundary, r.steps, r.wall_time_s, r.complete ? "" : " (incomplete)",
                       r.cpu_time_s);
    for (std::size_t f = 0; f < t.figures.size(); ++f) {
      const RunErrors e = run_errors(r, *find(conv, r.group, f));
      out += fmt::format(" {} | {} | {} |", r.figures[f] ? number(r.figures[f]) : "-",
                         percent(e.vs_finest), percent(e.vs_extrapolated));
    }
    out += '\n';
  }
  out +=
      "\n## Convergence (three finest spacings)\n\n"
      "| settings | figure | points | sequence | observed order | extrapolated | finest dx (m) "
      "| finest value | finest vs extrapolated |\n|---|---|---|---|---|---|---|---|---|\n";
  for (const StudyConvergence& c : conv) {
    std::optional<double> finest_error;
    if (c.finest_value && c.extrapolation.status == ConvergenceStatus::monotone) {
      finest_error = relative_change(*c.finest_value, *c.extrapolation.extrapolated);
    }
    auto dash = [](const std::string& s) { return s.empty() ? std::string("-") : s; };
    out += fmt::format("| {} | {} | {} | {} | {} | {} | {} | {} | {} |\n", c.group,
                       t.figures[c.figure].name, c.points, to_string(c.extrapolation.status),
                       dash(number(c.extrapolation.order)),
                       dash(number(c.extrapolation.extrapolated)), dash(number(c.finest_dx_m)),
                       dash(number(c.finest_value)), percent(finest_error));
  }
  return out;
}

}  // namespace

std::vector<fs::path> write_study_tables(const StudyTable& table, const fs::path& dir) {
  const std::vector<StudyConvergence> conv = table.convergence();
  const std::vector<std::pair<fs::path, std::string>> files{
      {dir / "study.csv", runs_csv(table, conv)},
      {dir / "study_convergence.csv", convergence_csv(table, conv)},
      {dir / "study.md", markdown(table, conv)},
      {dir / "study.svg", study_plot_svg(table)},
  };
  std::vector<fs::path> written;
  for (const auto& [path, content] : files) {
    report::write_file_atomic(path, content);
    written.push_back(path);
  }
  return written;
}

}  // namespace pierflow::study
