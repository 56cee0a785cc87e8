// The deposit figure of a terrain run draws the ground's contours where the elevation model puts
// them; that of a run without a terrain scene draws none.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "esri_grid.hpp"
#include "pierflow/assess/assessment.hpp"
#include "pierflow/pages/pages.hpp"
#include "pierflow/site/site.hpp"
#include "report_scratch_dir.hpp"
#include "terrain_keys.hpp"

using namespace pierflow;
namespace fs = std::filesystem;

namespace {

constexpr double kX0 = 320000.0, kY0 = 4100000.0;  // the grid's south-west corner

// Ground falling east at 0.15 on 3 x 1.2 m of 0.05 m cells: z = 500 - 0.15 (x - kX0).
void write_model(const fs::path& file) {
  test::write_esri_grid(file, 60, 24, 0.05, kX0, kY0,
                        [](double x, double) { return 500.0 - 0.15 * (x - kX0); });
}

std::string site_text() {
  auto s = [](double v) { return std::to_string(v); };
  return "site: {name: slope}\n"
         "debris: {class: low-viscous, unit_weight_kN_m3: 12}\n"
         "scene:\n  type: terrain\n  elevation_model: slope.asc\n" +
         test::area_keys("window", kX0 + 0.05, kX0 + 2.95, kY0 + 0.05, kY0 + 1.15) +
         test::inflow_keys(kX0 + 0.4, kY0 + 0.1, kX0 + 0.4, kY0 + 1.1, 1.0,
                           "{peak_discharge_m3_s: 0.03, volume_m3: 0.045, time_to_peak_s: 0.5}") +
         "piers:\n  - {diameter_m: 0.16, height_m: 0.5, x_m: " + s(kX0 + 1.8) +
         ", y_m: " + s(kY0 + 0.6) +
         "}\nsimulation: {dx_m: 0.04, duration_s: 2.4, output_interval_s: 0.3}\n";
}

assess::Assessment assessment_with_grid() {
  assess::Assessment a;
  a.piers.emplace_back();
  report::PlanGrid& g = a.piers[0].deposit.final_grid;
  g.cell_m = 0.1;  // the scene frame: the window's south-west corner at 0
  g.nx = 29;
  g.ny = 11;
  g.values.assign(g.nx * g.ny, 0.0);
  g.values[5 * g.nx + 18] = 0.2;
  return a;
}

}  // namespace

TEST(DepositFigure, TerrainRunDrawsTheGroundContours) {
  report::test::ScratchDir dir;
  write_model(dir.path() / "slope.asc");
  assess::Assessment a = assessment_with_grid();
  a.run.site = site::parse_site(site_text(), (dir.path() / "site.yaml").string());
  a.run.map_origin_m = {kX0 + 0.05, kY0 + 0.05};
  const std::string svg = pages::run_figures(a).deposit;
  // ground from 499.5575 (east) to 499.9925 (west): every 0.05 m, 499.6 to 499.95
  ASSERT_NE(svg.find("ground contours every 0.05 m, 499.6 to 499.95 m"), std::string::npos);
  // The contours run north-south; at z = 500 - 0.15 (x + 0.05) the 499.8 one lies at x = 1.2833
  // in the scene frame, drawn at 70 + 1.2833 * 440 / 2.9 px (the plot area 440 px wide).
  const std::string path = svg.substr(svg.find("<path d=\""));
  EXPECT_NE(path.find("M264.7 "), std::string::npos);
  EXPECT_NE(path.find("L264.7 "), std::string::npos);
}

TEST(DepositFigure, NoTerrainNoContours) {
  const std::string svg = pages::run_figures(assessment_with_grid()).deposit;
  EXPECT_EQ(svg.find("<path"), std::string::npos);
  EXPECT_EQ(svg.find("contours"), std::string::npos);
}
