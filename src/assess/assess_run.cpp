// assess_run(): the figures of each pier from the run record.
#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include <fmt/format.h>

#include "pierflow/assess/assessment.hpp"
#include "pierflow/assess/empirical.hpp"
#include "pierflow/material/material.hpp"
#include "pierflow/report/quantity.hpp"
#include "pierflow/report/vtu_read.hpp"

namespace pierflow::assess {
namespace {

using nlohmann::json;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
using material::kLowerCriticalReynolds;
using material::kUpperCriticalReynolds;

std::span<const double> column(const RunRecord& r, const std::string& name) {
  const auto it = std::find(r.columns.begin(), r.columns.end(), name);
  if (it == r.columns.end()) {
    throw RunDirError(fmt::format("{}: no column '{}'", r.series_file.string(), name));
  }
  return r.series[static_cast<std::size_t>(it - r.columns.begin())];
}

template <typename T>
std::size_t nearest_in_time(const std::vector<T>& items, double t) {
  std::size_t best = 0;
  for (std::size_t k = 1; k < items.size(); ++k) {
    if (std::abs(items[k].t_s - t) < std::abs(items[best].t_s - t)) best = k;
  }
  return best;
}

// Mean equivalent thickness over the cells whose centre lies in the box upstream of the pier's
// impact face along its approach direction d (0.5 D to 1.5 D upstream, across the pier's width);
// the cell holding the box's centre when no centre falls inside.
double upstream_depth_m(const report::PlanGrid& g, const PierFootprint& pier, double D) {
  const StreamFrame f = stream_frame(pier);
  const StreamBox b = stream_box(pier);
  const double s_lo = b.s_lo_m - 1.5 * D, s_hi = b.s_lo_m - 0.5 * D;
  double sum = 0.0;
  std::size_t n = 0;
  for (std::size_t j = 0; j < g.ny; ++j) {
    const double y = g.cell_centre_y_m(j);
    for (std::size_t i = 0; i < g.nx; ++i) {
      const double x = g.cell_centre_x_m(i);
      const double across = f.n(x, y), along = f.s(x, y);
      if (across < b.n_lo_m || across > b.n_hi_m) continue;
      if (along < s_lo || along > s_hi || !std::isfinite(g.at(i, j))) continue;
      sum += g.at(i, j);
      ++n;
    }
  }
  if (n) return sum / static_cast<double>(n);
  double x, y;
  f.point(0.5 * (s_lo + s_hi), f.n(pier.x_m, pier.y_m), x, y);
  const double fi = (x - g.x0_m) / g.cell_m, fj = (y - g.y0_m) / g.cell_m;
  if (fi < 0 || fj < 0 || fi >= static_cast<double>(g.nx) || fj >= static_cast<double>(g.ny)) {
    return 0.0;
  }
  const double v = g.at(static_cast<std::size_t>(fi), static_cast<std::size_t>(fj));
  return std::isfinite(v) ? v : 0.0;
}

void deposit_figures(const report::PlanGrid& g, const PierFootprint& pier, double threshold,
                     DepositFigures& d) {
  d.final_grid = g;
  d.max_thickness_m = 0.0;
  d.min_thickness_m = kNaN;
  d.wetted_area_m2 = 0.0;
  d.depth_at_pier_m = 0.0;
  for (std::size_t j = 0; j < g.ny; ++j) {
    for (std::size_t i = 0; i < g.nx; ++i) {
      const double v = g.at(i, j);
      if (!std::isfinite(v)) continue;
      const double dist = signed_distance_m(pier, g.cell_centre_x_m(i), g.cell_centre_y_m(j));
      if (dist >= 0.0 && dist <= 1.5 * g.cell_m) d.depth_at_pier_m = std::max(d.depth_at_pier_m, v);
      if (v < threshold) continue;
      d.wetted_area_m2 += g.cell_m * g.cell_m;
      d.max_thickness_m = std::max(d.max_thickness_m, v);
      d.min_thickness_m = std::isnan(d.min_thickness_m) ? v : std::min(d.min_thickness_m, v);
    }
  }
  if (std::isnan(d.min_thickness_m)) d.min_thickness_m = 0.0;
}

std::vector<CrossCheck> cross_checks(const PierAssessment& p, const RunRecord& run,
                                     const Settings& s) {
  std::vector<CrossCheck> out;
  if (!p.loads.reached || !(p.flow.h_m > 0.0)) return out;  // no flow at the pier: nothing to check
  const double v = p.flow.v_m_s, h = p.flow.h_m, rho = p.flow.rho_kg_m3, D = p.width_normal_m;
  const json dyn_inputs = {{"v_m_s", v}, {"h_m", h}, {"rho_kg_m3", rho}, {"D_m", D}};
  const std::vector<Quantity> dynamic = {Quantity::flow_depth, Quantity::velocity,
                                         Quantity::density};
  auto against_peak = [&](CrossCheck c) {
    c.rests_on = dynamic;
    c.unresolved = resolution_note(p.resolution, c.rests_on);
    c.compared_with = "peak";
    c.simulated_N = p.loads.peak_N;
    if (c.estimate_N > 0.0) c.ratio = p.loads.peak_N / c.estimate_N;
    out.push_back(std::move(c));
  };
  struct Alpha {
    double alpha;
    const char* source;
  };
  for (const Alpha& a :
       {Alpha{2.0, "Watanabe & Ikeya 1981"}, Alpha{2.5, "GEO Report 270 (Kwan 2012)"},
        Alpha{3.0, "Zhang 1993, Jiangjia Ravine (lower end of 3-5)"},
        Alpha{5.0, "Zhang 1993, Jiangjia Ravine (upper end of 3-5)"}}) {
    CrossCheck c;
    c.name = fmt::format("hydrodynamic, alpha = {:g}", a.alpha);
    c.formula = "F = alpha rho v^2 h D";
    c.source = a.source;
    c.coefficient = fmt::format("alpha = {:g}", a.alpha);
    c.inputs = dyn_inputs;
    c.estimate_N = empirical::hydrodynamic_force_N(a.alpha, rho, v, h, D);
    against_peak(std::move(c));
  }
  {
    const bool rect = p.pier.shape == site::PierShape::rectangle;
    const bool square = rect && std::abs(p.pier.length_m - p.pier.width_m) < 1e-9;
    const double lambda = square ? 1.47 : rect ? 1.33 : 1.0;
    CrossCheck c;
    c.name = "DZ/T 0239-2004 slurry impact";
    c.formula = "F = lambda (gamma / g) v^2 sin(beta) h D";
    c.source = "DZ/T 0239-2004 (Chinese code for debris-flow prevention works)";
    c.coefficient = fmt::format("lambda = {:g} ({} face), beta = 90 deg", lambda,
                                square ? "square"
                                : rect ? "rectangular"
                                       : "circular");
    c.inputs = dyn_inputs;
    c.estimate_N = empirical::dzt0239_pressure_Pa(lambda, rho, v, 0.5 * std::numbers::pi) * h * D;
    against_peak(std::move(c));
  }
  {
    CrossCheck c;
    c.name = "Hübl & Holzinger 2003";
    c.formula = "F = 5 rho v^0.8 (g h)^0.6 h D";
    c.source = "Hübl & Holzinger 2003 (miniaturised tests), as in Hübl et al. 2009";
    c.coefficient = "5, exponents 0.8 and 0.6 (SI units)";
    c.inputs = dyn_inputs;
    c.estimate_N = empirical::hubl_holzinger_pressure_Pa(rho, v, h) * h * D;
    against_peak(std::move(c));
  }
  {
    const double alpha = empirical::cui_alpha(p.regime.froude);
    CrossCheck c;
    c.name = "Cui et al. 2015, Froude-dependent alpha";
    c.formula = "F = alpha rho v^2 h D, alpha = 5.3 Fr^-1.5";
    c.source = "Cui, Zeng & Lei 2015, Earth Surf. Process. Landforms 40";
    c.coefficient = fmt::format("alpha = {:.3g} at Fr = {:.3g}", alpha, p.regime.froude);
    c.inputs = dyn_inputs;
    c.inputs["Fr"] = p.regime.froude;
    c.estimate_N = empirical::hydrodynamic_force_N(alpha, rho, v, h, D);
    against_peak(std::move(c));
  }
  {
    const double hd = p.deposit.depth_at_pier_m;
    CrossCheck c;
    c.name = "hydrostatic on the deposit";
    c.formula = "F = 0.5 k rho g h_d^2 D";
    c.source = "static debris load (GEO Report 270); k = 1 for fluid-like debris at rest";
    c.coefficient = fmt::format("k = {:g}", s.static_k);
    c.inputs = {{"rho_kg_m3", run.density_kg_m3}, {"h_d_m", hd}, {"D_m", D}};
    c.estimate_N = empirical::static_force_N(s.static_k, run.density_kg_m3, hd, D);
    c.compared_with = "static";
    if (p.loads.static_N) {
      c.simulated_N = *p.loads.static_N;
      if (c.estimate_N > 0.0) c.ratio = *p.loads.static_N / c.estimate_N;
    } else {
      c.note = "no simulated static load to compare with (the deposit did not settle)";
    }
    out.push_back(std::move(c));
  }
  if (p.boulder_force_N) {
    CrossCheck c;
    c.name = "boulder impact (Hertz), EMPIRICAL, NOT SIMULATED";
    c.formula = "F = K_c 4000 v^1.2 r^2 (kN; v m/s, r m)";
    c.source = "GEO Report 270 (Kwan 2012), Hertz equation for rigid barriers";
    c.coefficient = fmt::format("K_c = {:g}", s.boulder_k_c);
    c.inputs = {{"v_m_s", v}, {"r_m", 0.5 * *run.boulder_m}};
    c.estimate_N = *p.boulder_force_N;
    c.compared_with = "none";
    c.rests_on = {Quantity::velocity};
    c.unresolved = resolution_note(p.resolution, c.rests_on);
    c.note =
        "block stones are not in the continuum model (docs/assessment.md §9); the boulder is "
        "taken to travel at the approach velocity of the flow";
    out.push_back(std::move(c));
  }
  return out;
}

// Mean of x over the samples [begin, end of the record).
double window_mean(std::span<const double> x, std::size_t begin) {
  double sum = 0.0;
  for (std::size_t i = begin; i < x.size(); ++i) sum += x[i];
  return sum / static_cast<double>(x.size() - begin);
}

std::optional<double> height_of(double moment_N_m, double force_N) {
  if (!(force_N > 0.0)) return std::nullopt;
  return moment_N_m / force_N;
}

// Base shear, overturning moment, resultant heights and the face-pressure profile of one pier
// from its series (format 2), filtered as the loads are.
PierLoadFigures pier_load_figures(const RunRecord& run, const SeriesPierLayout& layout,
                                  const std::string& prefix, const PierAssessment& p,
                                  const Settings& s) {
  PierLoadFigures f;
  f.available = true;
  f.layout = layout;
  const auto filtered = [&](const std::string& name) {
    return low_pass(column(run, prefix + name), run.rate_Hz, s.filter);
  };
  const LoadFigures& face = p.loads;
  const LoadFigures& net = p.net_loads;
  const std::vector<double> face_moment = filtered("face_M_N_m");
  const std::vector<double> fx = filtered("Fx_N"), fy = filtered("Fy_N");
  const std::vector<double> moment = filtered("M_N_m");
  std::vector<double> shear(fx.size());
  for (std::size_t i = 0; i < fx.size(); ++i) shear[i] = std::hypot(fx[i], fy[i]);
  std::vector<std::vector<double>> bands;
  for (std::size_t k = 0; k + 1 < layout.band_edges_z_m.size(); ++k) {
    bands.push_back(filtered(fmt::format("face_p{}_Pa", k + 1)));
  }

  // The impact face.
  if (face.reached) {
    f.face_peak_height_m = height_of(face_moment[face.peak_index], face.peak_N);
    for (const std::vector<double>& b : bands) f.profile_peak_Pa.push_back(b[face.peak_index]);
  }
  if (face.static_N) {
    for (const std::vector<double>& b : bands) {
      f.profile_static_Pa.push_back(window_mean(b, face.window_begin));
    }
    if (!face.static_is_zero) {
      f.face_static_height_m =
          height_of(window_mean(face_moment, face.window_begin), *face.static_N);
    }
    if (p.deposit.depth_at_pier_m > 0.0) {
      f.face_static_height_hydrostatic_m = p.deposit.depth_at_pier_m / 3.0;
    }
  }
  if (face.reached && !f.face_peak_height_m) {
    f.notes.push_back("the filtered face load at its peak is not positive: no resultant height");
  }
  if (face.static_N && face.static_is_zero) {
    f.notes.push_back("the static face load is practically zero: no static resultant height");
  }

  // The whole pier.
  if (net.reached) {
    std::size_t is = net.arrival_index, im = is;
    for (std::size_t i = is; i < shear.size(); ++i) {
      if (shear[i] > shear[is]) is = i;
      if (moment[i] > moment[im]) im = i;
    }
    f.shear_peak_N = shear[is];
    f.shear_peak_time_s = p.t_s[is];
    f.moment_peak_N_m = moment[im];
    f.moment_peak_time_s = p.t_s[im];
    f.peak_height_m = height_of(f.moment_peak_N_m, net.filtered_N[im]);
    if (!f.peak_height_m) {
      f.notes.push_back(
          "the filtered net streamwise force at the moment peak is not positive: no resultant "
          "height of the whole pier");
    }
  }
  if (net.static_N) {
    f.shear_static_N = window_mean(shear, net.window_begin);
    f.moment_static_N_m = window_mean(moment, net.window_begin);
    if (!net.static_is_zero) {
      f.static_height_m = height_of(*f.moment_static_N_m, *net.static_N);
    } else {
      f.notes.push_back(
          "the static net load is practically zero (the loads on the pier's faces balance): no "
          "static resultant height of the whole pier");
    }
  } else if (net.reached) {
    f.notes.push_back("the net load did not settle: no static base shear or moment");
  }
  return f;
}

FlowRegime regime_by_reynolds(double reynolds) {
  return reynolds < kLowerCriticalReynolds   ? FlowRegime::laminar
         : reynolds > kUpperCriticalReynolds ? FlowRegime::turbulent
                                             : FlowRegime::transitional;
}

Regime regime_of(const FlowAtPier& f, double eta, bool closure) {
  Regime r;
  r.eta_Pa_s = eta;
  if (!(f.v_m_s > 0.0)) {
    r.verdict = FlowRegime::none;
    r.note = "no flow at the pier: no regime";
    return r;
  }
  if (!(f.h_m > 0.0)) {
    r.verdict = FlowRegime::none;
    r.note =
        "no flow depth was measured upstream of the pier (no wet deposit-grid cell 0.5 D to 1.5 D "
        "upstream of the impact face at the output nearest the peak): Re and Fr are not known, "
        "and the rules that need Fr (blockage-low-froude, foundation-scour-strengthen and the "
        "local-scour rules) are not applied";
    return r;
  }
  r.reynolds = empirical::reynolds(f.v_m_s, f.rho_kg_m3, f.h_m, eta);
  r.froude = empirical::froude(f.v_m_s, f.h_m);
  r.verdict = regime_by_reynolds(r.reynolds);
  if (r.verdict != FlowRegime::laminar && closure) {
    r.note = fmt::format(
        "Re = {:.3g} is above {:g}, so the flow at the pier is {}. The run carried the "
        "Smagorinsky sub-particle-scale eddy viscosity (docs/scenes.md), which adds the "
        "dissipation of the unresolved eddies to the Bingham model; it is a closure of the "
        "smallest scales, not a calibrated turbulence model of debris flow, so the run-out and "
        "the vacuum-zone closure keep more uncertainty than the peak load (docs/theory.md §1; "
        "docs/accuracy.md compares flume case 1 with and without it).",
        r.reynolds, kLowerCriticalReynolds, to_string(r.verdict));
  } else if (r.verdict != FlowRegime::laminar) {
    r.note = fmt::format(
        "Re = {:.3g} is above {:g}, so the flow at the pier is {}. The laminar Bingham model used "
        "here has no turbulent (Reynolds) stresses and dissipates too little in this range: after "
        "the impact the simulated flow likely spreads too far and too fast, and the wake refills "
        "too quickly. Treat the run-out, the vacuum-zone closure and the dynamic phase with "
        "caution; the peak load is less affected (docs/theory.md §1).",
        r.reynolds, kLowerCriticalReynolds, to_string(r.verdict));
  }
  return r;
}

// The scene's estimate before the run beside the assessment's figure at the pier, what each is
// computed from, why they differ, and what the closure decision rests on (docs/assessment.md §5).
void compare_with_estimate(Regime& r, const RunRecord& run, const FlowAtPier& f) {
  r.closure_on = run.turbulence_closure;
  r.closure_basis = run.closure_reason.empty()
                        ? std::string("not recorded (a run of an earlier pierflow)")
                        : run.closure_reason;
  r.estimate = run.regime_estimate;
  const std::string closure = fmt::format(
      "The turbulence closure was {} ({} by simulation.turbulence_closure = {}); its basis: {}.",
      r.closure_on ? "on" : "off", run.inputs.closure_setting == "auto" ? "decided" : "set",
      run.inputs.closure_setting.empty() ? std::string("?") : run.inputs.closure_setting,
      r.closure_basis);
  if (!r.estimate) {
    r.comparison =
        "The scene's a-priori estimate of Re is not recorded in this run directory. " + closure;
    return;
  }
  const RegimeEstimateRecord& e = *r.estimate;
  r.estimate_verdict = e.reynolds ? regime_by_reynolds(*e.reynolds) : FlowRegime::turbulent;
  const std::string estimate = fmt::format(
      "the scene's a-priori estimate Re0 = v0 rho0 L0 / eta_b = {} ({}), from the release "
      "alone before the run: v0 = {:.3g} m/s, the free-fall speed of the release height, and "
      "L0 = {:.3g} m, the Ritter depth 4/9 of the deepest released column, with the material's "
      "rho0 = {:.4g} kg/m^3 and eta_b = {:g} Pa s",
      e.reynolds ? fmt::format("{:.3g}", *e.reynolds) : std::string("infinite"),
      to_string(r.estimate_verdict), e.speed_m_s, e.depth_m, run.density_kg_m3, run.viscosity_Pa_s);
  if (r.verdict == FlowRegime::none) {
    r.comparison = fmt::format(
        "Re at the pier is not known (no flow depth or no flow measured there); {} decided the "
        "closure. {}",
        estimate, closure);
    return;
  }
  r.contradicts = r.estimate_verdict != r.verdict;
  std::string text = fmt::format(
      "Two Reynolds numbers. The assessment's Re = v rho h / eta_b = {:.3g} ({}) is of the "
      "simulated flow sampled at the pier: v = {:.3g} m/s, h = {:.3g} m, rho = {:.4g} kg/m^3. "
      "Beside it stands {}. ",
      r.reynolds, to_string(r.verdict), f.v_m_s, f.h_m, f.rho_kg_m3, estimate);
  if (e.speed_m_s > 0.0 && e.depth_m > 0.0) {
    text += fmt::format(
        "They differ because the estimate takes the release's upper bounds of speed and depth "
        "while the flow at the pier has lost height, speed and depth on its way: it arrives at "
        "{:.2g} of v0 and {:.2g} of L0. ",
        f.v_m_s / e.speed_m_s, f.h_m / e.depth_m);
  }
  text += closure;
  if (r.contradicts) {
    text += fmt::format(
        " The two fall in different regimes: the closure follows the estimate made before the "
        "run, the regime at the pier is that of the simulated flow{}.",
        r.closure_on ? "; where the flow at the pier is laminar the closure's eddy viscosity, "
                       "(C_s dx)^2 |S|, adds dissipation the laminar Bingham model does not need"
                     : "; the run carried no closure although the flow at the pier is above the "
                       "laminar range");
  }
  r.comparison = text;
}

// The governing characteristic loads and their design values (docs/assessment.md, "Design
// loads"): the simulated figure governs unless it lies below every empirical estimate whose
// inputs are resolved; then the lowest of those governs.
DesignLoads design_loads(const PierAssessment& p, const RunRecord& run, const Settings& s) {
  DesignLoads d;
  d.factors_given = run.design.given;
  d.dynamic_factor = run.design.dynamic_factor();
  d.static_factor = run.design.static_factor();
  d.basis = d.factors_given
                ? fmt::format(
                      "design loads = partial factor x characteristic load: {:g} on the "
                      "peak (dynamic) loads, {:g} on the static loads (site file, design)",
                      d.dynamic_factor, d.static_factor)
                : std::string(
                      "characteristic loads: the site file gives no design section, so "
                      "the partial factors are 1.0 and the design loads equal them");
  d.peak.kind = "peak";
  d.static_load.kind = "static";
  d.peak.factor = d.dynamic_factor;
  d.static_load.factor = d.static_factor;
  if (!p.loads.reached) {
    d.peak.governs = d.static_load.governs = "none";
    d.peak.why = d.static_load.why = "the flow did not reach the pier";
    return d;
  }
  // Peak: the simulated peak against the empirical estimates with resolved inputs.
  {
    GoverningLoad& g = d.peak;
    g.simulated_N = p.loads.peak_N;
    const CrossCheck* lowest = nullptr;
    double hi = 0.0;
    std::size_t unresolved = 0;
    for (const CrossCheck& c : p.cross_checks) {
      if (c.compared_with != "peak") continue;
      if (!c.unresolved.empty()) {
        ++unresolved;
        continue;
      }
      if (!lowest || c.estimate_N < lowest->estimate_N) lowest = &c;
      hi = std::max(hi, c.estimate_N);
    }
    if (!lowest) {
      g.governs = "simulated";
      g.why =
          unresolved
              ? fmt::format("no empirical estimate to weigh it against: theirs {}",
                            resolution_note(p.resolution, {Quantity::flow_depth, Quantity::velocity,
                                                           Quantity::density}))
              : std::string(
                    "no empirical estimate to weigh it against (no flow depth "
                    "measured upstream of the pier)");
    } else if (p.loads.peak_N >= lowest->estimate_N) {
      g.governs = "simulated";
      g.empirical_N = lowest->estimate_N;
      g.empirical_name = lowest->name;
      g.why = p.loads.peak_N <= hi ? fmt::format(
                                         "the simulated peak lies within the empirical estimates "
                                         "({}), which bracket it",
                                         report::format_force_range(lowest->estimate_N, hi))
                                   : fmt::format(
                                         "the simulated peak lies above every empirical estimate "
                                         "({})",
                                         report::format_force_range(lowest->estimate_N, hi));
    } else {
      g.governs = "empirical";
      g.empirical_N = lowest->estimate_N;
      g.empirical_name = lowest->name;
      g.why = fmt::format(
          "the simulated peak {} lies below every empirical estimate ({}), so none confirms "
          "it: the lowest, {}, governs until a finer run confirms the simulated figure "
          "(pierflow study)",
          report::format_force(p.loads.peak_N), report::format_force_range(lowest->estimate_N, hi),
          lowest->name);
    }
    g.characteristic_N = g.governs == "simulated" ? *g.simulated_N : *g.empirical_N;
    if (g.governs == "simulated") g.unresolved = resolution_note(p.resolution, kPeakLoadRestsOn);
  }
  // Static: the settled simulated load against the hydrostatic load on the final deposit.
  {
    GoverningLoad& g = d.static_load;
    g.simulated_N = p.loads.static_N;
    g.empirical_N = empirical::static_force_N(s.static_k, run.density_kg_m3,
                                              p.deposit.depth_at_pier_m, p.width_normal_m);
    g.empirical_name = "hydrostatic on the deposit";
    if (!g.simulated_N) {
      g.governs = "empirical";
      g.why =
          "no settled simulated static load: the hydrostatic load on the final deposit at "
          "the pier governs";
    } else if (*g.simulated_N >= *g.empirical_N) {
      g.governs = "simulated";
      g.why = fmt::format(
          "the settled simulated static load is at least the hydrostatic load "
          "on the final deposit ({})",
          report::format_force(*g.empirical_N));
    } else {
      g.governs = "empirical";
      g.why = fmt::format(
          "the settled simulated static load {} lies below the hydrostatic load on the "
          "final deposit ({}, k = {:g}), which governs",
          report::format_force(*g.simulated_N), report::format_force(*g.empirical_N), s.static_k);
    }
    g.characteristic_N = g.governs == "simulated" ? *g.simulated_N : *g.empirical_N;
    if (g.governs == "simulated") g.unresolved = resolution_note(p.resolution, kStaticLoadRestsOn);
  }
  d.peak.design_N = d.peak.factor * *d.peak.characteristic_N;
  d.static_load.design_N = d.static_load.factor * *d.static_load.characteristic_N;
  if (p.pier_loads.available) {
    d.shear_characteristic_N = p.pier_loads.shear_peak_N;
    d.shear_design_N = d.dynamic_factor * p.pier_loads.shear_peak_N;
    d.moment_characteristic_N_m = p.pier_loads.moment_peak_N_m;
    d.moment_design_N_m = d.dynamic_factor * p.pier_loads.moment_peak_N_m;
  }
  return d;
}

void check_assessable(const RunRecord& run, const Settings& s) {
  if (run.piers.empty()) {
    throw RunDirError(
        fmt::format("{}: the scene has no pier: nothing to assess", run.dir.string()));
  }
  if (!(s.filter.cutoff_Hz < 0.5 * run.rate_Hz)) {
    throw RunDirError(fmt::format(
        "{}: a filter cut-off of {:g} Hz needs a series sampled above {:g} Hz; this one is "
        "sampled at {:g} Hz (use --cutoff below {:g} Hz)",
        run.series_file.string(), s.filter.cutoff_Hz, 2.0 * s.filter.cutoff_Hz, run.rate_Hz,
        0.5 * run.rate_Hz));
  }
}

// Series of format 2 hold the load on the impact face, the moment and the face pressures
// besides the net force on the whole pier; those of format 1 the net force only.
bool has_face_series(const RunRecord& run) {
  return run.series_format >= 2;
}

// The prefix of pier k's columns in series.csv: none when the scene has one pier.
std::string column_prefix(const RunRecord& run, std::size_t k) {
  return run.piers.size() > 1 ? run.piers[k].label + "_" : "";
}

// Pier k with its raw series and their loads: on the impact face (format 2) or, from an older
// series, on the whole pier; and always the net load on the whole pier.
PierAssessment loads_of_pier(const RunRecord& run, std::size_t k, const Settings& s) {
  PierAssessment p;
  p.pier = run.piers[k];
  const bool face = has_face_series(run);
  // D: the face's projected width across the approach flow as the probes took it (format 2),
  // else the footprint's extent across its approach direction
  p.width_normal_m = face ? run.series_piers[k].face_width_m : projected_width_m(p.pier);
  const std::string prefix = column_prefix(run, k);
  const auto t = column(run, "t_s");
  const auto v = column(run, prefix + "v_impact_m_s");
  const auto net = column(run, prefix + (face ? "F_N" : "Fx_N"));
  const auto force = face ? column(run, prefix + "face_F_N") : net;
  p.load_component = face ? LoadComponent::impact_face : LoadComponent::whole_pier;
  p.t_s.assign(t.begin(), t.end());
  p.force_N.assign(force.begin(), force.end());
  p.net_force_N.assign(net.begin(), net.end());
  p.v_m_s.assign(v.begin(), v.end());
  if (p.t_s.empty()) {
    throw RunDirError(fmt::format("{}: the series holds no sample", run.series_file.string()));
  }
  // Reached: the load on the impact face (format 1: the net load) rises to the reach threshold
  // (reach.hpp); the net load of format 2 beside it counts any contact, since the loads on the
  // faces of a pier surrounded by debris cancel in it.
  const double reach_N =
      kReachFractionOfLayerLoad * layer_load_N(run.density_kg_m3, run.dx_m, p.width_normal_m);
  p.loads = assess_loads(t, force, v, run.rate_Hz, s.filter, s.settle, reach_N);
  p.net_loads = face ? assess_loads(t, net, v, run.rate_Hz, s.filter, s.settle) : p.loads;
  return p;
}

// The approach flow the empirical formulas take: the velocity from the loads, the depth from the
// deposit grid nearest the peak, and the material's density until face_runup_and_density()
// finds the density at the impact face.
FlowAtPier approach_flow(const RunRecord& run, const PierAssessment& p) {
  FlowAtPier f;
  f.v_m_s = p.loads.approach_velocity_m_s;
  f.v_how = fmt::format(
      "maximum of the filtered impact velocity (eq. 23) between the arrival at t = {:.3g} s "
      "and the peak, reached at t = {:.3g} s",
      p.loads.arrival_time_s, p.loads.approach_velocity_time_s);
  const std::size_t g = nearest_in_time(run.deposits, p.loads.peak_time_s);
  f.grid_time_s = run.deposits[g].t_s;
  f.h_m = p.loads.reached ? upstream_depth_m(run.deposits[g].grid, p.pier, p.width_normal_m) : 0.0;
  f.h_how = fmt::format(
      "mean equivalent thickness of the deposit-grid cells 0.5 D to 1.5 D upstream of the "
      "impact face, across the pier width, at t = {:.3g} s (the output nearest the peak)",
      f.grid_time_s);
  f.rho_kg_m3 = run.density_kg_m3;
  f.rho_how = "reference density of the material (no snapshot near the peak)";
  return f;
}

// The vacuum zone over the run and the final deposit around the pier, from the deposit grids.
void wake_and_deposit(const RunRecord& run, double wet_threshold_m, PierAssessment& p) {
  // a column holding exactly the threshold counts as wet whatever the rounding of its thickness
  const double threshold = wet_threshold_m * (1.0 - 1e-9);
  std::vector<WakeExtent> wake;
  for (const TimedGrid& tg : run.deposits) {
    wake.push_back(measure_wake(tg.grid, p.pier, threshold, tg.t_s));
  }
  p.vacuum = summarise_wake(std::move(wake), wet_threshold_m);
  deposit_figures(run.deposits.back().grid, p.pier, threshold, p.deposit);
  p.deposit.final_time_s = run.deposits.back().t_s;
}

// What the series and the deposit grids give of pier k: loads, approach flow, vacuum zone,
// deposit and, from a series of format 2, base shear, moment and face pressures.
PierAssessment assess_pier(const RunRecord& run, std::size_t k, double wet_threshold_m,
                           const Settings& s) {
  PierAssessment p = loads_of_pier(run, k, s);
  if (!has_face_series(run)) {
    p.pier_loads.unavailable_reason = fmt::format(
        "the series is of format {} (an older pierflow wrote it): it holds the net force on "
        "the whole pier only, so the load on the impact face, the overturning moment and the "
        "face-pressure profile are not known; `loads` is the net streamwise load",
        run.series_format);
  }
  p.flow = approach_flow(run, p);
  wake_and_deposit(run, wet_threshold_m, p);
  if (has_face_series(run)) {
    p.pier_loads = pier_load_figures(run, run.series_piers[k], column_prefix(run, k), p, s);
  }
  return p;
}

report::VtuSnapshot read_snapshot(const std::filesystem::path& file) {
  try {
    return report::read_vtu_file(file, {"kind", "density_kg_m3"});
  } catch (const std::exception& e) {
    throw RunDirError(e.what());
  }
}

// The fluid of one snapshot on a pier's impact side within `band_m` of its outline.
struct FluidAtFace {
  double top_m = 0.0;  // highest fluid surface above the pier's base
  double density_sum_kg_m3 = 0.0;
  std::size_t particles = 0;
};

FluidAtFace fluid_at_face(const report::VtuSnapshot& snap, const PierFootprint& pier, double band_m,
                          double dx_m) {
  const std::vector<double>& kind = snap.point_data.at("kind").values;
  const std::vector<double>& rho = snap.point_data.at("density_kg_m3").values;
  const StreamFrame f = stream_frame(pier);
  const double s_pier = f.s(pier.x_m, pier.y_m);
  FluidAtFace out;
  for (std::size_t i = 0; i < snap.points; ++i) {
    // fluid on the impact side: not beyond the pier's centre along d
    if (kind[i] != 0.0 || f.s(snap.x_m[i], snap.y_m[i]) > s_pier) continue;
    if (signed_distance_m(pier, snap.x_m[i], snap.y_m[i]) > band_m) continue;
    out.top_m = std::max(out.top_m, snap.z_m[i] + 0.5 * dx_m - pier.base_z_m);
    out.density_sum_kg_m3 += rho[i];
    ++out.particles;
  }
  return out;
}

// The fluid front of a snapshot along the approach direction of `frame`: the fluid particle
// (kind 0; fluid that left the domain is kind 2 and no longer flows) with the largest s.
FrontSample front_of(const report::VtuSnapshot& snap, double t_s, const StreamFrame& frame) {
  const std::vector<double>& kind = snap.point_data.at("kind").values;
  FrontSample front{t_s, std::nullopt, 0.0, 0.0};
  for (std::size_t i = 0; i < snap.points; ++i) {
    if (kind[i] != 0.0) continue;
    const double s = frame.s(snap.x_m[i], snap.y_m[i]);
    if (!front.s_m || s > *front.s_m) front = {t_s, s, snap.x_m[i], snap.y_m[i]};
  }
  return front;
}

// Run-up at the impact face of every pier in every snapshot, the density near the face in the
// snapshot nearest the pier's peak, and the fluid front of every snapshot along each pier's
// approach direction.
void face_runup_and_density(const RunRecord& run, const Settings& s,
                            std::vector<PierAssessment>& piers) {
  std::vector<std::size_t> peak_snapshot(piers.size(), 0), velocity_snapshot(piers.size(), 0);
  for (std::size_t k = 0; k < piers.size(); ++k) {
    if (!run.snapshots.empty()) {
      peak_snapshot[k] = nearest_in_time(run.snapshots, piers[k].loads.peak_time_s);
      velocity_snapshot[k] =
          nearest_in_time(run.snapshots, piers[k].loads.approach_velocity_time_s);
    }
  }
  // the distinct approach directions, and each pier's
  std::vector<std::array<double, 2>> directions;
  std::vector<std::size_t> direction_of(piers.size());
  for (std::size_t k = 0; k < piers.size(); ++k) {
    const std::array<double, 2>& d = piers[k].pier.approach_direction;
    auto it = std::find(directions.begin(), directions.end(), d);
    if (it == directions.end()) it = directions.insert(directions.end(), d);
    direction_of[k] = static_cast<std::size_t>(it - directions.begin());
  }
  const double band = s.face_band_over_dx * run.dx_m;
  for (std::size_t si = 0; si < run.snapshots.size(); ++si) {
    const double t = run.snapshots[si].t_s;
    const report::VtuSnapshot snap = read_snapshot(run.snapshots[si].file);
    std::vector<FrontSample> fronts;
    for (const std::array<double, 2>& d : directions) fronts.push_back(front_of(snap, t, {d}));
    for (std::size_t k = 0; k < piers.size(); ++k) {
      PierAssessment& p = piers[k];
      p.front.push_back(fronts[direction_of[k]]);
      const FluidAtFace f = fluid_at_face(snap, p.pier, band, run.dx_m);
      p.deposit.runup_t_s.push_back(t);
      p.deposit.runup_height_m.push_back(f.particles ? f.top_m : 0.0);
      if (f.particles && f.top_m > p.deposit.runup_height_max_m) {
        p.deposit.runup_height_max_m = f.top_m;
        p.deposit.runup_time_s = t;
      }
      if (si == velocity_snapshot[k] && p.loads.reached) {
        p.flow.v_particles = f.particles;
        p.flow.v_how += fmt::format(
            "; {} fluid particles within {:g} dx of the impact face at t = {:.3g} s (the snapshot "
            "nearest it)",
            f.particles, s.face_band_over_dx, t);
      }
      if (si == peak_snapshot[k] && f.particles && p.loads.reached) {
        p.flow.rho_particles = f.particles;
        p.flow.rho_kg_m3 = f.density_sum_kg_m3 / static_cast<double>(f.particles);
        p.flow.rho_how = fmt::format(
            "mean density of the {} fluid particles within {:g} dx of the impact face at "
            "t = {:.3g} s (the snapshot nearest the peak)",
            f.particles, s.face_band_over_dx, t);
      }
    }
  }
}

// HEC-18 local scour at the pier (docs/assessment.md §2) and the factors it took.
struct LocalScour {
  double depth_m = 0.0;       // 0 where the regime, and so Fr, is not known
  double width_m = 0.0;       // a: the pier's width across its long axis
  double k1 = 1.0, k2 = 1.0;  // nose-shape and angle-of-attack factors
};

LocalScour local_scour(const PierAssessment& p) {
  LocalScour scour;
  const bool square_nose = p.pier.shape == site::PierShape::rectangle;
  const double attack_deg = std::remainder(attack_angle_deg(p.pier), 180.0);
  const double attack = attack_deg * std::numbers::pi / 180.0;
  scour.k1 = empirical::hec18_k1(square_nose, attack_deg);
  scour.k2 = empirical::hec18_k2(p.pier.length_m, p.pier.width_m, attack);
  scour.width_m = p.pier.width_m;
  if (p.regime.verdict == FlowRegime::none) return scour;
  scour.depth_m =
      empirical::hec18_scour_m(scour.k1, scour.k2, 1.1, scour.width_m, p.flow.h_m, p.regime.froude);
  // the cap of round noses aligned with the flow (empirical.hpp)
  if (!square_nose && std::abs(attack) < 1e-9) {
    scour.depth_m = std::min(scour.depth_m, (p.regime.froude <= 0.8 ? 2.4 : 3.0) * scour.width_m);
  }
  return scour;
}

RuleInputs rule_inputs(const PierAssessment& p, const RunRecord& run, const LocalScour& scour) {
  RuleInputs in;
  in.debris_class = run.debris_class;
  in.reached = p.loads.reached;
  if (p.regime.verdict != FlowRegime::none) in.froude = p.regime.froude;
  in.reynolds = p.regime.reynolds;
  in.regime = p.regime.verdict;
  in.flow_depth_m = p.flow.h_m;
  in.approach_velocity_m_s = p.flow.v_m_s;
  in.peak_N = p.loads.peak_N;
  in.static_N = p.loads.static_N;
  in.load_on = p.load_component;
  in.runup_height_m = p.deposit.runup_height_max_m;
  in.runup_empirical_m = p.deposit.runup_empirical_m;
  in.deposit_at_pier_m = p.deposit.depth_at_pier_m;
  if (p.pier.height_m > 0.0) in.pier_height_m = p.pier.height_m;
  in.resolution = p.resolution;
  in.wake_formed = p.vacuum.opens_at_s.has_value();
  in.wake_closes_at_s = p.vacuum.closes_at_s;
  in.pier_width_m = p.width_normal_m;
  in.pier_length_m = p.pier.length_m;
  in.pier_shape = p.pier.shape;
  in.pier_orientation_deg = attack_angle_deg(p.pier);
  in.scour_depth_m = scour.depth_m;
  in.scour_width_m = scour.width_m;
  in.scour_k1 = scour.k1;
  in.scour_k2 = scour.k2;
  in.boulder_force_N = p.boulder_force_N;
  in.deck_clearance_m = run.deck_clearance_m;
  in.opening_width_m = run.opening_width_m;
  in.foundation_depth_m = run.foundation_depth_m;
  in.boulder_m = run.boulder_m;
  return in;
}

// Whether the flow reached the pier, from its loads, and where it did not, why: the front's
// position along the pier's approach direction and its speed at the end of the record
// (reach.hpp).
Reach reach_of(const PierAssessment& p, const RunRecord& run) {
  const std::vector<FrontSample>& front = p.front;
  ReachInputs in;
  // Contact with any of its particles: the whole pier's load counts it (debris that brushes
  // the sides or fills the wake touches the pier without loading its face).
  in.contact = p.loads.contact || p.net_loads.contact;
  in.largest_load_N = p.loads.contact ? p.loads.peak_N : 0.0;
  in.threshold_N = p.loads.reach_threshold_N;
  in.direction = p.pier.approach_direction;
  in.face_s_m = stream_box(p.pier).s_lo_m;
  in.centre_s_m = stream_frame(p.pier).s(p.pier.x_m, p.pier.y_m);
  in.dx_m = run.dx_m;
  in.start_s = p.t_s.front();
  // the time the run reached: the final snapshot's, a little after the last sample's
  in.end_s = std::max(p.t_s.back(), front.empty() ? p.t_s.back() : front.back().t_s);
  in.front = front;
  return judge_reach(in);
}

// Regime, run-up rise, scour, boulder impact, cross-checks and the rules of a pier whose flow
// and run-up are known.
void judge_pier(PierAssessment& p, const RunRecord& run, const Settings& s) {
  if (p.loads.reached) {
    ResolutionInputs ri;
    ri.dx_m = run.dx_m;
    if (p.flow.h_m > 0.0) ri.flow_depth_m = p.flow.h_m;
    ri.pier_width_m = p.width_normal_m;
    ri.velocity_particles = p.flow.v_particles;
    ri.density_particles = p.flow.rho_particles;
    ri.velocity_how =
        "fluid particles within the face band on the snapshot nearest the approach velocity";
    ri.density_how = p.flow.rho_particles
                         ? std::string("fluid particles behind the mean density at the face")
                         : std::string("not sampled: the material's reference density is used");
    p.resolution = judge_resolution(ri);
  }
  p.regime = regime_of(p.flow, run.viscosity_Pa_s, run.turbulence_closure);
  p.regime.unresolved =
      resolution_note(p.resolution, {Quantity::flow_depth, Quantity::velocity, Quantity::density});
  compare_with_estimate(p.regime, run, p.flow);
  p.deposit.runup_m = std::max(0.0, p.deposit.runup_height_max_m - p.flow.h_m);
  p.deposit.runup_empirical_m = empirical::runup_empirical_m(p.flow.v_m_s, 0.5 * std::numbers::pi);
  const LocalScour scour = local_scour(p);
  p.scour_depth_m = scour.depth_m;
  if (run.boulder_m && p.loads.reached) {
    p.boulder_force_N =
        empirical::boulder_hertz_force_N(s.boulder_k_c, p.flow.v_m_s, 0.5 * *run.boulder_m);
  }
  p.cross_checks = cross_checks(p, run, s);
  p.design = design_loads(p, run, s);
  p.rule_inputs = rule_inputs(p, run, scour);
  p.risk = apply_rules(p.rule_inputs);
}

}  // namespace

Assessment assess_run(RunRecord run, const Settings& s) {
  check_assessable(run, s);
  Assessment a;
  a.settings = s;
  a.warnings = run.warnings;
  a.wet_threshold_m =
      s.wet_particles_per_cell * run.dx_m * run.dx_m * run.dx_m / (run.cell_m * run.cell_m);
  if (run.extrapolated) {
    a.warnings.push_back("the rheology is extrapolated beyond the calibrated table: " +
                         run.extrapolation_reason);
  }
  for (std::size_t k = 0; k < run.piers.size(); ++k) {
    a.piers.push_back(assess_pier(run, k, a.wet_threshold_m, s));
    if (!has_face_series(run)) {
      a.warnings.push_back("series format 1: " + a.piers.back().pier_loads.unavailable_reason);
    }
  }
  face_runup_and_density(run, s, a.piers);
  if (run.snapshots.empty()) a.warnings.push_back("no snapshots: run-up is not assessed");
  // after the snapshots: Re, the cross-checks, the run-up rise and the front take what they found
  std::vector<PierVerdictInput> verdict_inputs;
  for (PierAssessment& p : a.piers) {
    judge_pier(p, run, s);
    p.reach = reach_of(p, run);
    verdict_inputs.push_back({p.pier.label, p.reach.reached, p.reach.why, p.rule_inputs});
  }
  a.verdict = make_verdict(verdict_inputs);
  for (std::size_t k = 1; k < a.piers.size(); ++k) {
    if (a.piers[k].loads.peak_N > a.piers[a.governing].loads.peak_N) a.governing = k;
  }
  a.run = std::move(run);
  return a;
}

}  // namespace pierflow::assess
