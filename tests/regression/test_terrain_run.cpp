// A terrain site end to end (docs/terrain.md): a sloped channel on an elevation model written by
// the test, debris entering through an inflow section with a triangular hydrograph, walls on two
// sides and the downstream side open, a pier on the ground. The run keeps its model, balances
// its mass to the particle, is assessed again from its own directory, and an interrupted run
// resumed from its checkpoint ends as the uninterrupted one.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "../unit/esri_grid.hpp"
#include "../unit/report_scratch_dir.hpp"
#include "../unit/terrain_keys.hpp"
#include "pierflow/assess/assessment.hpp"
#include "pierflow/driver/run.hpp"
#include "pierflow/report/atomic_file.hpp"
#include "pierflow/report/json.hpp"
#include "pierflow/rundir/layout.hpp"
#include "stopped_run.hpp"

using namespace pierflow;
namespace fs = std::filesystem;

namespace {

constexpr double kX0 = 320000.0, kY0 = 4100000.0;  // the grid's south-west corner

// A channel 0.6 m wide falling east at 0.15 between banks rising 1 : 1 to 0.4 m, on 3 x 1.2 m of
// 0.05 m cells.
void write_model(const fs::path& file) {
  test::write_esri_grid(file, 60, 24, 0.05, kX0, kY0, [](double x, double y) {
    return 500.0 - 0.15 * (x - kX0) + std::clamp(std::abs(y - kY0 - 0.6) - 0.3, 0.0, 0.4);
  });
}

std::string site_text(const std::string& hydrograph =
                          "{peak_discharge_m3_s: 0.03, volume_m3: 0.045, time_to_peak_s: 0.5}") {
  auto at = [](double x, double y) {
    return "x_m: " + std::to_string(kX0 + x) + ", y_m: " + std::to_string(kY0 + y);
  };
  return "site: {name: terrain-run}\n"
         "debris: {class: low-viscous, unit_weight_kN_m3: 12}\n"
         "scene:\n"
         "  type: terrain\n"
         "  elevation_model: channel.asc\n" +
         test::area_keys("window", kX0 + 0.05, kX0 + 2.95, kY0 + 0.05, kY0 + 1.15) +
         "  walls: [north, south]\n" +
         test::inflow_keys(kX0 + 0.4, kY0 + 0.1, kX0 + 0.4, kY0 + 1.1, 1.0, hydrograph) +
         "piers:\n  - {diameter_m: 0.16, height_m: 0.5, " + at(1.8, 0.6) +
         "}\n"
         "simulation: {dx_m: 0.04, duration_s: 2.4, output_interval_s: 0.3}\n";
}

driver::RunRequest request_for(const fs::path& site, const fs::path& out) {
  driver::RunRequest request;
  request.site_file = site;
  request.threads = 1;
  request.out_dir = out;
  return request;
}

// Runs the prepared run to step `stop_at` (0: the end), counting the steps where the mass does
// not balance: initial fluid + entered != fluid in the domain + left.
driver::RunOutcome run_until(const driver::PreparedRun& prepared, long stop_at,
                             std::size_t& unbalanced) {
  const std::size_t initial = prepared.scene.particles.count(sph::Kind::fluid);
  return test::run_until(prepared, stop_at, [&](const sph::Solver& solver) {
    const sph::InletStats in = solver.inlet_stats();
    std::size_t free = 0;
    const sph::ParticleStore& P = solver.particles();
    for (std::size_t i = 0; i < P.fluid_count; ++i) free += P.kind[i] == sph::Kind::fluid;
    if (initial + in.entered != free + solver.excluded_count()) ++unbalanced;
  });
}

using test::comparable_summary;

}  // namespace

TEST(TerrainRun, BalancesItsMassKeepsItsModelAndResumesToTheSameResult) {
  report::test::ScratchDir scratch;
  write_model(scratch / "channel.asc");
  std::ofstream(scratch / "site.yaml") << site_text();

  std::size_t unbalanced = 0;
  const fs::path a = scratch / "a";
  const driver::PreparedRun prepared_a = driver::prepare_run(request_for(scratch / "site.yaml", a));
  ASSERT_TRUE(prepared_a.scene.settings.inlet.enabled());
  const driver::RunOutcome whole = run_until(prepared_a, 0, unbalanced);
  ASSERT_EQ(whole.status, driver::RunStatus::complete) << whole.error;
  EXPECT_EQ(unbalanced, 0u) << "steps where initial + entered != in the domain + left";

  // the summary's balance, and the volume entered against the hydrograph's
  const nlohmann::json s = report::read_json_file(a / rundir::kSummaryFile);
  const nlohmann::json& in = s["run"]["inflow"];
  EXPECT_EQ(in["balance_particles"].get<long long>(), 0);
  EXPECT_GT(in["entered_particles"].get<long long>(), 300);
  const double layer_m3 = 30 * std::pow(0.04, 3);  // the section's widest layer, with margin
  EXPECT_NEAR(in["entered_volume_m3"].get<double>(), in["prescribed_volume_m3"].get<double>(),
              layer_m3);
  // the debris reached the open east side and left there
  EXPECT_GT(in["left_particles"].get<long long>(), 0);

  // the model is kept, and the run directory's own site finds it
  EXPECT_TRUE(fs::exists(a / rundir::kElevationModelDir / "channel.asc"));
  fs::remove(scratch / "channel.asc");
  const assess::Assessment again = assess::assess_run(assess::load_run(a));
  ASSERT_TRUE(again.run.site.has_value());
  EXPECT_EQ(again.run.site->scene_type(), site::SceneType::terrain);
  write_model(scratch / "channel.asc");

  // interrupted twice and resumed: the same run
  const fs::path b = scratch / "b";
  std::size_t unbalanced_b = 0;
  const driver::RunOutcome first =
      run_until(driver::prepare_run(request_for(scratch / "site.yaml", b)), 400, unbalanced_b);
  ASSERT_EQ(first.status, driver::RunStatus::interrupted) << first.error;
  const driver::RunOutcome last = run_until(driver::prepare_resume(b, {}), 0, unbalanced_b);
  ASSERT_EQ(last.status, driver::RunStatus::complete) << last.error;
  EXPECT_EQ(unbalanced_b, 0u);
  EXPECT_EQ(report::read_file(a / rundir::kSeriesFile), report::read_file(b / rundir::kSeriesFile));
  nlohmann::json sa = comparable_summary(a), sb = comparable_summary(b);
  EXPECT_EQ(sa["run"]["inflow"], sb["run"]["inflow"]);
  EXPECT_EQ(sa["run"]["steps"], sb["run"]["steps"]);
}

// Bad terrain input stops the program before anything is written: exit code 2, the file, line
// and key named, no run directory.
// `pierflow run site.yaml --out out` in `dir` is refused: exit code 2, `diagnostic` on the error
// stream, no run directory.
void expect_refused(const fs::path& dir, const std::string& diagnostic) {
  const std::string command = "cd '" + dir.string() + "' && '" + PIERFLOW_BINARY +
                              "' run site.yaml --out out > stdout.txt 2> stderr.txt";
  const int status = std::system(command.c_str());
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 2);
  const std::string err = report::read_file(dir / "stderr.txt");
  EXPECT_NE(err.find(diagnostic), std::string::npos) << err;
  EXPECT_FALSE(fs::exists(dir / "out"));
}

TEST(TerrainRun, BadTerrainInputIsRefusedAndNothingIsWritten) {
  report::test::ScratchDir scratch;
  std::ofstream(scratch / "channel.asc") << "not a raster\n";
  std::ofstream(scratch / "site.yaml") << site_text();
  expect_refused(scratch.path(),
                 "site.yaml:5:20: scene.elevation_model: cannot use the elevation model");
}

// An inflow the scene finds it cannot carry is named at the `inflow` key's line and column, as
// the loader names a key.
TEST(TerrainRun, AnInflowTheSceneCannotCarryIsRefusedAtItsKey) {
  report::test::ScratchDir scratch;
  write_model(scratch / "channel.asc");
  // 3 m^3/s at 1 m/s would need a flow 5 m deep in a channel 0.4 m deep
  std::ofstream(scratch / "site.yaml")
      << site_text("{peak_discharge_m3_s: 3, volume_m3: 30, time_to_peak_s: 5}");
  expect_refused(scratch.path(),
                 "site.yaml:8:3: scene.inflow: the peak discharge 3 m^3/s at max_velocity_m_s = "
                 "1 m/s needs a flow");
}
