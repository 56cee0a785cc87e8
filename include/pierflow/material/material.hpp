#pragma once
// Debris-flow material: the debris classes, the study's rheology table and the mapping from a
// class and a unit weight to the Bingham / Drucker-Prager parameters of docs/theory.md §1
// (docs/material.md explains every number here and where it comes from).
//
// This stage takes plain values; it knows nothing of site files.
#include <array>
#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace pierflow::material {

// Gravitational acceleration used to turn unit weight into density, m/s^2 (docs/material.md).
inline constexpr double kGravity_m_s2 = 9.81;
// Density of a unit weight, kg/m^3 from kN/m^3.
constexpr double density_of_unit_weight_kg_m3(double unit_weight_kN_m3) {
  return unit_weight_kN_m3 * 1000.0 / kGravity_m_s2;
}

// Critical Reynolds numbers of the flow (docs/theory.md eq. 24, after Liang et al. 2021):
// laminar below the lower, where the laminar Bingham model holds, turbulent above the upper,
// transitional between.
inline constexpr double kLowerCriticalReynolds = 2320.0;
inline constexpr double kUpperCriticalReynolds = 13800.0;

// Debris classes of Chinese practice (docs/material.md), by behaviour of the flow.
enum class DebrisClass { low_viscous, sub_viscous, viscous };

// Site-file spelling of each class, indexed by the enum value.
inline constexpr std::array<std::string_view, 3> kDebrisClassNames = {"low-viscous", "sub-viscous",
                                                                      "viscous"};

std::string_view to_string(DebrisClass debris_class);
// The class spelt `name` (one of kDebrisClassNames), or nothing.
std::optional<DebrisClass> parse_debris_class(std::string_view name);

// Closed interval [min, max] of accepted values, in the unit of the constant's name.
struct Interval {
  double min;
  double max;
  constexpr bool contains(double value) const { return value >= min && value <= max; }
};

// Unit weight a class is expected to have, kN/m^3. The bands are approximate and overlap; a
// class whose band does not contain the site's unit weight gives a warning, not an error.
struct ClassBand {
  DebrisClass debris_class;
  Interval unit_weight_kN_m3;
};
inline constexpr std::array<ClassBand, 3> kClassBands = {{
    {DebrisClass::low_viscous, {11.0, 18.0}},
    {DebrisClass::sub_viscous, {14.0, 20.0}},
    {DebrisClass::viscous, {18.0, 23.0}},
}};
// Below this unit weight Chinese practice regards a flow as a flood, not a debris flow, kN/m^3.
inline constexpr double kFloodBelow_kN_m3 = 13.0;

// One row of the study's material table (docs/material.md; Liang et al. 2021).
struct StudyRow {
  std::string_view case_name;
  double density_kg_m3;
  double viscosity_Pa_s;  // Bingham viscosity eta_b
  double friction;        // equivalent internal friction coefficient mu, dimensionless
  DebrisClass study_class;
};
inline constexpr std::array<StudyRow, 4> kStudyRows = {{
    {"#1", 1220.0, 0.01, 0.10, DebrisClass::low_viscous},
    {"#2", 1440.0, 0.10, 0.12, DebrisClass::low_viscous},
    {"#3", 1675.0, 0.50, 0.16, DebrisClass::sub_viscous},
    {"#4", 1910.0, 1.00, 0.22, DebrisClass::viscous},
}};
// Cohesion given by the mapping, Pa: the study gives none (docs/material.md, a choice).
inline constexpr double kMappedCohesion_Pa = 0.0;
// Unit weights of the flows in the study's laboratory tests, kN/m^3 (docs/material.md).
inline constexpr Interval kLabUnitWeight_kN_m3 = {11.0, 19.0};
// Accepted input. Lighter than clear water is impossible for a water-sediment mixture; heavier
// than 30 kN/m^3 is beyond any natural debris flow. The viscosity range starts at that of water
// (about 20 C), which is also where the mapping arrives at the lightest accepted unit weight.
inline constexpr Interval kUnitWeightRange_kN_m3 = {9.81, 30.0};
inline constexpr Interval kDensityRange_kg_m3 = {1000.0, 3060.0};
inline constexpr Interval kViscosityRange_Pa_s = {1.0e-3, 1.0e3};
inline constexpr Interval kFrictionRange = {0.0, 1.0};
inline constexpr Interval kCohesionRange_Pa = {0.0, 5.0e4};
// Pore-fluid pressure as a share of the total pressure, lambda (Iverson 1997): the friction acts
// on the effective pressure (1 - lambda) p. A share of 0.95 or more leaves no friction worth the
// name (a liquefied flow is Newtonian with eta_b: give friction 0).
inline constexpr Interval kPorePressureRatioRange = {0.0, 0.9};
// Density of the pore fluid, kg/m^3: water. The mapped pore-pressure ratio is that of a
// hydrostatic pore fluid in a saturated mixture, lambda = rho_water / rho (docs/material.md).
inline constexpr double kPoreFluidDensity_kg_m3 = 1000.0;

// How the rheology is mapped from the debris a site describes (docs/material.md): the study's
// table by unit weight (the laboratory calibration of the flume), or the exponential relations
// of O'Brien & Julien (1988) by volumetric sediment concentration, the field practice of mudflow
// models such as FLO-2D.
enum class RheologyMapping { study_table, obrien_julien };
inline constexpr std::array<std::string_view, 2> kRheologyMappingNames = {"study-table",
                                                                          "obrien-julien"};
std::string_view to_string(RheologyMapping mapping);

// One sediment of O'Brien & Julien (1988, J. Hydraul. Eng. 114(8), 877-887) as the FLO-2D
// Reference Manual tabulates them, in the published units: yield stress
// tau_y = tau_a exp(tau_b Cv) in dyne/cm^2, Bingham viscosity eta = eta_a exp(eta_b Cv) in poise.
struct Sediment {
  std::string_view name;
  double tau_a_dyne_cm2, tau_b;
  double eta_a_poise, eta_b;
};
inline constexpr std::array<Sediment, 8> kSediments = {{
    {"aspen-pit-1", 0.181, 25.7, 0.0360, 22.1},
    {"aspen-pit-2", 2.72, 10.4, 0.0538, 14.5},
    {"aspen-natural-soil", 0.152, 18.7, 0.00136, 28.4},
    {"aspen-mine-fill", 0.0473, 21.1, 0.128, 12.0},
    {"aspen-mine-source-area", 0.291, 14.3, 0.000201, 33.1},
    {"glenwood-1", 0.0345, 20.1, 0.00283, 23.0},
    {"glenwood-3", 0.000707, 29.8, 0.00632, 19.9},
    {"glenwood-4", 0.00172, 29.5, 0.000602, 33.1},
}};
// Site-file spelling of each sediment, indexed as kSediments.
inline constexpr std::array<std::string_view, kSediments.size()> kSedimentNames = [] {
  std::array<std::string_view, kSediments.size()> names{};
  for (std::size_t i = 0; i < names.size(); ++i) names[i] = kSediments[i].name;
  return names;
}();
inline constexpr double kPa_per_dyne_cm2 = 0.1;
inline constexpr double kPa_s_per_poise = 0.1;
// Volumetric sediment concentrations the relations were measured over (docs/material.md); the
// mapping refuses a concentration outside them rather than extrapolate an exponential.
inline constexpr Interval kConcentrationRange = {0.10, 0.45};
// Density of the sediment's solids, kg/m^3; quartz by default.
inline constexpr Interval kSolidsDensityRange_kg_m3 = {2000.0, 3000.0};
inline constexpr double kDefaultSolidsDensity_kg_m3 = 2650.0;
// Cv of a water-sediment mixture of this density: (rho - rho_water) / (rho_s - rho_water).
double concentration_of(double density_kg_m3, double solids_density_kg_m3);

// What a site says about its debris. Explicit values (the optionals) win over the mapping.
struct DebrisInput {
  DebrisClass debris_class = DebrisClass::low_viscous;
  double unit_weight_kN_m3 = 0.0;
  RheologyMapping mapping = RheologyMapping::study_table;
  // obrien_julien only: the sediment (an index into kSediments), its solids' density, and the
  // concentration; without one, Cv = concentration_of(unit weight / g, solids density).
  std::size_t sediment = 0;
  double solids_density_kg_m3 = kDefaultSolidsDensity_kg_m3;
  std::optional<double> concentration;
  std::optional<double> density_kg_m3;
  std::optional<double> viscosity_Pa_s;
  std::optional<double> friction;  // dimensionless
  std::optional<double> cohesion_Pa;
  std::optional<double> pore_pressure_ratio;  // lambda, dimensionless
};

// Where a resolved value came from.
enum class ValueSource { mapping, site };
std::string_view to_string(ValueSource source);

struct ResolvedMaterial {
  RheologyMapping mapping = RheologyMapping::study_table;
  // obrien_julien: the sediment's name and the concentration the relations were evaluated at.
  std::string sediment;
  std::optional<double> concentration;
  double density_kg_m3 = 0.0;
  double viscosity_Pa_s = 0.0;  // Bingham viscosity eta_b
  double friction = 0.0;        // mu of the study's table, dimensionless
  double cohesion_Pa = 0.0;     // c of eq. (6)
  double pore_pressure_ratio = 0.0;  // lambda: the pore fluid's share of the pressure
  // The friction of eq. (6) on the total pressure: tau_y = c + mu (1 - lambda) p (Iverson 1997).
  double effective_friction() const { return friction * (1.0 - pore_pressure_ratio); }
  ValueSource density_source = ValueSource::mapping;
  ValueSource viscosity_source = ValueSource::mapping;
  ValueSource friction_source = ValueSource::mapping;
  ValueSource cohesion_source = ValueSource::mapping;
  ValueSource pore_pressure_source = ValueSource::mapping;
  // True when a mapped viscosity or friction lies outside the study's rows; the reason says how
  // far and whether the laboratory tests covered that unit weight.
  bool extrapolated = false;
  std::string extrapolation_reason;
  // Human-readable doubts about the input (class vs unit weight, flood-like flow, density vs
  // unit weight); none of them stops a run.
  std::vector<std::string> warnings;
};

// The mapping in words, for the run's opening lines and the report: "the study's table by unit
// weight" or "O'Brien & Julien (1988), sediment glenwood-1 at Cv = 0.35".
std::string mapping_text(const ResolvedMaterial& material);

// Maps class and unit weight to the material (docs/material.md). Throws std::invalid_argument
// when a value lies outside its accepted range above.
ResolvedMaterial resolve_material(const DebrisInput& input);

}  // namespace pierflow::material
