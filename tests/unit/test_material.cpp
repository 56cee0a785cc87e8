// The unit-weight mapping of docs/material.md: the study's rows, monotonicity, extrapolation,
// explicit values, class warnings and rejected input.
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "pierflow/material/material.hpp"

namespace pm = pierflow::material;

namespace {

pm::DebrisInput input(pm::DebrisClass debris_class, double unit_weight_kN_m3) {
  pm::DebrisInput in;
  in.debris_class = debris_class;
  in.unit_weight_kN_m3 = unit_weight_kN_m3;
  return in;
}

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

}  // namespace

TEST(Material, StudyRowsAreReproducedExactly) {
  for (const pm::StudyRow& row : pm::kStudyRows) {
    const double gamma = row.density_kg_m3 * pm::kGravity_m_s2 / 1000.0;
    const pm::ResolvedMaterial m = pm::resolve_material(input(row.study_class, gamma));
    EXPECT_NEAR(m.density_kg_m3, row.density_kg_m3, 1e-9) << row.case_name;
    EXPECT_EQ(m.viscosity_Pa_s, row.viscosity_Pa_s) << row.case_name;
    EXPECT_EQ(m.friction, row.friction) << row.case_name;
    EXPECT_EQ(m.cohesion_Pa, 0.0) << row.case_name;
    EXPECT_FALSE(m.extrapolated) << row.case_name;
    EXPECT_EQ(m.viscosity_source, pm::ValueSource::mapping);
    EXPECT_EQ(m.density_source, pm::ValueSource::mapping);
  }
}

TEST(Material, UnitWeightsAsWrittenInTheSiteFilesLandOnTheRows) {
  const double written[] = {11.9682, 14.1264, 16.43175, 18.7371};
  for (std::size_t i = 0; i < pm::kStudyRows.size(); ++i) {
    const pm::StudyRow& row = pm::kStudyRows[i];
    const pm::ResolvedMaterial m = pm::resolve_material(input(row.study_class, written[i]));
    EXPECT_EQ(m.viscosity_Pa_s, row.viscosity_Pa_s) << row.case_name;
    EXPECT_EQ(m.friction, row.friction) << row.case_name;
  }
}

TEST(Material, InterpolatesViscosityInLogSpaceAndFrictionLinearly) {
  // Halfway in density between rows #1 (1220) and #2 (1440).
  const double gamma = 1330.0 * pm::kGravity_m_s2 / 1000.0;
  const pm::ResolvedMaterial m = pm::resolve_material(input(pm::DebrisClass::low_viscous, gamma));
  EXPECT_NEAR(m.viscosity_Pa_s, std::sqrt(0.01 * 0.10), 1e-12);
  EXPECT_NEAR(m.friction, 0.11, 1e-12);
  EXPECT_FALSE(m.extrapolated);
}

TEST(Material, MonotoneAndInsideTheAcceptedRangesOverTheWholeInputRange) {
  const pm::Interval range = pm::kUnitWeightRange_kN_m3;
  pm::ResolvedMaterial previous = pm::resolve_material(input(pm::DebrisClass::viscous, range.min));
  const int steps = 20000;
  for (int i = 1; i <= steps; ++i) {
    const double gamma = range.min + (range.max - range.min) * i / steps;
    const pm::ResolvedMaterial m = pm::resolve_material(input(pm::DebrisClass::viscous, gamma));
    ASSERT_GE(m.density_kg_m3, previous.density_kg_m3) << gamma;
    ASSERT_GE(m.viscosity_Pa_s, previous.viscosity_Pa_s) << gamma;
    ASSERT_GE(m.friction, previous.friction) << gamma;
    ASSERT_GE(m.viscosity_Pa_s, pm::kViscosityRange_Pa_s.min * (1.0 - 1e-12)) << gamma;
    ASSERT_LE(m.viscosity_Pa_s, pm::kViscosityRange_Pa_s.max) << gamma;
    ASSERT_TRUE(pm::kFrictionRange.contains(m.friction)) << gamma;
    ASSERT_TRUE(pm::kDensityRange_kg_m3.contains(m.density_kg_m3)) << gamma;
    previous = m;
  }
}

TEST(Material, EndsOfTheAcceptedRange) {
  // Continuing segment #1-#2 reaches water's viscosity exactly at 1000 kg/m^3.
  const pm::ResolvedMaterial low = pm::resolve_material(input(pm::DebrisClass::low_viscous, 9.81));
  EXPECT_NEAR(low.density_kg_m3, 1000.0, 1e-9);
  EXPECT_NEAR(low.viscosity_Pa_s, 1.0e-3, 1e-15);
  EXPECT_NEAR(low.friction, 0.08, 1e-12);
  const pm::ResolvedMaterial high = pm::resolve_material(input(pm::DebrisClass::viscous, 30.0));
  EXPECT_NEAR(high.viscosity_Pa_s, 29.56, 0.01);
  EXPECT_NEAR(high.friction, 0.5131, 1e-4);
}

TEST(Material, FlagsExtrapolationBelowTheRows) {
  const pm::ResolvedMaterial in_lab =
      pm::resolve_material(input(pm::DebrisClass::low_viscous, 11.5));
  EXPECT_TRUE(in_lab.extrapolated);
  EXPECT_LT(in_lab.viscosity_Pa_s, 0.01);
  EXPECT_LT(in_lab.friction, 0.10);
  EXPECT_EQ(in_lab.extrapolation_reason,
            "unit weight 11.5 kN/m^3 is below the study's lowest row (case #1, 11.97 kN/m^3) and "
            "within the laboratory tests' 11-19 kN/m^3; viscosity and friction extrapolated by "
            "continuing the #1-#2 segment (viscosity in log space)");
  const pm::ResolvedMaterial outside =
      pm::resolve_material(input(pm::DebrisClass::low_viscous, 10.5));
  EXPECT_TRUE(outside.extrapolated);
  EXPECT_TRUE(contains(outside.extrapolation_reason, "and outside the laboratory tests'"));
}

TEST(Material, FlagsExtrapolationAboveTheRows) {
  const pm::ResolvedMaterial in_lab = pm::resolve_material(input(pm::DebrisClass::viscous, 18.9));
  EXPECT_TRUE(in_lab.extrapolated);
  EXPECT_GT(in_lab.viscosity_Pa_s, 1.0);
  EXPECT_GT(in_lab.friction, 0.22);
  EXPECT_TRUE(contains(in_lab.extrapolation_reason, "above the study's highest row (case #4"));
  EXPECT_TRUE(contains(in_lab.extrapolation_reason, "within the laboratory tests' 11-19 kN/m^3"));
  EXPECT_TRUE(contains(in_lab.extrapolation_reason, "the #3-#4 segment"));
  const pm::ResolvedMaterial outside = pm::resolve_material(input(pm::DebrisClass::viscous, 22.0));
  EXPECT_TRUE(contains(outside.extrapolation_reason, "outside the laboratory tests'"));
}

TEST(Material, ExplicitValuesWinFieldByField) {
  pm::DebrisInput in = input(pm::DebrisClass::sub_viscous, 16.0);
  in.viscosity_Pa_s = 2.5;
  in.cohesion_Pa = 300.0;
  const pm::ResolvedMaterial m = pm::resolve_material(in);
  EXPECT_EQ(m.viscosity_Pa_s, 2.5);
  EXPECT_EQ(m.viscosity_source, pm::ValueSource::site);
  EXPECT_EQ(m.cohesion_Pa, 300.0);
  EXPECT_EQ(m.cohesion_source, pm::ValueSource::site);
  EXPECT_EQ(m.friction_source, pm::ValueSource::mapping);
  EXPECT_EQ(m.density_source, pm::ValueSource::mapping);
  EXPECT_NEAR(m.density_kg_m3, 16000.0 / 9.81, 1e-9);

  in.density_kg_m3 = 1631.0;
  in.friction = 0.3;
  const pm::ResolvedMaterial all = pm::resolve_material(in);
  EXPECT_EQ(all.density_kg_m3, 1631.0);
  EXPECT_EQ(all.density_source, pm::ValueSource::site);
  EXPECT_EQ(all.friction, 0.3);
  EXPECT_EQ(all.friction_source, pm::ValueSource::site);
  EXPECT_EQ(to_string(all.friction_source), "site");
  EXPECT_EQ(to_string(m.friction_source), "mapping");
}

TEST(Material, ExplicitRheologyLeavesNothingExtrapolated) {
  pm::DebrisInput in = input(pm::DebrisClass::viscous, 22.0);
  in.viscosity_Pa_s = 5.0;
  in.friction = 0.3;
  EXPECT_FALSE(pm::resolve_material(in).extrapolated);
  in.friction.reset();
  const pm::ResolvedMaterial m = pm::resolve_material(in);
  EXPECT_TRUE(m.extrapolated);
  EXPECT_TRUE(contains(m.extrapolation_reason, "; friction extrapolated by continuing"));
  EXPECT_FALSE(contains(m.extrapolation_reason, "log space"));
}

TEST(Material, WarnsWhenClassAndUnitWeightDisagree) {
  const pm::ResolvedMaterial m = pm::resolve_material(input(pm::DebrisClass::low_viscous, 21.0));
  ASSERT_EQ(m.warnings.size(), 1u);
  EXPECT_EQ(m.warnings[0],
            "debris class low-viscous expects a unit weight of about 11-18 kN/m^3, but the site "
            "gives 21 kN/m^3 (that suggests viscous); the rheology follows the unit weight");
  const pm::ResolvedMaterial both = pm::resolve_material(input(pm::DebrisClass::viscous, 15.0));
  ASSERT_EQ(both.warnings.size(), 1u);
  EXPECT_TRUE(contains(both.warnings[0], "(that suggests low-viscous or sub-viscous)"));
  const pm::ResolvedMaterial none = pm::resolve_material(input(pm::DebrisClass::viscous, 25.0));
  ASSERT_EQ(none.warnings.size(), 1u);
  EXPECT_TRUE(contains(none.warnings[0], "(no class band contains it)"));
  // The rheology does not depend on the class.
  EXPECT_EQ(pm::resolve_material(input(pm::DebrisClass::low_viscous, 21.0)).viscosity_Pa_s,
            pm::resolve_material(input(pm::DebrisClass::viscous, 21.0)).viscosity_Pa_s);
}

TEST(Material, StudyClassesGiveNoClassWarning) {
  for (const pm::StudyRow& row : pm::kStudyRows) {
    const double gamma = row.density_kg_m3 * pm::kGravity_m_s2 / 1000.0;
    for (const std::string& w : pm::resolve_material(input(row.study_class, gamma)).warnings) {
      EXPECT_FALSE(contains(w, "debris class")) << row.case_name << ": " << w;
    }
  }
}

TEST(Material, WarnsOfFloodLikeFlows) {
  const pm::ResolvedMaterial m = pm::resolve_material(input(pm::DebrisClass::low_viscous, 12.0));
  ASSERT_EQ(m.warnings.size(), 1u);
  EXPECT_EQ(m.warnings[0],
            "unit weight 12 kN/m^3 is below about 13 kN/m^3, where Chinese practice regards a "
            "flow as a sediment-laden flood rather than a debris flow");
  EXPECT_TRUE(pm::resolve_material(input(pm::DebrisClass::low_viscous, 13.0)).warnings.empty());
}

TEST(Material, WarnsWhenExplicitDensityContradictsUnitWeight) {
  pm::DebrisInput in = input(pm::DebrisClass::viscous, 20.0);
  in.density_kg_m3 = 2200.0;
  const pm::ResolvedMaterial m = pm::resolve_material(in);
  ASSERT_EQ(m.warnings.size(), 1u);
  EXPECT_EQ(m.warnings[0],
            "explicit density 2200 kg/m^3 differs by 7.9 % from unit weight / g = 2038.7 kg/m^3; "
            "the unit weight still drives the mapped rheology");
  in.density_kg_m3 = 2040.0;
  EXPECT_TRUE(pm::resolve_material(in).warnings.empty());
}

TEST(Material, RejectsAbsurdInput) {
  for (const double gamma : {0.0, -5.0, 9.0, 30.5, 45.0, std::nan("")}) {
    EXPECT_THROW(pm::resolve_material(input(pm::DebrisClass::viscous, gamma)),
                 std::invalid_argument)
        << gamma;
  }
  try {
    pm::resolve_material(input(pm::DebrisClass::viscous, 45.0));
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "unit weight must lie in [9.81, 30] kN/m^3, got 45");
  }
  pm::DebrisInput in = input(pm::DebrisClass::viscous, 20.0);
  in.viscosity_Pa_s = 0.0;
  EXPECT_THROW(pm::resolve_material(in), std::invalid_argument);
  in.viscosity_Pa_s.reset();
  in.friction = -0.1;
  EXPECT_THROW(pm::resolve_material(in), std::invalid_argument);
  in.friction.reset();
  in.cohesion_Pa = 1.0e6;
  EXPECT_THROW(pm::resolve_material(in), std::invalid_argument);
  in.cohesion_Pa.reset();
  in.density_kg_m3 = 500.0;
  EXPECT_THROW(pm::resolve_material(in), std::invalid_argument);
}

// The O'Brien & Julien (1988) relations as published: tau_y = a exp(b Cv) dyne/cm^2 and
// eta = a exp(b Cv) poise, here for Glenwood 1 at Cv 0.35 (docs/material.md's table: 3.9 Pa and
// 0.89 Pa s), the yield stress as cohesion without friction.
TEST(Material, ConcentrationMappingFollowsTheExponentialRelations) {
  pm::DebrisInput in = input(pm::DebrisClass::low_viscous, 15.0);
  in.mapping = pm::RheologyMapping::obrien_julien;
  in.sediment = 5;
  ASSERT_EQ(pm::kSediments[in.sediment].name, "glenwood-1");
  in.concentration = 0.35;
  const pm::ResolvedMaterial m = pm::resolve_material(in);
  EXPECT_EQ(m.mapping, pm::RheologyMapping::obrien_julien);
  EXPECT_EQ(m.sediment, "glenwood-1");
  EXPECT_NEAR(m.cohesion_Pa, 0.1 * 0.0345 * std::exp(20.1 * 0.35), 1e-12);
  EXPECT_NEAR(m.cohesion_Pa, 3.92, 0.01);
  EXPECT_NEAR(m.viscosity_Pa_s, 0.1 * 0.00283 * std::exp(23.0 * 0.35), 1e-12);
  EXPECT_NEAR(m.viscosity_Pa_s, 0.887, 0.001);
  EXPECT_EQ(m.friction, 0.0);
  EXPECT_EQ(m.pore_pressure_ratio, 0.0);
  EXPECT_EQ(m.cohesion_source, pm::ValueSource::mapping);
  EXPECT_FALSE(m.extrapolated);
  EXPECT_DOUBLE_EQ(m.density_kg_m3, 15.0 * 1000.0 / pm::kGravity_m_s2);
  EXPECT_EQ(pm::mapping_text(m), "O'Brien & Julien (1988), sediment glenwood-1 at Cv = 0.35");
  // Ten times the yield stress for a fall in Cv of ln(10) / b_tau.
  in.concentration = 0.35 - std::log(10.0) / 20.1;
  EXPECT_NEAR(m.cohesion_Pa / pm::resolve_material(in).cohesion_Pa, 10.0, 1e-9);
}

// Without a concentration, Cv comes from the unit weight and the solids' density; outside the
// fitted 0.10-0.45 the mapping refuses rather than extrapolate.
TEST(Material, ConcentrationFromTheUnitWeightAndItsRange) {
  const double rho = 1000.0 + 0.3 * (2650.0 - 1000.0);
  pm::DebrisInput in = input(pm::DebrisClass::low_viscous, rho * pm::kGravity_m_s2 / 1000.0);
  in.mapping = pm::RheologyMapping::obrien_julien;
  const pm::ResolvedMaterial m = pm::resolve_material(in);
  ASSERT_TRUE(m.concentration);
  EXPECT_NEAR(*m.concentration, 0.3, 1e-12);
  EXPECT_NEAR(pm::concentration_of(rho, 2650.0), 0.3, 1e-12);
  in.solids_density_kg_m3 = 2400.0;  // lighter solids: more of them for the same unit weight
  EXPECT_GT(*pm::resolve_material(in).concentration, 0.3);
  in.unit_weight_kN_m3 = 20.0;  // Cv 0.62: a viscous debris flow, outside the relations
  in.solids_density_kg_m3 = 2650.0;
  EXPECT_THROW(pm::resolve_material(in), std::invalid_argument);
  in.unit_weight_kN_m3 = 15.0;
  in.concentration = 0.05;
  EXPECT_THROW(pm::resolve_material(in), std::invalid_argument);
  // A given concentration the unit weight contradicts is a warning; the rheology follows it.
  in.concentration = 0.2;
  const pm::ResolvedMaterial given = pm::resolve_material(in);
  EXPECT_EQ(*given.concentration, 0.2);
  bool warned = false;
  for (const std::string& w : given.warnings) warned |= contains(w, "the concentration Cv = 0.2");
  EXPECT_TRUE(warned);
}

// A relation that falls below water's viscosity at low Cv gives water's, and says so; explicit
// values still win.
TEST(Material, ConcentrationMappingKeepsWatersViscosityAndExplicitValues) {
  pm::DebrisInput in = input(pm::DebrisClass::low_viscous, 12.0);
  in.mapping = pm::RheologyMapping::obrien_julien;
  in.sediment = 4;
  ASSERT_EQ(pm::kSediments[in.sediment].name, "aspen-mine-source-area");
  in.concentration = 0.10;  // 0.00055 Pa s by the relation
  const pm::ResolvedMaterial m = pm::resolve_material(in);
  EXPECT_EQ(m.viscosity_Pa_s, pm::kViscosityRange_Pa_s.min);
  bool warned = false;
  for (const std::string& w : m.warnings) warned |= contains(w, "below that of water");
  EXPECT_TRUE(warned);
  in.cohesion_Pa = 50.0;
  in.friction = 0.1;
  const pm::ResolvedMaterial given = pm::resolve_material(in);
  EXPECT_EQ(given.cohesion_Pa, 50.0);
  EXPECT_EQ(given.cohesion_source, pm::ValueSource::site);
  EXPECT_EQ(given.friction, 0.1);
}

TEST(Material, ClassNamesRoundTrip) {
  for (const std::string_view name : pm::kDebrisClassNames) {
    const auto c = pm::parse_debris_class(name);
    ASSERT_TRUE(c.has_value()) << name;
    EXPECT_EQ(pm::to_string(*c), name);
  }
  EXPECT_FALSE(pm::parse_debris_class("Viscous").has_value());
}
