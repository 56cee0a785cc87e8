#include <fmt/format.h>

#include "pierflow/version.hpp"

namespace pierflow {

std::string build_text(const BuildInfo& info) {
  if (info.commit == "unknown") return fmt::format("pierflow {}, commit unknown", info.version);
  return fmt::format("pierflow {}, commit {} of {}{}", info.version, info.commit.substr(0, 12),
                     info.commit_date, info.modified ? ", with uncommitted changes" : "");
}

std::string version_text(const BuildInfo& info) {
  std::string text = fmt::format("pierflow {}\n", info.version);
  if (info.commit == "unknown") return text + "commit: unknown (not built from a git checkout)\n";
  text += fmt::format("commit: {}\ndate: {}\n", info.commit, info.commit_date);
  if (info.modified) text += "built with uncommitted changes to that commit\n";
  return text;
}

nlohmann::json build_json(const BuildInfo& info) {
  return {{"version", std::string(info.version)},
          {"commit", std::string(info.commit)},
          {"commit_date", std::string(info.commit_date)},
          {"modified", info.modified}};
}

std::string recorded_build_text(const nlohmann::json& record) {
  if (!record.is_object()) return "an unrecorded pierflow";
  const auto text = [&](const char* key) {
    const auto it = record.find(key);
    return it != record.end() && it->is_string() ? it->get<std::string>() : std::string("unknown");
  };
  const std::string version = text("version"), commit = text("commit"), date = text("commit_date");
  const auto modified = record.find("modified");
  return build_text({version, commit, date,
                     modified != record.end() && modified->is_boolean() && modified->get<bool>()});
}

}  // namespace pierflow
