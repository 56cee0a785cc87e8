// report.html and report.md of one run.
#include <fmt/format.h>

#include "pierflow/material/material.hpp"
#include "pierflow/pages/pages.hpp"
#include "pierflow/report/atomic_file.hpp"
#include "pierflow/report/quantity.hpp"
#include "pierflow/report/svg.hpp"
#include "pierflow/rundir/layout.hpp"
#include "summary_rows.hpp"

namespace pierflow::pages {
namespace {

using report::escape_xml;
namespace fs = std::filesystem;

constexpr const char* kStyle =
    R"(body{font-family:sans-serif;max-width:1000px;margin:1em auto;padding:0 1em;color:#222}
h1{font-size:1.5em;margin-bottom:.2em}h2{border-bottom:1px solid #ccc;padding-bottom:.2em;margin-top:1.6em}
.sub{color:#555;margin-top:0}.glance{display:grid;grid-template-columns:1fr 1fr;gap:.6em;margin:1em 0}
.card{border:1px solid #bbb;border-radius:6px;padding:.6em .8em;background:#fafafa}
.card h3{margin:0 0 .3em 0;font-size:.95em;color:#555;text-transform:uppercase;letter-spacing:.04em}
.big{font-size:1.6em;font-weight:bold}.todo{grid-column:1 / span 2}
.risk-low{color:#1a7f37}.risk-medium{color:#b35c00}.risk-high{color:#c62828}
.warn{border-left:4px solid #e69500;background:#fff7e6;padding:.4em .8em;margin:.6em 0}
table{border-collapse:collapse;margin:.6em 0;font-size:.92em}td,th{border:1px solid #ccc;padding:.25em .5em;text-align:left;vertical-align:top}
th{background:#f0f0f0}.emp{color:#6a3d9a;font-weight:bold}figure{margin:1em 0}svg{max-width:100%;height:auto}
small{color:#555}
.verdict{border:3px solid #777;border-radius:8px;padding:.4em 1em;margin:1em 0}
.verdict h2{border:none;margin:.2em 0;font-size:1.6em}
.verdict-pass{border-color:#1a7f37}.verdict-pass h2{color:#1a7f37}
.verdict-fail{border-color:#c62828;background:#fff5f5}.verdict-fail h2{color:#c62828}
.verdict-none{border-color:#777;background:#f4f4f4}.verdict-none h2{color:#444}
.check-fail{color:#c62828}.check-pass{color:#1a7f37}.check-none{color:#555})";

std::string risk_class(const std::string& level) {
  return level == "low" || level == "medium" || level == "high" ? "risk-" + level : "risk-none";
}

std::string verdict_class(assess::Outcome outcome) {
  switch (outcome) {
    case assess::Outcome::pass:
      return "verdict-pass";
    case assess::Outcome::fail:
      return "verdict-fail";
    case assess::Outcome::not_assessed:
      break;
  }
  return "verdict-none";
}

// The verdict at the top of the page: the outcome, each failing check in red with what it would
// take to pass, the passing ones, and those that could not be checked.
std::string verdict_html(const assess::Assessment& a) {
  const assess::Verdict& v = a.verdict;
  std::string h =
      fmt::format("<div class=\"verdict {}\">\n<h2>Verdict: {}</h2>\n", verdict_class(v.outcome),
                  escape_xml(std::string(assess::to_string(v.outcome))));
  if (v.outcome == assess::Outcome::not_assessed) {
    h += fmt::format("<p><b>Not assessed:</b> {}.</p>\n", escape_xml(v.why));
    const std::string todo = assess::what_to_do(a.main().reach);
    if (!todo.empty()) h += fmt::format("<p><b>What to do:</b> {}.</p>\n", escape_xml(todo));
    h += "<p><small>No load, risk level or recommendation is given for a pier the flow did not "
         "reach (docs/assessment.md §1).</small></p>\n";
  } else {
    h += fmt::format("<p>{}</p>\n", escape_xml(verdict_summary(v)));
  }
  h += "<ul>\n";
  for (const assess::CheckResult& c : v.failing) {
    h += fmt::format("<li class=\"check-fail\"><b>FAIL</b> {} <small>(rule {})</small></li>\n",
                     escape_xml(check_text(c)), escape_xml(c.rule));
  }
  for (const assess::CheckResult& c : v.passing) {
    h += fmt::format("<li class=\"check-pass\"><b>pass</b> {}</li>\n", escape_xml(check_text(c)));
  }
  for (const assess::NotChecked& c : v.not_checked) {
    if (c.check == "pier" && a.piers.size() == 1) continue;  // the reason above says it
    h += fmt::format("<li class=\"check-none\"><b>not checked</b> {}</li>\n",
                     escape_xml(check_text(c)));
  }
  h += "</ul>\n";
  if (!v.failing.empty() || !v.passing.empty()) {
    h += "<p><small>Each check compares a figure of the run with the threshold of a rule of the "
         "rule table (docs/assessment.md §6).</small></p>\n";
  }
  return h + "</div>\n";
}

// The inputs of the run, near the top: geometry, material, bridge data, settings.
std::string inputs_html(const assess::Assessment& a) {
  std::string h = "<h2>Inputs</h2>\n<table>\n";
  std::string group;
  for (const detail::EchoRow& r : detail::input_rows(a)) {
    h += fmt::format("<tr><th>{}</th><th>{}</th><td>{}</td></tr>\n",
                     r.group == group ? std::string() : escape_xml(r.group), escape_xml(r.label),
                     escape_xml(r.value));
    group = r.group;
  }
  return h + "</table>\n";
}

// The quantities the run does not resolve, and what rests on them.
std::string resolution_html(const assess::Assessment& a) {
  const std::vector<std::string> lines = detail::unresolved_lines(a.main());
  if (lines.empty()) return "";
  std::string h =
      "<div class=\"warn\"><b>unresolved inputs:</b> the figures marked "
      "[unresolved] rest on them, and the verdict checks and rules built on them are "
      "not made; " +
      escape_xml(std::string(assess::kRefineAdvice)) +
      " (docs/assessment.md, \"Resolution of the inputs\").<ul>";
  for (const std::string& l : lines) h += "<li>" + escape_xml(l) + "</li>";
  return h + "</ul></div>\n";
}

std::string design_html(const assess::PierAssessment& p) {
  if (!p.reach.reached) return "";
  const assess::DesignLoads& d = p.design;
  std::string h = "<h2>Characteristic and design loads</h2>\n<p>" + escape_xml(d.basis) +
                  ". The simulated and the empirical loads are characteristic values; the "
                  "simulated figure governs unless it lies below every empirical estimate whose "
                  "inputs are resolved, and then the lowest of those governs.</p>\n"
                  "<table>\n<tr><th>load</th><th>simulated</th><th>empirical</th><th>governs</th>"
                  "<th>characteristic</th><th>factor</th><th>design</th></tr>\n";
  for (const assess::GoverningLoad* g : {&d.peak, &d.static_load}) {
    h += fmt::format(
        "<tr><td>{} load, {}</td><td>{}</td><td>{}</td><td>{}<br><small>{}</small></td>"
        "<td>{}</td><td>{:g}</td><td><b>{}</b>{}</td></tr>\n",
        g->kind, escape_xml(detail::load_name(p)), format_force(g->simulated_N),
        g->empirical_N ? format_force(g->empirical_N) + " (" + escape_xml(g->empirical_name) + ")"
                       : std::string("-"),
        escape_xml(g->governs), escape_xml(g->why), format_force(g->characteristic_N), g->factor,
        format_force(g->design_N),
        g->unresolved.empty() ? "" : "<br><small>[" + escape_xml(g->unresolved) + "]</small>");
  }
  if (d.shear_design_N) {
    h += fmt::format(
        "<tr><td>peak base shear</td><td>{}</td><td>-</td><td>simulated</td><td>{}</td>"
        "<td>{:g}</td><td><b>{}</b></td></tr>\n",
        format_force(d.shear_characteristic_N), format_force(d.shear_characteristic_N),
        d.dynamic_factor, format_force(d.shear_design_N));
    h += fmt::format(
        "<tr><td>peak overturning moment</td><td>{}</td><td>-</td><td>simulated</td><td>{}</td>"
        "<td>{:g}</td><td><b>{}</b></td></tr>\n",
        format_moment(d.moment_characteristic_N_m), format_moment(d.moment_characteristic_N_m),
        d.dynamic_factor, format_moment(d.moment_design_N_m));
  }
  return h + "</table>\n";
}

std::string findings_list(const std::vector<assess::Finding>& findings, bool with_because) {
  std::string out = "<ul>\n";
  for (const assess::Finding& f : findings) {
    out +=
        fmt::format("<li><b>{}</b>: {}{}</li>\n",
                    escape_xml(std::string(assess::to_string(f.topic))), escape_xml(f.text),
                    with_because ? " <small>(because " + escape_xml(f.because) + ")</small>" : "");
  }
  return out + "</ul>\n";
}

// The rules not applied because their figures are unresolved, each with its id.
std::string withheld_list(const std::vector<assess::Finding>& withheld) {
  if (withheld.empty()) return "";
  std::string out = "<small>withheld, their figures unresolved:</small><ul>\n";
  for (const assess::Finding& f : withheld) {
    out += fmt::format("<li><b>{}</b> ({}): {}</li>\n",
                       escape_xml(std::string(assess::to_string(f.topic))), escape_xml(f.rule),
                       escape_xml(f.text));
  }
  return out + "</ul>\n";
}

// The whole pier's figures in one line: "peak base shear, peak moment".
std::string pier_headline(const assess::PierAssessment& p) {
  const assess::PierLoadFigures& f = p.pier_loads;
  if (!f.available) return "-";
  return fmt::format("{}, {}", format_force(f.shear_peak_N), format_moment(f.moment_peak_N_m));
}

std::string pier_detail(const assess::PierAssessment& p) {
  const assess::PierLoadFigures& f = p.pier_loads;
  if (!f.available) return f.unavailable_reason;
  std::string text = fmt::format(
      "peak base shear at t = {:.3g} s; peak overturning moment about the base at t = {:.3g} s, "
      "resultant {} above the base; impact-face resultant {} above the base at the face peak",
      f.shear_peak_time_s, f.moment_peak_time_s, detail::optional_number(f.peak_height_m, "m"),
      detail::optional_number(f.face_peak_height_m, "m"));
  if (f.shear_static_N) {
    text += fmt::format("; static base shear {}, moment {}", format_force(f.shear_static_N),
                        format_moment(f.moment_static_N_m));
    if (f.static_height_m) text += ", resultant " + detail::number(*f.static_height_m, "m");
  }
  if (f.face_static_height_m) {
    text += fmt::format("; static impact-face resultant {} (hydrostatic h_d / 3: {})",
                        detail::number(*f.face_static_height_m, "m"),
                        detail::optional_number(f.face_static_height_hydrostatic_m, "m"));
  }
  return text;
}

// What the loads are, in words.
std::string load_definitions(const assess::PierAssessment& p) {
  if (!p.pier_loads.available) return "Loads: " + p.pier_loads.unavailable_reason + ".";
  const assess::SeriesPierLayout& L = p.pier_loads.layout;
  return fmt::format(
      "The approach flow runs along ({:g}, {:g}). Impact face: the pier particles under the part "
      "of the outline whose outward normal faces the approach flow; its load is the streamwise "
      "component of the force of the debris on them (eq. 22), over a projected width of {:.3g} m. "
      "Whole pier (net): the force on every pier particle, the upstream and downstream faces "
      "together. Base shear: the horizontal magnitude of the net force; overturning moment: the "
      "moment of the streamwise forces about the horizontal axis normal to the flow through the "
      "base point ({:g}, {:g}, {:g}) m, positive tipping the pier downstream; resultant height = "
      "moment / streamwise force.",
      L.approach_direction[0], L.approach_direction[1], L.face_width_m, L.base_point_m[0],
      L.base_point_m[1], L.base_point_m[2]);
}

std::string profile_text(const assess::Assessment& a) {
  const assess::PierAssessment& p = a.main();
  const assess::SeriesPierLayout& L = p.pier_loads.layout;
  return fmt::format(
      "Face-pressure profile: the streamwise force on the impact face in {} height bands of {:.3g} "
      "m (two particle layers) over each band's projected area (band height x {:.3g} m), "
      "filtered as the loads are; at the face peak (t = {:.3g} s){}. The hydrostatic line is "
      "rho g (h_d - z) on the final deposit depth at the pier h_d = {:.3g} m, rho = {:.4g} "
      "kg/m^3.",
      L.band_edges_z_m.size() - 1,
      L.band_edges_z_m.size() > 2 ? L.band_edges_z_m[1] - L.band_edges_z_m[0]
                                  : L.band_edges_z_m.back() - L.band_edges_z_m.front(),
      L.face_width_m, p.loads.peak_time_s,
      p.pier_loads.profile_static_Pa.empty()
          ? "; no static profile (the face load did not settle)"
          : fmt::format(" and the mean over the static window ({:.3g}-{:.3g} s)",
                        p.loads.window_start_s, p.loads.window_end_s),
      p.deposit.depth_at_pier_m, a.run.density_kg_m3);
}

std::string run_line(const assess::Assessment& a) {
  return fmt::format(
      "{} scene, resolution {} (dx = {:g} m), {} fluid and {} boundary particles; "
      "debris class {}, {:g} kN/m^3, density {:.4g} kg/m^3, Bingham viscosity {:g} Pa s",
      a.run.scene_type, a.run.resolution, a.run.dx_m, a.run.particles_fluid,
      a.run.particles_boundary, material::to_string(a.run.debris_class), a.run.unit_weight_kN_m3,
      a.run.density_kg_m3, a.run.viscosity_Pa_s);
}

// The document's head, the title and the run line.
std::string head_html(const assess::Assessment& a) {
  return fmt::format(
      "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n"
      "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n"
      "<link rel=\"icon\" href=\"data:,\">\n<title>pierflow assessment: {0}</title>\n"
      "<style>{1}</style>\n</head>\n<body>\n<h1>Debris-flow assessment of {2}: {0}</h1>\n"
      "<p class=\"sub\">{3}</p>\n",
      escape_xml(a.run.site_name), kStyle, escape_xml(a.main().pier.label),
      escape_xml(run_line(a)));
}

std::string warnings_html(const assess::Assessment& a) {
  std::string h;
  for (const std::string& w : a.warnings) {
    h += fmt::format("<div class=\"warn\"><b>warning:</b> {}</div>\n", escape_xml(w));
  }
  return h;
}

// The first screen of a pier the flow did not reach: how near it came, and no load figure.
std::string not_reached_glance_html(const assess::PierAssessment& p) {
  const assess::Reach& r = p.reach;
  std::string h = "<div class=\"glance\">\n";
  h += fmt::format(
      "<div class=\"card\"><h3>Load on the {}</h3><div class=\"big\">not assessed</div>"
      "<small>largest filtered load {} against the {} that counts as reaching the pier</small>"
      "</div>\n",
      escape_xml(detail::load_name(p)), format_force(r.largest_load_N),
      format_force(r.threshold_N));
  h += fmt::format(
      "<div class=\"card\"><h3>Flow front at the end</h3><div class=\"big\">{}</div>"
      "<small>{}</small></div>\n",
      !r.gap_m       ? std::string("-")
      : *r.gap_m < 0 ? fmt::format("{:.3g} m beyond", -*r.gap_m)
                     : fmt::format("{:.3g} m short", *r.gap_m),
      r.estimated_arrival_s ? fmt::format("advancing at {:.3g} m/s: arrival at about t = {:.3g} s",
                                          r.front_speed_m_s.value_or(0.0), *r.estimated_arrival_s)
      : r.front_stopped     ? std::string("stopped upstream")
      : r.front_passed      ? std::string("past the pier")
                            : std::string("not known"));
  h += "<div class=\"card\"><h3>Blockage risk</h3><div class=\"big risk-none\">not "
       "assessed</div>" +
       (p.risk.reasons.empty()
            ? std::string()
            : "<small>from the site data alone:</small>" + findings_list(p.risk.reasons, true)) +
       "</div>\n</div>\n";
  return h;
}

// The first screen: the cards an engineer reads first, what to do last.
std::string glance_html(const assess::Assessment& a) {
  const assess::PierAssessment& p = a.main();
  if (!p.reach.reached) return not_reached_glance_html(p);
  const assess::LoadFigures& L = p.loads;
  const std::string on = detail::load_name(p);
  std::string h = "<div class=\"glance\">\n";
  h += fmt::format(
      "<div class=\"card\"><h3>Peak load, {} (simulated, characteristic)</h3><div "
      "class=\"big\">{}</div>"
      "<small>streamwise, {} at t = {:.3g} s; raw maximum {}; whole pier (net) {}; design {} "
      "({} governs, x {:g}){}</small></div>\n",
      escape_xml(on), format_force(L.peak_N), escape_xml(a.settings.filter.kind()), L.peak_time_s,
      format_force(L.peak_raw_N), format_force(p.net_loads.peak_N),
      format_force(p.design.peak.design_N), escape_xml(p.design.peak.governs), p.design.peak.factor,
      escape_xml(detail::unresolved_mark(
          assess::resolution_note(p.resolution, assess::kPeakLoadRestsOn))));
  h += fmt::format(
      "<div class=\"card\"><h3>Static load, {} (simulated, characteristic)</h3><div "
      "class=\"big\">{}</div><small>{}; whole pier (net) {}{}</small></div>\n",
      escape_xml(on), L.static_N ? format_force(L.static_N) : "not settled",
      escape_xml(detail::static_text(L)),
      p.net_loads.static_N ? format_force(p.net_loads.static_N) : "not settled",
      escape_xml(detail::unresolved_mark(
          assess::resolution_note(p.resolution, assess::kStaticLoadRestsOn))));
  h += fmt::format(
      "<div class=\"card\"><h3>Blockage risk</h3><div class=\"big {}\">{}</div>{}</div>\n",
      risk_class(p.risk.blockage), escape_xml(p.risk.blockage),
      p.risk.reasons.empty() ? "<small>no blockage rule triggered</small>"
                             : findings_list(p.risk.reasons, true));
  h += fmt::format(
      "<div class=\"card\"><h3>Amplification and regime</h3><div class=\"big\">{}</div>"
      "<small>peak / static; at the pier Re = {:.3g}, Fr = {:.3g}: {}{}; the scene's estimate "
      "before the run Re0 = {} decided the closure ({})</small></div>\n",
      L.amplification ? fmt::format("{:.3g}", *L.amplification) : "-", p.regime.reynolds,
      p.regime.froude, escape_xml(std::string(assess::to_string(p.regime.verdict))),
      escape_xml(detail::unresolved_mark(p.regime.unresolved)),
      p.regime.estimate && p.regime.estimate->reynolds
          ? fmt::format("{:.3g}", *p.regime.estimate->reynolds)
          : std::string(p.regime.estimate ? "infinite" : "not recorded"),
      p.regime.closure_on ? "on" : "off");
  h += fmt::format(
      "<div class=\"card\"><h3>Base shear and overturning moment</h3><div "
      "class=\"big\">{}</div><small>{}</small></div>\n",
      escape_xml(pier_headline(p)), escape_xml(pier_detail(p)));
  h += "<div class=\"card todo\"><h3>What to do</h3>" +
       findings_list(p.risk.recommendations, true) + withheld_list(p.risk.withheld) +
       "</div>\n</div>\n";
  return h;
}

// The simulated figures are those of one spacing, and the spacing moves them.
std::string spacing_caveat(const assess::Assessment& a) {
  return fmt::format(
      "Every simulated figure is that of this run's spacing, dx = {:g} m, and moves with it: the "
      "static load on the impact face of the study's viscous flume fell from 16.2 to 9.1 N "
      "between dx = 0.04 and 0.015 m, its deposit spreading wider at every step, and had not "
      "converged (docs/accuracy.md). pierflow study shows how this site's figures move.",
      a.run.dx_m);
}

// Which figures are simulated and which empirical, and where the model is out of its range.
std::string provenance_html(const assess::Assessment& a, const assess::PierAssessment& p) {
  std::string h =
      "<p><b>Simulated</b> (3-D SPH, continuum Bingham debris, docs/theory.md): the force and "
      "impact velocity series, the vacuum zone, the deposit and the run-up. <span "
      "class=\"emp\">Empirical</span> "
      "(formulas from the literature, not simulated): the cross-check loads, the boulder impact, "
      "the empirical run-up and the HEC-18 local scour. Block stones are not in the continuum "
      "model. " +
      escape_xml(spacing_caveat(a)) + "</p>\n";
  if (!p.regime.note.empty()) {
    h += fmt::format("<div class=\"warn\"><b>model range:</b> {}</div>\n",
                     escape_xml(p.regime.note));
  }
  return h;
}

std::string key_figures_html(const assess::Assessment& a) {
  std::string h = "<h2>Key figures</h2>\n<table>\n";
  for (const detail::Row& r : detail::key_rows(a)) {
    h += fmt::format("<tr><th>{}</th><td>{}</td></tr>\n", escape_xml(r.label), escape_xml(r.value));
  }
  return h + "</table>\n";
}

// The settle test as the loads were judged by it (docs/assessment.md §1).
std::string settle_test_text(const assess::Assessment& a) {
  const assess::LoadFigures& L = a.main().loads;
  const assess::SettleCriteria& c = a.settings.settle;
  return fmt::format(
      "final window of clamp({:g} x record, {:g} s, {:g} s) = {:.3g}-{:.3g} s; "
      "filtered force within +-{:g} % of its window mean ({}, range "
      "{}); mean impact velocity in the window at most {:g} % of "
      "the approach velocity",
      c.window_fraction, c.min_window_s, c.max_window_s, L.window_start_s, L.window_end_s,
      100 * c.band_fraction, report::format_force(L.window_mean_N, 4),
      report::format_force_range(L.window_min_N, L.window_max_N, 4),
      100 * c.rest_velocity_fraction);
}

// The force figure, what the loads are, the filter and the settle test, and the face-pressure
// profile.
std::string loads_html(const assess::Assessment& a, const RunFigures& fig) {
  const assess::PierAssessment& p = a.main();
  const assess::LoadFigures& L = p.loads;
  std::string h = "<h2>Loads</h2>\n<figure>" + fig.force + "</figure>\n";
  h += "<p>" + escape_xml(load_definitions(p)) + "</p>\n";
  h += fmt::format("<p>Filter: {}. Static load ({}): {}. Settle test: {}.</p>\n",
                   escape_xml(a.settings.filter.kind()), escape_xml(detail::load_name(p)),
                   escape_xml(detail::static_text(L)), escape_xml(settle_test_text(a)));
  if (!L.not_settled_reasons.empty()) {
    h += "<p>Not settled because:</p><ul>";
    for (const std::string& r : L.not_settled_reasons) h += "<li>" + escape_xml(r) + "</li>";
    h += "</ul>\n";
  }
  if (p.pier_loads.available) {
    h += "<figure>" + fig.profile + "</figure>\n";
    h += "<p>" + escape_xml(profile_text(a)) + "</p>\n";
    if (!p.pier_loads.notes.empty()) {
      h += "<ul>";
      for (const std::string& n : p.pier_loads.notes) h += "<li>" + escape_xml(n) + "</li>";
      h += "</ul>\n";
    }
  }
  return h;
}

std::string cross_checks_html(const assess::PierAssessment& p) {
  std::string h = "<h2>Empirical cross-checks <span class=\"emp\">(not simulated)</span></h2>\n";
  h += fmt::format(
      "<p>Inputs from the simulation near the pier: v = {:.3g} m/s ({}); h = {:.3g} m ({}); "
      "rho = {:.4g} kg/m^3 ({}); D = {:.3g} m (pier width normal to the flow).</p>\n",
      p.flow.v_m_s, escape_xml(p.flow.v_how), p.flow.h_m, escape_xml(p.flow.h_how),
      p.flow.rho_kg_m3, escape_xml(p.flow.rho_how), p.width_normal_m);
  h += "<table>\n<tr><th>check</th><th>formula</th><th>coefficient</th><th>estimate</th>"
       "<th>simulated</th><th>simulated / estimate</th><th>source</th></tr>\n";
  for (const assess::CrossCheck& c : p.cross_checks) {
    h += fmt::format(
        "<tr><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}{}</td></"
        "tr>\n",
        escape_xml(c.name), escape_xml(c.formula), escape_xml(c.coefficient),
        format_force(c.estimate_N),
        c.simulated_N ? format_force(c.simulated_N) + " (" + c.compared_with + ")" : "-",
        c.ratio ? fmt::format("{:.3g}", *c.ratio) : "-", escape_xml(c.source),
        (c.note.empty() ? "" : "<br><small>" + escape_xml(c.note) + "</small>") +
            (c.unresolved.empty()
                 ? ""
                 : "<br><small class=\"check-fail\">[" + escape_xml(c.unresolved) + "]</small>"));
  }
  return h + "</table>\n";
}

// Impact velocity, vacuum zone, run-up and deposit.
std::string flow_around_pier_html(const assess::Assessment& a, const RunFigures& fig) {
  const assess::PierAssessment& p = a.main();
  std::string h = "<h2>Flow around the pier</h2>\n<figure>" + fig.velocity + "</figure>\n";
  h += "<figure>" + fig.vacuum + "</figure>\n";
  h += fmt::format(
      "<p>Vacuum zone (dry wake): largest length {} at t = {:.3g} s, largest width {} at "
      "t = {:.3g} s; {}; {}. A deposit-grid column is wet when its equivalent thickness is at "
      "least {:.3g} m (one fluid particle in the {:.3g} m cell).</p>\n",
      detail::number(p.vacuum.max_length_m, "m"), p.vacuum.max_length_time_s,
      detail::number(p.vacuum.max_width_m, "m"), p.vacuum.max_width_time_s,
      p.vacuum.opens_at_s ? fmt::format("opens at t = {:.3g} s", *p.vacuum.opens_at_s)
                          : std::string("no wake formed"),
      p.vacuum.opens_at_s
          ? (p.vacuum.closes_at_s ? fmt::format("closes at t = {:.3g} s", *p.vacuum.closes_at_s)
                                  : std::string("still open at the end of the run"))
          : std::string("nothing to close"),
      a.wet_threshold_m, a.run.cell_m);
  h += "<figure>" + fig.runup + "</figure>\n";
  h += "<figure>" + fig.deposit + "</figure>\n";
  h += fmt::format(
      "<p>Deposit at t = {:.3g} s: depth at the pier {}, thickness {} to {} over a wetted area of "
      "{:.3g} m^2. Run-up height at the impact face {} (t = {:.3g} s), {} above the approach "
      "depth; empirical 1.6 v^2/2g = {}.</p>\n",
      p.deposit.final_time_s, detail::number(p.deposit.depth_at_pier_m, "m"),
      detail::number(p.deposit.min_thickness_m, "m"),
      detail::number(p.deposit.max_thickness_m, "m"), p.deposit.wetted_area_m2,
      detail::number(p.deposit.runup_height_max_m, "m"), p.deposit.runup_time_s,
      detail::number(p.deposit.runup_m, "m"), detail::number(p.deposit.runup_empirical_m, "m"));
  return h;
}

std::string regime_html(const assess::PierAssessment& p) {
  return fmt::format(
      "<h2>Flow regime</h2>\n"
      "<p>Re = v rho h / eta_b = {:.3g} (eta_b = {:g} Pa s, docs/theory.md eq. 24), Fr = v / "
      "sqrt(g h) = {:.3g}: <b>{}</b> (laminar below {:g}, turbulent above {:g}){}. {}</p>\n"
      "<p>{}{}</p>\n",
      p.regime.reynolds, p.regime.eta_Pa_s, p.regime.froude,
      escape_xml(std::string(assess::to_string(p.regime.verdict))),
      material::kLowerCriticalReynolds, material::kUpperCriticalReynolds,
      escape_xml(detail::unresolved_mark(p.regime.unresolved)), escape_xml(p.regime.note),
      p.regime.contradicts ? "<b>The estimate and the flow at the pier disagree.</b> " : "",
      escape_xml(p.regime.comparison));
}

// Every rule that triggered, with the blockage points they add up to.
std::string risk_html(const assess::PierAssessment& p) {
  std::string h =
      "<h2>Risk and recommendations</h2>\n<table>\n<tr><th>rule</th><th>topic</th><th>what</th>"
      "<th>because</th></tr>\n";
  for (const auto* list : {&p.risk.reasons, &p.risk.recommendations, &p.risk.withheld}) {
    for (const assess::Finding& f : *list) {
      h += fmt::format("<tr><td>{}</td><td>{}</td><td>{}</td><td>{}</td></tr>\n",
                       escape_xml(f.rule), escape_xml(std::string(assess::to_string(f.topic))),
                       escape_xml(f.text), escape_xml(f.because));
    }
  }
  return h + fmt::format(
                 "</table>\n<p>Blockage: {} point(s), 0 low, 1-2 medium, 3 or more high. The "
                 "rules and the sources of their thresholds are listed in "
                 "docs/assessment.md.</p>\n",
                 p.risk.points);
}

// One row per pier where the scene has several; nothing otherwise.
std::string all_piers_html(const assess::Assessment& a) {
  if (a.piers.size() < 2) return "";
  std::string h = fmt::format(
      "<h2>All piers</h2>\n<table><tr><th>pier</th><th>peak, {0}</th><th>static, {0}</th>"
      "<th>peak, whole pier (net)</th><th>static, whole pier (net)</th><th>overturning moment "
      "peak</th><th>blockage</th></tr>\n",
      escape_xml(detail::load_name(a.main())));
  for (const assess::PierAssessment& q : a.piers) {
    h += fmt::format(
        "<tr><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td></"
        "tr>\n",
        q.pier.label, format_force(q.loads.peak_N), format_force(q.loads.static_N),
        format_force(q.net_loads.peak_N), format_force(q.net_loads.static_N),
        q.pier_loads.available ? format_moment(q.pier_loads.moment_peak_N_m) : "-",
        q.risk.blockage);
  }
  return h + "</table>\n";
}

std::string footer_html(const assess::Assessment& a) {
  return fmt::format("<p><small>Run directory {}; run {}; {}.</small></p>\n</body>\n</html>\n",
                     escape_xml(a.run.dir.filename().string()),
                     a.run.complete ? "complete" : "incomplete", escape_xml(build_footer(a)));
}

}  // namespace

std::string run_report_html(const assess::Assessment& a, const RunFigures& fig) {
  const assess::PierAssessment& p = a.main();
  return head_html(a) + verdict_html(a) + resolution_html(a) + warnings_html(a) + inputs_html(a) +
         glance_html(a) + provenance_html(a, p) + key_figures_html(a) + design_html(p) +
         loads_html(a, fig) + cross_checks_html(p) + flow_around_pier_html(a, fig) +
         regime_html(p) + risk_html(p) + all_piers_html(a) + footer_html(a);
}

std::string run_report_markdown(const assess::Assessment& a) {
  const assess::PierAssessment& p = a.main();
  const assess::LoadFigures& L = p.loads;
  std::string m = fmt::format("# Debris-flow assessment of {}: {}\n\n{}\n\n", p.pier.label,
                              a.run.site_name, run_line(a));
  const assess::Verdict& v = a.verdict;
  m += fmt::format("## Verdict: {}\n\n", assess::to_string(v.outcome));
  if (v.outcome == assess::Outcome::not_assessed) {
    m += "**Not assessed:** " + v.why + ".\n\n";
    const std::string todo = assess::what_to_do(p.reach);
    if (!todo.empty()) m += "**What to do:** " + todo + ".\n\n";
    m += "No load, risk level or recommendation is given for a pier the flow did not reach "
         "(docs/assessment.md §1).\n\n";
  } else {
    m += verdict_summary(v) + "\n\n";
  }
  for (const assess::CheckResult& c : v.failing) {
    m += "* **FAIL** " + check_text(c) + " (rule " + c.rule + ")\n";
  }
  for (const assess::CheckResult& c : v.passing) m += "* pass: " + check_text(c) + "\n";
  for (const assess::NotChecked& c : v.not_checked) {
    if (c.check == "pier" && a.piers.size() == 1) continue;
    m += "* not checked: " + check_text(c) + "\n";
  }
  m += "\n";
  if (const std::vector<std::string> lines = detail::unresolved_lines(p); !lines.empty()) {
    m += "> **unresolved inputs:** the figures marked [unresolved] rest on them, and the verdict "
         "checks and rules built on them are not made; " +
         std::string(assess::kRefineAdvice) + ".\n>\n";
    for (const std::string& l : lines) m += "> * " + l + "\n";
    m += "\n";
  }
  for (const std::string& w : a.warnings) m += "> **warning:** " + w + "\n\n";
  m += "## Inputs\n\n| | input | value |\n|---|---|---|\n";
  {
    std::string group;
    for (const detail::EchoRow& r : detail::input_rows(a)) {
      m += "| " + (r.group == group ? std::string() : r.group) + " | " + r.label + " | " + r.value +
           " |\n";
      group = r.group;
    }
  }
  m += "\n";
  const std::string on = detail::load_name(p);
  if (!p.reach.reached) {
    m += fmt::format(
        "* **Load on the {}:** not assessed (largest filtered load {} against the {} that "
        "counts as reaching the pier)\n* **Blockage risk:** not assessed",
        on, format_force(p.reach.largest_load_N), format_force(p.reach.threshold_N));
    for (const assess::Finding& f : p.risk.reasons) m += "; from the site data: " + f.because;
    m += "\n";
  } else {
    m += fmt::format(
        "* **Peak load, {} (simulated, characteristic):** {} at t = {:.3g} s ({}); raw maximum "
        "{}; whole pier (net) {}{}\n",
        on, format_force(L.peak_N), L.peak_time_s, a.settings.filter.kind(),
        format_force(L.peak_raw_N), format_force(p.net_loads.peak_N),
        detail::unresolved_mark(assess::resolution_note(p.resolution, assess::kPeakLoadRestsOn)));
    m += fmt::format(
        "* **Static load, {} (simulated, characteristic):** {}; whole pier (net) {}{}\n", on,
        detail::static_text(L),
        p.net_loads.static_N ? format_force(p.net_loads.static_N) : "not settled",
        detail::unresolved_mark(assess::resolution_note(p.resolution, assess::kStaticLoadRestsOn)));
    m += fmt::format("* **Base shear and overturning moment:** {}; {}\n", pier_headline(p),
                     pier_detail(p));
    m += "* **Blockage risk:** " + p.risk.blockage;
    for (const assess::Finding& f : p.risk.reasons) m += "; " + f.because;
    m += "\n* **What to do:**\n";
    for (const assess::Finding& f : p.risk.recommendations) {
      m += fmt::format("  * {}: {} (because {})\n", assess::to_string(f.topic), f.text, f.because);
    }
    for (const assess::Finding& f : p.risk.withheld) {
      m += fmt::format("  * withheld, {} ({}): {}\n", assess::to_string(f.topic), f.rule, f.text);
    }
  }
  m += "\nSimulated: force and velocity series, vacuum zone, deposit, run-up. Empirical (not "
       "simulated): cross-check loads, boulder impact, empirical run-up, HEC-18 scour. " +
       spacing_caveat(a) + "\n\n";
  if (!p.regime.note.empty()) m += "> **model range:** " + p.regime.note + "\n\n";
  m += "## Key figures\n\n| figure | value |\n|---|---|\n";
  for (const detail::Row& r : detail::key_rows(a)) m += "| " + r.label + " | " + r.value + " |\n";
  if (p.reach.reached) {
    m += "\n## Characteristic and design loads\n\n" + p.design.basis +
         ". The simulated and the empirical loads are characteristic values; the simulated figure "
         "governs unless it lies below every empirical estimate whose inputs are resolved, and "
         "then the lowest of those governs.\n\n| load | value |\n|---|---|\n";
    for (const detail::Row& r : detail::design_rows(p)) {
      m += "| " + r.label + " | " + r.value + " |\n";
    }
  }
  m += "\n## Loads\n\n![force](figures/force.svg)\n\n" + load_definitions(p) + "\n\n";
  m += "Filter: " + a.settings.filter.kind() + ".\n\n";
  for (const std::string& r : L.not_settled_reasons) m += "* not settled: " + r + "\n";
  if (p.pier_loads.available) {
    m += "\n![face-pressure profile](figures/profile.svg)\n\n" + profile_text(a) + "\n\n";
    for (const std::string& n : p.pier_loads.notes) m += "* " + n + "\n";
  }
  m += fmt::format(
      "\n## Empirical cross-checks (not simulated)\n\nInputs: v = {:.3g} m/s ({}); h = {:.3g} m "
      "({}); rho = {:.4g} kg/m^3 ({}); D = {:.3g} m.\n\n| check | formula | coefficient | estimate "
      "| simulated | simulated / estimate | source |\n|---|---|---|---|---|---|---|\n",
      p.flow.v_m_s, p.flow.v_how, p.flow.h_m, p.flow.h_how, p.flow.rho_kg_m3, p.flow.rho_how,
      p.width_normal_m);
  for (const assess::CrossCheck& c : p.cross_checks) {
    m += fmt::format(
        "| {} | `{}` | {} | {} | {} | {} | {} |\n", c.name, c.formula, c.coefficient,
        format_force(c.estimate_N),
        c.simulated_N ? format_force(c.simulated_N) + " (" + c.compared_with + ")" : "-",
        c.ratio ? fmt::format("{:.3g}", *c.ratio) : "-",
        c.source + detail::unresolved_mark(c.unresolved));
  }
  m += "\n## Flow around the pier\n\n![impact velocity](figures/velocity.svg)\n\n"
       "![vacuum zone](figures/vacuum.svg)\n\n![run-up](figures/runup.svg)\n\n"
       "![deposit](figures/deposit.svg)\n\n";
  m += fmt::format(
      "Wet threshold {:.3g} m (one particle per {:.3g} m cell). Regime at the pier: Re = {:.3g}, "
      "Fr = {:.3g}, {}{}.\n\n{}\n\n## Risk and recommendations\n\n| rule | topic | what | "
      "because |\n|---|---|---|---|\n",
      a.wet_threshold_m, a.run.cell_m, p.regime.reynolds, p.regime.froude,
      assess::to_string(p.regime.verdict), detail::unresolved_mark(p.regime.unresolved),
      p.regime.comparison);
  for (const auto* list : {&p.risk.reasons, &p.risk.recommendations, &p.risk.withheld}) {
    for (const assess::Finding& f : *list) {
      m += fmt::format("| {} | {} | {} | {} |\n", f.rule, assess::to_string(f.topic), f.text,
                       f.because);
    }
  }
  m += fmt::format("\nRun directory {}; run {}; {}.\n", a.run.dir.filename().string(),
                   a.run.complete ? "complete" : "incomplete", build_footer(a));
  return m;
}

void write_run_report(const assess::Assessment& a) {
  const RunFigures fig = run_figures(a);
  const fs::path dir = a.run.dir;
  fs::create_directories(dir / kFiguresDir);
  const std::pair<const char*, const std::string*> files[] = {
      {"force.svg", &fig.force},   {"profile.svg", &fig.profile}, {"velocity.svg", &fig.velocity},
      {"vacuum.svg", &fig.vacuum}, {"deposit.svg", &fig.deposit}, {"runup.svg", &fig.runup}};
  for (const auto& [name, svg] : files) {
    if (svg->empty()) {
      std::filesystem::remove(dir / kFiguresDir / name);  // an older run's, now without content
    } else {
      report::write_file_atomic(dir / kFiguresDir / name, *svg);
    }
  }
  report::write_file_atomic(dir / rundir::kReportMarkdownFile, run_report_markdown(a));
  report::write_file_atomic(dir / rundir::kReportHtmlFile, run_report_html(a, fig));
}

}  // namespace pierflow::pages
