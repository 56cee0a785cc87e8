#include "pierflow/assess/verdict.hpp"

#include <algorithm>

#include <fmt/format.h>
#include <fmt/ranges.h>

namespace pierflow::assess {
namespace {

const Rule& rule(std::string_view id) {
  const std::vector<Rule>& table = rule_table();
  const auto it =
      std::find_if(table.begin(), table.end(), [&](const Rule& r) { return r.id == id; });
  if (it == table.end()) throw std::logic_error("verdict check names no rule " + std::string(id));
  return *it;
}

std::optional<std::string> no_flow_depth(const RuleInputs& in, std::string_view what) {
  if (in.froude && in.flow_depth_m > 0.0) return std::nullopt;
  return fmt::format("no flow depth was measured upstream of the pier, so there is no {}", what);
}

std::vector<VerdictCheck> make_checks() {
  std::vector<VerdictCheck> t;
  t.push_back(
      {"clearance",
       "deck soffit (clearance) >= flow top at the pier (deposit + governing run-up height) + "
       "freeboard",
       {"clearance-short"},
       [](const RuleInputs& in) -> std::optional<std::string> {
         if (in.deck_clearance_m) return std::nullopt;
         return fmt::format(
             "no deck clearance in the site file (bridge.deck_clearance_m): reserve at least "
             "{:.2f} m (clearance-reserve)",
             required_clearance_m(in));
       },
       [](const RuleInputs& in) {
         const FlowTop top = flow_top(in);
         return fmt::format(
             "clearance {:.2f} m against {:.2f} m required (deposit {:.3g} m + {} run-up height "
             "{:.3g} m + freeboard {:g} m; {})",
             *in.deck_clearance_m, required_clearance_m(in), in.deposit_at_pier_m, top.governs,
             top.governing_m - in.deposit_at_pier_m, kFreeboard_m, flow_top_text(top));
       },
       [](const RuleInputs& in) {
         return fmt::format(
             "raise the deck soffit by {:.2f} m, to {:.2f} m above the bed (or lower the bed and "
             "keep it clear)",
             required_clearance_m(in) - *in.deck_clearance_m, required_clearance_m(in));
       }});
  t.push_back(
      {"pier height",
       "pier top >= flow top at the pier (deposit + governing run-up height)",
       {"pier-overtopped"},
       [](const RuleInputs& in) -> std::optional<std::string> {
         if (in.pier_height_m) return std::nullopt;
         return std::string("the pier's height is not known");
       },
       [](const RuleInputs& in) {
         const FlowTop top = flow_top(in);
         return fmt::format("pier top {:.2f} m above its base against the flow top {:.2f} m ({})",
                            *in.pier_height_m, top.governing_m, flow_top_text(top));
       },
       [](const RuleInputs& in) {
         const FlowTop top = flow_top(in);
         return fmt::format(
             "the flow overtops the pier by {:.2f} m: a pier (or the deck it carries) at least "
             "{:.2f} m above the bed, or a pier top and bearings designed for the overtopping "
             "flow",
             top.governing_m - *in.pier_height_m, top.governing_m);
       }});
  t.push_back(
      {"foundation depth",
       "founding depth >= HEC-18 local scour",
       {"foundation-too-shallow"},
       [](const RuleInputs& in) -> std::optional<std::string> {
         if (!in.froude) return no_flow_depth(in, "HEC-18 local scour (foundation-scour-unknown)");
         if (in.foundation_depth_m) return std::nullopt;
         return fmt::format(
             "no founding depth in the site file (bridge.foundation_depth_m): found below the "
             "{:.2f} m of HEC-18 local scour plus general scour (foundation-depth-unknown)",
             in.scour_depth_m);
       },
       [](const RuleInputs& in) {
         return fmt::format("founding depth {:.2f} m against {:.2f} m of HEC-18 local scour",
                            *in.foundation_depth_m, in.scour_depth_m);
       },
       [](const RuleInputs& in) {
         return fmt::format(
             "found the pier {:.2f} m deeper, at least {:.2f} m below the bed (local scour "
             "alone: add general scour and a margin)",
             in.scour_depth_m - *in.foundation_depth_m, in.scour_depth_m);
       }});
  t.push_back(
      {"Froude number",
       "Fr >= 1 at the pier (supercritical approach)",
       {"blockage-low-froude"},
       [](const RuleInputs& in) { return no_flow_depth(in, "Froude number"); },
       [](const RuleInputs& in) {
         return fmt::format("Froude number {:.2f} at the pier against at least {:g}", *in.froude,
                            kLowFroude);
       },
       [](const RuleInputs& in) {
         return fmt::format(
             "a flow arriving supercritical (Fr >= {:g}; {:.2f} here): a subcritical flow slows "
             "and deposits at the pier, so keep the opening clear of the deposit",
             kLowFroude, *in.froude);
       }});
  t.push_back(
      {"deposit at the pier",
       "deposit depth at the pier < 1.0 x approach flow depth",
       {"blockage-thick-deposit"},
       [](const RuleInputs& in) -> std::optional<std::string> {
         if (in.flow_depth_m > 0.0) return std::nullopt;
         return std::string(
             "no flow depth was measured upstream of the pier to compare the deposit with");
       },
       [](const RuleInputs& in) {
         return fmt::format(
             "deposit {:.3g} m at the pier against less than {:.3g} m ({:g} x the approach flow "
             "depth)",
             in.deposit_at_pier_m, kThickDepositOverDepth * in.flow_depth_m,
             kThickDepositOverDepth);
       },
       [](const RuleInputs& in) {
         return fmt::format(
             "a deposit thinner than the approach flow, {:.3g} m less here: the flow stops at "
             "the pier rather than passing it, so reserve the opening (and clearance) for the "
             "deposit",
             in.deposit_at_pier_m - kThickDepositOverDepth * in.flow_depth_m);
       }});
  t.push_back(
      {"opening for the design boulder",
       "opening / design boulder >= 2",
       {"blockage-boulder-high", "blockage-boulder-medium"},
       [](const RuleInputs& in) -> std::optional<std::string> {
         if (in.opening_width_m && in.boulder_m && *in.boulder_m > 0.0) return std::nullopt;
         return std::string(
             "no opening width and design boulder in the site file (bridge.opening_width_m, "
             "bridge.design_boulder_diameter_m)");
       },
       [](const RuleInputs& in) {
         return fmt::format(
             "opening {:.2f} m / design boulder {:.2f} m = {:.2f} against at least {:g}",
             *in.opening_width_m, *in.boulder_m, *in.opening_width_m / *in.boulder_m,
             kOpeningOverBoulderMedium);
       },
       [](const RuleInputs& in) {
         const double needed = kOpeningOverBoulderMedium * *in.boulder_m;
         return fmt::format(
             "widen the opening to at least {:.2f} m ({:.2f} m more), or retain boulders larger "
             "than {:.2f} m upstream",
             needed, needed - *in.opening_width_m, *in.opening_width_m / kOpeningOverBoulderMedium);
       }});
  // What each check's figures rest on (resolution.hpp).
  for (VerdictCheck& c : t) {
    if (c.id == "foundation depth") {
      c.rests_on = {Quantity::flow_depth, Quantity::velocity, Quantity::pier_width};
    }
    if (c.id == "Froude number") c.rests_on = {Quantity::flow_depth, Quantity::velocity};
    if (c.id == "deposit at the pier") c.rests_on = {Quantity::flow_depth};
  }
  // Every rule a check names is a rule of the table.
  for (const VerdictCheck& c : t) {
    for (std::string_view id : c.failing_rules) rule(id);
  }
  return t;
}

}  // namespace

std::string_view to_string(Outcome outcome) {
  return kOutcomeNames[static_cast<std::size_t>(outcome)];
}

const std::vector<VerdictCheck>& verdict_checks() {
  static const std::vector<VerdictCheck> checks = make_checks();
  return checks;
}

Verdict make_verdict(const std::vector<PierVerdictInput>& piers) {
  Verdict v;
  bool any_unreached = false;
  std::vector<std::string> unreached;
  for (const PierVerdictInput& p : piers) {
    if (!p.reached) {
      any_unreached = true;
      v.not_checked.push_back({"pier", p.label, p.not_reached_why});
      unreached.push_back(fmt::format("{}: {}", p.label, p.not_reached_why));
      continue;
    }
    for (const VerdictCheck& c : verdict_checks()) {
      if (std::string why = rests_on_text(p.inputs.resolution, c.rests_on); !why.empty()) {
        v.not_checked.push_back({std::string(c.id), p.label, std::move(why)});
        continue;
      }
      if (const std::optional<std::string> why = c.unknown(p.inputs)) {
        v.not_checked.push_back({std::string(c.id), p.label, *why});
        continue;
      }
      std::string failed_by;
      for (std::string_view id : c.failing_rules) {
        if (failed_by.empty() && rule(id).applies(p.inputs)) failed_by = id;
      }
      if (failed_by.empty()) {
        v.passing.push_back({std::string(c.id), p.label, std::string(c.failing_rules.front()),
                             c.figures(p.inputs), ""});
      } else {
        v.failing.push_back(
            {std::string(c.id), p.label, failed_by, c.figures(p.inputs), c.to_pass(p.inputs)});
      }
    }
  }
  if (!v.failing.empty()) {
    v.outcome = Outcome::fail;
  } else if (any_unreached) {
    v.outcome = Outcome::not_assessed;
    v.why = piers.size() == 1 ? piers.front().not_reached_why
                              : fmt::format("{}", fmt::join(unreached, "; "));
  } else if (v.passing.empty()) {
    v.outcome = Outcome::not_assessed;
    v.why = "no check of the verdict could be made: every one lacks a figure (see not_checked)";
  } else {
    v.outcome = Outcome::pass;
  }
  return v;
}

}  // namespace pierflow::assess
