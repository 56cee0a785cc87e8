#pragma once
// A problem with what the user asked for, found before anything is written (other than the site
// file's own diagnostics, which come as site::SiteError): a bad option, or a run directory that
// cannot be used (not a run directory, locked by another writer, holding a completed run, or a
// checkpoint that cannot be continued). The program exits 2 for it (docs/running.md).
#include <stdexcept>

namespace pierflow::rundir {

class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace pierflow::rundir
