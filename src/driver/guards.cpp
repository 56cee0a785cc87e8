#include "pierflow/driver/guards.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <cmath>

#include "pierflow/driver/progress.hpp"
#include "pierflow/site/resolution.hpp"
#include "pierflow/study/calibration.hpp"

namespace pierflow::driver {

std::string Refusal::message() const {
  if (particle_limit) return fmt::format("{}: {}; {}", option, fmt::join(problems, "; "), remedy);
  std::string text = fmt::format("{}: the spacing is too coarse for site {}:", option, site);
  for (const std::string& p : problems) text += "\n  " + p;
  return text + "\n" + remedy;
}

std::string Refusal::summary() const {
  return fmt::format("{} ({})", fmt::join(problems, "; "), remedy);
}

std::optional<Refusal> spacing_refusal(const RunRequest& request, const site::Site& site) {
  if (!request.preset && !request.dx_m) return std::nullopt;
  const double dx = site.simulation.dx_m;
  Refusal r;
  r.site = site.name;
  r.option = request.dx_m
                 ? fmt::format("--dx {:g}", dx)
                 : fmt::format("--preset {} (dx = {:g} m)", site::to_string(*request.preset), dx);
  for (const site::ResolutionLimit& limit : site::resolution_limits(site)) {
    const double spacings = limit.size_m / dx;
    if (spacings >= limit.min_spacings) continue;
    r.problems.push_back(
        fmt::format("{}: {} {:.4g} m spans only {:.2g} particle spacings; at least {:.3g} are "
                    "needed",
                    limit.path, limit.what, limit.size_m, spacings, limit.min_spacings));
  }
  if (const auto* t = std::get_if<site::TankScene>(&site.scene);
      t && t->still_depth_m > 0.0 && t->still_depth_m < dx) {
    r.problems.push_back(
        fmt::format("scene.still_depth_m: {:g} m is thinner than one spacing", t->still_depth_m));
  }
  if (!r.problems.empty()) {
    r.remedy =
        fmt::format("the largest spacing accepted is {:.3g} m", site::largest_accepted_dx_m(site));
    return r;
  }
  const double particles = site::released_volume_m3(site) / std::pow(dx, 3);
  if (particles > site::kMaxFluidParticles) {
    r.problems.push_back(
        fmt::format("gives about {:.2g} fluid particles, more than the {:.0e} "
                    "accepted",
                    particles, site::kMaxFluidParticles));
    r.particle_limit = true;
    r.remedy = fmt::format("the smallest spacing accepted is {:.3g} m",
                           site::smallest_accepted_dx_m(site));
    return r;
  }
  return std::nullopt;
}

double confirmation_wall_time_s(const study::RunPlan& plan, int threads) {
  if (plan.wall_time_s) return *plan.wall_time_s;
  return plan.steps * kUncalibratedFluid_s * static_cast<double>(plan.fluid) /
         static_cast<double>(std::max(threads, 1));
}

std::optional<std::string> confirmation_reason(const study::RunPlan& plan, int threads) {
  std::vector<std::string> why;
  const double wall_s = confirmation_wall_time_s(plan, threads);
  if (wall_s > kConfirmWallTime_s) {
    why.push_back(fmt::format("estimated at {}{}, more than {:g} h", format_duration(wall_s),
                              plan.wall_time_s ? "" : " without a throughput calibration",
                              kConfirmWallTime_s / 3600.0));
  }
  if (const std::uintmax_t bytes = plan.disk.total_bytes(); bytes > kConfirmDisk_bytes) {
    why.push_back(
        fmt::format("{} of output, more than {}", disk_size(bytes), disk_size(kConfirmDisk_bytes)));
  }
  if (why.empty()) return std::nullopt;
  return fmt::format("{}", fmt::join(why, " and "));
}

std::optional<std::string> confirmation_reason(const PreparedRun& run, int threads) {
  const sph::Solver solver(run.scene.settings, run.scene.particles);
  const std::optional<study::Calibration> calibration = study::stored_calibration(solver.settings(), threads);
  const study::RunPlan plan = study::plan_run(run.scene, solver, run.site.simulation.duration_s,
                                run.site.simulation.output_interval_s,
                                calibration ? std::optional(calibration->model) : std::nullopt);
  return confirmation_reason(plan, threads);
}

std::string confirmation_error(const PreparedRun& run, const std::string& why) {
  return fmt::format("{}: the run is {}; give --yes to run it (docs/running.md)",
                     run.request.site_file.string(), why);
}

std::string disk_size(std::uintmax_t bytes) {
  const double b = static_cast<double>(bytes);
  if (b < 1e6) return fmt::format("{:.0f} kB", b / 1e3);
  if (b < 1e9) return fmt::format("{:.{}f} MB", b / 1e6, b < 1e7 ? 1 : 0);
  if (b < 1e12) return fmt::format("{:.{}f} GB", b / 1e9, b < 1e10 ? 1 : 0);
  return fmt::format("{:.1f} TB", b / 1e12);
}

}  // namespace pierflow::driver
