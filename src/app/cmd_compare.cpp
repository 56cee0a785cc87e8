// `pierflow compare RUN_DIR... --out DIR`: runs side by side (docs/running.md).
#include <filesystem>
#include <iostream>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <fmt/ostream.h>

#include "commands.hpp"
#include "pierflow/assess/assessment.hpp"
#include "pierflow/driver/run.hpp"
#include "pierflow/pages/pages.hpp"

namespace pierflow::app {

void add_compare_command(CLI::App& cli, int& exit_code) {
  CLI::App* cmd = cli.add_subcommand(
      "compare",
      "compare assessed runs: one table, force curves overlaid, vacuum zones side by side");
  auto dirs = std::make_shared<std::vector<std::string>>();
  auto settings = std::make_shared<assess::Settings>();
  cmd->add_option("--cutoff", settings->filter.cutoff_Hz,
                  "cut-off of the low-pass force filter, Hz (default 10)")
      ->check(positive());
  auto out = std::make_shared<std::string>();
  cmd->add_option("RUN_DIR", *dirs, "run directories (two or more)")->required()->expected(2, -1);
  cmd->add_option("--out", *out, "directory for compare.html, compare.md and figures/")->required();
  cmd->callback([dirs, out, settings, &exit_code] {
    exit_code = run_command_body<assess::RunDirError>([&] {
      std::vector<assess::Assessment> runs;
      std::vector<std::string> names;
      for (const std::string& d : *dirs) {
        runs.push_back(assess::assess_run(assess::load_run(d), *settings));
        names.push_back(std::filesystem::path(d).lexically_normal().filename().string());
        if (names.back().empty()) names.back() = runs.back().run.site_name;
      }
      std::vector<const assess::Assessment*> pointers;
      for (const assess::Assessment& a : runs) pointers.push_back(&a);
      pages::write_comparison(pointers, names, *out);
      fmt::print("comparison of {} runs: {}\n", runs.size(),
                 (std::filesystem::path(*out) / "compare.html").string());
      return kExitOk;
    });
  });
}

}  // namespace pierflow::app
