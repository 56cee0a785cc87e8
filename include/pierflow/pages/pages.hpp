#pragma once
// The pages people read: the per-run report (report.html, self-contained with inline SVG, and
// report.md with its figures as SVG files), the comparison of several runs and the index of a
// batch. They only format an assess::Assessment; nothing here computes a figure.
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "pierflow/assess/assessment.hpp"
#include "pierflow/rundir/layout.hpp"

namespace pierflow::pages {

// The plots of one run, as standalone SVG documents.
struct RunFigures {
  std::string force;     // raw and filtered streamwise force on the impact face (or the whole
                         // pier, from a series of format 1), the filtered net force, peak and
                         // static marked
  std::string profile;   // face pressure against height, at the peak and static, beside the
                         // hydrostatic line; empty without an impact-face series (format 1)
  std::string velocity;  // impact velocity, raw and filtered
  std::string vacuum;    // vacuum-zone length and width over time
  std::string deposit;   // plan-view deposit thickness map at the final time, piers drawn
  std::string runup;     // run-up height at the impact face over time
};
RunFigures run_figures(const assess::Assessment& a);

std::string run_report_html(const assess::Assessment& a, const RunFigures& figures);
std::string run_report_markdown(const assess::Assessment& a);  // links figures/<name>.svg

// Writes report.html, report.md and figures/*.svg into the run directory, each atomically.
void write_run_report(const assess::Assessment& a);

// The folder of the figures beside a page: a run's report (pierflow/rundir/layout.hpp) and a
// comparison alike.
inline constexpr const char* kFiguresDir = rundir::kFiguresDir;

// `compare`: one table of the key figures, the force curves overlaid, the vacuum-zone extents
// side by side. Writes compare.html, compare.md and figures/*.svg into `out_dir`; `names`
// label the runs (one per assessment).
void write_comparison(const std::vector<const assess::Assessment*>& runs,
                      const std::vector<std::string>& names, const std::filesystem::path& out_dir);

// One line of a batch index.
struct BatchEntry {
  std::string site_file;                           // as given
  std::string site_name;                           // empty when the site could not be read
  std::filesystem::path run_dir;                   // relative to the index
  std::string status;                              // complete | not assessed | failed | ...
  std::string error;                               // why it failed, or was not assessed
  std::string verdict;                             // pass | fail | not assessed; "" without one
  std::vector<std::string> failing;                // the failing checks, "check, pier"
  std::optional<double> peak_N, static_N;          // on the impact face (format 1: net)
  std::optional<double> net_peak_N, net_static_N;  // on the whole pier
  std::optional<double> moment_peak_N_m;           // overturning moment about the base
  std::string blockage;
};
// How the batch names a site, the same in every row whether it ran or not: the site file as
// given, with the site's name when the file could be read ("sites/a.yaml (gully-a)").
std::string batch_site_label(const BatchEntry& entry);
// Writes <name>.html and <name>.md into `out_dir`, linking every run's report. A multi-line
// error stays in its cell (line breaks, and `|` escaped in Markdown).
void write_batch_index(const std::vector<BatchEntry>& entries, const std::string& shard,
                       const std::filesystem::path& out_dir, const std::string& name);

// "1.23 kN" or "456 N"; "-" for no value.
std::string format_force(std::optional<double> N);
// A moment in N m, kN m or MN m by its magnitude; "-" when there is none.
std::string format_moment(std::optional<double> N_m);

// The verdict in one line: "fail: 1 of 3 checks fails (clearance of pier1); 2 not checked",
// "pass: 3 checks pass; 2 not checked", "not assessed: <why>".
std::string verdict_summary(const assess::Verdict& v);
// One check: "clearance, pier1: clearance 2.00 m against 3.36 m required", with "; to pass: ..."
// for a failing one.
std::string check_text(const assess::CheckResult& c);
std::string check_text(const assess::NotChecked& c);

// "report: pierflow 0.1.0, commit ... ; run: pierflow ..." (the footer of every page).
std::string build_footer(const assess::Assessment& a);

// How firmly a load record passes or fails the settle test (docs/assessment.md §1): "settle
// margin 13", or for a marginal verdict "settle margin 1.3: marginal, a perturbed run may not
// settle" (or "may settle"); "" when the record is too short to judge.
std::string settle_margin_text(const assess::LoadFigures& L);

}  // namespace pierflow::pages
