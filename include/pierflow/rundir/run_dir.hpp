#pragma once
// What a run directory holds (layout.hpp) and the checks and clean-ups before a run writes it:
// whether it holds a completed run, reading its summary and parameters, making it ready for a
// new run or a resumed one. Shared by the driver, which writes run directories, and the
// assessment, which reads them (docs/running.md).
#include <cstddef>
#include <filesystem>
#include <ostream>

#include <nlohmann/json.hpp>

namespace pierflow::rundir {

// summary.json and parameters.json of `dir`, parsed; throw report::read_json_file's errors for a
// file that is missing or not JSON.
nlohmann::json read_summary(const std::filesystem::path& dir);
nlohmann::json read_parameters(const std::filesystem::path& dir);

// True when `dir` holds a completed run: its summary.json says `run.complete: true`.
bool holds_completed_run(const std::filesystem::path& dir);

// Before a new run: removes the files of a previous run from `dir` (kRunFiles and kRunDirs, the
// summary first replaced by one that reads as not complete), or creates it. Throws InputError,
// with nothing changed, when `dir` is something else, or holds a completed run and `force` is not
// given. Says on `out` (may be null) that a previous run is replaced.
void prepare_for_new_run(const std::filesystem::path& dir, bool force, std::ostream* out);

// Removes the reports of an assessment (report.html, report.md, figures/) from a run directory.
void remove_reports(const std::filesystem::path& dir);

// Before a resumed run continues: removes the temporaries of atomic writes a kill interrupted
// (`.<name>.tmp-<pid>-<n>`), every output numbered from `outputs` on (written after the
// checkpoint; the resumed run writes them again), and the reports of an assessment of the
// stopped run (`pierflow assess` on it), which the continued run makes out of date.
void clean_for_resume(const std::filesystem::path& dir, std::size_t outputs);

}  // namespace pierflow::rundir
