#pragma once
// Risks and recommendations as data (docs/assessment.md §6): one table of rules, each with its
// topic, the condition that triggers it, what it says, which figure triggered it and where its
// threshold comes from. docs/assessment.md mirrors the table.
#include <array>
#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "pierflow/assess/empirical.hpp"
#include "pierflow/assess/resolution.hpp"
#include "pierflow/material/material.hpp"
#include "pierflow/site/site.hpp"

namespace pierflow::assess {

// The flow regime at the pier by its Reynolds number (docs/theory.md eq. 24); `none` where no
// flow or no flow depth was measured there, so that the Reynolds number is not known.
enum class FlowRegime { none, laminar, transitional, turbulent };
// Spelling of each regime in summary.json and the reports, indexed by the enum value.
inline constexpr std::array<std::string_view, 4> kFlowRegimeNames = {"none", "laminar",
                                                                     "transitional", "turbulent"};
std::string_view to_string(FlowRegime regime);

// Which load of a pier its loads are: on its impact face (series format 2) or on the whole pier
// (format 1, which has no face).
enum class LoadComponent { impact_face, whole_pier };
// "impact face" or "whole pier".
std::string_view to_string(LoadComponent component);

// The figures the rules look at (SI units), gathered from the assessment of the governing pier.
struct RuleInputs {
  material::DebrisClass debris_class = material::DebrisClass::low_viscous;
  bool reached = false;  // the flow reached the pier
  // Fr at the pier; none when no flow depth was measured upstream of it (the rules that need it
  // are then not applied)
  std::optional<double> froude;
  double reynolds = 0.0;
  FlowRegime regime = FlowRegime::none;
  double flow_depth_m = 0.0;
  double approach_velocity_m_s = 0.0;
  double peak_N = 0.0;  // filtered, on `load_on`
  std::optional<double> static_N;
  LoadComponent load_on = LoadComponent::impact_face;
  double runup_height_m = 0.0;          // simulated, above the bed
  double runup_empirical_m = 0.0;       // 1.6 v^2 / (2 g), above the flow surface
  double deposit_at_pier_m = 0.0;
  // The pier's height above its base (the site's piers[].height_m); none: not known, and the
  // pier-height check is not made.
  std::optional<double> pier_height_m;
  // Whether the flow depth, the velocity and density samples and the pier width are resolved
  // (resolution.hpp); empty: not judged, all taken as resolved.
  Resolution resolution;
  bool wake_formed = false;
  std::optional<double> wake_closes_at_s;
  double pier_width_m = 0.0;   // normal to the flow
  double pier_length_m = 0.0;  // along its long axis
  site::PierShape pier_shape = site::PierShape::cylinder;
  double pier_orientation_deg = 0.0;
  double scour_depth_m = 0.0;             // HEC-18 local scour estimate
  double scour_width_m = 0.0;             // the pier width a of that estimate (its short side)
  double scour_k1 = 1.0, scour_k2 = 1.0;  // its nose-shape and angle-of-attack factors
  std::optional<double> boulder_force_N;
  std::optional<double> deck_clearance_m, opening_width_m, foundation_depth_m, boulder_m;
};

enum class Topic { blockage, clearance, foundation, protection };
std::string_view to_string(Topic topic);

struct Rule {
  std::string_view id;
  Topic topic;
  std::string_view threshold;  // the threshold in words, as in docs/assessment.md
  std::string_view source;     // where the threshold comes from
  int blockage_points;         // blockage rules: weight towards the risk level; 0 otherwise
  std::function<bool(const RuleInputs&)> applies;
  std::function<std::string(const RuleInputs&)> text;     // what to do / what it means
  std::function<std::string(const RuleInputs&)> because;  // the figure that triggered it
  // The quantities its figures rest on: where one is unresolved the rule is withheld, not
  // applied (resolution.hpp).
  std::vector<Quantity> rests_on = {};
};

// Constants of the rules (their sources are in the table and docs/assessment.md).
inline constexpr double kFreeboard_m = 0.5;
inline constexpr double kLowFroude = 1.0;
inline constexpr double kThickDepositOverDepth = 1.0;
inline constexpr double kOpeningOverBoulderHigh = 1.5;
inline constexpr double kOpeningOverBoulderMedium = 2.0;
inline constexpr double kNoseAlignment_deg = empirical::kHec18NoseAttack_deg;  // HEC-18 K1's limit
inline constexpr int kBlockageHighPoints = 3;

// The rule table, in the order reports list it.
const std::vector<Rule>& rule_table();

// The top of the flow at the pier above the bed, from the simulated and the empirical run-up
// (docs/assessment.md §4): simulated = deposit at the pier + simulated run-up height; empirical
// = deposit + flow depth h + 1.6 v^2 / 2g, usable only where h was measured and h and the
// velocity sample are resolved. The larger usable one governs (with one empirical estimate, the
// simulated figure governs unless it lies below it).
struct FlowTop {
  double simulated_m = 0.0;
  std::optional<double> empirical_m;  // none where not usable
  std::string empirical_not_used;     // why not, where not
  double governing_m = 0.0;
  std::string governs;  // "simulated" | "empirical"
};
FlowTop flow_top(const RuleInputs& in);
// "simulated run-up governs (deposit 0.11 m + run-up height 0.20 m = 0.31 m; empirical 0.25 m)"
std::string flow_top_text(const FlowTop& top);

// Required clear height under the deck: the governing flow top + freeboard, m; and the same with
// the empirical run-up (deposit + flow depth + 1.6 v^2 / 2g + freeboard) whether usable or not.
double required_clearance_m(const RuleInputs& in);
double required_clearance_empirical_m(const RuleInputs& in);
// Height of the casing the protection-casing rule asks for: the governing flow top, at most the
// pier's height.
double casing_height_m(const RuleInputs& in);

struct Finding {
  std::string rule;  // id
  Topic topic;
  std::string text;
  std::string because;
};

struct RiskAssessment {
  // low | medium | high; "not assessed" where the flow did not reach the pier
  std::string blockage;
  int points = 0;
  std::vector<Finding> reasons;          // the blockage rules that triggered
  std::vector<Finding> recommendations;  // clearance, foundation and protection rules
  // Rules that would trigger but rest on an unresolved quantity: not applied, no points; `text`
  // says what was withheld, `because` why (resolution.hpp).
  std::vector<Finding> withheld;
};

RiskAssessment apply_rules(const RuleInputs& inputs);

}  // namespace pierflow::assess
