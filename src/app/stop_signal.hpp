#pragma once
// The stop signal of the subcommands that simulate (`run`, `study`, `batch`; docs/running.md):
// the first SIGINT or SIGTERM asks the current run to stop after its step; the handlers are then
// reset, so a second one ends the process at once.
#include <atomic>

namespace pierflow::app {

// The number of the first SIGINT or SIGTERM since install_stop_handlers(); 0 before one.
const std::atomic<int>& stop_signal();

void install_stop_handlers();

}  // namespace pierflow::app
