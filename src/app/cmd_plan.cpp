// `pierflow plan SITE.yaml` (docs/accuracy.md): its options; the plan itself is study::run_plan().
#include <iostream>
#include <memory>
#include <string>

#include "pierflow/study/site_plan.hpp"
#include "subcommand.hpp"

namespace pierflow::app {

Subcommand register_plan_command(CLI::App& cli) {
  auto request = std::make_shared<PlanRequest>();
  auto duration = std::make_shared<double>(0.0);
  auto alpha = std::make_shared<double>(0.0);
  auto closure = std::make_shared<std::string>();
  CLI::App* plan = cli.add_subcommand(
      "plan", "particles, memory, steps and estimated wall time of every resolution preset");
  plan->add_option("SITE", request->site_file, "site file (YAML, docs/site-format.md)")->required();
  plan->add_option("--threads", request->threads, "OpenMP threads the runs would use")
      ->check(positive());
  CLI::Option* duration_option =
      plan->add_option("--duration", *duration, "simulated time, s; overrides the site's")
          ->check(positive());
  CLI::Option* closure_option =
      plan->add_option("--closure", *closure,
                       "turbulence closure: auto, on or off; overrides the site's")
          ->check(CLI::IsMember({"auto", "on", "off"}));
  CLI::Option* alpha_option =
      plan->add_option("--artificial-viscosity", *alpha,
                       "Monaghan alpha in [0, 1], 0 = off; overrides the site's")
          ->check(in_range(0.0, 1.0));
  plan->add_flag("--calibrate", request->calibrate,
                 "measure the throughput of this machine again (else the stored calibration)");
  plan->add_option("--calibration-steps", request->calibration_steps,
                   "timed steps per calibration scene")
      ->check(positive());
  return {plan, [=] {
            if (*duration_option) request->duration_s = *duration;
            if (*alpha_option) request->artificial_viscosity_alpha = *alpha;
            return run_guarded([&] {
              if (*closure_option) request->closure = parse_closure(*closure, "--closure");
              return run_plan(*request, std::cout, std::cerr);
            });
          }};
}

}  // namespace pierflow::app
