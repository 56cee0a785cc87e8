#include "pierflow/rundir/run_dir.hpp"

#include <fmt/format.h>
#include <fmt/ostream.h>

#include <string>
#include <vector>

#include "pierflow/report/json.hpp"
#include "pierflow/rundir/input_error.hpp"
#include "pierflow/rundir/layout.hpp"
#include "pierflow/version.hpp"

namespace pierflow::rundir {

namespace fs = std::filesystem;
using nlohmann::json;

json read_summary(const fs::path& dir) {
  return report::read_json_file(dir / kSummaryFile);
}

json read_parameters(const fs::path& dir) {
  return report::read_json_file(dir / kParametersFile);
}

bool holds_completed_run(const fs::path& dir) {
  if (!fs::is_regular_file(dir / kSummaryFile)) return false;
  try {
    const json summary = read_summary(dir);
    const json* run = summary.contains("run") ? &summary["run"] : nullptr;
    return run && run->is_object() && run->value("complete", false) == true;
  } catch (const std::exception&) {
    return false;  // unreadable: a run that never finished writing its summary
  }
}

void prepare_for_new_run(const fs::path& dir, bool force, std::ostream* out) {
  if (!fs::exists(dir)) {
    fs::create_directories(dir);
    return;
  }
  if (!fs::is_directory(dir)) {
    throw InputError(fmt::format("{}: exists and is not a directory", dir.string()));
  }
  if (fs::is_empty(dir)) return;
  if (!fs::exists(dir / kSummaryFile)) {
    throw InputError(fmt::format(
        "{}: not empty and holds no {}, so it is not a pierflow run directory; give another "
        "--out",
        dir.string(), kSummaryFile));
  }
  const bool complete = holds_completed_run(dir);
  if (complete && !force) {
    throw InputError(fmt::format(
        "{}: holds a completed run; it is kept. --force replaces it (its files are removed "
        "first), or give another --out",
        dir.string()));
  }
  if (out) {
    fmt::print(*out, "replacing the previous {}run in {}\n", complete ? "completed " : "",
               dir.string());
  }
  // The summary goes first, atomically: stopped part way through (a kill), the directory holds
  // no run that reads as complete, and the next run replaces it without --force.
  report::write_json_file(
      dir / kSummaryFile,
      {{"pierflow", build_json()}, {"run", {{"complete", false}, {"stopped", "replaced"}}}});
  for (const char* name : kRunFiles) fs::remove(dir / name);
  for (const char* name : kRunDirs) fs::remove_all(dir / name);
}

void remove_reports(const fs::path& dir) {
  for (const char* name : kReportFiles) fs::remove(dir / name);
  fs::remove_all(dir / kFiguresDir);
}

void clean_for_resume(const fs::path& dir, std::size_t outputs) {
  for (const fs::path& sub : {dir, dir / kSnapshotsDir, dir / kDepositDir}) {
    if (!fs::is_directory(sub)) continue;
    std::vector<fs::path> stale;
    for (const fs::directory_entry& e : fs::directory_iterator(sub)) {
      const std::string name = e.path().filename().string();
      if (name.starts_with(".") && name.find(".tmp-") != std::string::npos) stale.push_back(e);
    }
    for (const fs::path& p : stale) fs::remove(p);
  }
  for (std::size_t k = outputs;; ++k) {
    bool any = false;
    for (const fs::path& file : {snapshot_file(k), deposit_file(k), occupancy_file(k)}) {
      any = fs::remove(dir / file) || any;
    }
    if (!any) break;
  }
  remove_reports(dir);
}

}  // namespace pierflow::rundir
