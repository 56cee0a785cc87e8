#pragma once
// A subcommand of the program registered from its own file: the CLI11 subcommand and what runs
// it once the command line is parsed (returns the exit code).
#include <functional>
#include <optional>

#include <CLI/CLI.hpp>

#include "option_checks.hpp"
#include "stages.hpp"

namespace pierflow::app {

struct Subcommand {
  CLI::App* command = nullptr;
  std::function<int()> run;
};

// Runs `body` and maps what it throws to the program's exit codes (docs/running.md): a bad site
// file (its diagnostics printed) or bad options exit 2, anything else 1.
int run_guarded(const std::function<int()>& body);

// `pierflow plan` (cmd_plan.cpp) and `pierflow study` (cmd_study.cpp).
Subcommand register_plan_command(CLI::App& cli);
Subcommand register_study_command(CLI::App& cli);

// Registers plan and study; after parsing, run_parsed() runs the one that was given and returns
// its exit code, or nothing when another subcommand was given.
class AccuracyCommands {
 public:
  explicit AccuracyCommands(CLI::App& cli)
      : plan_(register_plan_command(cli)), study_(register_study_command(cli)) {}
  std::optional<int> run_parsed() const {
    for (const Subcommand* s : {&plan_, &study_}) {
      if (s->command->parsed()) return s->run();
    }
    return std::nullopt;
  }

 private:
  Subcommand plan_, study_;
};

}  // namespace pierflow::app
