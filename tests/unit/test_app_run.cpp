// The run of one site without a long simulation: command-line overrides, run-directory naming
// and handling, exit codes and durations as printed.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <csignal>
#include <filesystem>
#include <limits>
#include <sstream>
#include <thread>

#include "pierflow/driver/assess_dir.hpp"
#include "pierflow/driver/batch.hpp"
#include "pierflow/driver/progress.hpp"
#include "pierflow/driver/run.hpp"
#include "pierflow/report/atomic_file.hpp"
#include "pierflow/report/json.hpp"
#include "pierflow/rundir/run_dir.hpp"
#include "pierflow/rundir/run_dir_lock.hpp"
#include "report_scratch_dir.hpp"

#include <nlohmann/json.hpp>

using namespace pierflow;
namespace fs = std::filesystem;
using report::test::ScratchDir;

namespace {

const fs::path kSite = fs::path(PIERFLOW_SOURCE_DIR) / "tests/regression/data/tiny-tank.yaml";

driver::RunRequest tiny_tank() {
  driver::RunRequest request;
  request.site_file = kSite;
  return request;
}

// The tiny tank prepared for 0.002 s into `dir`, and run there once (complete, and not
// assessed: the flow is far from the pier). The run returned replaces a completed run when
// `force` is given.
driver::PreparedRun completed_short_run(const fs::path& dir, bool force = true) {
  driver::RunRequest request = tiny_tank();
  request.out_dir = dir;
  request.duration_s = 0.002;
  driver::PreparedRun run = driver::prepare_run(request);
  const driver::RunOutcome first = driver::execute_run(run, {});
  EXPECT_EQ(first.status, driver::RunStatus::complete);
  EXPECT_EQ(first.verdict, assess::Outcome::not_assessed);
  run.request.force = force;
  return run;
}

// The tiny tank as a site of another name, written to dir/<name>.yaml.
fs::path tiny_tank_named(const fs::path& dir, const std::string& name) {
  std::string text = report::read_file(kSite);
  text.replace(text.find("name: tiny-tank"), 15, "name: " + name);
  report::write_file_atomic(dir / (name + ".yaml"), text);
  return dir / (name + ".yaml");
}

}  // namespace

// The mapping that produced the material is named in the run's files and its report.
TEST(AppRun, TheMaterialMappingIsRecordedAndReported) {
  ScratchDir dir;
  std::string site = report::read_file(kSite);
  const std::string debris =
      "  unit_weight_kN_m3: 14.1264   # kN/m^3; 1440 kg/m^3, the study's case #2\n";
  ASSERT_NE(site.find(debris), std::string::npos);
  site.replace(site.find(debris), debris.size(),
               "  unit_weight_kN_m3: 14.1264\n  mapping: obrien-julien\n  sediment: glenwood-1\n");
  report::write_file_atomic(dir / "mud.yaml", site);
  driver::RunRequest request = tiny_tank();
  request.site_file = dir / "mud.yaml";
  request.out_dir = dir / "run";
  request.duration_s = 0.002;
  std::ostringstream out;
  driver::RunControl control;
  control.out = &out;
  ASSERT_EQ(driver::run_site(request, control).status, driver::RunStatus::complete);
  EXPECT_NE(
      out.str().find("\nmapping: O'Brien & Julien (1988), sediment glenwood-1 at Cv = 0.267"),
      std::string::npos)
      << out.str();
  const nlohmann::json m = report::read_json_file(dir / "run" / "parameters.json")["material"];
  EXPECT_EQ(m["mapping"], "obrien-julien");
  EXPECT_EQ(m["sediment"], "glenwood-1");
  EXPECT_NEAR(m["concentration"].get<double>(), 0.267, 0.001);
  EXPECT_EQ(m["friction"], 0.0);
  EXPECT_NE(report::read_file(dir / "run" / "report.md")
                .find("O'Brien & Julien (1988), sediment glenwood-1"),
            std::string::npos);
  // and the report says that its figures are those of one spacing
  EXPECT_NE(report::read_file(dir / "run" / "report.md")
                .find("Every simulated figure is that of this run's spacing, dx = 0.02 m"),
            std::string::npos);
  // The study's table, named so, for the fixture as it is.
  completed_short_run(dir / "plain");
  EXPECT_EQ(report::read_json_file(dir / "plain" / "parameters.json")["material"]["mapping"],
            "study-table");
}

// `pierflow assess` shows its stages on a terminal (here a stream standing for one).
TEST(AppRun, AssessShowsItsStages) {
  ScratchDir dir;
  completed_short_run(dir.path());
  std::ostringstream terminal, out;
  driver::StageProgress progress(&terminal);
  EXPECT_EQ(driver::run_assess(dir.path(), {}, out, &progress), driver::kExitNotAssessed);
  const std::string shown = terminal.str();
  for (const char* stage : {"reading the series, snapshots and deposit maps",
                            "loads, vacuum zone, deposit and rules", "writing the reports"}) {
    EXPECT_NE(shown.find("assessing " + dir.path().string() + ": " + stage), std::string::npos)
        << stage << "\n" << shown;
  }
  EXPECT_NE(out.str().find("verdict:"), std::string::npos);
}

TEST(AppRun, ExitCodes) {
  EXPECT_EQ(driver::exit_code(driver::RunStatus::complete), 0);
  EXPECT_EQ(driver::exit_code(driver::RunStatus::failed), 1);
  EXPECT_EQ(driver::exit_code(driver::RunStatus::unstable), 3);
  EXPECT_EQ(driver::exit_code(driver::RunStatus::interrupted), 130);
  EXPECT_EQ(driver::kExitBadInput, 2);
  // A completed run is judged by its verdict: not assessed is a code of its own.
  driver::RunOutcome o;
  o.status = driver::RunStatus::complete;
  EXPECT_EQ(driver::exit_code(o), 0);  // a scene without piers
  for (const auto outcome : {assess::Outcome::pass, assess::Outcome::fail}) {
    o.verdict = outcome;
    EXPECT_EQ(driver::exit_code(o), 0);
  }
  o.verdict = assess::Outcome::not_assessed;
  EXPECT_EQ(driver::exit_code(o), 4);
  EXPECT_EQ(driver::kExitNotAssessed, 4);
  o.status = driver::RunStatus::interrupted;
  EXPECT_EQ(driver::exit_code(o), 130);
}

TEST(AppRun, FormatsDurations) {
  EXPECT_EQ(driver::format_duration(38.4), "38s");
  EXPECT_EQ(driver::format_duration(252.0), "4m12s");
  EXPECT_EQ(driver::format_duration(3720.0), "1h02m");
  EXPECT_EQ(driver::format_duration(std::numeric_limits<double>::quiet_NaN()), "?");
}

TEST(AppRun, ProgressCountsThisSessionOnly) {
  const driver::PreparedRun run = driver::prepare_run(tiny_tank());
  sph::Solver solver(run.scene.settings, run.scene.particles);
  for (int k = 0; k < 5; ++k) solver.step();
  // a session that starts here (as a resumed run does) has simulated nothing yet: no ETA, and
  // no rate from the earlier steps
  std::ostringstream out;
  driver::ProgressReporter progress(&out, driver::ProgressStyle::lines, 0.3, solver.time(),
                                 solver.steps());
  progress.finish(solver);
  EXPECT_NE(out.str().find("step 5 "), std::string::npos) << out.str();
  EXPECT_NE(out.str().find("ETA ?  0 particle-steps/s"), std::string::npos) << out.str();
}

// The stages before the first step show on a terminal: a line refreshed in place, ended with the
// task's time, or wiped when the task took less than a second; nothing without a terminal.
TEST(AppRun, StageProgressShowsLongTasksOnly) {
  std::ostringstream out;
  {
    driver::StageProgress stages(&out);
    stages.begin("building the scene");
    stages.stage("piers");
    stages.end();
  }
  EXPECT_NE(out.str().find("\rbuilding the scene: piers ... (0s)"), std::string::npos) << out.str();
  EXPECT_EQ(out.str().find("done in"), std::string::npos) << out.str();
  EXPECT_TRUE(out.str().ends_with("\r\x1b[K")) << out.str();  // wiped
  out.str("");
  {
    driver::StageProgress stages(&out);
    stages.begin("setting up the solver");
    std::this_thread::sleep_for(std::chrono::milliseconds(1100));
    stages.end();
    stages.begin("a task an error ends");
  }
  EXPECT_NE(out.str().find("\rsetting up the solver: done in 1s\x1b[K\n"), std::string::npos)
      << out.str();
  EXPECT_TRUE(out.str().ends_with("a task an error ends ...\x1b[K\r\x1b[K")) << out.str();
  driver::StageProgress silent(nullptr);
  silent.begin("nothing");
  silent.stage("at all");
  silent.end();
}

TEST(AppRun, SiteSpacingNamesTheRunDirectory) {
  const driver::PreparedRun run = driver::prepare_run(tiny_tank());
  EXPECT_EQ(run.resolution_label, "dx0.02");
  EXPECT_EQ(run.run_dir, fs::path("runs") / "tiny-tank-dx0.02");
  EXPECT_EQ(run.scene.settings.dx_m, 0.02);
  EXPECT_EQ(run.site.simulation.duration_s, 0.4);
  EXPECT_EQ(run.site_text, report::read_file(kSite));
}

TEST(AppRun, PresetThenSpacingOverrideTheSite) {
  driver::RunRequest request = tiny_tank();
  request.preset = site::Preset::standard;
  const driver::PreparedRun preset = driver::prepare_run(request);
  EXPECT_EQ(preset.resolution_label, "standard");
  EXPECT_EQ(preset.run_dir, fs::path("runs") / "tiny-tank-standard");
  EXPECT_TRUE(preset.site.simulation.dx_from_preset);

  request.dx_m = 0.015;
  request.duration_s = 0.02;
  request.out_dir = "elsewhere";
  const driver::PreparedRun spacing = driver::prepare_run(request);
  EXPECT_EQ(spacing.resolution_label, "dx0.015");
  EXPECT_EQ(spacing.scene.settings.dx_m, 0.015);
  EXPECT_EQ(spacing.run_dir, fs::path("elsewhere"));
  EXPECT_EQ(spacing.site.simulation.duration_s, 0.02);
  // The output interval never exceeds the duration.
  EXPECT_EQ(spacing.site.simulation.output_interval_s, 0.02);
}

// The resolution guard applies to a spacing from the command line: the tiny tank's 0.06 m pier
// needs 3 spacings (h_over_dx = 1.3), so 0.02 m is the largest spacing accepted.
TEST(AppRun, RefusesASpacingTooCoarseForThePier) {
  driver::RunRequest request = tiny_tank();
  request.dx_m = 0.025;
  try {
    driver::prepare_run(request);
    ADD_FAILURE() << "dx = 0.025 m accepted";
  } catch (const driver::InputError& e) {
    EXPECT_EQ(std::string(e.what()),
              "--dx 0.025: the spacing is too coarse for site tiny-tank:\n"
              "  piers[0]: the pier diameter 0.06 m spans only 2.4 particle spacings; at least 3 "
              "are needed\n"
              "the largest spacing accepted is 0.02 m");
  }
  request.dx_m = 0.02;
  EXPECT_NO_THROW(driver::prepare_run(request));

  request = tiny_tank();
  request.preset = site::Preset::quick;
  try {
    driver::prepare_run(request);
    ADD_FAILURE() << "preset quick accepted";
  } catch (const driver::InputError& e) {
    const std::string text = e.what();
    EXPECT_EQ(text.rfind("--preset quick (dx = 0.04 m): the spacing is too coarse", 0), 0) << text;
    // The column height 0.15 m needs 2 h/dx + 1 = 3.6 layers: 10.4 spacings of 0.04 m would do.
    EXPECT_NE(text.find("piers[0]: the pier diameter 0.06 m spans only 1.5"), std::string::npos);
    EXPECT_EQ(text.find("column_height"), std::string::npos) << text;
  }
  // A spacing so fine that the particle limit is passed.
  request = tiny_tank();
  request.dx_m = 0.0005;
  EXPECT_THROW(driver::prepare_run(request), driver::InputError);
}

TEST(AppRun, RejectsBadOptions) {
  for (double dx : {-1.0, 0.0, std::numeric_limits<double>::quiet_NaN(), 11.0}) {
    driver::RunRequest request = tiny_tank();
    request.dx_m = dx;
    EXPECT_THROW(driver::prepare_run(request), driver::InputError) << dx;
  }
  driver::RunRequest request = tiny_tank();
  request.duration_s = 0.0;
  EXPECT_THROW(driver::prepare_run(request), driver::InputError);
  request = tiny_tank();
  request.site_file = fs::path(PIERFLOW_SOURCE_DIR) / "tests/fixtures/sites/negative-size.yaml";
  EXPECT_THROW(driver::prepare_run(request), site::SiteError);
}

// --closure and --artificial-viscosity go onto the site's simulation settings and win over its
// keys; the scene's reasons then name the site's settings, and parameters.json records them.
TEST(AppRun, EffectOverridesWinOverTheSiteKeys) {
  ScratchDir dir;
  const fs::path site_file = dir / "keys.yaml";
  report::write_file_atomic(site_file, report::read_file(kSite) +
                                           "  turbulence_closure: off\n"
                                           "  artificial_viscosity_alpha: 0\n");
  auto effect = [](const driver::PreparedRun& run, const std::string& name) {
    for (const scene::EffectDecision& e : run.scene.effects)
      if (e.name == name) return e;
    ADD_FAILURE() << "no decision " << name;
    return scene::EffectDecision{};
  };
  driver::RunRequest request = tiny_tank();
  request.site_file = site_file;
  const driver::PreparedRun keys = driver::prepare_run(request);
  EXPECT_EQ(keys.site.simulation.turbulence_closure, site::TurbulenceClosure::off);
  EXPECT_EQ(keys.scene.settings.smagorinsky_cs, 0.0);
  EXPECT_EQ(keys.scene.settings.artificial_viscosity_alpha, 0.0);
  EXPECT_EQ(effect(keys, "turbulence_closure").reason.rfind("requested off", 0), 0u);
  EXPECT_EQ(effect(keys, "artificial_viscosity").reason.rfind("explicitly off", 0), 0u);

  request.closure = site::TurbulenceClosure::on;
  request.artificial_viscosity_alpha = 0.05;
  request.out_dir = dir / "run";
  request.duration_s = 0.002;
  const driver::PreparedRun overridden = driver::prepare_run(request);
  EXPECT_EQ(overridden.site.simulation.turbulence_closure, site::TurbulenceClosure::on);
  EXPECT_EQ(overridden.site.simulation.artificial_viscosity_alpha, 0.05);
  EXPECT_EQ(overridden.scene.settings.smagorinsky_cs, scene::kSmagorinskyConstant);
  EXPECT_EQ(overridden.scene.settings.artificial_viscosity_alpha, 0.05);
  const std::string closure = effect(overridden, "turbulence_closure").reason;
  EXPECT_EQ(closure.rfind("requested on by the site's simulation.turbulence_closure (site file or "
                          "command line)",
                          0),
            0u)
      << closure;
  EXPECT_TRUE(effect(overridden, "artificial_viscosity").on);

  // auto from the command line undoes the site's off: the tiny tank's estimate decides.
  request.closure = site::TurbulenceClosure::automatic;
  const driver::PreparedRun automatic = driver::prepare_run(request);
  EXPECT_EQ(effect(automatic, "turbulence_closure").reason.rfind("auto: ", 0), 0u);
  EXPECT_EQ(automatic.scene.settings.smagorinsky_cs > 0.0,
            automatic.scene.regime.reynolds > scene::kLowerCriticalReynolds);

  ASSERT_EQ(driver::execute_run(overridden, {}).status, driver::RunStatus::complete);
  const nlohmann::json parameters = report::read_json_file(overridden.run_dir / "parameters.json");
  EXPECT_EQ(parameters["site"]["simulation"]["turbulence_closure"], "on");
  EXPECT_EQ(parameters["site"]["simulation"]["artificial_viscosity_alpha"], 0.05);
  const nlohmann::json summary = report::read_json_file(overridden.run_dir / "summary.json");
  bool listed = false;
  for (const nlohmann::json& e : summary["effects"]) {
    if (e["name"] != "turbulence_closure") continue;
    listed = true;
    EXPECT_EQ(e["on"], true);
    EXPECT_EQ(e["reason"].get<std::string>().rfind("requested on", 0), 0u);
  }
  EXPECT_TRUE(listed);
}

TEST(AppRun, RejectsBadEffectOverrides) {
  for (double alpha : {-0.1, 1.5, std::numeric_limits<double>::quiet_NaN()}) {
    driver::RunRequest request = tiny_tank();
    request.artificial_viscosity_alpha = alpha;
    EXPECT_THROW(driver::prepare_run(request), driver::InputError) << alpha;
  }
  EXPECT_EQ(driver::parse_closure("off", "--closure"), site::TurbulenceClosure::off);
  EXPECT_EQ(driver::parse_closure("auto", "--closure"), site::TurbulenceClosure::automatic);
  try {
    driver::parse_closure("sometimes", "--closure");
    ADD_FAILURE() << "accepted";
  } catch (const driver::InputError& e) {
    EXPECT_EQ(std::string(e.what()), "--closure: unknown value 'sometimes'; use auto, on, off");
  }
}

TEST(AppRun, RefusesADirectoryThatIsNotARun) {
  ScratchDir dir;
  report::write_file_atomic(dir / "notes.txt", "mine\n");
  driver::RunRequest request = tiny_tank();
  request.out_dir = dir.path();
  const driver::PreparedRun run = driver::prepare_run(request);
  EXPECT_THROW(driver::execute_run(run, {}), driver::InputError);
  EXPECT_EQ(dir.entries(), std::vector<std::string>{"notes.txt"});
}

TEST(AppRun, ReplacesThePreviousRunOnly) {
  ScratchDir dir;
  const driver::PreparedRun run = completed_short_run(dir.path());
  report::write_file_atomic(dir / "snapshots/snapshot_00099.vtu", "stale");
  report::write_file_atomic(dir / "notes.txt", "mine\n");
  const driver::RunOutcome again = driver::execute_run(run, {});
  ASSERT_EQ(again.status, driver::RunStatus::complete);
  EXPECT_FALSE(fs::exists(dir / "snapshots/snapshot_00099.vtu"));
  EXPECT_TRUE(fs::exists(dir / "notes.txt"));
  EXPECT_EQ(report::read_json_file(again.summary_path)["run"]["complete"], true);
}

// A completed run is kept unless --force is given: refused with the directory named, nothing
// changed; with --force it is replaced. A run that did not complete is replaced without it.
TEST(AppRun, RefusesToReplaceACompletedRunWithoutForce) {
  ScratchDir dir;
  const driver::PreparedRun run = completed_short_run(dir.path(), false);
  const std::string summary = report::read_file(dir / "summary.json");
  const std::string series = report::read_file(dir / "series.csv");
  try {
    driver::execute_run(run, {});
    ADD_FAILURE() << "replaced a completed run without --force";
  } catch (const driver::InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(dir.path().string() + ": holds a completed run"), std::string::npos)
        << what;
    EXPECT_NE(what.find("--force replaces it"), std::string::npos) << what;
  }
  EXPECT_EQ(report::read_file(dir / "summary.json"), summary);
  EXPECT_EQ(report::read_file(dir / "series.csv"), series);
  EXPECT_TRUE(fs::exists(dir / "report.html"));
  EXPECT_TRUE(rundir::holds_completed_run(dir.path()));
  driver::PreparedRun forced = run;
  forced.request.force = true;
  EXPECT_EQ(driver::execute_run(forced, {}).status, driver::RunStatus::complete);
  // An interrupted run is no completed one: replaced without --force.
  std::atomic<int> stop{SIGINT};
  driver::RunControl control;
  control.stop_signal = &stop;
  EXPECT_EQ(driver::execute_run(forced, control).status, driver::RunStatus::interrupted);
  EXPECT_FALSE(rundir::holds_completed_run(dir.path()));
  EXPECT_EQ(driver::execute_run(run, {}).status, driver::RunStatus::complete);
}

// A replacement stopped part way (here: a file of the run that cannot be removed) leaves no run
// that reads as complete: the earlier summary is rewritten before anything is removed.
TEST(AppRun, AReplacementStoppedPartWayLeavesNoCompleteRun) {
  ScratchDir dir;
  const driver::PreparedRun run = completed_short_run(dir.path());
  fs::remove(dir / "site.yaml");
  fs::create_directories(dir / "site.yaml");
  report::write_file_atomic(dir / "site.yaml" / "in-the-way", "a directory that stays\n");
  EXPECT_THROW(driver::execute_run(run, {}), driver::InputError);
  EXPECT_FALSE(rundir::holds_completed_run(dir.path()));
  const nlohmann::json s = report::read_json_file(dir / "summary.json");
  EXPECT_EQ(s["run"]["complete"], false);
  EXPECT_EQ(s["run"]["stopped"], "replaced");
  EXPECT_FALSE(s.contains("verdict"));
  EXPECT_FALSE(fs::exists(dir / "report.html"));
}

TEST(AppBatch, RefusesSitesThatShareARunDirectoryInEveryShard) {
  ScratchDir dir;
  fs::create_directories(dir / "north");
  fs::copy_file(kSite, dir / "tiny.yaml");
  fs::copy_file(kSite, dir / "north" / "tiny.yaml");  // the same site.name, tiny-tank
  for (const char* shard : {"", "1/2", "2/2"}) {
    driver::BatchRequest request;
    request.sites = {dir / "tiny.yaml", dir / "north" / "tiny.yaml"};
    request.out_dir = dir / "out";
    if (*shard) request.shard = driver::parse_shard(shard);
    std::ostringstream out, err;
    EXPECT_EQ(driver::run_batch(request, out, err, nullptr), driver::kExitBadInput) << shard;
    EXPECT_NE(err.str().find("site.name 'tiny-tank' gives the run directory"), std::string::npos)
        << err.str();
    EXPECT_NE(err.str().find((dir / "north" / "tiny.yaml").string()), std::string::npos);
    EXPECT_FALSE(fs::exists(dir / "out" / "tiny-tank-dx0.02")) << shard;
  }
}

// Each site's lines on standard output name it and say how it ended.
TEST(AppBatch, NamesEachSiteAndItsOutcome) {
  ScratchDir dir;
  fs::copy_file(kSite, dir / "tiny.yaml");
  report::write_file_atomic(dir / "broken.yaml", "site: [\n");
  driver::BatchRequest request;
  request.sites = {dir / "tiny.yaml", dir / "broken.yaml"};
  request.out_dir = dir / "out";
  request.overrides.duration_s = 0.25;  // the front reaches the pier at about 0.19 s
  request.overrides.threads = 1;
  std::ostringstream out, err;
  EXPECT_EQ(driver::run_batch(request, out, err, nullptr), driver::kExitBadInput);
  std::string text = out.str();
  EXPECT_NE(text.find("== tiny-tank (" + (dir / "tiny.yaml").string() + ") -> "), std::string::npos)
      << text;
  const std::string tiny = (dir / "tiny.yaml").string() + " (tiny-tank)";
  EXPECT_NE(text.find("\n   " + tiny + ": complete, verdict "), std::string::npos) << text;
  EXPECT_NE(text.find(", peak load "), std::string::npos) << text;
  EXPECT_NE(text.find(" N on the impact face, blockage "), std::string::npos) << text;
  EXPECT_NE(text.find("\n   " + (dir / "broken.yaml").string() +
                      ": failed (exit code 2): bad site file\n"),
            std::string::npos)
      << text;
  // The index names both rows the same way, and the broken site's error (several lines: the
  // diagnostics) stays in its row: every table line has the table's ten cells.
  const std::string index = report::read_file(dir / "out" / "index.md");
  EXPECT_NE(index.find("\n| " + tiny + " | complete |"), std::string::npos) << index;
  EXPECT_NE(index.find("\n| " + (dir / "broken.yaml").string() + " | failed: bad site file<br>" +
                       (dir / "broken.yaml").string() + ":"),
            std::string::npos)
      << index;
  std::istringstream lines(index);
  int rows = 0;
  for (std::string line; std::getline(lines, line);) {
    if (line.empty() || line[0] != '|') continue;
    int bars = 0;
    for (std::size_t i = 0; i < line.size(); ++i) {
      bars += line[i] == '|' && (i == 0 || line[i - 1] != '\\');
    }
    EXPECT_EQ(bars, 11) << line;
    ++rows;
  }
  EXPECT_EQ(rows, 4);  // header, rule, two sites
  // A flow that has not reached the pier by the end: not assessed, and why.
  request.sites = {dir / "tiny.yaml"};
  request.out_dir = dir / "short";
  request.overrides.duration_s = 0.002;
  out.str("");
  EXPECT_EQ(driver::run_batch(request, out, err, nullptr), driver::kExitNotAssessed);
  text = out.str();
  EXPECT_NE(text.find("\n   " + tiny + ": not assessed (exit code 4): "), std::string::npos)
      << text;
}

// A batch stopped part way is continued by `batch --resume DIR`: a site completed before is kept
// as it is, a stopped run resumes from its checkpoint, a site not yet run is run; the index then
// lists all of them.
TEST(AppBatch, ResumeContinuesWhereTheBatchStopped) {
  ScratchDir dir;
  const auto named = [&](const std::string& name) { return tiny_tank_named(dir.path(), name); };
  driver::BatchRequest request;
  request.sites = {named("kept"), named("stopped"), named("fresh")};
  request.out_dir = dir / "out";
  request.overrides.duration_s = 0.01;
  request.overrides.threads = 1;
  std::ostringstream out, err;
  const std::atomic<int> stop{SIGINT};  // before the first site: every site not run
  EXPECT_EQ(driver::run_batch(request, out, err, &stop), driver::kExitInterrupted);
  EXPECT_NE(err.str().find("to resume the batch: pierflow batch --resume " +
                           (dir / "out").string()),
            std::string::npos)
      << err.str();
  ASSERT_TRUE(fs::exists(dir / "out" / "batch.json"));
  // As if the batch had run the first site and stopped in the second.
  driver::RunRequest one = request.overrides;
  one.site_file = dir / "kept.yaml";
  one.out_dir = dir / "out" / "kept-dx0.02";
  ASSERT_EQ(driver::run_site(one, {}).status, driver::RunStatus::complete);
  const std::string kept_summary = report::read_file(dir / "out" / "kept-dx0.02" / "summary.json");
  one.site_file = dir / "stopped.yaml";
  one.out_dir = dir / "out" / "stopped-dx0.02";
  std::atomic<int> halt{0};
  driver::RunControl control;
  control.stop_signal = &halt;
  control.observer = [&](const sph::Solver& solver) {
    if (solver.steps() == 5) halt.store(SIGINT);
  };
  ASSERT_EQ(driver::execute_run(driver::prepare_run(one), control).status,
            driver::RunStatus::interrupted);

  const int threads = 1;
  const driver::BatchRequest again = driver::resume_batch(dir / "out", std::nullopt, threads);
  EXPECT_TRUE(again.resume);
  EXPECT_EQ(again.sites.size(), 3u);
  std::ostringstream out2, err2;
  EXPECT_EQ(driver::run_batch(again, out2, err2, nullptr), driver::kExitNotAssessed)
      << err2.str();  // 0.01 s: complete, the flow not at the pier
  const std::string text = out2.str();
  EXPECT_NE(text.find("kept-dx0.02: completed before, kept"), std::string::npos) << text;
  EXPECT_NE(text.find("stopped-dx0.02, resumed from its checkpoint"), std::string::npos) << text;
  EXPECT_NE(text.find("fresh-dx0.02\n"), std::string::npos) << text;
  EXPECT_EQ(report::read_file(dir / "out" / "kept-dx0.02" / "summary.json"), kept_summary);
  EXPECT_TRUE(rundir::holds_completed_run(dir / "out" / "stopped-dx0.02"));
  EXPECT_TRUE(rundir::holds_completed_run(dir / "out" / "fresh-dx0.02"));
  const std::string index = report::read_file(dir / "out" / "index.md");
  for (const char* site : {"kept", "stopped", "fresh"}) {
    EXPECT_NE(index.find(std::string(" (") + site + ") | not assessed: "), std::string::npos)
        << site << "\n" << index;
  }
  // Nothing to resume where no batch ran.
  EXPECT_THROW(driver::resume_batch(dir.path(), std::nullopt, threads), driver::InputError);
}

// Shards sharing one --out keep a batch file each and resume apart; a batch given --force
// replaces, when resumed, a completed run that is older than the batch.
TEST(AppBatch, ShardsResumeApartAndForceReplacesWhatCameBefore) {
  ScratchDir dir;
  const auto named = [&](const std::string& name) { return tiny_tank_named(dir.path(), name); };
  driver::BatchRequest request;
  request.sites = {named("a"), named("b")};
  request.out_dir = dir / "out";
  request.overrides.duration_s = 0.01;
  request.overrides.threads = 1;
  // A run of site a completed before the batch.
  driver::RunRequest before = request.overrides;
  before.site_file = dir / "a.yaml";
  before.out_dir = dir / "out" / "a-dx0.02";
  ASSERT_EQ(driver::run_site(before, {}).status, driver::RunStatus::complete);
  const std::atomic<int> stop{SIGINT};
  request.overrides.force = true;
  for (std::size_t i : {1, 2}) {
    request.shard = driver::Shard{i, 2};
    std::ostringstream out, err;
    EXPECT_EQ(driver::run_batch(request, out, err, &stop), driver::kExitInterrupted);
    EXPECT_NE(err.str().find("--shard " + std::to_string(i) + "/2\n"), std::string::npos)
        << err.str();
    EXPECT_TRUE(fs::exists(dir / "out" / ("batch-" + std::to_string(i) + "-of-2.json")));
  }
  const int threads = 1;
  EXPECT_THROW(driver::resume_batch(dir / "out", std::nullopt, threads), driver::InputError);
  std::ostringstream out, err;
  const driver::BatchRequest first =
      driver::resume_batch(dir / "out", driver::Shard{1, 2}, threads);
  EXPECT_EQ(driver::run_batch(first, out, err, nullptr), driver::kExitNotAssessed) << err.str();
  // shard 1 holds site a, run again (its earlier run predates the forced batch); not site b
  EXPECT_NE(out.str().find("== a ("), std::string::npos) << out.str();
  EXPECT_EQ(out.str().find("completed before, kept"), std::string::npos) << out.str();
  EXPECT_EQ(out.str().find("== b ("), std::string::npos) << out.str();
  EXPECT_FALSE(fs::exists(dir / "out" / "b-dx0.02"));
  // resumed once more, site a is now this batch's own run: kept
  std::ostringstream again;
  EXPECT_EQ(driver::run_batch(driver::resume_batch(dir / "out", driver::Shard{1, 2}, threads),
                              again, err, nullptr),
            driver::kExitNotAssessed);
  EXPECT_NE(again.str().find("a-dx0.02: completed before, kept"), std::string::npos)
      << again.str();
}

TEST(AppBatch, AnInterruptionThatLeavesSitesNotRunIsNotSuccess) {
  ScratchDir dir;
  driver::BatchRequest request;
  request.sites = {kSite};
  request.out_dir = dir / "out";
  const std::atomic<int> stop{SIGINT};  // arrived before the first site
  std::ostringstream out, err;
  EXPECT_EQ(driver::run_batch(request, out, err, &stop), driver::kExitInterrupted);
  EXPECT_NE(report::read_file(dir / "out" / "index.md").find("not run"), std::string::npos);
}

TEST(AppRun, AFailedAssessmentLeavesNoReportAndSaysSoInTheSummary) {
  ScratchDir dir;
  const driver::PreparedRun run = completed_short_run(dir.path());
  ASSERT_TRUE(fs::exists(dir / "report.html"));
  // The same run again, with a file where the report's figures go (made while the simulation
  // runs): it stands for any failure of the assessment after a complete simulation.
  driver::RunControl control;
  control.observer = [&](const sph::Solver&) {
    if (!fs::exists(dir / "figures")) report::write_file_atomic(dir / "figures", "in the way\n");
  };
  const driver::RunOutcome again = driver::execute_run(run, control);
  EXPECT_EQ(again.status, driver::RunStatus::failed);
  EXPECT_NE(again.error.find("its assessment failed"), std::string::npos) << again.error;
  const nlohmann::json s = report::read_json_file(again.summary_path);
  EXPECT_EQ(s["run"]["complete"], true);
  EXPECT_EQ(s["run"]["stopped"], "error");
  EXPECT_FALSE(s.contains("loads"));
  EXPECT_FALSE(fs::exists(dir / "report.html"));
  EXPECT_FALSE(fs::exists(dir / "report.md"));
}

TEST(AppRun, OneWriterPerRunDirectory) {
  ScratchDir dir;
  const driver::PreparedRun run = completed_short_run(dir.path());
  const std::string summary = report::read_file(dir / "summary.json");
  {
    // another writer holds the directory: the run is refused before it changes anything
    const rundir::RunDirLock other(dir.path());
    EXPECT_THROW(rundir::RunDirLock{dir.path()}, driver::InputError);
    try {
      driver::execute_run(run, {});
      ADD_FAILURE() << "ran into a locked directory";
    } catch (const driver::InputError& e) {
      EXPECT_NE(std::string(e.what()).find("another pierflow process is writing"),
                std::string::npos)
          << e.what();
    }
    EXPECT_EQ(report::read_file(dir / "summary.json"), summary);
    EXPECT_TRUE(fs::exists(dir / "report.html"));
  }
  // released with its holder
  EXPECT_EQ(driver::execute_run(run, {}).status, driver::RunStatus::complete);
}

// The batch lists a site whose flow did not reach the pier as not assessed, with its own exit
// code, and keeps a completed run unless --force is given.
TEST(AppBatch, ASiteNotAssessedIsListedSoAndExitsFour) {
  ScratchDir dir;
  driver::BatchRequest request;
  request.sites = {kSite};
  request.out_dir = dir / "out";
  request.overrides.duration_s = 0.002;
  std::ostringstream out, err;
  EXPECT_EQ(driver::run_batch(request, out, err, nullptr), driver::kExitNotAssessed) << err.str();
  const std::string index = report::read_file(dir / "out" / "index.md");
  EXPECT_NE(index.find("| not assessed: the flow did not reach the pier"), std::string::npos)
      << index;
  EXPECT_NE(index.find("| not assessed | - |"), std::string::npos) << index;  // verdict, no load
  EXPECT_NE(index.find("[report](tiny-tank-dx0.02/report.html)"), std::string::npos) << index;
  // again into the same directory: the completed run is kept, the site listed as failed
  std::ostringstream out2, err2;
  EXPECT_EQ(driver::run_batch(request, out2, err2, nullptr), driver::kExitBadInput);
  EXPECT_NE(err2.str().find("holds a completed run"), std::string::npos) << err2.str();
  request.overrides.force = true;
  std::ostringstream out3, err3;
  EXPECT_EQ(driver::run_batch(request, out3, err3, nullptr), driver::kExitNotAssessed) << err3.str();
}
