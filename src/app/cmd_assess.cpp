// `pierflow assess RUN_DIR`: re-assesses a run directory without simulating (docs/running.md).
#include <iostream>
#include <optional>
#include <string>

#include <fmt/format.h>
#include <fmt/ostream.h>

#include "commands.hpp"
#include "pierflow/driver/assess_dir.hpp"
#include "pierflow/driver/run.hpp"
#include "pierflow/rundir/run_dir_lock.hpp"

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
    exit_code = run_command_body<assess::RunDirError>([&] {
      // not while a run (or another assessment) writes the directory
      std::optional<RunDirLock> lock;
      try {
        lock.emplace(*dir);
      } catch (const InputError& e) {
        throw assess::RunDirError(e.what());
      }
      const assess::Assessment a = assess_directory(*dir, &std::cout, *settings);
      return a.verdict.outcome == assess::Outcome::not_assessed ? kExitNotAssessed : kExitOk;
    });
  });
}

}  // namespace pierflow::app
