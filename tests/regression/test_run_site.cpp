// End-to-end runs of a tiny tank with one pier (data/tiny-tank.yaml) through driver::run_site and
// through the `pierflow` program: the invariants of a running simulation, the pier series, the
// run directory, thread-count independence, and the outcomes of an interrupted, an unstable and a
// rejected run.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>

#include "../unit/report_scratch_dir.hpp"
#include "pierflow/assess/assessment.hpp"
#include "pierflow/driver/run.hpp"
#include "pierflow/probe/snapshot_writer.hpp"
#include "pierflow/report/atomic_file.hpp"
#include "pierflow/report/csv.hpp"
#include "pierflow/report/grid.hpp"
#include "pierflow/report/json.hpp"
#include "pierflow/report/vtu_read.hpp"
#include "pierflow/rundir/layout.hpp"
#include "pierflow/scene/pier.hpp"
#include "pierflow/study/plan.hpp"

using namespace pierflow;
namespace fs = std::filesystem;

namespace {

const fs::path kSite = fs::path(PIERFLOW_SOURCE_DIR) / "tests/regression/data/tiny-tank.yaml";
constexpr double kDuration_s = 0.3;  // the front reaches the pier after about 0.19 s

// What the observer saw over a whole run.
struct Invariants {
  std::size_t fluid_initial = 0;
  std::size_t fluid_count_changes = 0;
  std::size_t fluid_in_pier = 0;
  std::size_t fluid_below_floor = 0;
};

struct CheckedRun {
  driver::RunOutcome outcome;
  Invariants seen;
};

driver::RunRequest request_for(const fs::path& out, int threads) {
  driver::RunRequest request;
  request.site_file = kSite;
  request.duration_s = kDuration_s;
  request.threads = threads;
  request.out_dir = out;
  return request;
}

CheckedRun run_checked(const fs::path& out, int threads) {
  const driver::PreparedRun prepared = driver::prepare_run(request_for(out, threads));
  CheckedRun run;
  run.seen.fluid_initial = prepared.scene.particles.count(sph::Kind::fluid);
  driver::RunControl control;
  control.observer = [&](const sph::Solver& solver) {
    const sph::ParticleStore& P = solver.particles();
    std::size_t fluid = 0;
    for (std::size_t i = 0; i < P.size(); ++i) {
      if (P.kind[i] != sph::Kind::fluid) continue;
      ++fluid;
      if (!(P.z[i] > prepared.scene.floor_z_m)) ++run.seen.fluid_below_floor;
      for (const scene::PierRegion& pier : prepared.scene.piers) {
        if (P.z[i] < pier.top_z_m &&
            scene::nearest_outline_point(pier.pier, P.x[i], P.y[i]).distance_m <= 0.0) {
          ++run.seen.fluid_in_pier;
        }
      }
    }
    if (fluid != run.seen.fluid_initial || solver.excluded_count() != 0) {
      ++run.seen.fluid_count_changes;
    }
  };
  run.outcome = driver::execute_run(prepared, control);
  return run;
}

// The runs are shared by the tests of the suite and made when first needed (ctest runs each
// test in its own process, so a test pays only for the runs it uses).
class TinyTank : public ::testing::Test {
 protected:
  static const CheckedRun& one() { return run(one_, "one-thread", 1); }
  static const CheckedRun& two() { return run(two_, "two-threads", 2); }
  static void TearDownTestSuite() {
    one_.reset();
    two_.reset();
    if (!root_.empty()) fs::remove_all(root_);
  }

 private:
  static const CheckedRun& run(std::unique_ptr<CheckedRun>& slot, const char* name, int threads) {
    if (root_.empty()) {
      root_ = fs::temp_directory_path() / ("pierflow-regression-" + std::to_string(::getpid()));
      fs::remove_all(root_);
    }
    if (!slot) slot = std::make_unique<CheckedRun>(run_checked(root_ / name, threads));
    return *slot;
  }
  static inline fs::path root_;
  static inline std::unique_ptr<CheckedRun> one_, two_;
};

}  // namespace

TEST_F(TinyTank, CompletesWithTheRequiredSummary) {
  ASSERT_EQ(one().outcome.status, driver::RunStatus::complete) << one().outcome.error;
  const fs::path dir = one().outcome.run_dir;
  const nlohmann::json summary = report::read_json_file(dir / "summary.json");
  for (const char* key : {"material", "run", "effects", "pass_times_s"}) {
    EXPECT_TRUE(summary.contains(key)) << key;
  }
  for (const char* key : {"density_kg_m3", "viscosity_Pa_s", "friction", "cohesion_Pa",
                          "extrapolated", "extrapolation_reason", "warnings"}) {
    EXPECT_TRUE(summary["material"].contains(key)) << key;
  }
  const nlohmann::json& run = summary["run"];
  for (const char* key : {"dx_m", "particles_fluid", "particles_boundary", "steps", "sim_time_s",
                          "wall_time_s", "threads", "complete"}) {
    EXPECT_TRUE(run.contains(key)) << key;
  }
  EXPECT_EQ(run["complete"], true);
  EXPECT_FALSE(run.contains("stopped"));
  EXPECT_EQ(run["threads"], 1);
  EXPECT_EQ(run["dx_m"], 0.02);
  EXPECT_EQ(run["steps"], one().outcome.steps);
  EXPECT_GE(run["sim_time_s"].get<double>(), kDuration_s);
  EXPECT_EQ(run["particles_fluid"], one().seen.fluid_initial);
  EXPECT_EQ(run["particles_excluded"], 0);
  ASSERT_TRUE(summary["effects"].is_array());
  ASSERT_FALSE(summary["effects"].empty());
  for (const auto& effect : summary["effects"]) {
    EXPECT_TRUE(effect.contains("name") && effect.contains("on") && effect.contains("reason"));
  }
  EXPECT_GT(summary["pass_times_s"]["total"].get<double>(), 0.0);

  // The run directory: the finished series, the input copied, the index and maps of every output.
  EXPECT_EQ(report::read_file(dir / "site.yaml"), report::read_file(kSite));
  EXPECT_TRUE(fs::exists(dir / "parameters.json"));
  EXPECT_TRUE(fs::exists(dir / "series.csv"));
  EXPECT_FALSE(fs::exists(dir / "series.csv.partial"));
  const std::size_t outputs = summary["outputs"]["snapshots"].get<std::size_t>();
  EXPECT_GE(outputs, 7u);  // t = 0, every 0.05 s, and the final state
  for (std::size_t k = 0; k < outputs; ++k) {
    EXPECT_TRUE(fs::exists(dir / rundir::snapshot_file(k))) << k;
    EXPECT_TRUE(fs::exists(dir / rundir::deposit_file(k))) << k;
    EXPECT_TRUE(fs::exists(dir / rundir::occupancy_file(k))) << k;
  }
  for (const auto& entry : fs::recursive_directory_iterator(dir)) {
    EXPECT_EQ(entry.path().filename().string().find(".tmp-"), std::string::npos) << entry.path();
  }
}

// Each snapshot holds the fluid and the pier; the walls and floor are in boundary.vtu, listed
// beside every snapshot as part 1 of the index, which the assessment's reader does not take for
// a snapshot. What the run wrote is what the plan estimated: the VTU files to the byte, the
// whole directory within 15 % (docs/running.md, "Disk").
TEST_F(TinyTank, WritesTheBoundaryOnceAndWhatThePlanEstimates) {
  ASSERT_EQ(one().outcome.status, driver::RunStatus::complete) << one().outcome.error;
  const fs::path dir = one().outcome.run_dir;
  const driver::PreparedRun prepared = driver::prepare_run(request_for(dir, 1));
  const nlohmann::json summary = report::read_json_file(dir / "summary.json");
  const std::size_t outputs = summary["outputs"]["snapshots"].get<std::size_t>();
  EXPECT_EQ(summary["outputs"]["snapshots_boundary"], "snapshots/boundary.vtu");
  const std::uint16_t pier_group = prepared.scene.piers.at(0).group;
  std::size_t pier_particles = 0;
  for (std::size_t i = 0; i < prepared.scene.particles.size(); ++i) {
    pier_particles += prepared.scene.particles.group[i] == pier_group;
  }
  const std::size_t fluid = prepared.scene.particles.count(sph::Kind::fluid);
  const std::size_t walls = prepared.scene.particles.size() - fluid - pier_particles;
  const report::VtuSnapshot last =
      report::read_vtu_file(dir / rundir::snapshot_file(outputs - 1), {"group"});
  EXPECT_EQ(last.points, fluid + pier_particles);
  for (const double g : last.point_data.at("group").values) {
    EXPECT_TRUE(g == 0.0 || g == pier_group) << g;
  }
  const fs::path boundary = dir / rundir::boundary_file();
  EXPECT_EQ(report::read_vtu_file(boundary, {}).points, walls);
  const assess::RunRecord record = assess::load_run(dir);
  ASSERT_EQ(record.snapshots.size(), outputs);
  for (std::size_t k = 0; k < outputs; ++k) {
    EXPECT_EQ(record.snapshots[k].file, dir / rundir::snapshot_file(k));
  }

  const sph::Solver solver(prepared.scene.settings, prepared.scene.particles);
  const study::DiskEstimate disk =
      study::plan_run(prepared.scene, solver, kDuration_s,
                      prepared.site.simulation.output_interval_s, std::nullopt)
          .disk;
  EXPECT_EQ(disk.snapshots, outputs);
  EXPECT_EQ(disk.snapshot_particles, fluid + pier_particles);
  EXPECT_EQ(disk.boundary_particles, walls);
  for (std::size_t k = 0; k < outputs; ++k) {
    EXPECT_EQ(fs::file_size(dir / rundir::snapshot_file(k)), disk.snapshot_bytes());
  }
  EXPECT_EQ(fs::file_size(boundary), disk.boundary_bytes());
  std::uintmax_t written = 0;
  for (const auto& e : fs::recursive_directory_iterator(dir)) {
    if (e.is_regular_file()) written += e.file_size();
  }
  const double estimated = static_cast<double>(disk.total_bytes());
  EXPECT_NEAR(estimated / static_cast<double>(written), 1.0, 0.15)
      << estimated << " bytes estimated, " << written << " written";
}

TEST_F(TinyTank, FluidIsConservedAndStaysOutOfPierAndFloor) {
  EXPECT_GT(one().seen.fluid_initial, 400u);
  EXPECT_EQ(one().seen.fluid_count_changes, 0u);
  EXPECT_EQ(one().seen.fluid_in_pier, 0u);
  EXPECT_EQ(one().seen.fluid_below_floor, 0u);
}

TEST_F(TinyTank, FinalDepositHoldsAllTheFluid) {
  const fs::path dir = one().outcome.run_dir;
  const nlohmann::json summary = report::read_json_file(dir / "summary.json");
  const std::size_t last = summary["outputs"]["snapshots"].get<std::size_t>() - 1;
  const report::PlanGrid deposit = report::read_plan_grid(dir / rundir::deposit_file(last));
  const report::PlanGrid occupancy = report::read_plan_grid(dir / rundir::occupancy_file(last));
  double volume_m3 = 0.0;
  std::size_t solid_cells = 0, wet_cells = 0;
  for (std::size_t c = 0; c < deposit.values.size(); ++c) {
    if (std::isnan(deposit.values[c])) {
      ++solid_cells;
      EXPECT_TRUE(std::isnan(occupancy.values[c]));
      continue;
    }
    volume_m3 += deposit.values[c] * deposit.cell_m * deposit.cell_m;
    wet_cells += occupancy.values[c] == 1.0;
  }
  const double dx = 0.02;
  EXPECT_NEAR(volume_m3, static_cast<double>(one().seen.fluid_initial) * dx * dx * dx, 1e-9);
  EXPECT_GT(solid_cells, 0u);  // the pier
  EXPECT_GT(wet_cells, 0u);
}

TEST_F(TinyTank, PierForceIsZeroBeforeTheFrontAndStreamwiseAfter) {
  const report::CsvSeries series = report::read_csv_series(one().outcome.run_dir / "series.csv");
  const auto t = series.column("t_s");
  const auto fx = series.column("Fx_N");
  const auto fz = series.column("Fz_N");
  const auto v = series.column("v_impact_m_s");
  ASSERT_GE(t.size(), 290u);  // 1000 Hz over 0.3 s
  // Arrival: the first sample with fluid within the kernel support of the pier.
  std::size_t arrival = 0;
  while (arrival < t.size() && std::isnan(v[arrival])) ++arrival;
  ASSERT_LT(arrival, t.size());
  EXPECT_GT(t[arrival], 0.1);  // 0.17 m of dry floor to cross
  for (std::size_t k = 0; k < arrival; ++k) {
    EXPECT_EQ(fx[k], 0.0) << t[k];
    EXPECT_EQ(fz[k], 0.0) << t[k];
  }
  double fx_max = 0.0, fx_mean_after = 0.0;
  std::size_t after = 0;
  for (std::size_t k = arrival; k < t.size(); ++k) {
    fx_max = std::max(fx_max, fx[k]);
    if (t[k] >= t[arrival] + 0.02) fx_mean_after += fx[k], ++after;
  }
  ASSERT_GT(after, 0u);
  fx_mean_after /= static_cast<double>(after);
  EXPECT_GT(fx_max, 1.0);         // N: a surge of ~1 m/s on a 0.06 m pier
  EXPECT_GT(fx_mean_after, 0.5);  // pushed downstream once the front has arrived
  // The impact face takes the surge; the whole pier's streamwise force along the approach
  // flow (+x) is Fx; nothing acts before the front arrives.
  const auto face = series.column("face_F_N");
  const auto net = series.column("F_N");
  const auto moment = series.column("M_N_m");
  double face_max = 0.0;
  for (std::size_t k = 0; k < t.size(); ++k) {
    EXPECT_EQ(net[k], fx[k]) << t[k];
    if (k < arrival) {
      EXPECT_EQ(face[k], 0.0) << t[k];
      EXPECT_EQ(moment[k], 0.0) << t[k];
    }
    face_max = std::max(face_max, face[k]);
  }
  EXPECT_GT(face_max, 1.0);  // N: the surge on the upstream half
}

TEST_F(TinyTank, SeriesIsIdenticalForOneAndTwoThreads) {
  ASSERT_EQ(two().outcome.status, driver::RunStatus::complete) << two().outcome.error;
  EXPECT_EQ(two().outcome.steps, one().outcome.steps);
  EXPECT_EQ(report::read_file(two().outcome.run_dir / "series.csv"),
            report::read_file(one().outcome.run_dir / "series.csv"));
  const nlohmann::json summary = report::read_json_file(two().outcome.run_dir / "summary.json");
  EXPECT_EQ(summary["run"]["threads"], 2);
}

TEST(RunSite, InterruptedRunKeepsWhatItWroteAndSaysSo) {
  report::test::ScratchDir scratch;
  const driver::PreparedRun prepared = driver::prepare_run(request_for(scratch / "run", 1));
  std::atomic<int> stop{0};
  driver::RunControl control;
  control.stop_signal = &stop;
  control.observer = [&](const sph::Solver& solver) {
    if (solver.steps() == 30) stop.store(2);
  };
  const driver::RunOutcome outcome = driver::execute_run(prepared, control);
  EXPECT_EQ(outcome.status, driver::RunStatus::interrupted);
  EXPECT_EQ(driver::exit_code(outcome.status), 130);
  EXPECT_EQ(outcome.steps, 30);
  const nlohmann::json summary = report::read_json_file(outcome.summary_path);
  EXPECT_EQ(summary["run"]["complete"], false);
  EXPECT_EQ(summary["run"]["stopped"], "interrupted");
  EXPECT_EQ(summary["run"]["steps"], 30);
  const report::CsvSeries series = report::read_csv_series(outcome.run_dir / "series.csv");
  EXPECT_GT(series.rows(), 5u);
  EXPECT_FALSE(fs::exists(outcome.run_dir / "series.csv.partial"));
  EXPECT_EQ(outcome.resume_command, driver::resume_command(outcome.run_dir));
}

// The resume command quotes a directory a shell would split or expand.
TEST(RunSite, ResumeCommandIsQuotedForTheShell) {
  EXPECT_EQ(driver::resume_command("runs/gully-a-quick"),
            "pierflow run --resume runs/gully-a-quick");
  EXPECT_EQ(driver::resume_command("runs/my site"), "pierflow run --resume 'runs/my site'");
  EXPECT_EQ(driver::resume_command("runs/it's"), "pierflow run --resume 'runs/it'\\''s'");
  EXPECT_EQ(driver::resume_command("runs/$HOME"), "pierflow run --resume 'runs/$HOME'");
}

TEST(RunSite, InstabilityStopsWithItsMessage) {
  report::test::ScratchDir scratch;
  driver::PreparedRun prepared = driver::prepare_run(request_for(scratch / "run", 1));
  // A health check no weakly compressible step can pass: the first density change fails it.
  prepared.scene.settings.max_density_deviation = 1e-12;
  const driver::RunOutcome outcome = driver::execute_run(prepared, {});
  EXPECT_EQ(outcome.status, driver::RunStatus::unstable);
  EXPECT_EQ(driver::exit_code(outcome.status), 3);
  EXPECT_NE(outcome.error.find("numerical instability"), std::string::npos) << outcome.error;
  // The run has no artificial viscosity, so the message says what damps a splash.
  ASSERT_EQ(prepared.scene.settings.artificial_viscosity_alpha, 0.0);
  EXPECT_NE(outcome.error.find("--artificial-viscosity 0.01"), std::string::npos) << outcome.error;
  const nlohmann::json summary = report::read_json_file(outcome.summary_path);
  EXPECT_EQ(summary["run"]["complete"], false);
  EXPECT_EQ(summary["run"]["stopped"], "instability");
  EXPECT_EQ(summary["run"]["error"], outcome.error);
}

namespace {

// Runs the program in `dir` with `arguments`, stdout and stderr to files there; returns the
// exit code.
int run_program(const std::string& arguments, const report::test::ScratchDir& dir) {
  const std::string command = "cd '" + dir.path().string() + "' && '" + PIERFLOW_BINARY + "' " +
                              arguments + " > stdout.txt 2> stderr.txt";
  const int status = std::system(command.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

}  // namespace

TEST(Program, BadSiteGivesItsDiagnosticsAndWritesNothing) {
  report::test::ScratchDir scratch;
  const fs::path bad = fs::path(PIERFLOW_SOURCE_DIR) / "tests/fixtures/sites/negative-size.yaml";
  const fs::path out = scratch / "run";
  EXPECT_EQ(run_program("run '" + bad.string() + "' --out '" + out.string() + "'", scratch), 2);
  const std::string err = report::read_file(scratch / "stderr.txt");
  EXPECT_NE(err.find("negative-size.yaml:7:17: piers[0].diameter_m: must be greater than 0"),
            std::string::npos)
      << err;
  EXPECT_FALSE(fs::exists(out));
}

// 0.1 s of the tiny tank: the run completes, but the front (about 0.19 s from the pier) has not
// reached it, so the pier is not assessed: said first, with why and the front's arrival; no load,
// risk level or recommendation; exit code 4.
TEST(Program, RunsASiteAndSaysWhereTheResultsAre) {
  report::test::ScratchDir scratch;
  const fs::path out = scratch / "run";
  EXPECT_EQ(run_program("run '" + kSite.string() + "' --duration 0.1 --threads 1 --out '" +
                            out.string() + "'",
                        scratch),
            4);
  const std::string text = report::read_file(scratch / "stdout.txt");
  EXPECT_NE(text.find("particles: "), std::string::npos) << text;
  EXPECT_NE(text.find("summary: " + (out / "summary.json").string()), std::string::npos) << text;
  EXPECT_NE(text.find("verdict:       NOT ASSESSED: the flow did not reach the pier"),
            std::string::npos)
      << text;
  EXPECT_NE(text.find("blockage risk: not assessed"), std::string::npos) << text;
  EXPECT_EQ(text.find("peak load:"), std::string::npos) << text;
  const nlohmann::json s = report::read_json_file(out / "summary.json");
  EXPECT_EQ(s["run"]["complete"], true);
  EXPECT_EQ(s["verdict"]["outcome"], "not assessed");
  EXPECT_TRUE(s["verdict"]["failing"].empty());
  EXPECT_TRUE(s["verdict"]["passing"].empty());
  EXPECT_EQ(s["reach"]["reached"], false);
  EXPECT_EQ(s["risk"]["blockage"], "not assessed");
  EXPECT_TRUE(s["recommendations"].empty());
  // the front still advanced: its arrival is estimated, after the end of the run
  ASSERT_TRUE(s["reach"]["estimated_arrival_s"].is_number()) << s["reach"];
  EXPECT_GT(s["reach"]["estimated_arrival_s"].get<double>(), 0.1);
  EXPECT_NE(s["verdict"]["why"].get<std::string>().find("would arrive at about t ="),
            std::string::npos);
  const std::string html = report::read_file(out / "report.html");
  EXPECT_NE(html.find("<h2>Verdict: not assessed</h2>"), std::string::npos);
  EXPECT_NE(report::read_file(out / "report.md").find("## Verdict: not assessed"),
            std::string::npos);
  const std::string err = report::read_file(scratch / "stderr.txt");
  EXPECT_NE(err.find("pierflow: not assessed: "), std::string::npos) << err;
  // Not a terminal: plain progress lines, the last one at the end of the run.
  EXPECT_NE(err.find("100.0 %"), std::string::npos);
  // The completed run is kept: refused without --force, nothing changed; replaced with it.
  const std::string summary = report::read_file(out / "summary.json");
  EXPECT_EQ(run_program("run '" + kSite.string() + "' --duration 0.02 --threads 1 --out '" +
                            out.string() + "'",
                        scratch),
            2);
  EXPECT_NE(report::read_file(scratch / "stderr.txt")
                .find(out.string() + ": holds a completed run; it is kept. --force replaces it"),
            std::string::npos)
      << report::read_file(scratch / "stderr.txt");
  EXPECT_EQ(report::read_file(out / "summary.json"), summary);
  EXPECT_EQ(run_program("run '" + kSite.string() + "' --duration 0.02 --threads 1 --force --out '" +
                            out.string() + "'",
                        scratch),
            4);
  EXPECT_EQ(report::read_json_file(out / "summary.json")["run"]["duration_s"], 0.02);
}

// --version: the version, the commit and its date; the same build in the run's files.
TEST(Program, PrintsItsVersionAndRecordsIt) {
  report::test::ScratchDir scratch;
  ASSERT_EQ(run_program("--version", scratch), 0);
  const std::string text = report::read_file(scratch / "stdout.txt");
  EXPECT_EQ(text.rfind("pierflow ", 0), 0u) << text;
  EXPECT_NE(text.find("\ncommit: "), std::string::npos) << text;
  const bool git = text.find("commit: unknown") == std::string::npos;
  if (git) {
    EXPECT_NE(text.find("\ndate: "), std::string::npos) << text;
  }
  const fs::path out = scratch / "run";
  run_program(
      "run '" + kSite.string() + "' --duration 0.002 --threads 1 --out '" + out.string() + "'",
      scratch);
  const nlohmann::json s = report::read_json_file(out / "summary.json");
  const nlohmann::json p = report::read_json_file(out / "parameters.json");
  const std::string commit = s["pierflow"]["commit"].get<std::string>();
  EXPECT_NE(text.find("commit: " + commit), std::string::npos) << text;
  EXPECT_EQ(p["pierflow"], s["pierflow"]);
  EXPECT_EQ(s["assessment"]["pierflow"], s["pierflow"]);
  EXPECT_NE(report::read_file(out / "report.html").find(commit.substr(0, 12)), std::string::npos);
  EXPECT_NE(report::read_file(out / "report.md").find(commit.substr(0, 12)), std::string::npos);
}

TEST(Program, BadOptionIsBadInput) {
  report::test::ScratchDir scratch;
  EXPECT_EQ(run_program("run '" + kSite.string() + "' --preset coarse", scratch), 2);
  EXPECT_EQ(run_program("run '" + kSite.string() + "' --dx -1", scratch), 2);
  EXPECT_EQ(scratch.entries(), (std::vector<std::string>{"stderr.txt", "stdout.txt"}));
}

// A value out of its range is named with the value given and the range in plain figures.
TEST(Program, OptionOutOfRangeSaysWhatIsAccepted) {
  report::test::ScratchDir scratch;
  const auto stderr_of = [&](const std::string& command, const std::string& options) {
    EXPECT_EQ(run_program(command + " '" + kSite.string() + "' " + options, scratch), 2)
        << command << " " << options;
    return report::read_file(scratch / "stderr.txt");
  };
  std::string err = stderr_of("run", "--dx -1");
  EXPECT_NE(err.find("--dx: must be greater than 0 (got -1)"), std::string::npos) << err;
  EXPECT_EQ(err.find("17976931348623157"), std::string::npos) << err;
  err = stderr_of("run", "--threads 0");
  EXPECT_NE(err.find("--threads: must be greater than 0 (got 0)"), std::string::npos) << err;
  err = stderr_of("run", "--artificial-viscosity 2");
  EXPECT_NE(err.find("must be in [0, 1] (got 2)"), std::string::npos) << err;
  err = stderr_of("plan", "--duration abc");
  EXPECT_NE(err.find("--duration: not a number: 'abc'"), std::string::npos) << err;
  err = stderr_of("study", "--dx 0.1,0 --out study");
  EXPECT_NE(err.find("must be greater than 0 (got 0)"), std::string::npos) << err;
}

// --help names the default run directory of a preset and of an explicit spacing.
TEST(Program, HelpNamesTheDefaultRunDirectory) {
  report::test::ScratchDir scratch;
  ASSERT_EQ(run_program("run --help", scratch), 0);
  const std::string text = report::read_file(scratch / "stdout.txt");
  EXPECT_NE(text.find("runs/<site name>-<preset>"), std::string::npos) << text;
  EXPECT_NE(text.find("runs/<site name>-dx<dx>"), std::string::npos) << text;
}
