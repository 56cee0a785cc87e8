#include "pierflow/rundir/run_dir_lock.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>

#include <fmt/format.h>

#include "pierflow/rundir/input_error.hpp"

namespace pierflow::rundir {

RunDirLock::RunDirLock(const std::filesystem::path& dir) {
  fd_ = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd_ < 0) return;  // what cannot be opened is reported by the writes that follow
  if (::flock(fd_, LOCK_EX | LOCK_NB) == 0) return;
  const int error = errno;
  ::close(fd_);
  fd_ = -1;
  if (error == EWOULDBLOCK) {
    throw InputError(fmt::format(
        "{}: another pierflow process is writing this run directory (a run, a resumed run or "
        "an assessment); let it end first",
        dir.string()));
  }
  // A file system without locks (some network mounts): the directory goes unguarded, as it
  // would be without this class.
}

RunDirLock::~RunDirLock() {
  if (fd_ >= 0) ::close(fd_);  // closing the last descriptor releases the lock
}

}  // namespace pierflow::rundir
