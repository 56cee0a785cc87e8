// `pierflow assess RUN_DIR`: re-assesses a run directory without simulating (docs/running.md).
#include <unistd.h>

#include <iostream>
#include <memory>
#include <string>

#include "commands.hpp"
#include "pierflow/driver/assess_dir.hpp"
#include "pierflow/driver/progress.hpp"

namespace pierflow::app {

void add_assess_command(CLI::App& cli, int& exit_code) {
  CLI::App* cmd = cli.add_subcommand(
      "assess", "assess a run directory again (summary.json keys, report.html, report.md)");
  auto dir = std::make_shared<std::string>();
  auto settings = std::make_shared<assess::Settings>();
  cmd->add_option("--cutoff", settings->filter.cutoff_Hz,
                  "cut-off of the low-pass force filter, Hz (default 10)")
      ->check(positive());
  cmd->add_option("RUN_DIR", *dir, "run directory written by `pierflow run`")->required();
  cmd->callback([dir, settings, &exit_code] {
    exit_code = run_command_body<assess::RunDirError>(
        [&] {
          // on a terminal, the stages of a long assessment show (docs/running.md)
          StageProgress progress(::isatty(STDERR_FILENO) ? &std::cerr : nullptr);
          return run_assess(*dir, *settings, std::cout, &progress);
        });
  });
}

}  // namespace pierflow::app
