#include "pierflow/driver/assess_dir.hpp"

#include <optional>

#include <fmt/format.h>
#include <fmt/ostream.h>

#include "pierflow/driver/progress.hpp"
#include "pierflow/driver/run.hpp"

#include "pierflow/pages/pages.hpp"
#include "pierflow/report/quantity.hpp"
#include "pierflow/rundir/layout.hpp"
#include "pierflow/rundir/run_dir_lock.hpp"

namespace pierflow::driver {

void print_verdict(std::ostream& out, const assess::Assessment& a) {
  const assess::Verdict& v = a.verdict;
  if (v.outcome == assess::Outcome::not_assessed) {
    fmt::print(out, "  verdict:       NOT ASSESSED: {}\n", v.why);
  } else {
    fmt::print(out, "  verdict:       {}\n",
               v.outcome == assess::Outcome::fail ? "FAIL" + pages::verdict_summary(v).substr(4)
                                                  : pages::verdict_summary(v));
  }
  for (const assess::CheckResult& c : v.failing) {
    fmt::print(out, "    FAIL {}\n", pages::check_text(c));
  }
  for (const assess::CheckResult& c : v.passing)
    fmt::print(out, "    pass {}\n", pages::check_text(c));
  for (const assess::NotChecked& c : v.not_checked) {
    if (c.check == "pier" && a.piers.size() == 1) continue;  // the verdict line says it
    fmt::print(out, "    not checked: {}\n", pages::check_text(c));
  }
}

void print_first_screen(std::ostream& out, const assess::Assessment& a) {
  const assess::PierAssessment& p = a.main();
  const assess::LoadFigures& L = p.loads;
  fmt::print(out, "assessment of {} ({}):\n", a.run.site_name, p.pier.label);
  print_verdict(out, a);
  for (const std::string& w : a.warnings) fmt::print(out, "  warning: {}\n", w);
  if (!p.reach.reached) {
    // No load, risk level or recommendation for a pier the flow did not reach.
    fmt::print(
        out,
        "  load:          not assessed (largest filtered load {} on the {}, {} counts "
        "as reaching the pier)\n",
        pages::format_force(p.reach.largest_load_N),
        p.load_component == assess::LoadComponent::impact_face ? "impact face" : "whole pier (net)",
        pages::format_force(p.reach.threshold_N));
    fmt::print(out, "  blockage risk: not assessed\n");
    for (const assess::Finding& f : p.risk.reasons) {
      fmt::print(out, "    - from the site data: {}\n", f.because);
    }
    fmt::print(out, "  what to do:    {}\n", assess::what_to_do(p.reach));
    fmt::print(out, "report: {}\n", (a.run.dir / rundir::kReportHtmlFile).string());
    return;
  }
  const bool face = p.load_component == assess::LoadComponent::impact_face;
  const auto static_line = [](const assess::LoadFigures& F) {
    if (F.static_N) {
      return fmt::format("{} (settled from t = {:.3g} s; {}; {})", pages::format_force(F.static_N),
                         F.settled_from_s.value_or(F.window_start_s),
                         F.amplification ? fmt::format("amplification {:.3g}", *F.amplification)
                                         : F.amplification_note,
                         pages::settle_margin_text(F));
    }
    return "none, not settled: " +
           (F.not_settled_reasons.empty() ? F.amplification_note : F.not_settled_reasons.front()) +
           (F.settle_margin ? "; " + pages::settle_margin_text(F) : std::string());
  };
  fmt::print(out, "  peak load:     {} filtered at t = {:.3g} s (raw maximum {}) on the {}; {}{}\n",
             pages::format_force(L.peak_N), L.peak_time_s, pages::format_force(L.peak_raw_N),
             face ? "impact face" : "whole pier (net)", a.settings.filter.kind(),
             assess::resolution_note(p.resolution, assess::kPeakLoadRestsOn).empty()
                 ? ""
                 : " [unresolved]");
  fmt::print(out, "  static load:   {}\n", static_line(L));
  if (face) {
    const assess::LoadFigures& N = p.net_loads;
    const assess::PierLoadFigures& f = p.pier_loads;
    fmt::print(out, "  net load:      peak {} at t = {:.3g} s; static {}\n",
               pages::format_force(N.peak_N), N.peak_time_s, static_line(N));
    fmt::print(out,
               "  pier base:     peak shear {} at t = {:.3g} s; peak overturning moment {} at "
               "t = {:.3g} s, resultant {} above the base\n",
               pages::format_force(f.shear_peak_N), f.shear_peak_time_s,
               report::format_moment(f.moment_peak_N_m), f.moment_peak_time_s,
               f.peak_height_m ? fmt::format("{:.3g} m", *f.peak_height_m) : "-");
  }
  const assess::DesignLoads& d = p.design;
  fmt::print(out,
             "  design loads:  peak {} ({} governs, characteristic {} x {:g}); static {} ({} "
             "governs, characteristic {} x {:g}); {}\n",
             pages::format_force(d.peak.design_N), d.peak.governs,
             pages::format_force(d.peak.characteristic_N), d.peak.factor,
             pages::format_force(d.static_load.design_N), d.static_load.governs,
             pages::format_force(d.static_load.characteristic_N), d.static_load.factor, d.basis);
  const assess::Regime& r = p.regime;
  const std::string estimate =
      !r.estimate ? std::string("not recorded")
      : r.estimate->reynolds
          ? fmt::format("{:.3g} ({})", *r.estimate->reynolds, assess::to_string(r.estimate_verdict))
          : std::string("infinite (turbulent)");
  fmt::print(out,
             "  regime:        at the pier Re = {:.3g}, Fr = {:.3g}: {}{}; the scene's estimate "
             "before the run Re0 = {} decided the closure ({})\n",
             r.reynolds, r.froude, assess::to_string(r.verdict),
             r.unresolved.empty() ? "" : " [unresolved]", estimate, r.closure_on ? "on" : "off");
  for (const assess::QuantityResolution& q : p.resolution.quantities) {
    if (q.resolved) continue;
    fmt::print(out, "  unresolved:    {}; {}\n", assess::unresolved_text(q), assess::kRefineAdvice);
  }
  fmt::print(out, "  blockage risk: {}\n", p.risk.blockage);
  for (const assess::Finding& f : p.risk.reasons) fmt::print(out, "    - {}\n", f.because);
  fmt::print(out, "  what to do:\n");
  for (const assess::Finding& f : p.risk.recommendations) {
    fmt::print(out, "    - {}: {}\n", assess::to_string(f.topic), f.text);
  }
  for (const assess::Finding& f : p.risk.withheld) {
    fmt::print(out, "    - {} ({}): {}\n", assess::to_string(f.topic), f.rule, f.text);
  }
  fmt::print(out, "report: {}\n", (a.run.dir / rundir::kReportHtmlFile).string());
}

assess::Assessment assess_directory(const std::filesystem::path& dir, std::ostream* out,
                                    const assess::Settings& settings, StageProgress* progress) {
  const auto stage = [progress](std::string_view what) {
    if (progress) progress->stage(what);
  };
  if (progress) progress->begin(fmt::format("assessing {}", dir.string()));
  try {
    stage("reading the series, snapshots and deposit maps");
    const assess::RunRecord run = assess::load_run(dir);
    stage("loads, vacuum zone, deposit and rules");
    assess::Assessment a = assess::assess_run(run, settings);
    // The reports first, the summary's verdict last: a summary with a verdict has its reports
    // beside it, and an assessment stopped part way leaves the summary without one.
    stage("writing the reports");
    pages::write_run_report(a);
    assess::update_summary(a);
    if (progress) progress->end();
    if (out) print_first_screen(*out, a);
    return a;
  } catch (...) {
    if (progress) progress->abandon();
    throw;
  }
}

int run_assess(const std::filesystem::path& dir, const assess::Settings& settings,
               std::ostream& out, StageProgress* progress) {
  std::optional<rundir::RunDirLock> lock;
  try {
    lock.emplace(dir);
  } catch (const InputError& e) {
    throw assess::RunDirError(e.what());
  }
  const assess::Assessment a = assess_directory(dir, &out, settings, progress);
  return a.verdict.outcome == assess::Outcome::not_assessed ? kExitNotAssessed : kExitOk;
}

}  // namespace pierflow::driver
