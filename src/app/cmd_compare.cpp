// `pierflow compare RUN_DIR... --out DIR`: runs side by side (docs/running.md).
#include <filesystem>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "commands.hpp"
#include "pierflow/driver/compare.hpp"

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
      return run_compare(std::vector<std::filesystem::path>(dirs->begin(), dirs->end()), *out,
                         *settings, std::cout);
    });
  });
}

}  // namespace pierflow::app
