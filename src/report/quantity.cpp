#include "pierflow/report/quantity.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <string>

#include <fmt/format.h>

namespace pierflow::report {

namespace {

// The multiple the value reads in once printed to `digits` significant digits (999.96 N would
// print as 1e+03 N, so it reads in kN).
UnitScale scale_as_printed(double value, std::string_view unit, int digits) {
  if (!std::isfinite(value)) return unit_scale(value, unit);
  // strtod, not stod: a subnormal value reads back without an exception
  return unit_scale(std::strtod(fmt::format("{:.{}g}", value, digits).c_str(), nullptr), unit);
}

}  // namespace

UnitScale unit_scale(double magnitude, std::string_view unit) {
  const double m = std::abs(magnitude);
  if (!std::isfinite(m) || m < 1e3) return {std::string(unit), 1.0};
  if (m < 1e6) return {fmt::format("k{}", unit), 1e3};
  return {fmt::format("M{}", unit), 1e6};
}

std::string format_quantity(double value, std::string_view unit, int digits) {
  if (!std::isfinite(value)) return "-";
  const UnitScale u = scale_as_printed(value, unit, digits);
  return fmt::format("{:.{}g} {}", value / u.per_unit, digits, u.name);
}

std::string format_range(double low, double high, std::string_view unit, int digits) {
  if (!std::isfinite(low) || !std::isfinite(high)) return "-";
  const UnitScale u = scale_as_printed(std::max(std::abs(low), std::abs(high)), unit, digits);
  return fmt::format("{:.{}g} to {:.{}g} {}", low / u.per_unit, digits, high / u.per_unit, digits,
                     u.name);
}

}  // namespace pierflow::report
