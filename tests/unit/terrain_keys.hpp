#pragma once
// Site-file text of a terrain scene for the tests (docs/site-format.md): a mapping of the four
// edges (the window, a pond's area) and an inflow section, in map coordinates, m.
#include <string>
#include <string_view>

namespace pierflow::test {

// `  <key>: {x_min_m: .., x_max_m: .., y_min_m: .., y_max_m: ..}` and a line break.
inline std::string area_keys(std::string_view key, double x_min, double x_max, double y_min,
                             double y_max) {
  return "  " + std::string(key) + ": {x_min_m: " + std::to_string(x_min) +
         ", x_max_m: " + std::to_string(x_max) + ", y_min_m: " + std::to_string(y_min) +
         ", y_max_m: " + std::to_string(y_max) + "}\n";
}

// `scene.inflow`: the section from (x1, y1) to (x2, y2), its velocity at most, m/s, and the
// hydrograph as a flow mapping (`{peak_discharge_m3_s: .., volume_m3: .., time_to_peak_s: ..}`).
inline std::string inflow_keys(double x1, double y1, double x2, double y2, double max_velocity,
                               std::string_view hydrograph) {
  return "  inflow:\n    x1_m: " + std::to_string(x1) + "\n    y1_m: " + std::to_string(y1) +
         "\n    x2_m: " + std::to_string(x2) + "\n    y2_m: " + std::to_string(y2) +
         "\n    max_velocity_m_s: " + std::to_string(max_velocity) +
         "\n    hydrograph: " + std::string(hydrograph) + "\n";
}

}  // namespace pierflow::test
