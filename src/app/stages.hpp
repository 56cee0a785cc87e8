#pragma once
// The command line is a thin layer over the stages: it calls the run directory's, the driver's
// and the study's functions by their own names, as if they were its own (app::run_site(),
// app::InputError).
#include "pierflow/driver/run.hpp"
#include "pierflow/rundir/input_error.hpp"

namespace pierflow::study {}  // its headers come with the commands that use them

namespace pierflow::app {

using namespace pierflow::driver;
using namespace pierflow::rundir;
using namespace pierflow::study;

}  // namespace pierflow::app
