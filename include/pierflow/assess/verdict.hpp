#pragma once
// One overall verdict (docs/assessment.md §6, "The verdict"): pass, fail or not assessed, built
// from the rules of the rule table (rules.hpp) that compare a figure with a threshold. Each such
// rule is a check of the verdict: it fails when its failing rule triggers, passes when its figures
// are known and it does not, and is not checked when a figure it needs is missing (no bridge data,
// no flow depth measured). The checks are one table in code (verdict_checks()); the docs mirror
// it. Pure functions of the rule inputs.
#include <array>
#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "pierflow/assess/rules.hpp"

namespace pierflow::assess {

enum class Outcome { pass, fail, not_assessed };
// Spelling in summary.json and the reports, indexed by the enum value.
inline constexpr std::array<std::string_view, 3> kOutcomeNames = {"pass", "fail", "not assessed"};
std::string_view to_string(Outcome outcome);

struct VerdictCheck {
  std::string_view id;                          // "clearance"
  std::string_view criterion;                   // what passes, in words
  std::vector<std::string_view> failing_rules;  // rule ids (rules.hpp) whose trigger fails it
  // Why the check cannot be made for these inputs; nothing when it can.
  std::function<std::optional<std::string>(const RuleInputs&)> unknown;
  // The figure against its threshold: "clearance 2.00 m against 3.36 m required".
  std::function<std::string(const RuleInputs&)> figures;
  // What it would take to pass (asked only of a failing check).
  std::function<std::string(const RuleInputs&)> to_pass;
  // The quantities its figures rest on: where one is unresolved the check is not made
  // (resolution.hpp), and not_checked says which, by how much, and what to do.
  std::vector<Quantity> rests_on = {};
};

// The checks, in the order the reports list them.
const std::vector<VerdictCheck>& verdict_checks();

struct CheckResult {
  std::string check;  // VerdictCheck::id
  std::string pier;   // label
  std::string rule;   // the rule that failed it; for a passing check, its first failing rule
  std::string figures;
  std::string to_pass;  // empty when it passes
};

struct NotChecked {
  std::string check;  // VerdictCheck::id, or "pier" for a pier the flow did not reach
  std::string pier;
  std::string why;
};

struct Verdict {
  Outcome outcome = Outcome::not_assessed;
  std::vector<CheckResult> failing, passing;
  std::vector<NotChecked> not_checked;
  std::string why;  // why the run is not assessed; empty otherwise
};

// What the verdict takes of one pier.
struct PierVerdictInput {
  std::string label;
  bool reached = false;
  std::string not_reached_why;  // Reach::why
  RuleInputs inputs;
};

// fail when any check of a reached pier fails; else not assessed when a pier was not reached or
// no check could be made at all; else pass.
Verdict make_verdict(const std::vector<PierVerdictInput>& piers);

}  // namespace pierflow::assess
