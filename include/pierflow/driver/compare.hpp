#pragma once
// `pierflow compare`: assessed runs side by side (docs/running.md).
#include <filesystem>
#include <ostream>
#include <vector>

#include "pierflow/assess/assessment.hpp"

namespace pierflow::driver {

// Assesses every run directory of `dirs` (two or more) with `settings`, each named by its
// directory's name (its site's name where that is empty), and writes compare.html, compare.md
// and figures/ into `out_dir`; prints where to `out`. Returns the exit code (kExitOk). Throws
// assess::RunDirError for a directory that cannot be assessed.
int run_compare(const std::vector<std::filesystem::path>& dirs,
                const std::filesystem::path& out_dir, const assess::Settings& settings,
                std::ostream& out);

}  // namespace pierflow::driver
