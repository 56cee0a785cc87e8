#pragma once
// Plan-view geometry of a pier as the run directory describes it (summary.json `piers`): shape,
// size, centre and orientation. The assessment's own copy, so that it needs nothing of the
// scene stage.
#include <string>
#include <vector>

#include "pierflow/site/site.hpp"

namespace pierflow::assess {

struct PierFootprint {
  std::string label;      // "pier1", the column prefix of series.csv
  site::PierShape shape = site::PierShape::cylinder;
  double width_m = 0.0;   // across the long axis (the diameter of a cylinder)
  double length_m = 0.0;  // along the long axis, >= width_m
  double height_m = 0.0;
  double x_m = 0.0, y_m = 0.0;   // centre
  double orientation_deg = 0.0;  // long axis from +x, counter-clockwise
  double base_z_m = 0.0;
};

// Signed distance from (x, y) to the outline: negative inside, m.
double signed_distance_m(const PierFootprint& pier, double x_m, double y_m);

// Axis-aligned bounding box of the footprint.
struct PlanBox {
  double x_lo_m, x_hi_m, y_lo_m, y_hi_m;
};
PlanBox bounding_box(const PierFootprint& pier);

// Width of the footprint seen by a flow along +x (normal to the flow), m: D of
// docs/assessment.md §2.
double projected_width_m(const PierFootprint& pier);

// The outline as a closed polygon (for drawing), counter-clockwise.
void outline(const PierFootprint& pier, std::vector<double>& x_m, std::vector<double>& y_m);

}  // namespace pierflow::assess
