#pragma once
// One writer per run directory: an advisory lock (flock(2)) on the directory itself, held by the
// process that writes it: a run or a resumed run for its whole length (its final assessment
// included), `pierflow assess` while it rewrites the summary and the reports. A second writer is
// refused at once instead of interleaving its files with the first's. The lock goes with the
// process, so a killed run leaves none behind.
#include <filesystem>

namespace pierflow::rundir {

class RunDirLock {
 public:
  // Takes the lock on `dir`, an existing directory, without waiting. Throws InputError naming
  // the directory when another open of it (another process, or another lock of this one) holds
  // the lock. Where the file system has no locks, or the directory cannot be opened, it holds
  // none and the writes go on unguarded.
  explicit RunDirLock(const std::filesystem::path& dir);
  ~RunDirLock();
  RunDirLock(const RunDirLock&) = delete;
  RunDirLock& operator=(const RunDirLock&) = delete;

 private:
  int fd_ = -1;
};

}  // namespace pierflow::rundir
