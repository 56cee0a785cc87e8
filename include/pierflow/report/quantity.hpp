#pragma once
// Forces, moments and pressures in the unit an engineer reads them in: the base unit below
// 1e3, its kilo multiple below 1e6, its mega multiple above; the same unit in the text, the
// tables and on the axes of the plots.
#include <string>
#include <string_view>

namespace pierflow::report {

struct UnitScale {
  std::string name;       // e.g. "kN", "kN m", "kPa"
  double per_unit = 1.0;  // base units in one of these
};

// The multiple of `unit` ("N", "N m", "Pa") that a value of this magnitude reads in (sign
// ignored; a non-finite one reads in the base unit).
UnitScale unit_scale(double magnitude, std::string_view unit);

// "36.4 kN": `digits` significant digits in the multiple of `unit` the value prints in; "-" for
// a value that is not finite (none measured).
std::string format_quantity(double value, std::string_view unit, int digits = 3);
// "36.37 to 85.57 kN": both ends in the multiple of the larger magnitude.
std::string format_range(double low, double high, std::string_view unit, int digits = 3);

inline std::string format_force(double N, int digits = 3) {
  return format_quantity(N, "N", digits);
}
inline std::string format_force_range(double low_N, double high_N, int digits = 3) {
  return format_range(low_N, high_N, "N", digits);
}
inline std::string format_moment(double N_m, int digits = 3) {
  return format_quantity(N_m, "N m", digits);
}

}  // namespace pierflow::report
