#pragma once
// `pierflow plan SITE.yaml` (docs/accuracy.md): what each resolution preset of a site costs, from
// scenes built for real (plan.hpp) and a throughput model calibrated on this machine
// (calibration.hpp). It builds scenes through the driver, so it lives above it, with the study.
#include <filesystem>
#include <optional>
#include <ostream>

#include "pierflow/site/site.hpp"
#include "pierflow/study/calibration.hpp"

namespace pierflow::study {

// Scenes with more fluid than this are not built by the plan: their counts and step are scaled
// from the finest row that was built (fluid as dx^-3, boundary as dx^-2, the step as dx).
inline constexpr double kMaxPlannedFluid = 2e6;

struct PlanRequest {
  std::filesystem::path site_file;
  int threads = 0;  // OpenMP threads the runs would use; 0: OpenMP's choice
  std::optional<double> duration_s;
  std::optional<site::TurbulenceClosure> closure;
  std::optional<double> artificial_viscosity_alpha;
  bool calibrate = false;  // measure the throughput again even when a calibration is stored
  long calibration_steps = CalibrationOptions{}.timed_steps;
};

// Prints the plan of the site's own spacing (when it is not a preset's) and of every preset,
// coarse to fine, to `out`: particles, memory, time step, steps, estimated wall time and disk,
// or why `pierflow run` refuses the row and whether it needs --yes. The throughput model of each
// scheme is the stored calibration for this machine, else (or with request.calibrate) measured
// now and stored; warnings go to `err`. Returns the exit code (kExitOk). Throws site::SiteError
// for a bad site file and InputError for bad overrides, as prepare_run() does.
int run_plan(const PlanRequest& request, std::ostream& out, std::ostream& err);

}  // namespace pierflow::study
