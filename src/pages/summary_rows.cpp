#include "summary_rows.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "pierflow/pages/pages.hpp"
#include "pierflow/version.hpp"

namespace pierflow::pages {

std::string format_force(std::optional<double> N) {
  if (!N || !std::isfinite(*N)) return "-";
  if (std::abs(*N) >= 1000.0) return fmt::format("{:.3g} kN", *N / 1000.0);
  return fmt::format("{:.3g} N", *N);
}

std::string settle_margin_text(const assess::LoadFigures& L) {
  if (!L.settle_margin) return "";
  const std::string m = *L.settle_margin >= assess::kSettleMarginCap
                            ? fmt::format("settle margin over {:g}", assess::kSettleMarginCap)
                            : fmt::format("settle margin {:.2g}", *L.settle_margin);
  if (!L.settle_marginal) return m;
  return m + (L.settled ? ": marginal, a perturbed run may not settle"
                        : ": marginal, a perturbed run may settle");
}

std::string verdict_summary(const assess::Verdict& v) {
  const std::string unchecked =
      v.not_checked.empty() ? "" : fmt::format("; {} not checked", v.not_checked.size());
  switch (v.outcome) {
    case assess::Outcome::fail: {
      std::vector<std::string> names;
      for (const assess::CheckResult& c : v.failing) names.push_back(c.check + " of " + c.pier);
      return fmt::format("fail: {} of {} checks fail{} ({}){}", v.failing.size(),
                         v.failing.size() + v.passing.size(), v.failing.size() == 1 ? "s" : "",
                         fmt::join(names, ", "), unchecked);
    }
    case assess::Outcome::pass:
      return fmt::format("pass: {} check{} pass{}{}", v.passing.size(),
                         v.passing.size() == 1 ? "" : "s", v.passing.size() == 1 ? "es" : "",
                         unchecked);
    case assess::Outcome::not_assessed:
      break;
  }
  return "not assessed: " + v.why;
}

std::string check_text(const assess::CheckResult& c) {
  std::string text = fmt::format("{}, {}: {}", c.check, c.pier, c.figures);
  if (!c.to_pass.empty()) text += "; to pass: " + c.to_pass;
  return text;
}

std::string check_text(const assess::NotChecked& c) {
  return c.check == "pier" ? fmt::format("{}: {}", c.pier, c.why)
                           : fmt::format("{}, {}: {}", c.check, c.pier, c.why);
}

std::string build_footer(const assess::Assessment& a) {
  const std::string report = build_text();
  const std::string run = recorded_build_text(a.run.build);
  return run == report ? "assessed and run by " + report
                       : fmt::format("assessed by {}; run by {}", report, run);
}

namespace detail {

std::string number(double v, const char* unit) {
  if (!std::isfinite(v)) return "-";
  return fmt::format("{:.3g} {}", v, unit);
}

std::string optional_time(const std::optional<double>& t_s, const char* none) {
  return t_s ? fmt::format("t = {:.3g} s", *t_s) : std::string(none);
}

std::string optional_number(const std::optional<double>& v, const char* unit) {
  return v ? number(*v, unit) : std::string("-");
}

std::string static_text(const assess::LoadFigures& L) {
  if (L.static_N) {
    return fmt::format("{} (mean over {:.3g}-{:.3g} s, settled from {:.3g} s; {})",
                       format_force(L.static_N), L.window_start_s, L.window_end_s,
                       L.settled_from_s.value_or(L.window_start_s), settle_margin_text(L));
  }
  return "not settled: " +
         (L.not_settled_reasons.empty() ? L.amplification_note : L.not_settled_reasons.front()) +
         (L.settle_margin ? "; " + settle_margin_text(L) : std::string());
}

std::string load_name(const assess::PierAssessment& p) {
  return p.load_component == "impact face" ? "impact face" : "whole pier (net)";
}

std::vector<Row> key_rows(const assess::Assessment& a) {
  const assess::PierAssessment& p = a.main();
  const assess::PierLoadFigures& f = p.pier_loads;
  const bool face = p.load_component == "impact face";
  const std::string no_face = "- (" + f.unavailable_reason + ")";
  std::vector<Row> rows;
  rows.push_back({"verdict", a.verdict.outcome == assess::Outcome::not_assessed
                                 ? std::string("not assessed (below: why)")
                                 : verdict_summary(a.verdict)});
  rows.push_back({"flow reached the pier",
                  p.reach.reached ? fmt::format("yes, from t = {:.3g} s", p.loads.arrival_time_s)
                                  : "no: " + p.reach.why});
  auto load_rows = [&](const std::string& what, const assess::LoadFigures& L, bool known) {
    if (!p.reach.reached) {  // no load for a pier the flow did not reach
      for (const char* r : {"peak load", "static load", "dynamic amplification"}) {
        rows.push_back({fmt::format("{}, {}", r, what), "- (not assessed)"});
      }
      return;
    }
    if (!known) {
      for (const char* r : {"peak load", "static load", "dynamic amplification"}) {
        rows.push_back(
            {fmt::format("{}, {}", r, what), r == std::string("peak load") ? no_face : "-"});
      }
      return;
    }
    rows.push_back(
        {"peak load, " + what,
         fmt::format("{} at t = {:.3g} s filtered; raw {} at t = {:.3g} s", format_force(L.peak_N),
                     L.peak_time_s, format_force(L.peak_raw_N), L.peak_raw_time_s)});
    rows.push_back({"static load, " + what, static_text(L)});
    rows.push_back({"dynamic amplification, " + what, L.amplification
                                                          ? fmt::format("{:.3g}", *L.amplification)
                                                          : "- (" + L.amplification_note + ")"});
  };
  load_rows("impact face", p.loads, face);
  load_rows("whole pier (net)", p.net_loads, true);
  if (f.available && p.reach.reached) {
    rows.push_back({"base shear: peak / static",
                    fmt::format("{} at t = {:.3g} s / {}", format_force(f.shear_peak_N),
                                f.shear_peak_time_s, format_force(f.shear_static_N))});
    rows.push_back(
        {"overturning moment about the base: peak / static",
         fmt::format("{} at t = {:.3g} s / {}", number(f.moment_peak_N_m, "N m"),
                     f.moment_peak_time_s, optional_number(f.moment_static_N_m, "N m"))});
    rows.push_back({"resultant height above the base: impact face at its peak / static",
                    fmt::format("{} / {} (hydrostatic h_d / 3: {})",
                                optional_number(f.face_peak_height_m, "m"),
                                optional_number(f.face_static_height_m, "m"),
                                optional_number(f.face_static_height_hydrostatic_m, "m"))});
    rows.push_back({"resultant height above the base: whole pier at the moment peak / static",
                    fmt::format("{} / {}", optional_number(f.peak_height_m, "m"),
                                optional_number(f.static_height_m, "m"))});
  } else {
    for (const char* r :
         {"base shear: peak / static", "overturning moment about the base: peak / static",
          "resultant height above the base: impact face at its peak / static",
          "resultant height above the base: whole pier at the moment peak / static"}) {
      rows.push_back({r, "-"});
    }
  }
  double lo = INFINITY, hi = -INFINITY;
  for (const assess::CrossCheck& c : p.cross_checks) {
    if (c.compared_with != "peak") continue;
    lo = std::min(lo, c.estimate_N);
    hi = std::max(hi, c.estimate_N);
  }
  rows.push_back({"empirical peak estimates",
                  lo <= hi ? fmt::format("{} to {} (see cross-checks; compared with the {})",
                                         format_force(lo), format_force(hi), load_name(p))
                           : std::string("- (no flow at the pier)")});
  rows.push_back({"approach velocity v", number(p.flow.v_m_s, "m/s")});
  rows.push_back({"flow depth h at the pier", number(p.flow.h_m, "m")});
  const double corridor_m = 2.0 * assess::kWakeCorridorHalfWidthOverD * p.width_normal_m;
  const bool at_limit = p.vacuum.max_width_m >= corridor_m - 2.0 * a.run.cell_m;
  rows.push_back({"vacuum zone: largest length / width",
                  fmt::format("{} / {}{}", number(p.vacuum.max_length_m, "m"),
                              at_limit ? ">= " : "", number(p.vacuum.max_width_m, "m"))});
  rows.push_back(
      {"vacuum zone closes", p.vacuum.opens_at_s
                                 ? optional_time(p.vacuum.closes_at_s, "never (open at the end)")
                                 : std::string("no vacuum zone formed")});
  rows.push_back({"deposit depth at the pier", number(p.deposit.depth_at_pier_m, "m")});
  rows.push_back({"deposit thickness max / min (wetted)",
                  fmt::format("{} / {}", number(p.deposit.max_thickness_m, "m"),
                              number(p.deposit.min_thickness_m, "m"))});
  rows.push_back(
      {"run-up height at the impact face",
       fmt::format("{} (rise {} above h; empirical 1.6 v^2/2g: {})",
                   number(p.deposit.runup_height_max_m, "m"), number(p.deposit.runup_m, "m"),
                   number(p.deposit.runup_empirical_m, "m"))});
  rows.push_back(
      {"Re / Fr / regime", fmt::format("{:.3g} / {:.3g} / {}", p.regime.reynolds, p.regime.froude,
                                       assess::to_string(p.regime.verdict))});
  rows.push_back({"blockage risk", p.risk.blockage});
  return rows;
}

}  // namespace detail
}  // namespace pierflow::pages
