// The study's flume as a terrain (docs/validation.md, "Validation"): an elevation model of
// sites/flume-case4.yaml's flume (release tank and trough at 8.65 deg, 0.38 m wide with walls
// 0.4 m high, the 3 x 3 m platform with 0.5 m side walls) as raised ground, the release as a pond
// behind the gate, the pier at the same place, run through the driver at the quick preset like
// the flume itself: the peak load on the pier's face and the deposit at the pier agree with the
// flume's within the change of the flume's own figures from one spacing to the next.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <numbers>
#include <string>
#include <variant>

#include "../unit/report_scratch_dir.hpp"
#include "../unit/terrain_keys.hpp"
#include "pierflow/driver/run.hpp"
#include "pierflow/report/atomic_file.hpp"
#include "pierflow/site/site.hpp"

using namespace pierflow;
namespace fs = std::filesystem;

namespace {

// Map coordinates of the flume frame's origin (docs/site-format.md, "Frames": the trough outlet
// on the platform's centreline).
constexpr double kX0 = 1000.0, kY0 = 1000.0;

// The flume's geometry (sites/flume-case4.yaml), m and deg.
constexpr double kTrough = 3.5, kTank = 1.5, kWidth = 0.38, kTroughWall = 0.4;
constexpr double kPlatform = 3.0, kPlatformWidth = 3.0, kPlatformWall = 0.5;
const double kTan = std::tan(8.65 * std::numbers::pi / 180.0);

// The ground in the flume's frame: the platform at z = 0, its side walls as ground 0.5 m high;
// upstream of the outlet the trough and the release tank as a channel cut into ground that
// stands as high as their walls (0.4 m above the bed, and the platform's wall height beside the
// outlet), ending at the tank's upstream wall.
double flume_ground(double x, double y) {
  const double bed = -x * kTan;
  if (x >= 0.0) return std::abs(y) <= 0.5 * kPlatformWidth ? 0.0 : kPlatformWall;
  const double banks = std::max(bed + kTroughWall, kPlatformWall);
  if (std::abs(y) > 0.5 * kWidth || x < -(kTrough + kTank)) return banks;
  return bed;
}

std::string at(double v) {
  char b[40];
  std::snprintf(b, sizeof b, "%.10g", v);
  return b;
}

// A 1 cm model of the flume over x in [-5.2, 3.1] m, y in [-1.7, 1.7] m.
void write_flume_dem(const fs::path& file) {
  const double cell = 0.01, x0 = -5.2, y0 = -1.7;
  const int nx = 830, ny = 340;
  std::ofstream out(file);
  out << "ncols " << nx << "\nnrows " << ny << "\nxllcorner " << at(kX0 + x0) << "\nyllcorner "
      << at(kY0 + y0) << "\ncellsize " << cell << "\n";
  for (int row = 0; row < ny; ++row) {
    const double y = y0 + (ny - 1 - row + 0.5) * cell;
    for (int col = 0; col < nx; ++col) out << at(flume_ground(x0 + (col + 0.5) * cell, y)) << ' ';
    out << '\n';
  }
}

// The terrain site: the window from the tank's upstream wall (two spacings of it at 0.04 m) to
// the platform's open downstream edge, and across the platform with two spacings of its walls.
// At the quick preset's 0.04 m its columns are centred on y = 0 and on the flume's trough outlet
// x = 0 +- dx/2, and its deposit cells (2 dx) lie on the flume's (from x = 0 and y = -1.5 m).
std::string terrain_site(double pond_elevation_m) {
  return "site: {name: flume-case4-terrain}\n"
         "debris: {class: viscous, unit_weight_kN_m3: 18.7371}\n"
         "scene:\n  type: terrain\n  elevation_model: flume.asc\n" +
         test::area_keys("window", kX0 - 5.12, kX0 + kPlatform, kY0 - 1.58, kY0 + 1.58) +
         "  pond_elevation_m: " + at(pond_elevation_m) + "\n" +
         test::area_keys("pond_area", kX0 - kTrough - kTank, kX0 - kTrough, kY0 - 0.5 * kWidth,
                         kY0 + 0.5 * kWidth) +
         "piers:\n  - {shape: cylinder, diameter_m: 0.30, height_m: 0.6, x_m: " + at(kX0 + 0.54) +
         ", y_m: " + at(kY0) +
         "}\n"
         "simulation: {preset: quick, duration_s: 10.0, output_interval_s: 0.05}\n";
}

struct Figures {
  double peak_N = 0.0, static_N = 0.0, deposit_m = 0.0, wall_s = 0.0;
  long steps = 0;
  std::size_t fluid = 0;
};

Figures run_quick(const fs::path& site_file, const fs::path& out) {
  driver::RunRequest request;
  request.site_file = site_file;
  request.preset = site::Preset::quick;
  request.threads = 1;
  request.out_dir = out;
  const driver::PreparedRun prepared = driver::prepare_run(request);
  Figures f;
  f.fluid = prepared.scene.particles.count(sph::Kind::fluid);
  const driver::RunOutcome outcome = driver::execute_run(prepared, {});
  EXPECT_EQ(outcome.status, driver::RunStatus::complete) << site_file << ": " << outcome.error;
  const nlohmann::json summary = nlohmann::json::parse(report::read_file(out / "summary.json"));
  const nlohmann::json& L = summary.at("loads");
  f.peak_N = L.at("peak_N").get<double>();
  if (L.at("settled").get<bool>()) f.static_N = L.at("static_N").get<double>();
  f.deposit_m = summary.at("deposit").at("depth_at_pier_m").get<double>();
  f.wall_s = outcome.wall_time_s;
  f.steps = outcome.steps;
  std::printf(
      "%s at the quick preset: %zu fluid particles, peak %.4g N, static %.4g N, deposit "
      "at the pier %.4g m; %ld steps, %.0f s\n",
      site_file.filename().c_str(), f.fluid, f.peak_N, f.static_N, f.deposit_m, f.steps, f.wall_s);
  return f;
}

}  // namespace

TEST(TerrainFlume, Case4AtTheQuickPresetGivesTheFlumesPeakAndDeposit) {
  report::test::ScratchDir dir;
  const fs::path flume_site = fs::path(PIERFLOW_SOURCE_DIR) / "sites" / "flume-case4.yaml";
  const site::Site flume = site::load_site(flume_site);
  const double elevation = site::fluid_elevation_m(std::get<site::FlumeScene>(flume.scene));
  write_flume_dem(dir / "flume.asc");
  std::ofstream(dir / "flume-case4-terrain.yaml") << terrain_site(elevation);

  const Figures terrain = run_quick(dir / "flume-case4-terrain.yaml", dir / "terrain-run");
  const Figures reference = run_quick(flume_site, dir / "flume-run");

  // The tolerance: how much the flume's own figures change from the quick preset's spacing to
  // the next rung of its ladder, 0.04 m to 0.03 m, at the default cap both scenes run with
  // (docs/validation.md, "The study's flume as a terrain": filtered peak 69.16 -> 32.84 N,
  // deposit at the pier 0.080 -> 0.0975 m). A terrain that is the flume differs from it by how
  // its ground is discretised, which a change of the spacing changes as much.
  constexpr double kPeakScatter_N = 69.16 - 32.84, kDepositScatter_m = 0.0975 - 0.080;
  std::printf(
      "terrain - flume: peak %+.3g N (tolerance %.3g N), deposit at the pier %+.3g m "
      "(tolerance %.3g m), static %+.3g N; fluid %+.2f %%\n",
      terrain.peak_N - reference.peak_N, kPeakScatter_N, terrain.deposit_m - reference.deposit_m,
      kDepositScatter_m, terrain.static_N - reference.static_N,
      100.0 * (static_cast<double>(terrain.fluid) / reference.fluid - 1.0));
  EXPECT_LE(std::abs(terrain.peak_N - reference.peak_N), kPeakScatter_N);
  EXPECT_LE(std::abs(terrain.deposit_m - reference.deposit_m), kDepositScatter_m);
}
