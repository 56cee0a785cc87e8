#include "pierflow/assess/rules.hpp"
#include "pierflow/report/quantity.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

namespace pierflow::assess {
namespace {

double opening_over_boulder(const RuleInputs& in) {
  return *in.opening_width_m / *in.boulder_m;
}
bool boulder_ratio_known(const RuleInputs& in) {
  return in.opening_width_m && in.boulder_m && *in.boulder_m > 0.0;
}
std::vector<Rule> make_table() {
  std::vector<Rule> t;
  // --- Blockage: each rule adds points; 0 = low, 1-2 = medium, 3 or more = high.
  t.push_back(
      {"blockage-viscous", Topic::blockage, "debris class viscous",
       "Liang et al. 2021 (docs/assessment.md §9): viscous flows pile up around the pier and the "
       "deposit can block the opening",
       1,
       [](const RuleInputs& in) {
         return in.reached && in.debris_class == material::DebrisClass::viscous;
       },
       [](const RuleInputs&) {
         return std::string("viscous debris piles up around the pier and can block the opening");
       },
       [](const RuleInputs& in) {
         return fmt::format("debris class {}", material::to_string(in.debris_class));
       }});
  t.push_back(
      {"blockage-low-froude", Topic::blockage, "Fr < 1 at the pier",
       "candidate rule (docs/assessment.md §6); subcritical flow decelerates at the pier and "
       "deposits (Liang et al. 2021: Fr falls and the deposit thickens as viscosity rises)",
       1, [](const RuleInputs& in) { return in.reached && in.froude && *in.froude < kLowFroude; },
       [](const RuleInputs&) {
         return std::string(
             "the flow arrives subcritical and tends to stop and deposit at the pier");
       },
       [](const RuleInputs& in) {
         return fmt::format("Froude number {:.3g} < {:g} at the pier", *in.froude, kLowFroude);
       }});
  t.push_back(
      {"blockage-thick-deposit", Topic::blockage,
       "deposit depth at the pier >= 1.0 x approach flow depth",
       "pierflow choice (no code value found): a deposit as deep as the flow that made it means "
       "the flow stops at the pier rather than passing it",
       1,
       [](const RuleInputs& in) {
         return in.reached && in.flow_depth_m > 0.0 &&
                in.deposit_at_pier_m >= kThickDepositOverDepth * in.flow_depth_m;
       },
       [](const RuleInputs&) {
         return std::string("a thick deposit is left around the pier and narrows the opening");
       },
       [](const RuleInputs& in) {
         return fmt::format("deposit depth at the pier {:.3g} m >= {:g} x flow depth {:.3g} m",
                            in.deposit_at_pier_m, kThickDepositOverDepth, in.flow_depth_m);
       }});
  t.push_back({"blockage-boulder-high", Topic::blockage, "opening / design boulder < 1.5",
               "candidate range 1.5-2 (not confirmed against a code; docs/assessment.md §6)", 3,
               [](const RuleInputs& in) {
                 return boulder_ratio_known(in) &&
                        opening_over_boulder(in) < kOpeningOverBoulderHigh;
               },
               [](const RuleInputs&) {
                 return std::string("the design boulder can jam the opening under the bridge");
               },
               [](const RuleInputs& in) {
                 return fmt::format("opening {:.3g} m / design boulder {:.3g} m = {:.2f} < {:g}",
                                    *in.opening_width_m, *in.boulder_m, opening_over_boulder(in),
                                    kOpeningOverBoulderHigh);
               }});
  t.push_back({"blockage-boulder-medium", Topic::blockage, "1.5 <= opening / design boulder < 2",
               "candidate range 1.5-2 (not confirmed against a code; docs/assessment.md §6)", 1,
               [](const RuleInputs& in) {
                 if (!boulder_ratio_known(in)) return false;
                 const double r = opening_over_boulder(in);
                 return r >= kOpeningOverBoulderHigh && r < kOpeningOverBoulderMedium;
               },
               [](const RuleInputs&) {
                 return std::string(
                     "boulders of the design size can bridge the opening together with "
                     "the deposit");
               },
               [](const RuleInputs& in) {
                 return fmt::format("opening {:.3g} m / design boulder {:.3g} m = {:.2f} < {:g}",
                                    *in.opening_width_m, *in.boulder_m, opening_over_boulder(in),
                                    kOpeningOverBoulderMedium);
               }});

  // --- Clearance under the deck, and the pier's own height.
  auto because_clearance = [](const RuleInputs& in) {
    return fmt::format("required {:.3g} m = flow top at the pier {:.3g} m ({}) + freeboard {:g} m",
                       required_clearance_m(in), flow_top(in).governing_m,
                       flow_top_text(flow_top(in)), kFreeboard_m);
  };
  t.push_back(
      {"clearance-short", Topic::clearance,
       "deck clearance < flow top at the pier (deposit + governing run-up height) + freeboard "
       "(0.5 m)",
       "docs/assessment.md §6; Liang et al. 2021 (docs/assessment.md §9: reserve clearance for "
       "viscous flows); freeboard 0.5 m is a pierflow default, to be set by the governing code",
       0,
       [](const RuleInputs& in) {
         return in.reached && in.deck_clearance_m &&
                *in.deck_clearance_m < required_clearance_m(in);
       },
       [](const RuleInputs& in) {
         return fmt::format(
             "raise the deck soffit (or lower and keep clear the bed) to give at least {:.3g} m "
             "of clear height; the site has {:.3g} m",
             required_clearance_m(in), *in.deck_clearance_m);
       },
       because_clearance});
  t.push_back(
      {"clearance-sufficient", Topic::clearance,
       "deck clearance >= flow top at the pier + freeboard (0.5 m)", "as clearance-short", 0,
       [](const RuleInputs& in) {
         return in.reached && in.deck_clearance_m &&
                *in.deck_clearance_m >= required_clearance_m(in);
       },
       [](const RuleInputs& in) {
         return fmt::format(
             "the clear height of {:.3g} m suffices ({:.3g} m margin); keep the opening clear "
             "of deposits between events",
             *in.deck_clearance_m, *in.deck_clearance_m - required_clearance_m(in));
       },
       because_clearance});
  t.push_back({"clearance-reserve", Topic::clearance, "no deck clearance given for the site",
               "as clearance-short", 0,
               [](const RuleInputs& in) { return in.reached && !in.deck_clearance_m; },
               [](const RuleInputs& in) {
                 return fmt::format("reserve a clear height of at least {:.3g} m under the deck",
                                    required_clearance_m(in));
               },
               because_clearance});

  t.push_back(
      {"pier-overtopped", Topic::clearance,
       "pier height < flow top at the pier (deposit + governing run-up height)",
       "docs/assessment.md §6: a flow that rises above the pier's top passes over it, loads its "
       "top and whatever it carries, and no casing up to the top covers it",
       0,
       [](const RuleInputs& in) {
         return in.reached && in.pier_height_m && *in.pier_height_m < flow_top(in).governing_m;
       },
       [](const RuleInputs& in) {
         return fmt::format(
             "the flow overtops the pier: it reaches {:.3g} m at the pier, {:.3g} m above its "
             "top at {:.3g} m; raise the pier (or the deck it carries) above {:.3g} m, or design "
             "the pier's top and bearings for the overtopping flow",
             flow_top(in).governing_m, flow_top(in).governing_m - *in.pier_height_m,
             *in.pier_height_m, flow_top(in).governing_m);
       },
       [](const RuleInputs& in) {
         return fmt::format("pier height {:.3g} m against the flow top {:.3g} m ({})",
                            *in.pier_height_m, flow_top(in).governing_m,
                            flow_top_text(flow_top(in)));
       }});

  // --- Foundation and scour.
  t.push_back(
      {"foundation-scour-strengthen", Topic::foundation,
       "low-viscous class, Fr >= 1, turbulent or transitional at the pier, vacuum zone that "
       "forms and closes within the run",
       "Liang et al. 2021 (docs/assessment.md §9): turbulence at the impact face of low-viscous "
       "flows intensifies erosion at the foundation",
       0,
       [](const RuleInputs& in) {
         return in.reached && in.debris_class == material::DebrisClass::low_viscous && in.froude &&
                *in.froude >= kLowFroude && in.regime != FlowRegime::laminar && in.wake_formed &&
                in.wake_closes_at_s.has_value();
       },
       [](const RuleInputs&) {
         return std::string(
             "strengthen the foundation against scour on the impact side (apron or scour "
             "protection) and found it below general plus local scour with margin");
       },
       [](const RuleInputs& in) {
         return fmt::format(
             "low-viscous flow, Fr {:.3g}, Re {:.3g} ({}), vacuum zone closes at t = {:.3g} s",
             *in.froude, in.reynolds, to_string(in.regime), *in.wake_closes_at_s);
       }});
  auto because_scour = [](const RuleInputs& in) {
    return fmt::format(
        "HEC-18 (CSU) local pier scour {:.3g} m from pier width a = {:.3g} m, K1 = {:.3g}, "
        "K2 = {:.3g}, flow depth {:.3g} m, Fr {:.3g} (a clear-water baseline: debris flows are "
        "not in its data)",
        in.scour_depth_m, in.scour_width_m, in.scour_k1, in.scour_k2, in.flow_depth_m, *in.froude);
  };
  t.push_back(
      {"foundation-too-shallow", Topic::foundation, "founding depth < HEC-18 local scour",
       "HEC-18 CSU pier-scour equation (Arneson et al. 2012)", 0,
       [](const RuleInputs& in) {
         return in.reached && in.froude && in.foundation_depth_m &&
                *in.foundation_depth_m < in.scour_depth_m;
       },
       [](const RuleInputs& in) {
         return fmt::format(
             "deepen the foundation: founding depth {:.3g} m is above the local scour depth "
             "{:.3g} m, before any general scour",
             *in.foundation_depth_m, in.scour_depth_m);
       },
       because_scour});
  t.push_back(
      {"foundation-depth-check", Topic::foundation, "founding depth >= HEC-18 local scour",
       "HEC-18 CSU pier-scour equation (Arneson et al. 2012)", 0,
       [](const RuleInputs& in) {
         return in.reached && in.froude && in.foundation_depth_m &&
                *in.foundation_depth_m >= in.scour_depth_m;
       },
       [](const RuleInputs& in) {
         return fmt::format(
             "founding depth {:.3g} m is below the local scour depth {:.3g} m; check it against "
             "general plus local scour with margin",
             *in.foundation_depth_m, in.scour_depth_m);
       },
       because_scour});
  t.push_back(
      {"foundation-depth-unknown", Topic::foundation, "no founding depth given for the site",
       "HEC-18 CSU pier-scour equation (Arneson et al. 2012)", 0,
       [](const RuleInputs& in) { return in.reached && in.froude && !in.foundation_depth_m; },
       [](const RuleInputs& in) {
         return fmt::format(
             "found the pier below general scour plus local scour (at least {:.3g} m below the "
             "bed for local scour alone) with margin",
             in.scour_depth_m);
       },
       because_scour});
  t.push_back(
      {"foundation-scour-unknown", Topic::foundation,
       "no flow depth measured upstream of the pier, so no HEC-18 local scour",
       "HEC-18 CSU pier-scour equation (Arneson et al. 2012) needs the approach depth and Fr", 0,
       [](const RuleInputs& in) { return in.reached && !in.froude; },
       [](const RuleInputs& in) {
         std::string founding = in.foundation_depth_m ? fmt::format("the founding depth {:.3g} m",
                                                                    *in.foundation_depth_m)
                                                      : std::string("the founding depth");
         return fmt::format(
             "the local scour could not be estimated: check {} against general plus local scour "
             "from the approach flow depth and velocity at the site",
             founding);
       },
       [](const RuleInputs&) {
         return std::string(
             "no wet deposit-grid cell 0.5 D to 1.5 D upstream of the impact face at the output "
             "nearest the peak (the pier stands too close to the inflow edge, or the flow there "
             "was thinner than the wet threshold)");
       }});

  // --- Protection of the pier.
  t.push_back(
      {"protection-casing", Topic::protection, "the flow reaches the pier",
       "docs/assessment.md §6; Liang et al. 2021 (docs/assessment.md §9: anti-collision "
       "protection)",
       0, [](const RuleInputs& in) { return in.reached; },
       [](const RuleInputs& in) {
         const FlowTop top = flow_top(in);
         if (in.pier_height_m && *in.pier_height_m < top.governing_m) {
           return fmt::format(
               "fit an anti-collision casing or cushion on the impact face over the pier's whole "
               "height, {:.3g} m: the flow overtops the pier (it reaches {:.3g} m, {} run-up "
               "governing), so a casing to the top does not cover it (see pier-overtopped)",
               casing_height_m(in), top.governing_m, top.governs);
         }
         return fmt::format(
             "fit an anti-collision casing or cushion on the impact face from the bed up to at "
             "least {:.3g} m (deposit plus {} run-up height)",
             casing_height_m(in), top.governs);
       },
       [](const RuleInputs& in) {
         return fmt::format(
             "peak load {} on the {} (filtered), flow top {:.3g} m at the impact face ({})",
             report::format_force(in.peak_N), to_string(in.load_on), flow_top(in).governing_m,
             flow_top_text(flow_top(in)));
       }});
  t.push_back({"protection-nose", Topic::protection,
               "pier nose square (rectangle) or long axis more than 5 deg off the flow",
               "HEC-18 K1/K2 (square noses and skew raise scour and load); docs/assessment.md §6",
               0,
               [](const RuleInputs& in) {
                 const bool skewed =
                     in.pier_shape != site::PierShape::cylinder &&
                     std::abs(std::remainder(in.pier_orientation_deg, 180.0)) > kNoseAlignment_deg;
                 return in.reached && (in.pier_shape == site::PierShape::rectangle || skewed);
               },
               [](const RuleInputs&) {
                 return std::string("use a round or pointed pier nose aligned with the flow");
               },
               [](const RuleInputs& in) {
                 return fmt::format("pier shape {}, long axis at {:g} deg to the flow",
                                    site::to_string(in.pier_shape), in.pier_orientation_deg);
               }});
  t.push_back(
      {"protection-boulder", Topic::protection, "the site gives a design boulder",
       "GEO Report 270 (Kwan 2012) Hertz boulder impact; docs/assessment.md §9 (boulders are not "
       "in the continuum model)",
       0, [](const RuleInputs& in) { return in.reached && in.boulder_force_N.has_value(); },
       [](const RuleInputs& in) {
         return fmt::format(
             "design the impact face for a boulder impact of about {} in addition to the "
             "simulated debris load (empirical estimate, not simulated)",
             report::format_force(*in.boulder_force_N));
       },
       [](const RuleInputs& in) {
         return fmt::format("design boulder {:.3g} m at the approach velocity {:.3g} m/s",
                            *in.boulder_m, in.approach_velocity_m_s);
       }});
  // What each rule's figures rest on (resolution.hpp): Fr on the flow depth and the velocity,
  // Re also on the density, the local scour on the flow depth, the velocity and the pier width.
  const std::vector<Quantity> froude = {Quantity::flow_depth, Quantity::velocity};
  const std::vector<Quantity> scour = {Quantity::flow_depth, Quantity::velocity,
                                       Quantity::pier_width};
  for (Rule& r : t) {
    if (r.id == "blockage-low-froude") r.rests_on = froude;
    if (r.id == "blockage-thick-deposit") r.rests_on = {Quantity::flow_depth};
    if (r.id == "foundation-scour-strengthen") {
      r.rests_on = {Quantity::flow_depth, Quantity::velocity, Quantity::density};
    }
    if (r.id == "foundation-too-shallow" || r.id == "foundation-depth-check" ||
        r.id == "foundation-depth-unknown") {
      r.rests_on = scour;
    }
    if (r.id == "protection-boulder") r.rests_on = {Quantity::velocity};
  }
  return t;
}

}  // namespace

FlowTop flow_top(const RuleInputs& in) {
  FlowTop top;
  top.simulated_m = in.deposit_at_pier_m + in.runup_height_m;
  const std::string note =
      resolution_note(in.resolution, {Quantity::flow_depth, Quantity::velocity});
  if (!(in.flow_depth_m > 0.0)) {
    top.empirical_not_used = "no flow depth was measured upstream of the pier";
  } else if (!note.empty()) {
    top.empirical_not_used = note;
  } else {
    top.empirical_m = in.deposit_at_pier_m + in.flow_depth_m + in.runup_empirical_m;
  }
  top.governs = top.empirical_m && *top.empirical_m > top.simulated_m ? "empirical" : "simulated";
  top.governing_m = top.governs == "empirical" ? *top.empirical_m : top.simulated_m;
  return top;
}

std::string flow_top_text(const FlowTop& top) {
  const std::string empirical =
      top.empirical_m
          ? fmt::format("empirical deposit + h + 1.6 v^2/2g = {:.3g} m", *top.empirical_m)
          : "empirical run-up not used: " + top.empirical_not_used;
  return fmt::format("{} run-up governs; simulated deposit + run-up height = {:.3g} m; {}",
                     top.governs, top.simulated_m, empirical);
}

double casing_height_m(const RuleInputs& in) {
  const double top = flow_top(in).governing_m;
  return in.pier_height_m ? std::min(top, *in.pier_height_m) : top;
}

std::string_view to_string(FlowRegime regime) {
  return kFlowRegimeNames[static_cast<std::size_t>(regime)];
}

std::string_view to_string(LoadComponent component) {
  return component == LoadComponent::impact_face ? "impact face" : "whole pier";
}

std::string_view to_string(Topic topic) {
  switch (topic) {
    case Topic::blockage:
      return "blockage";
    case Topic::clearance:
      return "clearance";
    case Topic::foundation:
      return "foundation";
    case Topic::protection:
      return "protection";
  }
  return "?";
}

const std::vector<Rule>& rule_table() {
  static const std::vector<Rule> table = make_table();
  return table;
}

double required_clearance_m(const RuleInputs& in) {
  return flow_top(in).governing_m + kFreeboard_m;
}

double required_clearance_empirical_m(const RuleInputs& in) {
  return in.deposit_at_pier_m + in.flow_depth_m + in.runup_empirical_m + kFreeboard_m;
}

RiskAssessment apply_rules(const RuleInputs& in) {
  RiskAssessment r;
  for (const Rule& rule : rule_table()) {
    if (!rule.applies(in)) continue;
    if (const std::string note = resolution_note(in.resolution, rule.rests_on); !note.empty()) {
      r.withheld.push_back({std::string(rule.id), rule.topic, fmt::format("not applied ({})", note),
                            rule.because(in)});
      continue;
    }
    Finding f{std::string(rule.id), rule.topic, rule.text(in), rule.because(in)};
    if (rule.topic == Topic::blockage) {
      r.points += rule.blockage_points;
      r.reasons.push_back(std::move(f));
    } else {
      r.recommendations.push_back(std::move(f));
    }
  }
  // No risk level where the flow did not reach the pier: the boulder rules, which need no flow,
  // may still have found something, but the level would read as the flow's.
  r.blockage = !in.reached                       ? "not assessed"
               : r.points >= kBlockageHighPoints ? "high"
               : r.points >= 1                   ? "medium"
                                                 : "low";
  return r;
}

}  // namespace pierflow::assess
