// The overall verdict from crafted rule inputs: each check fails with what it would take to
// pass, passes, or is not checked; a pier the flow did not reach is not assessed.
#include <gtest/gtest.h>

#include <set>
#include <string>

#include "pierflow/assess/verdict.hpp"

using namespace pierflow::assess;
namespace pm = pierflow::material;

namespace {

// A supercritical flow that leaves a thin deposit, with no bridge data: the Froude number and
// the deposit pass, the clearance, the pier height (no height given), the foundation and the
// boulder opening are not checked.
RuleInputs base() {
  RuleInputs in;
  in.debris_class = pm::DebrisClass::low_viscous;
  in.reached = true;
  in.froude = 2.0;
  in.reynolds = 1000.0;
  in.regime = FlowRegime::laminar;
  in.flow_depth_m = 1.0;
  in.approach_velocity_m_s = 5.0;
  in.peak_N = 1e6;
  in.runup_height_m = 1.86;
  in.deposit_at_pier_m = 1.0 - 1e-9;  // just below the approach depth
  in.pier_width_m = 1.5;
  in.pier_length_m = 1.5;
  in.scour_depth_m = 3.0;
  return in;
}

Verdict of(const RuleInputs& in) {
  return make_verdict({{"pier1", in.reached, in.reached ? "" : "the flow did not reach it", in}});
}

std::set<std::string> checks(const std::vector<CheckResult>& list) {
  std::set<std::string> ids;
  for (const CheckResult& c : list) ids.insert(c.check);
  return ids;
}

}  // namespace

TEST(Verdict, EveryCheckNamesRulesOfTheTable) {
  std::set<std::string> ids;
  for (const Rule& r : rule_table()) ids.insert(std::string(r.id));
  for (const VerdictCheck& c : verdict_checks()) {
    EXPECT_FALSE(c.failing_rules.empty()) << c.id;
    for (std::string_view id : c.failing_rules) EXPECT_TRUE(ids.count(std::string(id))) << id;
  }
}

TEST(Verdict, PassesWhatItCanCheckAndListsTheRest) {
  const Verdict v = of(base());
  EXPECT_EQ(v.outcome, Outcome::pass);
  EXPECT_EQ(to_string(v.outcome), "pass");
  EXPECT_TRUE(v.failing.empty());
  EXPECT_EQ(checks(v.passing), (std::set<std::string>{"Froude number", "deposit at the pier"}));
  std::set<std::string> unchecked;
  for (const NotChecked& c : v.not_checked) unchecked.insert(c.check);
  EXPECT_EQ(unchecked, (std::set<std::string>{"clearance", "pier height", "foundation depth",
                                              "opening for the design boulder"}));
  EXPECT_TRUE(v.why.empty());
}

// The brief's example: a deck 2 m above the bed where deposit + run-up + freeboard ask 3.36 m.
TEST(Verdict, AShortClearanceFailsWithWhatItWouldTakeToPass) {
  RuleInputs in = base();
  in.deck_clearance_m = 2.0;
  const Verdict v = of(in);
  EXPECT_EQ(v.outcome, Outcome::fail);
  ASSERT_EQ(v.failing.size(), 1u);
  const CheckResult& c = v.failing[0];
  EXPECT_EQ(c.check, "clearance");
  EXPECT_EQ(c.rule, "clearance-short");
  EXPECT_EQ(c.pier, "pier1");
  EXPECT_EQ(c.figures.rfind("clearance 2.00 m against 3.36 m required", 0), 0u) << c.figures;
  EXPECT_EQ(c.to_pass.rfind("raise the deck soffit by 1.36 m, to 3.36 m above the bed", 0), 0u)
      << c.to_pass;
  // Just enough clearance passes, and is listed as passing.
  in.deck_clearance_m = 3.36;
  const Verdict ok = of(in);
  EXPECT_EQ(ok.outcome, Outcome::pass);
  EXPECT_TRUE(checks(ok.passing).count("clearance"));
}

TEST(Verdict, EachThresholdRuleFailsAcrossItsThreshold) {
  struct Case {
    const char* check;
    const char* rule;
    void (*fail)(RuleInputs&);
    void (*pass)(RuleInputs&);
  };
  const Case cases[] = {
      {"foundation depth", "foundation-too-shallow",
       [](RuleInputs& in) { in.foundation_depth_m = 2.9; },
       [](RuleInputs& in) { in.foundation_depth_m = 3.0; }},
      {"Froude number", "blockage-low-froude", [](RuleInputs& in) { in.froude = 0.99; },
       [](RuleInputs& in) { in.froude = 1.0; }},
      {"deposit at the pier", "blockage-thick-deposit",
       [](RuleInputs& in) { in.deposit_at_pier_m = 1.0; },
       [](RuleInputs& in) { in.deposit_at_pier_m = 0.99; }},
      {"opening for the design boulder", "blockage-boulder-high",
       [](RuleInputs& in) {
         in.opening_width_m = 1.4;
         in.boulder_m = 1.0;
       },
       [](RuleInputs& in) {
         in.opening_width_m = 2.0;
         in.boulder_m = 1.0;
       }},
      {"opening for the design boulder", "blockage-boulder-medium",
       [](RuleInputs& in) {
         in.opening_width_m = 1.9;
         in.boulder_m = 1.0;
       },
       [](RuleInputs& in) {
         in.opening_width_m = 2.1;
         in.boulder_m = 1.0;
       }},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.rule);
    RuleInputs failing = base(), passing = base();
    c.fail(failing);
    c.pass(passing);
    const Verdict f = of(failing), p = of(passing);
    EXPECT_EQ(f.outcome, Outcome::fail);
    ASSERT_EQ(f.failing.size(), 1u);
    EXPECT_EQ(f.failing[0].check, c.check);
    EXPECT_EQ(f.failing[0].rule, c.rule);
    EXPECT_FALSE(f.failing[0].to_pass.empty());
    EXPECT_EQ(p.outcome, Outcome::pass);
    EXPECT_TRUE(checks(p.passing).count(c.check));
  }
}

// A pier the flow did not reach is not assessed: no check, no risk level.
TEST(Verdict, APierTheFlowDidNotReachIsNotAssessed) {
  RuleInputs in = base();
  in.reached = false;
  in.deck_clearance_m = 2.0;  // would fail, but nothing is judged
  const Verdict v = of(in);
  EXPECT_EQ(v.outcome, Outcome::not_assessed);
  EXPECT_EQ(to_string(v.outcome), "not assessed");
  EXPECT_TRUE(v.failing.empty());
  EXPECT_TRUE(v.passing.empty());
  EXPECT_EQ(v.why, "the flow did not reach it");
  EXPECT_EQ(apply_rules(in).blockage, "not assessed");
  EXPECT_TRUE(apply_rules(in).recommendations.empty());
  // With no figure for any check, nothing can pass either.
  RuleInputs blind = base();
  blind.froude.reset();
  blind.flow_depth_m = 0.0;
  EXPECT_EQ(of(blind).outcome, Outcome::not_assessed);
  EXPECT_NE(of(blind).why.find("no check"), std::string::npos);
}

// With several piers a failing check of any reached pier fails the site; a pier not reached
// beside passing ones leaves it not assessed.
TEST(Verdict, SeveralPiers) {
  RuleInputs reached = base(), short_deck = base(), missed = base();
  short_deck.deck_clearance_m = 2.0;
  missed.reached = false;
  const Verdict fail =
      make_verdict({{"pier1", true, "", short_deck}, {"pier2", false, "no", missed}});
  EXPECT_EQ(fail.outcome, Outcome::fail);
  EXPECT_EQ(fail.failing.at(0).pier, "pier1");
  bool listed = false;
  for (const NotChecked& c : fail.not_checked)
    listed = listed || (c.pier == "pier2" && c.check == "pier");
  EXPECT_TRUE(listed);
  const Verdict partly =
      make_verdict({{"pier1", true, "", reached}, {"pier2", false, "no", missed}});
  EXPECT_EQ(partly.outcome, Outcome::not_assessed);
  EXPECT_EQ(partly.why, "pier2: no");
}
