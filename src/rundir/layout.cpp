#include "pierflow/rundir/layout.hpp"

#include <fmt/format.h>

namespace pierflow::rundir {

namespace fs = std::filesystem;

fs::path snapshot_file(std::size_t k) {
  return fs::path(kSnapshotsDir) / fmt::format("snapshot_{:05d}.vtu", k);
}
fs::path deposit_file(std::size_t k) {
  return fs::path(kDepositDir) / fmt::format("deposit_{:05d}.csv", k);
}
fs::path occupancy_file(std::size_t k) {
  return fs::path(kDepositDir) / fmt::format("occupancy_{:05d}.csv", k);
}
fs::path boundary_file() {
  return fs::path(kSnapshotsDir) / "boundary.vtu";
}

}  // namespace pierflow::rundir
