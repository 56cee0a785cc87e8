// End to end on the tiny tank (data/tiny-tank.yaml) through the `pierflow` program: the run ends
// with its assessment (every summary key of docs/output-format.md, report.html and report.md),
// `assess` re-assesses in place, `compare` and `batch --shard` work, and the HTML report opens
// in headless Chromium without console errors (a screenshot is kept in the build tree).
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <string>
#include <vector>

#include "../unit/report_scratch_dir.hpp"
#include "pierflow/report/atomic_file.hpp"
#include "pierflow/report/json.hpp"

using namespace pierflow;
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

const fs::path kSite = fs::path(PIERFLOW_SOURCE_DIR) / "tests/regression/data/tiny-tank.yaml";

int run_in(const fs::path& dir, const std::string& command_line) {
  const std::string command =
      "cd '" + dir.string() + "' && " + command_line + " > stdout.txt 2> stderr.txt";
  const int status = std::system(command.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

int program(const fs::path& dir, const std::string& arguments) {
  std::string command = "'";
  command += PIERFLOW_BINARY;
  command += "' ";
  return run_in(dir, command + arguments);
}

// One run of the tiny tank per test process, made when first needed.
class Assessed : public ::testing::Test {
 protected:
  static const fs::path& run_dir() {
    if (root_.empty()) {
      root_ = fs::temp_directory_path() / ("pierflow-assess-" + std::to_string(::getpid()));
      fs::remove_all(root_);
      fs::create_directories(root_);
      run_code_ = program(root_, "run '" + kSite.string() + "' --threads 1 --out tiny");
    }
    EXPECT_EQ(run_code_, 0) << report::read_file(root_ / "stderr.txt");
    return dir_ = root_ / "tiny";
  }
  static const fs::path& root() { return root_; }
  static void TearDownTestSuite() {
    if (!root_.empty()) fs::remove_all(root_);
  }

 private:
  static inline fs::path root_, dir_;
  static inline int run_code_ = -1;
};

void expect_keys(const json& j, std::initializer_list<const char*> keys, const char* where) {
  for (const char* k : keys) EXPECT_TRUE(j.contains(k)) << where << "." << k;
}

}  // namespace

TEST_F(Assessed, SummaryHasEveryAssessmentKey) {
  const json s = report::read_json_file(run_dir() / "summary.json");
  // The run's own keys are kept.
  expect_keys(s, {"site", "material", "run", "effects", "piers", "outputs", "pass_times_s"}, "");
  expect_keys(s["loads"],
              {"peak_N", "peak_raw_N", "peak_time_s", "static_N", "settled", "amplification",
               "filter", "static_window", "settle_criteria", "not_settled_reasons"},
              "loads");
  EXPECT_EQ(s["loads"]["filter"]["cutoff_Hz"], 10.0);
  EXPECT_NE(s["loads"]["filter"]["kind"].get<std::string>().find("Butterworth"), std::string::npos);
  EXPECT_GT(s["loads"]["peak_N"].get<double>(), 0.0);
  EXPECT_GE(s["loads"]["peak_raw_N"].get<double>(), s["loads"]["peak_N"].get<double>());
  if (s["loads"]["settled"].get<bool>()) {
    EXPECT_TRUE(s["loads"]["static_N"].is_number());
  } else {
    EXPECT_TRUE(s["loads"]["static_N"].is_null());
    EXPECT_FALSE(s["loads"]["static_reason"].get<std::string>().empty());
  }
  expect_keys(s["cross_checks"], {"inputs", "checks"}, "cross_checks");
  expect_keys(s["cross_checks"]["inputs"], {"v_m_s", "h_m", "rho_kg_m3", "D_m"}, "inputs");
  std::set<std::string> formulas;
  for (const json& c : s["cross_checks"]["checks"]) {
    expect_keys(c, {"name", "formula", "source", "estimate_N", "ratio_simulated_to_estimate"},
                "check");
    EXPECT_TRUE(c["empirical"].get<bool>());
    formulas.insert(c["formula"].get<std::string>());
  }
  EXPECT_GE(formulas.size(), 5u);  // hydrodynamic, DZ/T 0239, Hübl, Cui, hydrostatic
  expect_keys(s["vacuum_zone"],
              {"max_length_m", "max_width_m", "closes_at_s", "wet_threshold_m", "history"},
              "vacuum_zone");
  EXPECT_EQ(s["vacuum_zone"]["history"].size(), s["outputs"]["snapshots"].get<std::size_t>());
  expect_keys(s["deposit"],
              {"depth_at_pier_m", "max_thickness_m", "min_thickness_m", "runup_m", "runup_height_m",
               "runup_empirical_m"},
              "deposit");
  EXPECT_GT(s["deposit"]["max_thickness_m"].get<double>(), 0.0);
  EXPECT_GT(s["deposit"]["runup_height_m"].get<double>(), 0.0);
  expect_keys(s["regime"], {"Re", "Fr", "verdict", "note"}, "regime");
  const std::set<std::string> verdicts{"laminar", "transitional", "turbulent"};
  EXPECT_TRUE(verdicts.count(s["regime"]["verdict"].get<std::string>()));
  const std::set<std::string> levels{"low", "medium", "high"};
  EXPECT_TRUE(levels.count(s["risk"]["blockage"].get<std::string>()));
  EXPECT_TRUE(s["risk"]["reasons"].is_array());
  std::set<std::string> topics;
  for (const json& r : s["recommendations"]) {
    expect_keys(r, {"topic", "text", "because"}, "recommendation");
    topics.insert(r["topic"].get<std::string>());
  }
  EXPECT_EQ(topics, (std::set<std::string>{"clearance", "foundation", "protection"}));
  EXPECT_TRUE(fs::exists(run_dir() / "report.html"));
  EXPECT_TRUE(fs::exists(run_dir() / "report.md"));
  for (const char* f : {"force", "velocity", "vacuum", "deposit", "runup"}) {
    EXPECT_TRUE(fs::exists(run_dir() / "figures" / (std::string(f) + ".svg"))) << f;
  }
}

TEST_F(Assessed, AssessRewritesTheSummaryInPlace) {
  const fs::path dir = run_dir();
  json s = report::read_json_file(dir / "summary.json");
  s.erase("loads");
  s.erase("risk");
  report::write_json_file(dir / "summary.json", s);
  fs::remove(dir / "report.html");
  ASSERT_EQ(program(root(), "assess tiny --cutoff 20"), 0)
      << report::read_file(root() / "stderr.txt");
  const json again = report::read_json_file(dir / "summary.json");
  EXPECT_EQ(again["loads"]["filter"]["cutoff_Hz"], 20.0);
  EXPECT_TRUE(again.contains("risk"));
  EXPECT_EQ(again["run"], s["run"]);
  EXPECT_TRUE(fs::exists(dir / "report.html"));
  const std::string out = report::read_file(root() / "stdout.txt");
  for (const char* line : {"peak load:", "static load:", "blockage risk:", "what to do:"}) {
    EXPECT_NE(out.find(line), std::string::npos) << out;
  }
  // Not a run directory: bad input, nothing written.
  report::test::ScratchDir scratch;
  EXPECT_EQ(program(scratch.path(), "assess nowhere"), 2);
  // A cut-off the series' 1000 Hz cannot carry: bad input too, and the summary is kept.
  EXPECT_EQ(program(root(), "assess tiny --cutoff 500"), 2);
  EXPECT_NE(report::read_file(root() / "stderr.txt").find("use --cutoff below 500 Hz"),
            std::string::npos);
  EXPECT_EQ(report::read_json_file(dir / "summary.json"), again);
  // Not while another process writes the directory (flock(1) holds its lock): refused, unchanged.
  EXPECT_EQ(run_in(root(), std::string("flock tiny '") + PIERFLOW_BINARY + "' assess tiny"), 2);
  EXPECT_NE(report::read_file(root() / "stderr.txt").find("another pierflow process is writing"),
            std::string::npos);
  EXPECT_EQ(report::read_json_file(dir / "summary.json"), again);
}

TEST_F(Assessed, ReadsDepositGridsNumberedPastFiveDigits) {
  const fs::path original_dir = run_dir();  // made first: it sets root()
  const fs::path copy = root() / "tiny-long";
  fs::remove_all(copy);
  fs::copy(original_dir, copy, fs::copy_options::recursive);
  // the last grid as the run would number it from k = 100000 on (six digits)
  std::vector<fs::path> grids;
  for (const auto& e : fs::directory_iterator(copy / "deposit")) {
    if (e.path().filename().string().starts_with("deposit_")) grids.push_back(e.path());
  }
  std::sort(grids.begin(), grids.end());
  ASSERT_GE(grids.size(), 2u);
  fs::rename(grids.back(), copy / "deposit" / "deposit_100000.csv");
  ASSERT_EQ(program(root(), "assess tiny-long"), 0) << report::read_file(root() / "stderr.txt");
  const json s = report::read_json_file(copy / "summary.json");
  const json original = report::read_json_file(original_dir / "summary.json");
  ASSERT_TRUE(original["deposit"]["time_s"].is_number());
  EXPECT_EQ(s["deposit"]["time_s"], original["deposit"]["time_s"]);
  fs::remove_all(copy);
}

TEST_F(Assessed, CompareWritesOneTableAndTheOverlays) {
  const fs::path dir = run_dir();
  fs::copy(dir, root() / "tiny-copy", fs::copy_options::recursive);
  ASSERT_EQ(program(root(), "compare tiny tiny-copy --out cmp"), 0)
      << report::read_file(root() / "stderr.txt");
  const std::string html = report::read_file(root() / "cmp/compare.html");
  EXPECT_NE(html.find("<th>tiny</th><th>tiny-copy</th>"), std::string::npos);
  EXPECT_NE(html.find("peak load (filtered)"), std::string::npos);
  EXPECT_TRUE(fs::exists(root() / "cmp/compare.md"));
  EXPECT_TRUE(fs::exists(root() / "cmp/figures/compare_force.svg"));
  EXPECT_TRUE(fs::exists(root() / "cmp/figures/compare_vacuum_length.svg"));
  EXPECT_EQ(program(root(), "compare tiny --out cmp1"), 2);  // needs two runs
}

TEST(Batch, ShardsSplitThePortfolioAndLinkTheReports) {
  report::test::ScratchDir scratch;
  // Two sites: the tiny tank and a copy under another name.
  std::string text = report::read_file(kSite);
  text.replace(text.find("name: tiny-tank"), 15, "name: tiny-twin");
  report::write_file_atomic(scratch / "b-twin.yaml", text);
  fs::copy_file(kSite, scratch / "a-tiny.yaml");
  const std::string sites = "a-tiny.yaml b-twin.yaml";
  ASSERT_EQ(program(scratch.path(),
                    "batch " + sites + " --out out --shard 2/2 --duration 0.25 --threads 1"),
            0)
      << report::read_file(scratch / "stderr.txt");
  const std::string second = report::read_file(scratch / "out/index-2-of-2.md");
  EXPECT_NE(second.find("tiny-twin"), std::string::npos) << second;
  EXPECT_EQ(second.find("tiny-tank"), std::string::npos) << second;
  EXPECT_NE(second.find("](tiny-twin-dx0.02/report.html)"), std::string::npos) << second;
  EXPECT_TRUE(fs::exists(scratch / "out/tiny-twin-dx0.02/report.html"));
  EXPECT_FALSE(fs::exists(scratch / "out/tiny-tank-dx0.02"));
  // The other shard, with the arguments in another order: the same split.
  ASSERT_EQ(
      program(scratch.path(),
              "batch b-twin.yaml a-tiny.yaml --out out --shard 1/2 --duration 0.25 --threads 1"),
      0);
  const std::string first = report::read_file(scratch / "out/index-1-of-2.html");
  EXPECT_NE(first.find("tiny-tank"), std::string::npos);
  EXPECT_NE(first.find("href=\"tiny-tank-dx0.02/report.html\""), std::string::npos);
  const json s = report::read_json_file(scratch / "out/tiny-tank-dx0.02/summary.json");
  EXPECT_EQ(s["run"]["duration_s"], 0.25);
  EXPECT_TRUE(s.contains("loads"));
  EXPECT_EQ(program(scratch.path(), "batch " + sites + " --out out --shard 3/2"), 2);
}

// Headless Chromium as root needs no sandbox, and a fresh profile keeps it off the network.
int chromium(const fs::path& dir, const fs::path& page, const fs::path& png) {
  const fs::path profile = dir / ("profile-" + png.stem().string());
  fs::create_directories(profile);
  return run_in(dir,
                "timeout 120 chromium --headless --no-sandbox --disable-gpu --disable-quic "
                "--no-first-run --disable-background-networking --disable-component-update "
                "--disable-sync --user-data-dir='" +
                    profile.string() +
                    "' --enable-logging=stderr --v=0 --window-size=1200,2600 --screenshot='" +
                    png.string() + "' 'file://" + page.string() + "'");
}

TEST_F(Assessed, HtmlReportOpensInChromiumWithoutConsoleErrors) {
  if (std::system("command -v chromium > /dev/null 2>&1") != 0) {
    GTEST_SKIP() << "chromium is not installed (.ci/bootstrap installs it)";
  }
  const fs::path page = run_dir() / "report.html";  // makes the run first
  const fs::path artefacts = fs::path(PIERFLOW_ARTEFACT_DIR);
  fs::create_directories(artefacts);
  // The detector itself: a page with a console error must be caught.
  report::write_file_atomic(root() / "bad.html",
                            "<!DOCTYPE html><html><body><script>console.error('broken')</script>"
                            "</body></html>");
  ASSERT_EQ(chromium(root(), root() / "bad.html", root() / "bad.png"), 0);
  EXPECT_NE(report::read_file(root() / "stderr.txt").find(":CONSOLE"), std::string::npos);

  const fs::path png = artefacts / "tiny-tank-report.png";
  fs::remove(png);
  ASSERT_EQ(chromium(root(), page, png), 0) << report::read_file(root() / "stderr.txt");
  const std::string log = report::read_file(root() / "stderr.txt");
  EXPECT_EQ(log.find(":CONSOLE"), std::string::npos) << log;
  EXPECT_EQ(log.find("ERR_"), std::string::npos) << log;  // no failed load
  ASSERT_TRUE(fs::exists(png));
  EXPECT_GT(fs::file_size(png), 20000u);  // a rendered page, not a blank one
  // Self-contained: nothing to fetch.
  const std::string html = report::read_file(page);
  EXPECT_EQ(html.find("<script"), std::string::npos);
  EXPECT_EQ(html.find("http://"), html.find("http://www.w3.org/2000/svg"));
  EXPECT_EQ(html.find("https://"), std::string::npos);
}
