#pragma once
// `pierflow assess`: the assessment of a finished run directory, shared by `assess`, `run` (at the
// end of a completed run) and `batch`.
#include <filesystem>
#include <ostream>

#include "pierflow/assess/assessment.hpp"

namespace pierflow::driver {

class StageProgress;  // progress.hpp

// Reads the run directory, assesses it, writes report.html, report.md and figures/, then
// rewrites summary.json atomically with the assessment keys (the verdict among them). Prints the
// first-screen answers to `out` (if not null). `progress` (may be null) shows the stages on a
// terminal: reading the run's files, assessing, writing the reports. Throws assess::RunDirError
// for a directory that cannot be assessed.
assess::Assessment assess_directory(const std::filesystem::path& dir, std::ostream* out,
                                    const assess::Settings& settings = {},
                                    StageProgress* progress = nullptr);

// Prints the verdict (pass, fail or not assessed, with every check), then peak load, static
// load, blockage risk and what to do; for a pier the flow did not reach, why, and no load.
void print_first_screen(std::ostream& out, const assess::Assessment& a);

// `pierflow assess RUN_DIR`: assess_directory() under the run directory's lock, so not while a
// run (or another assessment) writes it, with the first screen printed to `out`. Returns the
// exit code: kExitNotAssessed when the verdict is not assessed, else kExitOk. Throws
// assess::RunDirError for a directory that cannot be assessed or is locked.
int run_assess(const std::filesystem::path& dir, const assess::Settings& settings,
               std::ostream& out, StageProgress* progress = nullptr);

}  // namespace pierflow::driver
