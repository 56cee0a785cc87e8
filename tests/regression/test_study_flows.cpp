// The study's low-viscous and viscous flumes (sites/flume-case1.yaml, sites/flume-case4.yaml) at
// the quick preset, 10 s each, through driver::prepare_run and driver::execute_run: the viscous
// debris comes to rest against the pier and loads it far more than the low-viscous debris, which
// mostly runs past (docs/assessment.md, the four flows); the viscous deposit passes the settle
// test firmly enough that rounding cannot change the verdict; and the viscous figures do not
// hang on the regularisation cap (docs/accuracy.md, "The regularisation cap").
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "pierflow/driver/run.hpp"
#include "pierflow/report/atomic_file.hpp"

using namespace pierflow;
namespace fs = std::filesystem;

namespace {

struct Loads {
  double eta_max_Pa_s = 0.0;  // the cap the run had
  double dx_m = 0.0;          // its particle spacing
  double deposit_m = 0.0;     // the final deposit at the pier
  double peak_N = 0.0;
  double window_mean_N = 0.0;  // the face load over the final window, settled or not
  bool settled = false;
  double static_N = 0.0;
  double settle_margin = 0.0;
};

Loads run_quick(const std::string& site, const fs::path& root,
                std::optional<double> eta_max_Pa_s = std::nullopt) {
  driver::RunRequest request;
  request.site_file = fs::path(PIERFLOW_SOURCE_DIR) / "sites" / (site + ".yaml");
  request.preset = site::Preset::quick;
  request.eta_max_Pa_s = eta_max_Pa_s;
  request.out_dir = root / (eta_max_Pa_s ? site + "-capped" : site);
  const driver::RunOutcome outcome = driver::execute_run(driver::prepare_run(request), {});
  EXPECT_EQ(outcome.status, driver::RunStatus::complete) << site << ": " << outcome.error;
  const nlohmann::json summary =
      nlohmann::json::parse(report::read_file(*request.out_dir / "summary.json"));
  const nlohmann::json& L = summary.at("loads");
  Loads out;
  out.eta_max_Pa_s = nlohmann::json::parse(report::read_file(*request.out_dir / "parameters.json"))
                         .at("solver")
                         .at("eta_max_Pa_s")
                         .get<double>();
  out.dx_m = summary.at("run").at("dx_m").get<double>();
  out.deposit_m = summary.at("deposit").at("depth_at_pier_m").get<double>();
  out.peak_N = L.at("peak_N").get<double>();
  out.window_mean_N = L.at("static_window").at("mean_N").get<double>();
  out.settled = L.at("settled").get<bool>();
  if (out.settled) out.static_N = L.at("static_N").get<double>();
  if (!L.at("settle_margin").is_null()) out.settle_margin = L.at("settle_margin").get<double>();
  std::printf(
      "%s at the quick preset, cap %.6g Pa s: peak %.4g N, final-window face load %.4g N, %s, "
      "settle margin %.3g, deposit at the pier %.3g m\n",
      site.c_str(), out.eta_max_Pa_s, out.peak_N, out.window_mean_N,
      out.settled ? "settled" : "not settled", out.settle_margin, out.deposit_m);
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

TEST(StudyFlows, TheViscousFiguresDoNotHangOnTheRegularisationCap) {
  const fs::path root =
      fs::temp_directory_path() / ("pierflow-study-cap-" + std::to_string(::getpid()));
  fs::remove_all(root);
  const Loads scene = run_quick("flume-case4", root);
  const Loads stiffer = run_quick("flume-case4", root, 10.0 * scene.eta_max_Pa_s);
  fs::remove_all(root);

  // Ten times the default cap changes the peak and the static load on the impact face by less
  // than 5 % (measured: +0.35 % and -4.2 %) ...
  ASSERT_TRUE(scene.settled);
  ASSERT_TRUE(stiffer.settled);
  EXPECT_NEAR(stiffer.peak_N, scene.peak_N, 0.05 * scene.peak_N);
  EXPECT_NEAR(stiffer.static_N, scene.static_N, 0.05 * scene.static_N);
  // ... and the deposit at the pier by 5 % or one particle, whichever is more: one particle in a
  // deposit cell (2 dx square) is dx^3 / (2 dx)^2 = dx / 4 of equivalent thickness, 0.01 m at
  // the quick preset's 0.04 m, an eighth of the 0.08 m deposit (measured: 0.08 -> 0.09 m).
  const double one_particle_m = scene.dx_m / 4.0;
  EXPECT_NEAR(stiffer.deposit_m, scene.deposit_m,
              std::max(0.05 * scene.deposit_m, one_particle_m) * (1.0 + 1e-9));
}
