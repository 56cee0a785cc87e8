// The summary.json keys of the assessment (docs/output-format.md).
#include <string>
#include <utility>

#include <fmt/format.h>

#include "pierflow/assess/assessment.hpp"
#include "pierflow/material/material.hpp"
#include "pierflow/report/json.hpp"
#include "pierflow/rundir/layout.hpp"
#include "pierflow/version.hpp"

namespace pierflow::assess {
namespace {

using nlohmann::json;

json optional_number(const std::optional<double>& v) {
  return v ? json(*v) : json(nullptr);
}

json optional_text(const std::string& text) {
  return text.empty() ? json(nullptr) : json(text);
}

json loads_json(const PierAssessment& p, const LoadFigures& L, std::string component,
                const Settings& s) {
  json j = {
      {"pier", p.pier.label},
      {"component", std::move(component)},
      {"filter", {{"kind", s.filter.kind()}, {"cutoff_Hz", s.filter.cutoff_Hz}}},
      {"reached", L.reached},
      {"contact", L.contact},
      {"reach_threshold_N", L.reach_threshold_N},
      {"arrival_time_s", L.reached ? json(L.arrival_time_s) : json(nullptr)},
      {"peak_N", L.peak_N},
      {"peak_time_s", L.peak_time_s},
      {"peak_raw_N", L.peak_raw_N},
      {"peak_raw_time_s", L.peak_raw_time_s},
      {"static_N", optional_number(L.static_N)},
      {"settled", L.settled},
      {"settled_from_s", optional_number(L.settled_from_s)},
      {"settle_margin", optional_number(L.settle_margin)},
      {"settle_marginal", L.settle_marginal},
      {"static_window",
       {{"start_s", L.window_start_s},
        {"end_s", L.window_end_s},
        {"mean_N", L.window_mean_N},
        {"min_N", L.window_min_N},
        {"max_N", L.window_max_N},
        {"median_abs_N", L.window_median_abs_N},
        {"mean_velocity_m_s", L.window_velocity_m_s}}},
      {"settle_criteria",
       fmt::format(
           "final window clamp({:g} x record, {:g} s, {:g} s); filtered force within "
           "+-{:g} % of its window mean and mean impact velocity <= {:g} % of the "
           "approach velocity; a window mean and median |force| below {:g} % of the peak is a "
           "settled zero load; a margin within a factor {:g} of 1 is marginal",
           s.settle.window_fraction, s.settle.min_window_s, s.settle.max_window_s,
           100.0 * s.settle.band_fraction, 100.0 * s.settle.rest_velocity_fraction,
           100.0 * s.settle.zero_fraction_of_peak, s.settle.marginal_factor)},
      {"not_settled_reasons", L.not_settled_reasons},
      {"amplification", optional_number(L.amplification)},
      {"unresolved", optional_text(resolution_note(p.resolution, kStaticLoadRestsOn))},
      {"peak_unresolved", optional_text(resolution_note(p.resolution, kPeakLoadRestsOn))},
      {"characteristic", true},
  };
  if (!L.static_N) {
    j["static_reason"] =
        L.not_settled_reasons.empty() ? L.amplification_note : L.not_settled_reasons.front();
  }
  if (!L.amplification) j["amplification_note"] = L.amplification_note;
  return j;
}

json pier_loads_json(const PierAssessment& p) {
  const PierLoadFigures& f = p.pier_loads;
  if (!f.available) {
    return {{"pier", p.pier.label}, {"available", false}, {"reason", f.unavailable_reason}};
  }
  const SeriesPierLayout& L = f.layout;
  return {
      {"pier", p.pier.label},
      {"available", true},
      {"approach_direction", L.approach_direction},
      {"base_point_m", L.base_point_m},
      {"face_width_m", L.face_width_m},
      {"face_resultant_height",
       {{"peak_m", optional_number(f.face_peak_height_m)},
        {"static_m", optional_number(f.face_static_height_m)},
        {"static_hydrostatic_m", optional_number(f.face_static_height_hydrostatic_m)},
        {"how",
         "filtered face_M_N_m / face_F_N at the face peak, and the ratio of their means over the "
         "static window; hydrostatic: h_d / 3 on the deposit depth at the pier"}}},
      {"base_shear",
       {{"peak_N", f.shear_peak_N},
        {"peak_time_s", f.shear_peak_time_s},
        {"static_N", optional_number(f.shear_static_N)},
        {"how", "|(Fx_N, Fy_N)| of the filtered net force components"}}},
      {"overturning_moment",
       {{"peak_N_m", f.moment_peak_N_m},
        {"peak_time_s", f.moment_peak_time_s},
        {"static_N_m", optional_number(f.moment_static_N_m)},
        {"axis",
         "horizontal, normal to the approach flow, through base_point_m; positive tips the pier "
         "downstream"}}},
      {"resultant_height",
       {{"at_moment_peak_m", optional_number(f.peak_height_m)},
        {"static_m", optional_number(f.static_height_m)},
        {"how", "filtered M_N_m / F_N (whole pier), height above the pier base"}}},
      {"profile",
       {{"band_edges_z_m", L.band_edges_z_m},
        {"peak_time_s", p.loads.peak_time_s},
        {"peak_Pa", f.profile_peak_Pa},
        {"static_Pa", f.profile_static_Pa.empty() ? json(nullptr) : json(f.profile_static_Pa)}}},
      {"notes", f.notes},
  };
}

json cross_checks_json(const PierAssessment& p) {
  json list = json::array();
  for (const CrossCheck& c : p.cross_checks) {
    list.push_back({{"name", c.name},
                    {"formula", c.formula},
                    {"source", c.source},
                    {"coefficient", c.coefficient},
                    {"inputs", c.inputs},
                    {"estimate_N", c.estimate_N},
                    {"compared_with", c.compared_with},
                    {"simulated_N", optional_number(c.simulated_N)},
                    {"ratio_simulated_to_estimate", optional_number(c.ratio)},
                    {"empirical", true},
                    {"resolved", c.unresolved.empty()},
                    {"unresolved", optional_text(c.unresolved)},
                    {"note", c.note}});
  }
  return {
      {"pier", p.pier.label},
      {"inputs",
       {{"v_m_s", p.flow.v_m_s},
        {"v_how", p.flow.v_how},
        {"h_m", p.flow.h_m},
        {"h_how", p.flow.h_how},
        {"rho_kg_m3", p.flow.rho_kg_m3},
        {"rho_how", p.flow.rho_how},
        {"D_m", p.width_normal_m},
        {"D_how", "pier width normal to the approach flow (the impact face's projected width)"}}},
      {"checks", list}};
}

json vacuum_json(const PierAssessment& p, double threshold_m) {
  json history = json::array();
  for (const WakeExtent& e : p.vacuum.history) {
    history.push_back({{"t_s", e.t_s}, {"length_m", e.length_m}, {"width_m", e.width_m}});
  }
  const double corridor_m = 2.0 * kWakeCorridorHalfWidthOverD * p.width_normal_m;
  const double cell_m = p.deposit.final_grid.cell_m;
  return {{"pier", p.pier.label},
          {"wet_threshold_m", threshold_m},
          {"corridor_width_m", corridor_m},
          {"width_at_corridor_limit", p.vacuum.max_width_m >= corridor_m - 2.0 * cell_m},
          {"wet_rule",
           fmt::format("a deposit-grid column is wet when its equivalent thickness is at least "
                       "the threshold (one fluid particle in the cell); the wake is the dry run "
                       "behind the pier flanked by wet cells on both sides and within +-2 D of "
                       "the pier axis, followed downstream {}; a width at the corridor limit "
                       "means the dry area is at least that wide",
                       stream_frame(p.pier).along_x()
                           ? "column by column"
                           : "along the approach direction, one row of cells across it at a "
                             "time")},
          {"max_length_m", p.vacuum.max_length_m},
          {"max_length_time_s", p.vacuum.max_length_time_s},
          {"max_width_m", p.vacuum.max_width_m},
          {"max_width_time_s", p.vacuum.max_width_time_s},
          {"opens_at_s", optional_number(p.vacuum.opens_at_s)},
          {"closes_at_s", optional_number(p.vacuum.closes_at_s)},
          {"history", history}};
}

json deposit_json(const PierAssessment& p) {
  const DepositFigures& d = p.deposit;
  json runup = json::array();
  for (std::size_t k = 0; k < d.runup_t_s.size(); ++k) {
    runup.push_back({{"t_s", d.runup_t_s[k]}, {"height_m", d.runup_height_m[k]}});
  }
  return {{"pier", p.pier.label},
          {"time_s", d.final_time_s},
          {"depth_at_pier_m", d.depth_at_pier_m},
          {"depth_at_pier_how",
           "largest equivalent thickness of the cells within 1.5 cells of "
           "the pier outline, final grid"},
          {"max_thickness_m", d.max_thickness_m},
          {"min_thickness_m", d.min_thickness_m},
          {"wetted_area_m2", d.wetted_area_m2},
          {"runup_height_m", d.runup_height_max_m},
          {"runup_height_how",
           "top of the highest fluid particle (centre + dx/2) above the pier "
           "base within 2 dx of the outline on the impact side, over all "
           "snapshots"},
          {"runup_time_s", d.runup_time_s},
          {"runup_m", d.runup_m},
          {"runup_how", "run-up height minus the approach flow depth h"},
          {"runup_empirical_m", d.runup_empirical_m},
          {"runup_empirical_formula", "1.6 v^2 / (2 g) sin(beta), beta = 90 deg (empirical)"},
          {"runup_history", runup}};
}

std::string load_component_text(const PierAssessment& p) {
  return p.load_component == LoadComponent::impact_face
             ? "face_F_N (impact face, streamwise: along the approach flow)"
             : "Fx_N (whole pier, net, streamwise; the series of format 1 has no impact face)";
}

std::string net_component_text(const Assessment& a) {
  return a.run.series_format >= 2 ? "F_N (whole pier, net, streamwise: along the approach flow)"
                                  : "Fx_N (whole pier, net, streamwise)";
}

json finding_json(const Finding& f) {
  return {
      {"rule", f.rule}, {"topic", to_string(f.topic)}, {"text", f.text}, {"because", f.because}};
}

json verdict_json(const Verdict& v) {
  json failing = json::array(), passing = json::array(), not_checked = json::array();
  for (const CheckResult& c : v.failing) {
    failing.push_back({{"check", c.check},
                       {"pier", c.pier},
                       {"rule", c.rule},
                       {"figures", c.figures},
                       {"to_pass", c.to_pass}});
  }
  for (const CheckResult& c : v.passing) {
    passing.push_back(
        {{"check", c.check}, {"pier", c.pier}, {"rule", c.rule}, {"figures", c.figures}});
  }
  for (const NotChecked& c : v.not_checked) {
    not_checked.push_back({{"check", c.check}, {"pier", c.pier}, {"why", c.why}});
  }
  return {{"outcome", to_string(v.outcome)},
          {"why", optional_text(v.why)},
          {"failing", failing},
          {"passing", passing},
          {"not_checked", not_checked},
          {"rules",
           "each check compares a figure with the threshold of a rule of the rule table: fail "
           "when a check of a reached pier fails, else not assessed when a pier was not reached "
           "(or nothing could be checked), else pass (docs/assessment.md §6, \"The verdict\")"}};
}

json resolution_json(const PierAssessment& p) {
  json quantities = json::array();
  for (const QuantityResolution& q : p.resolution.quantities) {
    quantities.push_back({{"quantity", q.key},
                          {"name", q.name},
                          {"value", optional_number(q.value)},
                          {"unit", q.unit},
                          {"needed", q.needed},
                          {"resolved", q.value ? json(q.resolved) : json(nullptr)},
                          {"how", q.how},
                          {"rests_on_it", q.rests_on}});
  }
  return {
      {"pier", p.pier.label},
      {"judged", !p.resolution.quantities.empty()},
      {"all_resolved", p.resolution.all_resolved()},
      {"thresholds",
       {{"flow_depth_dx", kMinFlowDepth_dx},
        {"pier_width_dx", kMinPierWidth_dx},
        {"sample_particles", kMinSampleParticles}}},
      {"quantities", quantities},
      {"rule",
       "a figure resting on an unresolved quantity is marked, and the verdict checks and "
       "rules built on it are not made (docs/assessment.md, \"Resolution of the inputs\")"},
      {"advice", p.resolution.all_resolved() ? json(nullptr) : json(std::string(kRefineAdvice))}};
}

json governing_json(const GoverningLoad& g) {
  return {{"simulated_N", optional_number(g.simulated_N)},
          {"empirical_N", optional_number(g.empirical_N)},
          {"empirical_name", optional_text(g.empirical_name)},
          {"governs", g.governs},
          {"why", g.why},
          {"characteristic_N", optional_number(g.characteristic_N)},
          {"factor", g.factor},
          {"design_N", optional_number(g.design_N)},
          {"unresolved", optional_text(g.unresolved)}};
}

json design_json(const PierAssessment& p) {
  const DesignLoads& d = p.design;
  return {{"pier", p.pier.label},
          {"basis", d.basis},
          {"factors_given", d.factors_given},
          {"dynamic_load_factor", d.dynamic_factor},
          {"static_load_factor", d.static_factor},
          {"rule",
           "the simulated figure governs unless it lies below every empirical estimate whose "
           "inputs are resolved; then the lowest of those governs (docs/assessment.md, \"Design "
           "loads\")"},
          {"peak", governing_json(d.peak)},
          {"static", governing_json(d.static_load)},
          {"base_shear_peak",
           {{"characteristic_N", optional_number(d.shear_characteristic_N)},
            {"design_N", optional_number(d.shear_design_N)}}},
          {"overturning_moment_peak",
           {{"characteristic_N_m", optional_number(d.moment_characteristic_N_m)},
            {"design_N_m", optional_number(d.moment_design_N_m)}}}};
}

json regime_json(const PierAssessment& p) {
  const Regime& r = p.regime;
  const bool known = p.rule_inputs.froude.has_value();
  json estimate = nullptr;
  if (r.estimate) {
    estimate = {{"Re", optional_number(r.estimate->reynolds)},
                {"v0_m_s", r.estimate->speed_m_s},
                {"L0_m", r.estimate->depth_m},
                {"verdict", to_string(r.estimate_verdict)},
                {"formula",
                 "Re0 = v0 rho0 L0 / eta_b: v0 the free-fall speed of the release height, L0 = "
                 "4/9 H0 the Ritter depth of the deepest released column, before the run "
                 "(docs/scenes.md)"}};
  }
  return {
      {"pier", p.pier.label},
      {"Re", known ? json(r.reynolds) : json(nullptr)},
      {"Fr", known ? json(*p.rule_inputs.froude) : json(nullptr)},
      {"eta_Pa_s", r.eta_Pa_s},
      {"Re_formula",
       "Re = v rho h / eta_b (docs/theory.md eq. 24, length = flow depth h): v, h, rho of the "
       "simulated flow sampled at the pier"},
      {"verdict", to_string(r.verdict)},
      {"limits", fmt::format("laminar below {:g}, turbulent above {:g} (docs/theory.md eq. 24)",
                             material::kLowerCriticalReynolds, material::kUpperCriticalReynolds)},
      {"resolved", r.unresolved.empty()},
      {"unresolved", optional_text(r.unresolved)},
      {"estimate", estimate},
      {"closure", {{"on", r.closure_on}, {"basis", r.closure_basis}}},
      {"contradicts", r.contradicts},
      {"comparison", r.comparison},
      {"note", r.note}};
}

json reach_json(const PierAssessment& p) {
  const Reach& r = p.reach;
  return {{"pier", p.pier.label},
          {"reached", r.reached},
          {"contact", r.contact},
          {"largest_load_N", r.largest_load_N},
          {"threshold_N", r.threshold_N},
          {"rule",
           fmt::format("reached when the filtered load on the impact face rises to at least {:g} "
                       "x rho g dx^2 D / 2, the face load of a still layer one particle spacing "
                       "deep (docs/assessment.md §1)",
                       kReachFractionOfLayerLoad)},
          {"approach_direction", r.direction},
          {"front_s_m", optional_number(r.front_s_m)},
          {"front_x_m", optional_number(r.front_x_m)},
          {"front_y_m", optional_number(r.front_y_m)},
          {"front_time_s", optional_number(r.front_time_s)},
          {"gap_m", optional_number(r.gap_m)},
          {"front_speed_m_s", optional_number(r.front_speed_m_s)},
          {"speed_window_s", optional_number(r.speed_window_s)},
          {"front_stopped", r.front_stopped},
          {"front_passed", r.front_passed},
          {"estimated_arrival_s", optional_number(r.estimated_arrival_s)},
          {"why", optional_text(r.why)}};
}

}  // namespace

json assessment_json(const Assessment& a) {
  const PierAssessment& p = a.main();
  json reasons = json::array(), recommendations = json::array(), withheld = json::array();
  for (const Finding& f : p.risk.reasons) reasons.push_back(finding_json(f));
  for (const Finding& f : p.risk.withheld) withheld.push_back(finding_json(f));
  for (const Finding& f : p.risk.recommendations) recommendations.push_back(finding_json(f));
  json piers = json::array();
  for (const PierAssessment& q : a.piers) {
    json entry = {{"label", q.pier.label},
                  {"reached", q.reach.reached},
                  {"peak_N", q.loads.peak_N},
                  {"static_N", optional_number(q.loads.static_N)},
                  {"net_peak_N", q.net_loads.peak_N},
                  {"net_static_N", optional_number(q.net_loads.static_N)},
                  {"base_shear_peak_N", nullptr},
                  {"moment_peak_N_m", nullptr},
                  {"blockage", q.risk.blockage}};
    if (q.pier_loads.available) {
      entry["base_shear_peak_N"] = q.pier_loads.shear_peak_N;
      entry["moment_peak_N_m"] = q.pier_loads.moment_peak_N_m;
    }
    piers.push_back(std::move(entry));
  }
  const RuleInputs& in = p.rule_inputs;
  return {
      {"verdict", verdict_json(a.verdict)},
      {"reach", reach_json(p)},
      {"assessment",
       {{"pier", p.pier.label},
        {"pierflow", build_json()},
        {"pier_choice", a.piers.size() > 1 ? "the pier with the largest filtered peak load on "
                                             "its impact face (net, from a series of format 1)"
                                           : "the only pier"},
        {"series_format", a.run.series_format},
        {"piers", piers},
        {"run_complete", a.run.complete},
        {"warnings", a.warnings},
        {"reports",
         {{"html", rundir::kReportHtmlFile},
          {"markdown", rundir::kReportMarkdownFile},
          {"figures", rundir::kFiguresDir}}}}},
      {"loads", loads_json(p, p.loads, load_component_text(p), a.settings)},
      {"net_loads", loads_json(p, p.net_loads, net_component_text(a), a.settings)},
      {"pier_loads", pier_loads_json(p)},
      {"cross_checks", cross_checks_json(p)},
      {"vacuum_zone", vacuum_json(p, a.wet_threshold_m)},
      {"deposit", deposit_json(p)},
      {"regime", regime_json(p)},
      {"resolution", resolution_json(p)},
      {"design_loads", design_json(p)},
      {"risk",
       {{"blockage", p.risk.blockage},
        {"points", p.risk.points},
        {"levels",
         "0 points low, 1-2 medium, 3 or more high; not assessed where the flow did not reach "
         "the pier"},
        {"reasons", reasons},
        {"required_clearance_m", in.reached ? json(required_clearance_m(in)) : json(nullptr)},
        {"required_clearance_empirical_m",
         in.reached ? json(required_clearance_empirical_m(in)) : json(nullptr)},
        {"freeboard_m", kFreeboard_m},
        {"flow_top", in.reached
                         ? json{{"simulated_m", flow_top(in).simulated_m},
                                {"empirical_m", optional_number(flow_top(in).empirical_m)},
                                {"empirical_not_used", flow_top(in).empirical_not_used.empty()
                                                           ? json(nullptr)
                                                           : json(flow_top(in).empirical_not_used)},
                                {"governing_m", flow_top(in).governing_m},
                                {"governs", flow_top(in).governs},
                                {"pier_height_m", optional_number(in.pier_height_m)},
                                {"overtopped", in.pier_height_m.has_value() &&
                                                   *in.pier_height_m < flow_top(in).governing_m}}
                         : json(nullptr)},
        {"casing_height_m", in.reached ? json(casing_height_m(in)) : json(nullptr)},
        {"local_scour_m", in.froude ? json(p.scour_depth_m) : json(nullptr)},
        {"local_scour_unresolved",
         optional_text(resolution_note(
             p.resolution, {Quantity::flow_depth, Quantity::velocity, Quantity::pier_width}))},
        {"withheld", withheld}}},
      {"recommendations", recommendations},
  };
}

void update_summary(const Assessment& a) {
  const std::filesystem::path file = a.run.dir / rundir::kSummaryFile;
  json summary = report::read_json_file(file);
  const json keys = assessment_json(a);
  for (const auto& [k, v] : keys.items()) summary[k] = v;
  report::write_json_file(file, summary);
}

}  // namespace pierflow::assess
