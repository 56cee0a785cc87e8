// The mappings of docs/material.md. By unit weight: the study's rows (Liang et al. 2021)
// reproduced exactly, viscosity interpolated in log space and friction linearly in density
// between them, the end segments continued beyond them. By concentration: the exponential
// relations of O'Brien & Julien (1988) for the named sediment.
#include "pierflow/material/material.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <stdexcept>

#include <fmt/format.h>

namespace pierflow::material {
namespace {

// A density within this relative distance of a row's is that row, so that a unit weight written
// as rho * g / 1000 lands on the row's values bit for bit.
constexpr double kRowSnapTolerance = 1.0e-9;

double unit_weight_kN_m3(double density_kg_m3) {
  return density_kg_m3 * kGravity_m_s2 / 1000.0;
}

void check_range(std::string_view name, double value, Interval range, std::string_view unit) {
  if (!std::isfinite(value) || !range.contains(value)) {
    throw std::invalid_argument(
        fmt::format("{} must lie in [{}, {}] {}, got {}", name, range.min, range.max, unit, value));
  }
}

struct Mapped {
  double viscosity_Pa_s;
  double friction;
};

// Viscosity and friction at `density_kg_m3` from the study's rows.
Mapped map_density(double density_kg_m3) {
  for (const StudyRow& row : kStudyRows) {
    if (std::abs(density_kg_m3 - row.density_kg_m3) <= kRowSnapTolerance * row.density_kg_m3) {
      return {row.viscosity_Pa_s, row.friction};
    }
  }
  // The segment between rows `i` and `i + 1` that holds the density; the first and last segments
  // also serve below and above the table.
  std::size_t i = 0;
  while (i + 2 < kStudyRows.size() && density_kg_m3 > kStudyRows[i + 1].density_kg_m3) ++i;
  const StudyRow& a = kStudyRows[i];
  const StudyRow& b = kStudyRows[i + 1];
  const double t = (density_kg_m3 - a.density_kg_m3) / (b.density_kg_m3 - a.density_kg_m3);
  const double log_viscosity =
      std::log(a.viscosity_Pa_s) + t * (std::log(b.viscosity_Pa_s) - std::log(a.viscosity_Pa_s));
  return {std::exp(log_viscosity), a.friction + t * (b.friction - a.friction)};
}

bool below_rows(double density_kg_m3) {
  const double lowest = kStudyRows.front().density_kg_m3;
  return density_kg_m3 < lowest * (1.0 - kRowSnapTolerance);
}

bool above_rows(double density_kg_m3) {
  const double highest = kStudyRows.back().density_kg_m3;
  return density_kg_m3 > highest * (1.0 + kRowSnapTolerance);
}

std::string extrapolation_reason(double unit_weight, bool below, bool viscosity_mapped,
                                 bool friction_mapped) {
  const StudyRow& end = below ? kStudyRows.front() : kStudyRows.back();
  const StudyRow& next = below ? kStudyRows[1] : kStudyRows[kStudyRows.size() - 2];
  const std::string fields = viscosity_mapped && friction_mapped ? "viscosity and friction"
                             : viscosity_mapped                  ? "viscosity"
                                                                 : "friction";
  const bool in_lab = kLabUnitWeight_kN_m3.contains(unit_weight);
  std::string reason = fmt::format(
      "unit weight {} kN/m^3 is {} the study's {} row (case {}, {:.2f} kN/m^3) and {} the "
      "laboratory tests' {}-{} kN/m^3; {} extrapolated by continuing the {}-{} segment",
      unit_weight, below ? "below" : "above", below ? "lowest" : "highest", end.case_name,
      unit_weight_kN_m3(end.density_kg_m3), in_lab ? "within" : "outside", kLabUnitWeight_kN_m3.min,
      kLabUnitWeight_kN_m3.max, fields, below ? end.case_name : next.case_name,
      below ? next.case_name : end.case_name);
  if (viscosity_mapped) reason += " (viscosity in log space)";
  return reason;
}

void add_class_warnings(const DebrisInput& input, std::vector<std::string>& warnings) {
  const double gamma = input.unit_weight_kN_m3;
  const Interval band = kClassBands[static_cast<std::size_t>(input.debris_class)].unit_weight_kN_m3;
  if (!band.contains(gamma)) {
    std::string fitting;
    for (const ClassBand& other : kClassBands) {
      if (other.unit_weight_kN_m3.contains(gamma)) {
        fitting += fitting.empty() ? "" : " or ";
        fitting += to_string(other.debris_class);
      }
    }
    warnings.push_back(fmt::format(
        "debris class {} expects a unit weight of about {}-{} kN/m^3, but the site gives {} "
        "kN/m^3 ({}); the rheology follows the unit weight",
        to_string(input.debris_class), band.min, band.max, gamma,
        fitting.empty() ? "no class band contains it" : "that suggests " + fitting));
  }
  if (gamma < kFloodBelow_kN_m3) {
    warnings.push_back(fmt::format(
        "unit weight {} kN/m^3 is below about {} kN/m^3, where Chinese practice regards a flow "
        "as a sediment-laden flood rather than a debris flow",
        gamma, kFloodBelow_kN_m3));
  }
}

}  // namespace

std::string_view to_string(DebrisClass debris_class) {
  return kDebrisClassNames[static_cast<std::size_t>(debris_class)];
}

std::optional<DebrisClass> parse_debris_class(std::string_view name) {
  for (std::size_t i = 0; i < kDebrisClassNames.size(); ++i) {
    if (kDebrisClassNames[i] == name) return static_cast<DebrisClass>(i);
  }
  return std::nullopt;
}

std::string_view to_string(RheologyMapping mapping) {
  return kRheologyMappingNames[static_cast<std::size_t>(mapping)];
}

double concentration_of(double density_kg_m3, double solids_density_kg_m3) {
  return (density_kg_m3 - kPoreFluidDensity_kg_m3) /
         (solids_density_kg_m3 - kPoreFluidDensity_kg_m3);
}

std::string mapping_text(const ResolvedMaterial& material) {
  if (material.mapping == RheologyMapping::study_table) return "the study's table by unit weight";
  return fmt::format("O'Brien & Julien (1988), sediment {} at Cv = {:.3g}", material.sediment,
                     material.concentration.value_or(0.0));
}

std::string_view to_string(ValueSource source) {
  return source == ValueSource::site ? "site" : "mapping";
}

ResolvedMaterial resolve_material(const DebrisInput& input) {
  check_range("unit weight", input.unit_weight_kN_m3, kUnitWeightRange_kN_m3, "kN/m^3");
  if (input.density_kg_m3) {
    check_range("density", *input.density_kg_m3, kDensityRange_kg_m3, "kg/m^3");
  }
  if (input.viscosity_Pa_s) {
    check_range("viscosity", *input.viscosity_Pa_s, kViscosityRange_Pa_s, "Pa s");
  }
  if (input.friction) check_range("friction", *input.friction, kFrictionRange, "");
  if (input.cohesion_Pa) check_range("cohesion", *input.cohesion_Pa, kCohesionRange_Pa, "Pa");
  if (input.pore_pressure_ratio)
    check_range("pore-pressure ratio", *input.pore_pressure_ratio, kPorePressureRatioRange, "");

  ResolvedMaterial m;
  m.mapping = input.mapping;
  const double mapped_density = density_of_unit_weight_kg_m3(input.unit_weight_kN_m3);
  const bool by_concentration = input.mapping == RheologyMapping::obrien_julien;
  Mapped mapped = map_density(mapped_density);
  double mapped_cohesion = kMappedCohesion_Pa;
  if (by_concentration) {
    if (input.sediment >= kSediments.size()) {
      throw std::invalid_argument(fmt::format("no sediment number {}", input.sediment));
    }
    const Sediment& sediment = kSediments[input.sediment];
    check_range("solids density", input.solids_density_kg_m3, kSolidsDensityRange_kg_m3,
                "kg/m^3");
    const double cv = input.concentration.value_or(
        concentration_of(mapped_density, input.solids_density_kg_m3));
    check_range("sediment concentration Cv", cv, kConcentrationRange, "");
    m.sediment = sediment.name;
    m.concentration = cv;
    // The yield stress is the matrix's own (cohesive) strength, without friction.
    const double eta = kPa_s_per_poise * sediment.eta_a_poise * std::exp(sediment.eta_b * cv);
    if (eta < kViscosityRange_Pa_s.min && !input.viscosity_Pa_s) {
      m.warnings.push_back(fmt::format(
          "the relation gives a viscosity of {:.3g} Pa s at Cv = {:.3g}, below that of water; "
          "water's {:g} Pa s is taken",
          eta, cv, kViscosityRange_Pa_s.min));
    }
    mapped = {std::max(eta, kViscosityRange_Pa_s.min), 0.0};
    mapped_cohesion = kPa_per_dyne_cm2 * sediment.tau_a_dyne_cm2 * std::exp(sediment.tau_b * cv);
  }
  auto pick = [](const std::optional<double>& explicit_value, double mapped_value, double& value,
                 ValueSource& source) {
    value = explicit_value.value_or(mapped_value);
    source = explicit_value ? ValueSource::site : ValueSource::mapping;
  };
  pick(input.density_kg_m3, mapped_density, m.density_kg_m3, m.density_source);
  pick(input.viscosity_Pa_s, mapped.viscosity_Pa_s, m.viscosity_Pa_s, m.viscosity_source);
  pick(input.friction, mapped.friction, m.friction, m.friction_source);
  pick(input.cohesion_Pa, mapped_cohesion, m.cohesion_Pa, m.cohesion_source);
  // a hydrostatic pore fluid in the saturated mixture (docs/material.md); none where there is no
  // friction for it to act against
  pick(input.pore_pressure_ratio,
       by_concentration
           ? 0.0
           : std::min(kPoreFluidDensity_kg_m3 / m.density_kg_m3, kPorePressureRatioRange.max),
       m.pore_pressure_ratio, m.pore_pressure_source);

  const bool viscosity_mapped = !input.viscosity_Pa_s;
  const bool friction_mapped = !input.friction;
  const bool below = below_rows(mapped_density);
  if (!by_concentration && (below || above_rows(mapped_density)) &&
      (viscosity_mapped || friction_mapped)) {
    m.extrapolated = true;
    m.extrapolation_reason =
        extrapolation_reason(input.unit_weight_kN_m3, below, viscosity_mapped, friction_mapped);
  }

  add_class_warnings(input, m.warnings);
  if (by_concentration && input.concentration) {
    const double implied = concentration_of(mapped_density, input.solids_density_kg_m3);
    if (std::abs(implied - *input.concentration) > 0.01) {
      m.warnings.push_back(fmt::format(
          "the concentration Cv = {:g} differs from the {:.3f} that the unit weight and a solids "
          "density of {:g} kg/m^3 imply; the rheology follows the given concentration",
          *input.concentration, implied, input.solids_density_kg_m3));
    }
  }
  if (input.density_kg_m3) {
    const double relative = std::abs(*input.density_kg_m3 - mapped_density) / mapped_density;
    if (relative > 0.01) {
      m.warnings.push_back(fmt::format(
          "explicit density {} kg/m^3 differs by {:.1f} % from unit weight / g = {:.1f} kg/m^3; "
          "the unit weight still drives the mapped rheology",
          *input.density_kg_m3, 100.0 * relative, mapped_density));
    }
  }
  return m;
}

}  // namespace pierflow::material
