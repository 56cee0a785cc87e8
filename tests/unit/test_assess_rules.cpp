// Each rule of the table triggers on a crafted case and not on its neighbour.
#include <gtest/gtest.h>

#include <algorithm>
#include <set>
#include <string>

#include "pierflow/assess/rules.hpp"

using namespace pierflow::assess;
namespace pm = pierflow::material;
namespace ps = pierflow::site;

namespace {

// A low-viscous, supercritical flow past a round pier with no bridge data: only the rules that
// always apply to a flow that reaches the pier fire.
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
  in.runup_height_m = 2.0;
  in.runup_empirical_m = 2.0;
  in.deposit_at_pier_m = 0.5;
  in.pier_width_m = 1.5;
  in.pier_length_m = 1.5;
  in.pier_shape = ps::PierShape::cylinder;
  in.scour_depth_m = 3.0;
  return in;
}

std::set<std::string> fired(const RuleInputs& in) {
  const RiskAssessment r = apply_rules(in);
  std::set<std::string> ids;
  for (const Finding& f : r.reasons) ids.insert(f.rule);
  for (const Finding& f : r.recommendations) ids.insert(f.rule);
  return ids;
}

void expect_toggles(const std::string& id, const RuleInputs& on, const RuleInputs& off) {
  EXPECT_TRUE(fired(on).count(id)) << id << " should fire";
  EXPECT_FALSE(fired(off).count(id)) << id << " should not fire on its neighbour";
}

}  // namespace

TEST(Rules, BaseCaseFiresOnlyTheGeneralRules) {
  const std::set<std::string> expected = {"clearance-reserve", "foundation-depth-unknown",
                                          "protection-casing"};
  EXPECT_EQ(fired(base()), expected);
  EXPECT_EQ(apply_rules(base()).blockage, "low");
  RuleInputs none = base();
  none.reached = false;
  EXPECT_TRUE(fired(none).empty());
}

TEST(Rules, EveryRuleHasAnIdSourceAndThreshold) {
  std::set<std::string> ids;
  for (const Rule& r : rule_table()) {
    EXPECT_TRUE(ids.insert(std::string(r.id)).second) << r.id;
    EXPECT_FALSE(r.source.empty()) << r.id;
    EXPECT_FALSE(r.threshold.empty()) << r.id;
  }
}

TEST(Rules, BlockageViscous) {
  RuleInputs on = base(), off = base();
  on.debris_class = pm::DebrisClass::viscous;
  off.debris_class = pm::DebrisClass::sub_viscous;
  expect_toggles("blockage-viscous", on, off);
}

TEST(Rules, BlockageLowFroude) {
  RuleInputs on = base(), off = base();
  on.froude = 0.99;
  off.froude = 1.0;
  expect_toggles("blockage-low-froude", on, off);
  // no flow depth measured upstream: Fr is not known, which is not Fr = 0
  RuleInputs unknown = base();
  unknown.froude.reset();
  unknown.flow_depth_m = 0.0;
  expect_toggles("blockage-low-froude", on, unknown);
  EXPECT_EQ(apply_rules(unknown).blockage, "low");
}

TEST(Rules, BlockageThickDeposit) {
  RuleInputs on = base(), off = base();
  on.deposit_at_pier_m = 1.0;
  off.deposit_at_pier_m = 0.99;
  expect_toggles("blockage-thick-deposit", on, off);
}

TEST(Rules, BlockageBoulderHighAndMedium) {
  RuleInputs high = base(), medium = base(), clear = base();
  high.boulder_m = medium.boulder_m = clear.boulder_m = 2.0;
  high.opening_width_m = 2.9;
  medium.opening_width_m = 3.0;
  clear.opening_width_m = 4.0;
  expect_toggles("blockage-boulder-high", high, medium);
  expect_toggles("blockage-boulder-medium", medium, clear);
  EXPECT_FALSE(fired(high).count("blockage-boulder-medium"));
}

TEST(Rules, BlockageLevels) {
  RuleInputs in = base();
  EXPECT_EQ(apply_rules(in).blockage, "low");
  in.froude = 0.5;
  EXPECT_EQ(apply_rules(in).blockage, "medium");
  in.debris_class = pm::DebrisClass::viscous;
  EXPECT_EQ(apply_rules(in).blockage, "medium");
  in.deposit_at_pier_m = 1.5;
  EXPECT_EQ(apply_rules(in).blockage, "high");
  RuleInputs boulder = base();
  boulder.boulder_m = 2.0;
  boulder.opening_width_m = 2.0;
  EXPECT_EQ(apply_rules(boulder).blockage, "high");
}

TEST(Rules, Clearance) {
  // Required: the flow top + freeboard 0.5 m; the empirical flow top, deposit 0.5 + h 1.0 +
  // 1.6 v^2/2g 2.0 = 3.5 m, governs over the simulated deposit 0.5 + run-up height 2.0 = 2.5 m.
  EXPECT_EQ(flow_top(base()).governs, "empirical");
  EXPECT_DOUBLE_EQ(required_clearance_m(base()), 4.0);
  RuleInputs simulated = base();
  simulated.runup_empirical_m = 0.9;  // 2.4 m: the simulated 2.5 m governs
  EXPECT_EQ(flow_top(simulated).governs, "simulated");
  EXPECT_DOUBLE_EQ(required_clearance_m(simulated), 3.0);
  RuleInputs short_ = base(), enough = base();
  short_.deck_clearance_m = 3.99;
  enough.deck_clearance_m = 4.0;
  expect_toggles("clearance-short", short_, enough);
  expect_toggles("clearance-sufficient", enough, short_);
  expect_toggles("clearance-reserve", base(), enough);
}

TEST(Rules, FoundationScourStrengthen) {
  RuleInputs on = base();
  on.regime = FlowRegime::turbulent;
  on.wake_formed = true;
  on.wake_closes_at_s = 3.0;
  for (int k = 0; k < 4; ++k) {
    RuleInputs off = on;
    if (k == 0) off.wake_closes_at_s.reset();  // the wake never closes
    if (k == 1) off.regime = FlowRegime::laminar;
    if (k == 2) off.froude = 0.9;
    if (k == 3) off.debris_class = pm::DebrisClass::sub_viscous;
    expect_toggles("foundation-scour-strengthen", on, off);
  }
}

TEST(Rules, FoundationDepth) {
  RuleInputs shallow = base(), deep = base();
  shallow.foundation_depth_m = 2.9;
  deep.foundation_depth_m = 3.0;
  expect_toggles("foundation-too-shallow", shallow, deep);
  expect_toggles("foundation-depth-check", deep, shallow);
  expect_toggles("foundation-depth-unknown", base(), deep);
  // the scour's figures as the estimate used them, the pier width a among them
  RuleInputs skewed = shallow;
  skewed.pier_width_m = 0.86;  // projected
  skewed.scour_width_m = 0.30;
  skewed.scour_k2 = 2.1;
  const RiskAssessment r = apply_rules(skewed);
  const auto f = std::find_if(r.recommendations.begin(), r.recommendations.end(),
                              [](const Finding& x) { return x.rule == "foundation-too-shallow"; });
  ASSERT_NE(f, r.recommendations.end());
  EXPECT_NE(f->because.find("a = 0.3 m, K1 = 1, K2 = 2.1"), std::string::npos) << f->because;
}

TEST(Rules, FoundationScourUnknown) {
  // Fr not known: no scour estimate, so none of the rules that compare with it
  for (const bool given : {false, true}) {
    RuleInputs known = base(), unknown = base();
    if (given) known.foundation_depth_m = unknown.foundation_depth_m = 2.0;
    unknown.froude.reset();
    unknown.flow_depth_m = 0.0;
    unknown.scour_depth_m = 0.0;
    expect_toggles("foundation-scour-unknown", unknown, known);
    const std::set<std::string> ids = fired(unknown);
    for (const char* id : {"foundation-too-shallow", "foundation-depth-check",
                           "foundation-depth-unknown", "foundation-scour-strengthen"})
      EXPECT_FALSE(ids.count(id)) << id;
  }
}

TEST(Rules, ProtectionNose) {
  RuleInputs rect = base(), skew = base(), aligned = base();
  rect.pier_shape = ps::PierShape::rectangle;
  skew.pier_shape = aligned.pier_shape = ps::PierShape::round_ended;
  skew.pier_orientation_deg = 6.0;
  aligned.pier_orientation_deg = 180.0;  // pointing the other way is still aligned
  expect_toggles("protection-nose", rect, aligned);
  expect_toggles("protection-nose", skew, aligned);
}

TEST(Rules, ProtectionBoulderAndCasing) {
  RuleInputs on = base();
  on.boulder_m = 1.0;
  on.boulder_force_N = 2e6;
  expect_toggles("protection-boulder", on, base());
  RuleInputs none = base();
  none.reached = false;
  expect_toggles("protection-casing", base(), none);
}
