#pragma once
// Subcommands besides `run`, each in its own cmd_<name>.cpp. A registration function adds the
// subcommand to the command line; its callback runs the command and stores the exit code.
#include <exception>
#include <iostream>

#include <fmt/format.h>
#include <fmt/ostream.h>
#include <CLI/CLI.hpp>

#include "option_checks.hpp"
#include "pierflow/driver/run.hpp"
#include "pierflow/rundir/run_dir_lock.hpp"
#include "stages.hpp"

namespace pierflow::app {

void add_assess_command(CLI::App& cli, int& exit_code);
void add_compare_command(CLI::App& cli, int& exit_code);
void add_batch_command(CLI::App& cli, int& exit_code);

// Runs a command's body (which returns its exit code) and maps a thrown error to the exit code,
// printing it: BadInput (a rejected run directory or option) -> kExitBadInput, anything else ->
// kExitFailure.
template <class BadInput, class Body>
int run_command_body(Body&& body) {
  try {
    return body();
  } catch (const BadInput& e) {
    fmt::print(std::cerr, "pierflow: error: {}\n", e.what());
    return kExitBadInput;
  } catch (const std::exception& e) {
    fmt::print(std::cerr, "pierflow: error: {}\n", e.what());
    return kExitFailure;
  }
}

// All three.
inline void add_assessment_commands(CLI::App& cli, int& exit_code) {
  add_assess_command(cli, exit_code);
  add_compare_command(cli, exit_code);
  add_batch_command(cli, exit_code);
}

}  // namespace pierflow::app
