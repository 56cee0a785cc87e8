#include "pierflow/driver/compare.hpp"

#include <string>

#include <fmt/format.h>
#include <fmt/ostream.h>

#include "pierflow/driver/run.hpp"
#include "pierflow/pages/pages.hpp"

namespace pierflow::driver {

int run_compare(const std::vector<std::filesystem::path>& dirs,
                const std::filesystem::path& out_dir, const assess::Settings& settings,
                std::ostream& out) {
  std::vector<assess::Assessment> runs;
  std::vector<std::string> names;
  for (const std::filesystem::path& d : dirs) {
    runs.push_back(assess::assess_run(assess::load_run(d), settings));
    names.push_back(d.lexically_normal().filename().string());
    if (names.back().empty()) names.back() = runs.back().run.site_name;
  }
  std::vector<const assess::Assessment*> pointers;
  for (const assess::Assessment& a : runs) pointers.push_back(&a);
  pages::write_comparison(pointers, names, out_dir);
  fmt::print(out, "comparison of {} runs: {}\n", runs.size(), (out_dir / "compare.html").string());
  return kExitOk;
}

}  // namespace pierflow::driver
