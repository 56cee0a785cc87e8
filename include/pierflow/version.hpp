#pragma once
// The identity of this build (docs/running.md, "Version"): the project version of CMakeLists.txt
// and the git commit of the source tree it was built from, with the commit's date. Both are
// read at every build, so they follow new commits without a reconfigure; outside a git checkout
// they are "unknown". `pierflow --version` prints them; parameters.json, summary.json and every
// report carry them.
#include <string>
#include <string_view>

#include <nlohmann/json.hpp>

namespace pierflow {

struct BuildInfo {
  std::string_view version;      // "0.1.0"
  std::string_view commit;       // the full commit hash, or "unknown"
  std::string_view commit_date;  // the commit's date, ISO 8601 (git's %cI), or "unknown"
  bool modified = false;         // tracked files differed from that commit when it was built
};

const BuildInfo& build_info();

// "pierflow 0.1.0, commit 0f029fa1 of 2026-12-24T10:00:00+00:00" (12 hex digits of the commit),
// with ", with uncommitted changes" for a modified tree, "commit unknown" outside git.
std::string build_text(const BuildInfo& info = build_info());

// What `pierflow --version` prints: the version, the full commit and its date, one a line.
std::string version_text(const BuildInfo& info = build_info());

// {"version": ..., "commit": ..., "commit_date": ..., "modified": ...}
nlohmann::json build_json(const BuildInfo& info = build_info());
// build_text() of such a record (a result file's `pierflow` key); "an unrecorded pierflow" for
// null or a malformed one (files written before pierflow recorded its build).
std::string recorded_build_text(const nlohmann::json& record);

}  // namespace pierflow
