// What the assessment says about the trust its figures deserve, on crafted inputs: figures that
// rest on an unresolved flow depth, velocity or density sample or pier width are marked and the
// checks built on them withheld; the pier's height and the deck are checked against the flow top;
// the scene's a-priori Reynolds number stands beside the one at the pier; characteristic and
// design loads with the one that governs; and the input echo of the reports.
#include <gtest/gtest.h>

#include <cmath>
#include <set>
#include <string>
#include <vector>

#include "pierflow/assess/assessment.hpp"
#include "pierflow/pages/pages.hpp"
#include "pierflow/site/site.hpp"
#include "series_columns.hpp"

using namespace pierflow;
using namespace pierflow::assess;

namespace {

constexpr double kRate_Hz = 1000.0;

double bump(double t) {
  return std::exp(-0.5 * std::pow((t - 1.0) / 0.1, 2));
}

// A run in a tank at spacing `dx_m`: a 0.2 m cylinder struck by a surge of 70 N on its impact
// face that leaves 30 N at rest, approach velocity 2 m/s, a uniform deposit of 0.06 m (so the
// approach depth h = 0.06 m), no snapshots (the density is the material's, 1500 kg/m^3, eta_b
// 0.1 Pa s).
RunRecord record(double dx_m) {
  RunRecord r;
  r.dir = "synthetic";
  r.site_name = "synthetic";
  r.scene_type = "tank";
  r.resolution = "dx";
  r.complete = true;
  r.debris_class = material::DebrisClass::low_viscous;
  r.density_kg_m3 = 1500.0;
  r.viscosity_Pa_s = 0.1;
  r.unit_weight_kN_m3 = 14.7;
  r.dx_m = dx_m;
  r.cell_m = 0.05;
  PierFootprint pier;
  pier.label = "pier1";
  pier.shape = site::PierShape::cylinder;
  pier.width_m = pier.length_m = 0.2;
  pier.height_m = 0.2;
  pier.x_m = 1.0;
  r.piers = {pier};
  r.series_format = 2;
  SeriesPierLayout L;
  L.label = "pier1";
  L.base_point_m = {1.0, 0.0, 0.0};
  L.face_width_m = 0.2;
  L.band_edges_z_m = {0.0, 0.1, 0.2};
  r.series_piers = {L};
  r.columns = test::one_pier_series_columns();
  r.series.assign(r.columns.size(), {});
  for (int i = 0; i < 4000; ++i) {
    const double t = i / kRate_Hz;
    const bool wet = t >= 0.5;
    const double g = wet ? bump(t) : 0.0;
    const double face = wet ? 30.0 + 40.0 * g : 0.0, face_M = wet ? 3.0 + 6.0 * g : 0.0;
    const double v = !wet ? NAN : t < 1.5 ? 2.0 : 0.0;
    const std::vector<double> row{t,
                                  face,
                                  0.0,
                                  -1.0,
                                  v,
                                  0.0,
                                  0.0,
                                  v,
                                  face,
                                  0.0,
                                  0.0,
                                  face,
                                  face_M,
                                  wet ? face_M / face : NAN,
                                  face,
                                  face,
                                  face_M,
                                  wet ? face_M / face : NAN,
                                  1000.0 * face / 30.0,
                                  500.0 * face / 30.0};
    for (std::size_t c = 0; c < row.size(); ++c) r.series[c].push_back(row[c]);
  }
  TimedGrid g;
  g.t_s = 3.999;
  g.grid.quantity = "deposit_thickness_m";
  g.grid.x0_m = 0.5;
  g.grid.y0_m = -0.5;
  g.grid.cell_m = 0.05;
  g.grid.nx = g.grid.ny = 20;
  g.grid.values.assign(400, 0.06);
  for (std::size_t j = 0; j < 20; ++j)
    for (std::size_t i = 0; i < 20; ++i) {
      if (std::hypot(g.grid.cell_centre_x_m(i) - 1.0, g.grid.cell_centre_y_m(j)) < 0.1)
        g.grid.at(i, j) = NAN;
    }
  r.deposits = {g};
  return r;
}

// Rule inputs of a supercritical flow 1 m deep at 5 m/s past a 1.5 m pier, resolved by default.
RuleInputs base() {
  RuleInputs in;
  in.debris_class = material::DebrisClass::low_viscous;
  in.reached = true;
  in.froude = 2.0;
  in.reynolds = 1000.0;
  in.regime = FlowRegime::laminar;
  in.flow_depth_m = 1.0;
  in.approach_velocity_m_s = 5.0;
  in.peak_N = 1e6;
  in.runup_height_m = 1.86;
  in.deposit_at_pier_m = 1.0 - 1e-9;
  in.pier_width_m = 1.5;
  in.pier_length_m = 1.5;
  in.scour_depth_m = 3.0;
  return in;
}

Verdict of(const RuleInputs& in) {
  return make_verdict({{"pier1", true, "", in}});
}

const NotChecked* not_checked(const Verdict& v, const std::string& check) {
  for (const NotChecked& c : v.not_checked) {
    if (c.check == check) return &c;
  }
  return nullptr;
}

const CheckResult* result(const std::vector<CheckResult>& list, const std::string& check) {
  for (const CheckResult& c : list) {
    if (c.check == check) return &c;
  }
  return nullptr;
}

std::set<std::string> ids(const std::vector<Finding>& list) {
  std::set<std::string> out;
  for (const Finding& f : list) out.insert(f.rule);
  return out;
}

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

}  // namespace

// Debris that touches the pier's sides but never loads its face: not reached, and said as such
// (not as a flow that never came within the kernel support of the pier).
TEST(Reach, ContactOffTheImpactFaceIsContact) {
  RunRecord run = record(0.025);
  for (std::size_t c = 0; c < run.columns.size(); ++c) {
    const std::string& name = run.columns[c];
    if (name.rfind("face_", 0) == 0) {
      for (double& v : run.series[c]) v = 0.0;
    } else if (name == "Fx_N" || name == "F_N" || name == "shear_N") {
      // the whole pier's load: 5 N from debris along its sides
      for (std::size_t i = 0; i < run.series[c].size(); ++i) {
        run.series[c][i] = run.series[0][i] >= 0.5 ? 5.0 : 0.0;
      }
    }
  }
  const Assessment a = assess_run(run);
  const Reach& r = a.main().reach;
  EXPECT_TRUE(r.contact);
  EXPECT_FALSE(r.reached);
  EXPECT_FALSE(contains(r.why, "no fluid came within the kernel support")) << r.why;
  EXPECT_TRUE(contains(r.why, "filtered load on the impact face rose to 0 N only")) << r.why;
}

TEST(Resolution, ThresholdsInSpacingsAndParticles) {
  ResolutionInputs in;
  in.dx_m = 0.4;
  in.flow_depth_m = 0.52;  // 1.3 dx
  in.pier_width_m = 1.9;   // 4.75 dx
  in.velocity_particles = 9;
  in.density_particles = 10;
  const Resolution r = judge_resolution(in);
  ASSERT_TRUE(r.unresolved(Quantity::flow_depth));
  EXPECT_EQ(unresolved_text(*r.unresolved(Quantity::flow_depth)),
            "the flow depth at the pier, 1.3 dx, below the 2 dx needed");
  EXPECT_FALSE(r.resolved(Quantity::pier_width));
  EXPECT_FALSE(r.resolved(Quantity::velocity));
  EXPECT_TRUE(r.resolved(Quantity::density));
  EXPECT_FALSE(r.all_resolved());
  in.flow_depth_m = 0.8;  // 2 dx
  in.pier_width_m = 2.0;  // 5 dx
  in.velocity_particles = 10;
  EXPECT_TRUE(judge_resolution(in).all_resolved());
  // Nothing measured or counted is not judged unresolved: the assessment says so on its own.
  in.flow_depth_m.reset();
  in.velocity_particles.reset();
  EXPECT_TRUE(judge_resolution(in).all_resolved());
}

// A depth of 1.3 dx would give Fr 0.5 (a blockage point) and a local scour below the founding
// depth ("deepen the foundation"): neither is applied, and the checks on them are not made.
TEST(Resolution, TheVerdictWithholdsTheChecksOnAnUnresolvedDepth) {
  RuleInputs in = base();
  in.froude = 0.5;
  in.foundation_depth_m = 1.0;  // above the 3 m of scour
  in.pier_height_m = 10.0;
  const Verdict resolved = of(in);
  ASSERT_TRUE(result(resolved.failing, "foundation depth"));
  ASSERT_TRUE(result(resolved.failing, "Froude number"));

  ResolutionInputs ri;
  ri.dx_m = 0.4;
  ri.flow_depth_m = 0.52;
  ri.pier_width_m = 2.0;
  in.resolution = judge_resolution(ri);
  const Verdict v = of(in);
  const std::string why =
      "rests on the flow depth at the pier, 1.3 dx, below the 2 dx needed; refine with pierflow "
      "study or a finer preset";
  for (const char* check : {"foundation depth", "Froude number", "deposit at the pier"}) {
    const NotChecked* c = not_checked(v, check);
    ASSERT_TRUE(c) << check;
    EXPECT_EQ(c->why, why) << check;
    EXPECT_FALSE(result(v.failing, check)) << check;
    EXPECT_FALSE(result(v.passing, check)) << check;
  }
  EXPECT_EQ(v.outcome, Outcome::pass);  // the pier height still passes
  ASSERT_TRUE(result(v.passing, "pier height"));

  const RiskAssessment r = apply_rules(in);
  EXPECT_FALSE(ids(r.recommendations).count("foundation-too-shallow"));
  EXPECT_FALSE(ids(r.reasons).count("blockage-low-froude"));
  EXPECT_TRUE(ids(r.withheld).count("foundation-too-shallow"));
  EXPECT_TRUE(ids(r.withheld).count("blockage-low-froude"));
  EXPECT_EQ(r.points, 0);
  for (const Finding& f : r.withheld) {
    EXPECT_EQ(f.text.rfind("not applied (unresolved: rests on the flow depth", 0), 0u) << f.text;
  }
}

TEST(Resolution, AnUnresolvedRunIsMarkedInTheSummaryAndTheReport) {
  // dx = 0.05 m: h = 0.06 m is 1.2 dx and the 0.2 m pier 4 dx.
  const Assessment a = assess_run(record(0.05));
  const PierAssessment& p = a.main();
  EXPECT_FALSE(p.resolution.resolved(Quantity::flow_depth));
  EXPECT_FALSE(p.resolution.resolved(Quantity::pier_width));
  EXPECT_TRUE(p.resolution.resolved(Quantity::density));  // the reference density, not sampled
  const nlohmann::json j = assessment_json(a);
  const nlohmann::json& q = j["resolution"]["quantities"];
  ASSERT_EQ(q.size(), 4u);
  EXPECT_EQ(q[0]["quantity"], "flow_depth");
  EXPECT_NEAR(q[0]["value"].get<double>(), 1.2, 1e-9);
  EXPECT_EQ(q[0]["resolved"], false);
  EXPECT_EQ(q[3]["quantity"], "pier_width");
  EXPECT_NEAR(q[3]["value"].get<double>(), 4.0, 1e-9);
  EXPECT_EQ(q[3]["resolved"], false);
  EXPECT_EQ(j["resolution"]["all_resolved"], false);
  for (const nlohmann::json& c : j["cross_checks"]["checks"]) {
    if (c["compared_with"] != "peak") continue;
    EXPECT_EQ(c["resolved"], false) << c["name"];
    EXPECT_TRUE(contains(c["unresolved"].get<std::string>(), "the flow depth at the pier, 1.2 dx"));
  }
  EXPECT_EQ(j["regime"]["resolved"], false);
  EXPECT_TRUE(contains(j["loads"]["unresolved"].get<std::string>(), "pier width"));
  EXPECT_FALSE(contains(j["loads"]["unresolved"].get<std::string>(), "flow depth"));
  EXPECT_TRUE(contains(j["loads"]["peak_unresolved"].get<std::string>(), "flow depth"));
  EXPECT_TRUE(contains(j["loads"]["peak_unresolved"].get<std::string>(), "pier width"));
  EXPECT_TRUE(contains(j["design_loads"]["peak"]["unresolved"].get<std::string>(), "4 dx"));
  bool froude_withheld = false;
  for (const nlohmann::json& c : j["verdict"]["not_checked"]) {
    if (c["check"] == "Froude number") {
      froude_withheld = true;
      EXPECT_EQ(c["why"].get<std::string>().rfind("rests on the flow depth at the pier, 1.2 dx", 0),
                0u);
    }
  }
  EXPECT_TRUE(froude_withheld);
  const std::string html = pages::run_report_html(a, {});
  EXPECT_TRUE(contains(html, "unresolved inputs:"));
  EXPECT_TRUE(contains(html, "[unresolved: rests on the flow depth at the pier, 1.2 dx"));
  EXPECT_TRUE(contains(pages::run_report_markdown(a), "> **unresolved inputs:**"));

  // At dx = 0.025 m every quantity is resolved and nothing is marked.
  const Assessment fine = assess_run(record(0.025));
  EXPECT_TRUE(fine.main().resolution.all_resolved());
  const nlohmann::json jf = assessment_json(fine);
  EXPECT_EQ(jf["resolution"]["all_resolved"], true);
  EXPECT_TRUE(jf["regime"]["unresolved"].is_null());
  EXPECT_FALSE(contains(pages::run_report_html(fine, {}), "[unresolved"));
}

TEST(Resolution, AShallowFlowMarksThePeakLoadAndNotTheStaticLoad) {
  // dx = 0.04 m: the 0.2 m pier is 5 dx (resolved), h = 0.06 m is 1.5 dx. The surge strikes as
  // one or two particle layers, so its peak is marked; the static load, on the resolved face, is
  // not.
  const Assessment a = assess_run(record(0.04));
  const PierAssessment& p = a.main();
  ASSERT_FALSE(p.resolution.resolved(Quantity::flow_depth));
  ASSERT_TRUE(p.resolution.resolved(Quantity::pier_width));
  const nlohmann::json j = assessment_json(a);
  for (const char* loads : {"loads", "net_loads"}) {
    EXPECT_TRUE(j[loads]["unresolved"].is_null()) << loads;
    EXPECT_TRUE(contains(j[loads]["peak_unresolved"].get<std::string>(),
                         "rests on the flow depth at the pier, 1.5 dx"))
        << loads;
  }
  EXPECT_TRUE(contains(j["design_loads"]["peak"]["unresolved"].get<std::string>(),
                       "the flow depth at the pier, 1.5 dx"));
  EXPECT_TRUE(j["design_loads"]["static"]["unresolved"].is_null());
  const std::string md = pages::run_report_markdown(a);
  const auto line_of = [&](const std::string& head) {
    const std::size_t at = md.find(head);
    return at == std::string::npos ? std::string() : md.substr(at, md.find('\n', at) - at);
  };
  const std::string peak = line_of("* **Peak load, impact face");
  const std::string stat = line_of("* **Static load, impact face");
  ASSERT_FALSE(peak.empty());
  ASSERT_FALSE(stat.empty());
  EXPECT_TRUE(contains(peak, "[unresolved: rests on the flow depth at the pier, 1.5 dx")) << peak;
  EXPECT_FALSE(contains(stat, "[unresolved")) << stat;

  // A flow of two spacings and more leaves the peak unmarked.
  const nlohmann::json jf = assessment_json(assess_run(record(0.03)));
  EXPECT_TRUE(jf["loads"]["peak_unresolved"].is_null());
  EXPECT_TRUE(jf["design_loads"]["peak"]["unresolved"].is_null());
}

// The brief's case: a 1.0 m pier under a deck 2.0 m above the bed, the flow topping out at
// deposit 1.0 m + run-up height 1.86 m = 2.86 m.
TEST(PierHeight, AnOvertoppedPierFailsAndItsCasingStopsAtItsTop) {
  RuleInputs in = base();
  in.pier_height_m = 1.0;
  in.deck_clearance_m = 2.0;
  const Verdict v = of(in);
  EXPECT_EQ(v.outcome, Outcome::fail);
  const CheckResult* pier = result(v.failing, "pier height");
  ASSERT_TRUE(pier);
  EXPECT_EQ(pier->rule, "pier-overtopped");
  EXPECT_EQ(pier->figures.rfind("pier top 1.00 m above its base against the flow top 2.86 m "
                                "(simulated run-up governs",
                                0),
            0u)
      << pier->figures;
  EXPECT_TRUE(contains(pier->to_pass, "overtops the pier by 1.86 m")) << pier->to_pass;
  ASSERT_TRUE(result(v.failing, "clearance"));

  EXPECT_DOUBLE_EQ(casing_height_m(in), 1.0);
  const RiskAssessment r = apply_rules(in);
  EXPECT_TRUE(ids(r.recommendations).count("pier-overtopped"));
  for (const Finding& f : r.recommendations) {
    if (f.rule != "protection-casing") continue;
    EXPECT_TRUE(contains(f.text, "over the pier's whole height, 1 m")) << f.text;
    EXPECT_TRUE(contains(f.text, "the flow overtops the pier")) << f.text;
    EXPECT_FALSE(contains(f.text, "up to at least 2.86")) << f.text;  // not above the top
  }

  in.pier_height_m = 3.0;
  const Verdict tall = of(in);
  ASSERT_TRUE(result(tall.passing, "pier height"));
  EXPECT_NEAR(casing_height_m(in), 2.86, 1e-6);
  EXPECT_FALSE(ids(apply_rules(in).recommendations).count("pier-overtopped"));
}

TEST(PierHeight, TheLargerRunUpGovernsWhereTheEmpiricalOneIsResolved) {
  RuleInputs in = base();
  in.runup_empirical_m = 2.0;  // deposit 1 + h 1 + 2 = 4 m against the simulated 2.86 m
  in.pier_height_m = 3.0;
  FlowTop top = flow_top(in);
  EXPECT_EQ(top.governs, "empirical");
  EXPECT_NEAR(top.governing_m, 4.0, 1e-6);
  EXPECT_NEAR(required_clearance_m(in), 4.5, 1e-6);
  ASSERT_TRUE(result(of(in).failing, "pier height"));

  ResolutionInputs ri;
  ri.dx_m = 0.4;
  ri.flow_depth_m = 0.52;
  ri.pier_width_m = 2.0;
  in.resolution = judge_resolution(ri);
  top = flow_top(in);
  EXPECT_EQ(top.governs, "simulated");
  EXPECT_FALSE(top.empirical_m);
  EXPECT_TRUE(contains(top.empirical_not_used, "flow depth at the pier, 1.3 dx"));
  EXPECT_TRUE(contains(flow_top_text(top), "empirical run-up not used"));
  ASSERT_TRUE(result(of(in).passing, "pier height"));
}

// A run whose closure the scene switched on by its estimate Re0 = 2.67e4 while the flow at the
// pier is laminar (Re = 2 x 1500 x 0.06 / 0.1 = 1800).
TEST(Regime, BothReynoldsNumbersTheirBasesAndTheClosureAreStated) {
  RunRecord run = record(0.025);
  run.turbulence_closure = true;
  run.closure_reason =
      "auto: estimated Re = v0 rho L0 / eta_b = 2.67e+04 (docs/theory.md eq. 24; v0 = 3.37 m/s "
      "free fall, L0 = 0.528 m Ritter depth, eta_b = 0.1 Pa s) exceeds the lower critical 2320";
  run.inputs.closure_setting = "auto";
  run.regime_estimate = RegimeEstimateRecord{3.37, 0.528, 2.67e4};
  const Assessment a = assess_run(run);
  const Regime& r = a.main().regime;
  EXPECT_EQ(r.verdict, FlowRegime::laminar);
  EXPECT_NEAR(r.reynolds, 1800.0, 1e-6);
  EXPECT_EQ(r.estimate_verdict, FlowRegime::turbulent);
  EXPECT_TRUE(r.contradicts);
  EXPECT_TRUE(r.closure_on);
  EXPECT_TRUE(contains(r.comparison, "Re = v rho h / eta_b = 1.8e+03 (laminar)")) << r.comparison;
  EXPECT_TRUE(contains(r.comparison, "Re0 = v0 rho0 L0 / eta_b = 2.67e+04 (turbulent)"))
      << r.comparison;
  EXPECT_TRUE(contains(r.comparison, "free-fall speed of the release height")) << r.comparison;
  EXPECT_TRUE(contains(r.comparison, "sampled at the pier")) << r.comparison;
  EXPECT_TRUE(contains(r.comparison, "0.59 of v0")) << r.comparison;  // 2 / 3.37
  EXPECT_TRUE(contains(r.comparison, "its basis: auto: estimated Re")) << r.comparison;
  const nlohmann::json j = assessment_json(a);
  EXPECT_EQ(j["regime"]["estimate"]["Re"], 2.67e4);
  EXPECT_EQ(j["regime"]["estimate"]["verdict"], "turbulent");
  EXPECT_EQ(j["regime"]["closure"]["on"], true);
  EXPECT_EQ(j["regime"]["closure"]["basis"], run.closure_reason);
  EXPECT_EQ(j["regime"]["contradicts"], true);
  const std::string html = pages::run_report_html(a, {});
  EXPECT_TRUE(contains(html, "Re0 = 2.67e+04 decided the closure (on)")) << html;
  EXPECT_TRUE(contains(html, "The estimate and the flow at the pier disagree."));
}

TEST(Design, CharacteristicLoadsTheOneThatGovernsAndTheFactors) {
  RunRecord run = record(0.025);
  // Characteristic only: the simulated peak (70 N) lies below every empirical estimate (the
  // lowest DZ/T 0239, 1500 x 2^2 x 0.06 x 0.2 = 72 N), which governs; the settled 30 N exceeds
  // the hydrostatic 5.3 N on the deposit and governs the static load.
  const Assessment a = assess_run(run);
  const DesignLoads& d = a.main().design;
  EXPECT_FALSE(d.factors_given);
  EXPECT_TRUE(contains(d.basis, "characteristic")) << d.basis;
  EXPECT_EQ(d.peak.governs, "empirical");
  EXPECT_EQ(d.peak.empirical_name, "DZ/T 0239-2004 slurry impact");
  EXPECT_NEAR(*d.peak.characteristic_N, 72.0, 1e-6);
  EXPECT_DOUBLE_EQ(*d.peak.design_N, *d.peak.characteristic_N);
  EXPECT_TRUE(contains(d.peak.why, "below every empirical estimate")) << d.peak.why;
  EXPECT_EQ(d.static_load.governs, "simulated");
  EXPECT_NEAR(*d.static_load.characteristic_N, 30.0, 1e-9);

  run.design.given = true;
  run.design.load_factor = 1.35;
  run.design.static_load_factor = 1.2;
  const Assessment f = assess_run(run);
  const DesignLoads& fd = f.main().design;
  EXPECT_TRUE(fd.factors_given);
  EXPECT_NEAR(*fd.peak.design_N, 1.35 * 72.0, 1e-6);
  EXPECT_NEAR(*fd.static_load.design_N, 1.2 * 30.0, 1e-9);
  ASSERT_TRUE(fd.moment_design_N_m);
  EXPECT_NEAR(*fd.moment_design_N_m, 1.35 * f.main().pier_loads.moment_peak_N_m, 1e-9);
  const nlohmann::json j = assessment_json(f);
  EXPECT_EQ(j["design_loads"]["peak"]["governs"], "empirical");
  EXPECT_NEAR(j["design_loads"]["static"]["design_N"].get<double>(), 36.0, 1e-9);
  EXPECT_EQ(j["design_loads"]["dynamic_load_factor"], 1.35);
  EXPECT_EQ(j["loads"]["characteristic"], true);
  const std::string html = pages::run_report_html(f, {});
  EXPECT_TRUE(contains(html, "<h2>Characteristic and design loads</h2>"));
  EXPECT_TRUE(contains(html, "97.2 N")) << "1.35 x 72 N";
}

TEST(Design, TheSimulatedPeakGovernsWhereTheEstimatesBracketIt) {
  RunRecord run = record(0.025);
  // a 1 m/s approach halves every estimate's v^2 term: DZ/T 18 N ... hydrodynamic alpha 5 90 N
  for (std::size_t c = 0; c < run.columns.size(); ++c) {
    if (run.columns[c] != "v_impact_m_s") continue;
    for (double& v : run.series[c]) {
      if (v == 2.0) v = 1.0;
    }
  }
  const Assessment a = assess_run(run);
  const GoverningLoad& g = a.main().design.peak;
  EXPECT_EQ(g.governs, "simulated");
  EXPECT_NEAR(*g.characteristic_N, a.main().loads.peak_N, 1e-12);
  EXPECT_TRUE(contains(g.why, "bracket it")) << g.why;
}

TEST(InputEcho, TheReportsOpenWithTheRunsInputs) {
  RunRecord run = record(0.025);
  run.site = site::parse_site(
      "site: {name: echo}\n"
      "debris: {class: low-viscous, unit_weight_kN_m3: 14.7}\n"
      "scene: {type: tank, tank_length_m: 2.0, tank_width_m: 1.0, tank_height_m: 0.5,\n"
      "        column_length_m: 0.4, column_height_m: 0.3}\n"
      "piers:\n  - {shape: cylinder, diameter_m: 0.2, x_m: 1.0, y_m: 0.5, height_m: 0.2}\n"
      "bridge: {deck_clearance_m: 0.45, foundation_depth_m: 0.3}\n"
      "simulation: {dx_m: 0.025}\n",
      "echo.yaml");
  run.deck_clearance_m = 0.45;
  run.foundation_depth_m = 0.3;
  run.inputs.preset = "standard";
  run.inputs.kernel = "cubic-spline";
  run.inputs.h_over_dx = 1.3;
  run.inputs.eta_max_Pa_s = 5000.0;
  run.inputs.duration_s = 4.0;
  run.inputs.threads = 1;
  run.inputs.friction = 0.12;
  run.inputs.material_sources = {{"viscosity_Pa_s", "mapped"}, {"friction", "mapped"}};
  const Assessment a = assess_run(run);
  const std::string html = pages::run_report_html(a, {});
  const std::size_t inputs = html.find("<h2>Inputs</h2>");
  ASSERT_NE(inputs, std::string::npos);
  EXPECT_LT(inputs, html.find("<h2>Key figures</h2>"));
  for (const char* part :
       {"channel (tank)", "tank 2 x 1 m", "cylinder, diameter 0.2 m, centre (1, 0) m, height 0.2 m",
        "unit weight 14.7 kN/m^3", "eta_b 0.1 Pa s (mapped)", "friction mu 0.12 (mapped)",
        "clearance (bed to soffit) 0.45 m", "founding depth 0.3 m",
        "none given: 1.0, loads characteristic", "dx = 0.025 m", "h/dx = 1.3",
        "kernel cubic-spline", "eta_max 5e+03 Pa s", "4 s simulated", "1 thread(s)"}) {
    EXPECT_TRUE(contains(html, part)) << part;
  }
  const std::string md = pages::run_report_markdown(a);
  ASSERT_NE(md.find("## Inputs"), std::string::npos);
  EXPECT_LT(md.find("## Inputs"), md.find("## Key figures"));
  EXPECT_TRUE(contains(md, "| settings | preset and spacing | standard, dx = 0.025 m")) << md;
}
