// The study's low-viscous and viscous flumes (sites/flume-case1.yaml, sites/flume-case4.yaml) at
// the quick preset, 10 s each, through driver::prepare_run and driver::execute_run: the viscous
// debris comes to rest against the pier and loads it far more than the low-viscous debris, which
// mostly runs past (docs/assessment.md, the four flows); the viscous deposit passes the settle
// test firmly enough that rounding cannot change the verdict.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "pierflow/driver/run.hpp"
#include "pierflow/report/atomic_file.hpp"

using namespace pierflow;
namespace fs = std::filesystem;

namespace {

struct Loads {
  double peak_N = 0.0;
  double window_mean_N = 0.0;  // the face load over the final window, settled or not
  bool settled = false;
  double static_N = 0.0;
  double settle_margin = 0.0;
};

Loads run_quick(const std::string& site, const fs::path& root) {
  driver::RunRequest request;
  request.site_file = fs::path(PIERFLOW_SOURCE_DIR) / "sites" / (site + ".yaml");
  request.preset = site::Preset::quick;
  request.out_dir = root / site;
  const driver::RunOutcome outcome = driver::execute_run(driver::prepare_run(request), {});
  EXPECT_EQ(outcome.status, driver::RunStatus::complete) << site << ": " << outcome.error;
  const nlohmann::json summary =
      nlohmann::json::parse(report::read_file(*request.out_dir / "summary.json"));
  const nlohmann::json& L = summary.at("loads");
  Loads out;
  out.peak_N = L.at("peak_N").get<double>();
  out.window_mean_N = L.at("static_window").at("mean_N").get<double>();
  out.settled = L.at("settled").get<bool>();
  if (out.settled) out.static_N = L.at("static_N").get<double>();
  if (!L.at("settle_margin").is_null()) out.settle_margin = L.at("settle_margin").get<double>();
  std::printf(
      "%s at the quick preset: peak %.3g N, final-window face load %.3g N, %s, settle "
      "margin %.3g\n",
      site.c_str(), out.peak_N, out.window_mean_N, out.settled ? "settled" : "not settled",
      out.settle_margin);
  return out;
}

}  // namespace

TEST(StudyFlows, ViscousDebrisRestsAgainstThePierAndLoadsItMoreThanLowViscous) {
  const fs::path root =
      fs::temp_directory_path() / ("pierflow-study-flows-" + std::to_string(::getpid()));
  fs::remove_all(root);
  const Loads low = run_quick("flume-case1", root);
  const Loads viscous = run_quick("flume-case4", root);
  fs::remove_all(root);

  // Both flows strike the pier.
  EXPECT_GT(low.peak_N, 20.0);
  EXPECT_GT(viscous.peak_N, 20.0);
  // The viscous deposit settles, firmly (a margin of at least the marginal factor, 2) ...
  ASSERT_TRUE(viscous.settled);
  EXPECT_GE(viscous.settle_margin, 2.0);
  // ... and rests against the pier with at least five times the low-viscous flow's final load
  // (measured: 13.9 N against 0.17 N) and a tenth of its own peak.
  EXPECT_GT(viscous.static_N, 5.0 * std::abs(low.window_mean_N));
  EXPECT_GT(viscous.static_N, 0.1 * viscous.peak_N);
}
