#include "summary_rows.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "pierflow/pages/pages.hpp"
#include "pierflow/report/quantity.hpp"
#include "pierflow/site/site.hpp"
#include "pierflow/version.hpp"

namespace pierflow::pages {

std::string format_force(std::optional<double> N) {
  if (!N || !std::isfinite(*N)) return "-";
  return report::format_force(*N);
}

std::string format_moment(std::optional<double> N_m) {
  if (!N_m || !std::isfinite(*N_m)) return "-";
  return report::format_moment(*N_m);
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
  return p.load_component == assess::LoadComponent::impact_face ? "impact face"
                                                                : "whole pier (net)";
}

std::string unresolved_mark(const std::string& note) {
  return note.empty() ? std::string() : " [" + note + "]";
}

std::vector<std::string> unresolved_lines(const assess::PierAssessment& p) {
  std::vector<std::string> lines;
  for (const assess::QuantityResolution& q : p.resolution.quantities) {
    if (q.resolved) continue;
    lines.push_back(
        fmt::format("{}: {} rest on it", assess::unresolved_text(q), fmt::join(q.rests_on, ", ")));
  }
  return lines;
}

namespace {

std::string source_of(const nlohmann::json& sources, const char* key) {
  const auto it = sources.find(key);
  return it != sources.end() && it->is_string() ? " (" + it->get<std::string>() + ")" : "";
}

std::string opt(const std::optional<double>& v, const char* format_unit) {
  return v ? fmt::format(fmt::runtime(format_unit), *v) : std::string("-");
}

}  // namespace

std::vector<EchoRow> input_rows(const assess::Assessment& a) {
  const assess::RunRecord& r = a.run;
  const assess::RunInputs& in = r.inputs;
  std::vector<EchoRow> rows;
  // Geometry: the channel and each pier.
  if (r.site && r.site->scene_type() == site::SceneType::flume) {
    const site::FlumeScene& f = std::get<site::FlumeScene>(r.site->scene);
    rows.push_back(
        {"geometry", "channel (flume)",
         fmt::format("trough {:g} m wide, {:g} m long at {:g} deg, walls {:g} m; "
                     "release tank {:g} m, release {:.4g} m^3; platform {:g} x {:g} m, "
                     "walls {:g} m",
                     f.trough_width_m, f.trough_length_m, f.trough_slope_deg,
                     f.trough_wall_height_m, f.release_tank_length_m, f.release_volume_m3,
                     f.platform_length_m, f.platform_width_m, f.platform_wall_height_m)});
  } else if (r.site && r.site->scene_type() == site::SceneType::terrain) {
    const site::TerrainScene& t = std::get<site::TerrainScene>(r.site->scene);
    std::string walls;
    for (site::WindowSide side : t.walls)
      walls += fmt::format("{}{}", walls.empty() ? "" : ", ",
                           site::kWindowSideNames[static_cast<int>(side)]);
    const terrain::Raster* m = t.raster.get();
    rows.push_back(
        {"geometry", "ground (terrain)",
         fmt::format(
             "elevation model {} ({}, {}; cells {:g} x {:g} m); window x {:.2f}..{:.2f} m, "
             "y {:.2f}..{:.2f} m; walls: {}",
             t.elevation_model, m && !m->crs.empty() ? m->crs : "no CRS",
             m ? m->horizontal_unit : "-", m ? m->cell_x_m : 0.0, m ? m->cell_y_m : 0.0,
             t.window.x_min_m, t.window.x_max_m, t.window.y_min_m, t.window.y_max_m,
             walls.empty() ? "none" : walls + fmt::format(", {:g} m high", t.wall_height_m))});
    if (t.inflow) {
      const site::Inflow& in = *t.inflow;
      const site::Hydrograph& h = in.hydrograph;
      rows.push_back(
          {"geometry", "inflow",
           fmt::format("section ({:.2f}, {:.2f}) to ({:.2f}, {:.2f}) m, velocity at most {:g} m/s; "
                       "{}",
                       in.from_m[0], in.from_m[1], in.to_m[0], in.to_m[1], in.max_velocity_m_s,
                       h.triangular
                           ? fmt::format("triangular hydrograph: peak {:g} m^3/s at {:g} s, "
                                         "volume {:g} m^3",
                                         h.peak_m3_s, h.time_to_peak_s, h.volume_m3)
                           : fmt::format("hydrograph of {} points over {:g} s", h.points.size(),
                                         h.points.back()[0]))});
    }
    if (t.pond_elevation_m) {
      rows.push_back(
          {"geometry", "pond",
           fmt::format("debris at rest below z = {:g} m at t = 0", *t.pond_elevation_m)});
    }
  } else if (r.site) {
    const site::TankScene& t = std::get<site::TankScene>(r.site->scene);
    rows.push_back({"geometry", "channel (tank)",
                    fmt::format("tank {:g} x {:g} m, walls {:g} m; column {:g} x {:g} m, {:g} m "
                                "high; still layer {:g} m",
                                t.tank_length_m, t.tank_width_m, t.tank_height_m, t.column_length_m,
                                t.column_width_m, t.column_height_m, t.still_depth_m)});
  } else {
    rows.push_back({"geometry", "channel", r.scene_type + " (site file not read)"});
  }
  for (const assess::PierFootprint& p : r.piers) {
    const std::string size = p.shape == site::PierShape::cylinder
                                 ? fmt::format("diameter {:g} m", p.width_m)
                                 : fmt::format("{:g} m wide, {:g} m long, long axis at {:g} deg",
                                               p.width_m, p.length_m, p.orientation_deg);
    rows.push_back(
        {"geometry", p.label,
         fmt::format("{}, {}, centre ({:g}, {:g}) m, height {:g} m above its base at "
                     "z = {:g} m",
                     site::to_string(p.shape), size, p.x_m, p.y_m, p.height_m, p.base_z_m)});
  }
  // Material.
  rows.push_back({"material", "debris",
                  fmt::format("class {}, unit weight {:g} kN/m^3, density {:.4g} kg/m^3{}",
                              material::to_string(r.debris_class), r.unit_weight_kN_m3,
                              r.density_kg_m3, source_of(in.material_sources, "density_kg_m3"))});
  rows.push_back({"material", "mapping", r.material_mapping});
  rows.push_back(
      {"material", "SPH parameters",
       fmt::format("Bingham viscosity eta_b {:g} Pa s{}; friction mu {}{}; cohesion c {}{}; "
                   "pore-pressure ratio {}{}{}",
                   r.viscosity_Pa_s, source_of(in.material_sources, "viscosity_Pa_s"),
                   opt(in.friction, "{:.3g}"), source_of(in.material_sources, "friction"),
                   opt(in.cohesion_Pa, "{:g} Pa"), source_of(in.material_sources, "cohesion_Pa"),
                   opt(in.pore_pressure_ratio, "{:.3g}"),
                   source_of(in.material_sources, "pore_pressure_ratio"),
                   r.extrapolated ? "; extrapolated beyond the calibrated table" : "")});
  // Bridge data and the design section.
  auto given = [](const std::optional<double>& v) {
    return v ? fmt::format("{:g} m", *v) : std::string("not given");
  };
  rows.push_back({"bridge", "deck",
                  fmt::format("clearance (bed to soffit) {}; opening width {}",
                              given(r.deck_clearance_m), given(r.opening_width_m))});
  rows.push_back({"bridge", "foundation", "founding depth " + given(r.foundation_depth_m)});
  rows.push_back({"bridge", "design boulder", given(r.boulder_m)});
  rows.push_back({"bridge", "partial factors",
                  r.design.given ? fmt::format("dynamic {:g}, static {:g} (site file, design)",
                                               r.design.dynamic_factor(), r.design.static_factor())
                                 : std::string("none given: 1.0, loads characteristic")});
  // Settings.
  rows.push_back(
      {"settings", "preset and spacing",
       fmt::format("{}{}, dx = {:g} m ({}), h/dx = {}, kernel {}",
                   in.preset.empty() ? std::string("-") : in.preset,
                   in.dx_from_preset ? "" : " (dx given)", r.dx_m,
                   r.resolution.empty() ? std::string("-") : r.resolution,
                   opt(in.h_over_dx, "{:g}"), in.kernel.empty() ? std::string("-") : in.kernel)});
  rows.push_back({"settings", "viscosity cap and viscous step",
                  fmt::format("eta_max {}, {} viscous step", opt(in.eta_max_Pa_s, "{:.3g} Pa s"),
                              in.viscous_step.empty() ? std::string("-") : in.viscous_step)});
  rows.push_back(
      {"settings", "duration, outputs, threads",
       fmt::format("{} simulated, snapshots every {}, {} thread(s); {} fluid and {} boundary "
                   "particles",
                   opt(in.duration_s, "{:g} s"), opt(in.output_interval_s, "{:g} s"),
                   in.threads ? std::to_string(*in.threads) : std::string("-"), r.particles_fluid,
                   r.particles_boundary)});
  rows.push_back(
      {"settings", "turbulence closure",
       fmt::format("{} ({}), artificial viscosity alpha {}", r.turbulence_closure ? "on" : "off",
                   in.closure_setting.empty() ? std::string("-") : in.closure_setting,
                   opt(in.artificial_viscosity_alpha, "{:g}"))});
  return rows;
}

std::vector<Row> design_rows(const assess::PierAssessment& p) {
  const assess::DesignLoads& d = p.design;
  std::vector<Row> rows;
  auto row = [&](const char* label, const assess::GoverningLoad& g) {
    if (g.governs == "none") {
      rows.push_back({label, "- (" + g.why + ")"});
      return;
    }
    rows.push_back(
        {label, fmt::format("characteristic {} ({} governs: {}); design {} (x {:g}){}",
                            format_force(g.characteristic_N), g.governs, g.why,
                            format_force(g.design_N), g.factor, unresolved_mark(g.unresolved))});
  };
  row("peak load on the impact face", d.peak);
  row("static load on the impact face", d.static_load);
  if (d.shear_design_N) {
    rows.push_back({"peak base shear (simulated)",
                    fmt::format("characteristic {}; design {} (x {:g})",
                                format_force(d.shear_characteristic_N),
                                format_force(d.shear_design_N), d.dynamic_factor)});
    rows.push_back({"peak overturning moment (simulated)",
                    fmt::format("characteristic {}; design {} (x {:g})",
                                format_moment(d.moment_characteristic_N_m),
                                format_moment(d.moment_design_N_m), d.dynamic_factor)});
  }
  return rows;
}

std::vector<Row> key_rows(const assess::Assessment& a) {
  const assess::PierAssessment& p = a.main();
  const assess::PierLoadFigures& f = p.pier_loads;
  const bool face = p.load_component == assess::LoadComponent::impact_face;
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
         fmt::format(
             "{} at t = {:.3g} s filtered; raw {} at t = {:.3g} s{}", format_force(L.peak_N),
             L.peak_time_s, format_force(L.peak_raw_N), L.peak_raw_time_s,
             unresolved_mark(assess::resolution_note(p.resolution, assess::kPeakLoadRestsOn)))});
    rows.push_back(
        {"static load, " + what, static_text(L) + unresolved_mark(assess::resolution_note(
                                                      p.resolution, assess::kStaticLoadRestsOn))});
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
    rows.push_back({"overturning moment about the base: peak / static",
                    fmt::format("{} at t = {:.3g} s / {}", format_moment(f.moment_peak_N_m),
                                f.moment_peak_time_s, format_moment(f.moment_static_N_m))});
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
  std::string cross_note;
  for (const assess::CrossCheck& c : p.cross_checks) {
    if (c.compared_with != "peak") continue;
    if (!c.unresolved.empty()) cross_note = c.unresolved;
    lo = std::min(lo, c.estimate_N);
    hi = std::max(hi, c.estimate_N);
  }
  rows.push_back({"empirical peak estimates",
                  lo <= hi ? fmt::format("{} to {} (see cross-checks; compared with the {}){}",
                                         format_force(lo), format_force(hi), load_name(p),
                                         unresolved_mark(cross_note))
                           : std::string("- (no flow at the pier)")});
  if (p.reach.reached) {
    rows.push_back({"design loads (peak / static, impact face)",
                    fmt::format("{} / {} ({})", format_force(p.design.peak.design_N),
                                format_force(p.design.static_load.design_N), p.design.basis)});
  } else {
    rows.push_back({"design loads (peak / static, impact face)", "- (not assessed)"});
  }
  rows.push_back({"approach velocity v",
                  number(p.flow.v_m_s, "m/s") + unresolved_mark(assess::resolution_note(
                                                    p.resolution, {assess::Quantity::velocity}))});
  rows.push_back(
      {"flow depth h at the pier",
       number(p.flow.h_m, "m") +
           (p.flow.h_m > 0.0 && a.run.dx_m > 0.0
                ? fmt::format(" ({:.2g} dx)", p.flow.h_m / a.run.dx_m)
                : std::string()) +
           unresolved_mark(assess::resolution_note(p.resolution, {assess::Quantity::flow_depth}))});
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
  if (p.reach.reached) {
    const assess::FlowTop top = assess::flow_top(p.rule_inputs);
    rows.push_back(
        {"flow top at the pier (deposit + governing run-up) / pier height",
         fmt::format("{} ({} governs) / {}{}", number(top.governing_m, "m"), top.governs,
                     optional_number(p.rule_inputs.pier_height_m, "m"),
                     p.rule_inputs.pier_height_m && *p.rule_inputs.pier_height_m < top.governing_m
                         ? ": the pier is overtopped"
                         : "")});
  }
  rows.push_back(
      {"run-up height at the impact face",
       fmt::format("{} (rise {} above h; empirical 1.6 v^2/2g: {})",
                   number(p.deposit.runup_height_max_m, "m"), number(p.deposit.runup_m, "m"),
                   number(p.deposit.runup_empirical_m, "m"))});
  rows.push_back(
      {"Re / Fr / regime at the pier (simulated flow)",
       fmt::format("{:.3g} / {:.3g} / {}{}", p.regime.reynolds, p.regime.froude,
                   assess::to_string(p.regime.verdict), unresolved_mark(p.regime.unresolved))});
  rows.push_back(
      {"Re0 before the run (scene's estimate, decided the closure)",
       p.regime.estimate
           ? fmt::format(
                 "{} / {}; closure {}",
                 p.regime.estimate->reynolds ? fmt::format("{:.3g}", *p.regime.estimate->reynolds)
                                             : std::string("infinite"),
                 assess::to_string(p.regime.estimate_verdict), p.regime.closure_on ? "on" : "off")
           : fmt::format("not recorded; closure {}", p.regime.closure_on ? "on" : "off")});
  rows.push_back({"blockage risk", p.risk.blockage});
  return rows;
}

}  // namespace detail
}  // namespace pierflow::pages
