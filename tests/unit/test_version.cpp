// The build knows its version and the git commit it was built from (docs/running.md, "Version"),
// read at every build: after a new commit and a build, the commit is the new one.
#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <memory>
#include <string>

#include "pierflow/version.hpp"

namespace {

// The first line a shell command prints, or nothing when it fails.
std::string first_line(const std::string& command) {
  std::unique_ptr<FILE, int (*)(FILE*)> pipe(::popen(command.c_str(), "r"), ::pclose);
  if (!pipe) return "";
  std::array<char, 256> buffer{};
  std::string line;
  if (std::fgets(buffer.data(), buffer.size(), pipe.get())) line = buffer.data();
  while (!line.empty() && (line.back() == '\n' || line.back() == '\r')) line.pop_back();
  return line;
}

}  // namespace

TEST(Version, IsTheProjectVersionAndTheCheckedOutCommit) {
  const pierflow::BuildInfo& b = pierflow::build_info();
  EXPECT_EQ(b.version, PIERFLOW_PROJECT_VERSION);
  const std::string head =
      first_line("git -C '" PIERFLOW_SOURCE_DIR "' rev-parse --verify HEAD 2>/dev/null");
  if (head.empty()) {
    EXPECT_EQ(b.commit, "unknown");
    EXPECT_EQ(b.commit_date, "unknown");
    return;
  }
  // A build older than the commit checked out would name the older commit.
  EXPECT_EQ(b.commit, head) << "the build names another commit than the one checked out";
  EXPECT_EQ(b.commit_date,
            first_line("git -C '" PIERFLOW_SOURCE_DIR "' log -1 --format=%cI HEAD 2>/dev/null"));
}

TEST(Version, TextAndRecord) {
  const pierflow::BuildInfo known{"1.2.3", "0123456789abcdef0123", "2026-01-02T03:04:05+00:00",
                                  false};
  EXPECT_EQ(pierflow::build_text(known),
            "pierflow 1.2.3, commit 0123456789ab of 2026-01-02T03:04:05+00:00");
  EXPECT_EQ(pierflow::version_text(known),
            "pierflow 1.2.3\ncommit: 0123456789abcdef0123\ndate: 2026-01-02T03:04:05+00:00\n");
  const pierflow::BuildInfo unknown{"1.2.3", "unknown", "unknown", false};
  EXPECT_EQ(pierflow::build_text(unknown), "pierflow 1.2.3, commit unknown");
  EXPECT_NE(pierflow::version_text(unknown).find("commit: unknown"), std::string::npos);
  const nlohmann::json record = pierflow::build_json(known);
  EXPECT_EQ(record["commit"], "0123456789abcdef0123");
  EXPECT_EQ(pierflow::recorded_build_text(record), pierflow::build_text(known));
  EXPECT_EQ(pierflow::recorded_build_text(nullptr), "an unrecorded pierflow");
}
