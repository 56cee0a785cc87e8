// End to end on the tiny tank (data/tiny-tank.yaml) through the `pierflow` program: the run ends
// with its assessment (every summary key of docs/output-format.md, report.html and report.md),
// `assess` re-assesses in place, `compare` and `batch --shard` work, and the HTML report opens
// in headless Chromium without console errors (a screenshot is kept in the build tree).
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <charconv>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <string>
#include <vector>

#include "../unit/report_scratch_dir.hpp"
#include "pierflow/report/atomic_file.hpp"
#include "pierflow/report/csv.hpp"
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

std::string fmt_cutoff(double hz) {
  char text[32];
  const auto end = std::to_chars(text, text + sizeof text, hz);
  return std::string(text, end.ptr);
}

void expect_keys(const json& j, std::initializer_list<const char*> keys, const char* where) {
  for (const char* k : keys) EXPECT_TRUE(j.contains(k)) << where << "." << k;
}

}  // namespace

TEST_F(Assessed, SummaryHasEveryAssessmentKey) {
  const json s = report::read_json_file(run_dir() / "summary.json");
  // The run's own keys are kept.
  expect_keys(
      s, {"pierflow", "site", "material", "run", "effects", "piers", "outputs", "pass_times_s"},
      "");
  // The verdict comes from the checks of the rule table; the flow reached the pier.
  expect_keys(s["verdict"], {"outcome", "why", "failing", "passing", "not_checked", "rules"},
              "verdict");
  const std::set<std::string> outcomes{"pass", "fail"};
  EXPECT_TRUE(outcomes.count(s["verdict"]["outcome"].get<std::string>())) << s["verdict"];
  EXPECT_FALSE(s["verdict"]["passing"].empty() && s["verdict"]["failing"].empty());
  EXPECT_EQ(s["reach"]["reached"], true);
  EXPECT_GT(s["reach"]["largest_load_N"].get<double>(), s["reach"]["threshold_N"].get<double>());
  EXPECT_EQ(s["assessment"]["pierflow"], s["pierflow"]);
  EXPECT_EQ(s["assessment"]["piers"][0]["reached"], true);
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
  EXPECT_NE(s["loads"]["component"].get<std::string>().find("impact face"), std::string::npos);
  expect_keys(s["net_loads"], {"peak_N", "peak_raw_N", "static_N", "settled", "amplification"},
              "net_loads");
  EXPECT_NE(s["net_loads"]["component"].get<std::string>().find("whole pier"), std::string::npos);
  // The surge pushes on the impact face; the net load is the face's less what acts on the back.
  EXPECT_GT(s["net_loads"]["peak_N"].get<double>(), 0.0);
  const json& pier = s["pier_loads"];
  EXPECT_TRUE(pier["available"].get<bool>());
  expect_keys(pier,
              {"approach_direction", "base_point_m", "face_width_m", "face_resultant_height",
               "base_shear", "overturning_moment", "resultant_height", "profile", "notes"},
              "pier_loads");
  EXPECT_EQ(pier["approach_direction"], json::array({1.0, 0.0}));
  EXPECT_DOUBLE_EQ(pier["face_width_m"].get<double>(), 0.06);
  EXPECT_GT(pier["base_shear"]["peak_N"].get<double>(), 0.0);
  EXPECT_GT(pier["overturning_moment"]["peak_N_m"].get<double>(), 0.0);
  const json& profile = pier["profile"];
  ASSERT_EQ(profile["peak_Pa"].size() + 1, profile["band_edges_z_m"].size());
  // The profile's bands integrate to the filtered face load at its peak.
  double face_N = 0.0;
  for (std::size_t k = 0; k < profile["peak_Pa"].size(); ++k) {
    face_N += profile["peak_Pa"][k].get<double>() * 0.06 *
              (profile["band_edges_z_m"][k + 1].get<double>() -
               profile["band_edges_z_m"][k].get<double>());
  }
  EXPECT_NEAR(face_N, s["loads"]["peak_N"].get<double>(),
              1e-6 * s["loads"]["peak_N"].get<double>());
  const json& piers = s["assessment"]["piers"];
  ASSERT_EQ(piers.size(), 1u);
  expect_keys(piers[0],
              {"peak_N", "static_N", "net_peak_N", "net_static_N", "base_shear_peak_N",
               "moment_peak_N_m", "blockage"},
              "assessment.piers");
  EXPECT_EQ(s["assessment"]["series_format"], 2);
  EXPECT_EQ(s["outputs"]["series"]["format"], 2);
  expect_keys(s["outputs"]["series"]["piers"][0], {"particles", "face_particles", "band_edges_z_m"},
              "outputs.series.piers");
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
  expect_keys(s["regime"], {"Re", "Fr", "verdict", "note", "estimate", "closure", "comparison"},
              "regime");
  // The scene's a-priori estimate reaches the assessment from parameters.json.
  const json parameters = report::read_json_file(root() / "tiny" / "parameters.json");
  const json& estimate = parameters["scene"]["regime_estimate"];
  ASSERT_TRUE(estimate.is_object()) << parameters["scene"];
  EXPECT_EQ(s["regime"]["estimate"]["Re"], estimate["reynolds"]);
  EXPECT_EQ(s["regime"]["estimate"]["v0_m_s"], estimate["speed_m_s"]);
  EXPECT_FALSE(s["regime"]["closure"]["basis"].get<std::string>().empty());
  expect_keys(s["resolution"], {"quantities", "all_resolved", "thresholds"}, "resolution");
  expect_keys(s["design_loads"], {"peak", "static", "basis"}, "design_loads");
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
  // The foundation rules rest on the flow depth and the velocity: at the tiny tank's spacing they
  // may be withheld as unresolved, and are then listed in risk.withheld instead.
  for (const json& r : s["risk"]["withheld"]) {
    expect_keys(r, {"rule", "topic", "text", "because"}, "withheld rule");
    EXPECT_EQ(r["text"].get<std::string>().rfind("not applied (unresolved: rests on ", 0), 0u) << r;
    // (a withheld blockage rule is a reason, not a recommendation)
    if (r["topic"] != "blockage") topics.insert(r["topic"].get<std::string>());
  }
  EXPECT_EQ(topics, (std::set<std::string>{"clearance", "foundation", "protection"}));
  EXPECT_TRUE(fs::exists(run_dir() / "report.html"));
  EXPECT_TRUE(fs::exists(run_dir() / "report.md"));
  for (const char* f : {"force", "profile", "velocity", "vacuum", "deposit", "runup"}) {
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
  for (const char* line :
       {"peak load:", "static load:", "net load:", "pier base:", "blockage risk:", "what to do:"}) {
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

// The verdict of the same run with bridge data in its site file: a deck too low for deposit,
// run-up and freeboard fails it, shown first in red with what it would take to pass; a deck high
// enough passes that check. (The tiny tank's deposit, three times its approach depth, fails
// another check either way.)
TEST_F(Assessed, ADeckTooLowFailsTheVerdict) {
  const fs::path original_dir = run_dir();  // made first: it sets root()
  const fs::path copy = root() / "tiny-bridge";
  fs::remove_all(copy);
  fs::copy(original_dir, copy, fs::copy_options::recursive);
  const std::string site = report::read_file(copy / "site.yaml");
  report::write_file_atomic(copy / "site.yaml", site + "bridge: {deck_clearance_m: 0.05}\n");
  ASSERT_EQ(program(root(), "assess tiny-bridge"), 0) << report::read_file(root() / "stderr.txt");
  const json s = report::read_json_file(copy / "summary.json");
  EXPECT_EQ(s["verdict"]["outcome"], "fail");
  json c;
  for (const json& f : s["verdict"]["failing"]) {
    if (f["check"] == "clearance") c = f;
  }
  ASSERT_TRUE(c.is_object()) << s["verdict"];
  EXPECT_EQ(c["rule"], "clearance-short");
  EXPECT_EQ(c["figures"].get<std::string>().rfind("clearance 0.05 m against ", 0), 0u) << c;
  EXPECT_EQ(c["to_pass"].get<std::string>().rfind("raise the deck soffit by ", 0), 0u) << c;
  const std::string out = report::read_file(root() / "stdout.txt");
  EXPECT_NE(out.find("verdict:       FAIL: "), std::string::npos) << out;
  EXPECT_NE(out.find("    FAIL clearance, pier1: clearance 0.05 m against "), std::string::npos);
  const std::string html = report::read_file(copy / "report.html");
  EXPECT_NE(html.find("<div class=\"verdict verdict-fail\">"), std::string::npos);
  EXPECT_NE(html.find("<li class=\"check-fail\"><b>FAIL</b> clearance, pier1"), std::string::npos);
  EXPECT_LT(html.find("Verdict: fail"), html.find("Peak load"));  // at the top
  EXPECT_NE(report::read_file(copy / "report.md").find("* **FAIL** clearance, pier1"),
            std::string::npos);
  report::write_file_atomic(copy / "site.yaml", site + "bridge: {deck_clearance_m: 50}\n");
  ASSERT_EQ(program(root(), "assess tiny-bridge"), 0);
  const json ok = report::read_json_file(copy / "summary.json");
  for (const json& f : ok["verdict"]["failing"]) EXPECT_NE(f["check"], "clearance") << f;
  bool clearance_passes = false;
  for (const json& p : ok["verdict"]["passing"]) clearance_passes |= p["check"] == "clearance";
  EXPECT_TRUE(clearance_passes) << ok["verdict"];
  fs::remove_all(copy);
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

// A run directory written before the series had the impact face (format 1: the net force and
// the impact velocity only) is still assessed, on the net load, and every page says so.
TEST_F(Assessed, AssessesASeriesOfFormatOneOnTheNetLoad) {
  const fs::path original_dir = run_dir();  // made first: it sets root()
  const fs::path old = root() / "tiny-format1";
  fs::remove_all(old);
  fs::copy(original_dir, old, fs::copy_options::recursive);
  // The series as format 1 wrote it: t_s and the seven columns of the pier.
  const report::CsvSeries series = report::read_csv_series(old / "series.csv");
  const std::vector<std::string> kept{"t_s",    "Fx_N",   "Fy_N",   "Fz_N",
                                      "vx_m_s", "vy_m_s", "vz_m_s", "v_impact_m_s"};
  std::string text = "# pierflow pier series, site tiny-tank\n";
  for (std::size_t c = 0; c < kept.size(); ++c) {
    if (c) text += ',';
    text += kept[c];
  }
  text += '\n';
  for (std::size_t i = 0; i < series.rows(); ++i) {
    for (std::size_t c = 0; c < kept.size(); ++c) {
      char number[32];
      const auto end = std::to_chars(number, number + sizeof number, series.column(kept[c])[i]);
      if (c) text += ',';
      text.append(number, end.ptr);
    }
    text += '\n';
  }
  report::write_file_atomic(old / "series.csv", text);
  json parameters = report::read_json_file(old / "parameters.json");
  parameters["probes"].erase("format");
  parameters["probes"].erase("piers");
  parameters["probes"]["columns"] = kept;
  report::write_json_file(old / "parameters.json", parameters);
  json summary = report::read_json_file(old / "summary.json");
  for (const char* k : {"loads", "net_loads", "pier_loads", "assessment"}) summary.erase(k);
  summary["outputs"]["series"].erase("format");
  summary["outputs"]["series"].erase("piers");
  report::write_json_file(old / "summary.json", summary);

  // with the cut-off the original was last assessed with
  const json original = report::read_json_file(original_dir / "summary.json");
  const std::string cutoff = fmt_cutoff(original["loads"]["filter"]["cutoff_Hz"].get<double>());
  ASSERT_EQ(program(root(), "assess tiny-format1 --cutoff " + cutoff), 0)
      << report::read_file(root() / "stderr.txt");
  const json s = report::read_json_file(old / "summary.json");
  EXPECT_EQ(s["assessment"]["series_format"], 1);
  EXPECT_NE(s["loads"]["component"].get<std::string>().find("format 1"), std::string::npos);
  // the load assessed is the net one, the same figures as the new series' net load
  EXPECT_EQ(s["loads"]["peak_N"], original["net_loads"]["peak_N"]);
  EXPECT_EQ(s["net_loads"]["peak_N"], original["net_loads"]["peak_N"]);
  EXPECT_FALSE(s["pier_loads"]["available"].get<bool>());
  EXPECT_NE(s["pier_loads"]["reason"].get<std::string>().find("format 1"), std::string::npos);
  bool warned = false;
  for (const json& w : s["assessment"]["warnings"]) {
    warned = warned || w.get<std::string>().starts_with("series format 1");
  }
  EXPECT_TRUE(warned) << s["assessment"]["warnings"];
  EXPECT_FALSE(fs::exists(old / "figures" / "profile.svg"));
  const std::string md = report::read_file(old / "report.md");
  EXPECT_NE(md.find("Peak load, whole pier (net)"), std::string::npos);
  EXPECT_EQ(md.find("profile.svg"), std::string::npos);
  // Compared beside a run of format 2: the same rows, "-" where the old series has no figure.
  ASSERT_EQ(program(root(), "compare tiny tiny-format1 --out cmp-format1"), 0)
      << report::read_file(root() / "stderr.txt");
  const std::string html = report::read_file(root() / "cmp-format1/compare.html");
  EXPECT_NE(html.find("peak load, impact face"), std::string::npos);
  EXPECT_NE(html.find("peak load, whole pier (net)"), std::string::npos);
  // A series newer than this pierflow reads: bad input, said so.
  parameters["probes"]["format"] = 3;
  report::write_json_file(old / "parameters.json", parameters);
  EXPECT_EQ(program(root(), "assess tiny-format1"), 2);
  EXPECT_NE(report::read_file(root() / "stderr.txt").find("newer than this pierflow reads"),
            std::string::npos);
  fs::remove_all(old);
}

TEST_F(Assessed, CompareWritesOneTableAndTheOverlays) {
  const fs::path dir = run_dir();
  fs::copy(dir, root() / "tiny-copy", fs::copy_options::recursive);
  ASSERT_EQ(program(root(), "compare tiny tiny-copy --out cmp"), 0)
      << report::read_file(root() / "stderr.txt");
  const std::string html = report::read_file(root() / "cmp/compare.html");
  EXPECT_NE(html.find("<th>tiny</th><th>tiny-copy</th>"), std::string::npos);
  EXPECT_NE(html.find("peak load, impact face"), std::string::npos);
  EXPECT_NE(html.find("overturning moment about the base"), std::string::npos);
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
  EXPECT_NE(first.find("static load, whole pier (net)"), std::string::npos);
  EXPECT_NE(first.find(" N m</td>"), std::string::npos);  // the overturning moment of the run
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
