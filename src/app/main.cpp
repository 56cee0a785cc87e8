// The pierflow program (docs/running.md): parses the command line, installs the signal handlers
// and hands the work to the stages. `pierflow run` is driver::run_site() in its two halves,
// prepare_run() (or prepare_resume()) and execute_run(), and report_outcome() for the exit code;
// the other subcommands are registered from their own files (commands.hpp, subcommand.hpp).
#include <unistd.h>

#include <iostream>
#include <string>

#include <CLI/CLI.hpp>

#include "commands.hpp"
#include "pierflow/driver/progress.hpp"
#include "pierflow/driver/run.hpp"
#include "pierflow/version.hpp"
#include "stop_signal.hpp"
#include "subcommand.hpp"

namespace {

using namespace pierflow;

int run_command(const app::RunRequest& request, const std::string& resume_dir) {
  return app::run_guarded([&] {
    // on a terminal, the build of a large scene shows its stages (docs/running.md)
    app::StageProgress stages(::isatty(STDERR_FILENO) ? &std::cerr : nullptr);
    const app::PreparedRun prepared = resume_dir.empty() ? app::prepare_run(request, &stages)
                                                         : app::prepare_resume(resume_dir, request);
    app::RunControl control;
    control.out = &std::cout;
    control.progress = &std::cerr;
    control.progress_style =
        ::isatty(STDERR_FILENO) ? app::ProgressStyle::terminal : app::ProgressStyle::lines;
    control.stop_signal = &app::stop_signal();
    app::install_stop_handlers();
    const app::RunOutcome outcome = app::execute_run(prepared, control);
    return app::report_outcome(outcome, app::stop_signal().load(), std::cout, std::cerr);
  });
}

}  // namespace

int main(int argc, char** argv) {
#ifdef __AVX2__
  if (!__builtin_cpu_supports("avx2")) {
    std::cerr << "pierflow: this build uses AVX2 instructions, which this processor does not have;"
                 " configure it with -DPIERFLOW_AVX2=OFF\n";
    return 2;
  }
#endif
  CLI::App cli{"pierflow: debris-flow impact on bridge piers by 3-D weakly-compressible SPH"};
  std::string version = version_text();
  version.pop_back();  // CLI11 ends the line
  cli.set_version_flag("--version", version,
                       "print the version, the git commit built and its date, and exit");
  cli.require_subcommand(1);
  CLI::App* run = cli.add_subcommand("run", "simulate one site and write its run directory");
  const app::AccuracyCommands accuracy_commands(cli);

  app::RunRequest request;
  std::string site_file, preset, out_dir, resume_dir, closure;
  std::string viscous_step;
  double dx_m = 0.0, duration_s = 0.0, checkpoint_min = 0.0, alpha = 0.0, eta_max = 0.0,
         tolerance = 0.0;
  CLI::Option* site_option =
      run->add_option("SITE", site_file, "site file (YAML, docs/site-format.md)");
  CLI::Option* preset_option =
      run->add_option("--preset", preset, "resolution preset; overrides the site's spacing")
          ->check(CLI::IsMember({"quick", "standard", "fine", "paper"}));
  CLI::Option* dx_option =
      run->add_option("--dx", dx_m, "particle spacing, m; overrides the preset")
          ->check(app::positive());
  CLI::Option* duration_option =
      run->add_option("--duration", duration_s, "simulated time, s; overrides the site's")
          ->check(app::positive());
  CLI::Option* closure_option =
      run->add_option("--closure", closure,
                      "turbulence closure: auto, on or off; overrides the site's")
          ->check(CLI::IsMember({"auto", "on", "off"}));
  CLI::Option* alpha_option =
      run->add_option("--artificial-viscosity", alpha,
                      "Monaghan alpha in [0, 1], 0 = off; overrides the site's")
          ->check(app::in_range(0.0, 1.0));
  CLI::Option* eta_max_option =
      run->add_option("--regularisation", eta_max,
                      "regularisation cap eta_max, Pa s (default: docs/scenes.md)")
          ->check(app::positive());
  CLI::Option* viscous_option =
      run->add_option("--viscous-step", viscous_step,
                      "explicit or implicit viscous step (default: docs/scenes.md)")
          ->check(CLI::IsMember({"explicit", "implicit"}));
  CLI::Option* tolerance_option =
      run->add_option("--solver-tolerance", tolerance,
                      "implicit viscous solve: momentum residual, in g (default 1e-3)")
          ->check(app::in_range(sph::kMinImplicitTolerance_g, sph::kMaxImplicitTolerance_g));
  run->add_option("--threads", request.threads, "OpenMP threads (default: OpenMP's choice)")
      ->check(app::positive());
  CLI::Option* out_option =
      run->add_option("--out", out_dir,
                      "run directory (default: runs/<site name>-<preset>, or "
                      "runs/<site name>-dx<dx> for a spacing given by --dx or the site file)");
  CLI::Option* force_option =
      run->add_flag("--force", request.force,
                    "replace a completed run in the run directory (refused without it)");
  CLI::Option* checkpoint_option = run->add_option(
      "--checkpoint-every", checkpoint_min,
      "wall-clock minutes between checkpoints, 0 = none (default 3, longer for a checkpoint slow "
      "to write; a signal always writes one)");
  run->add_flag("--yes", request.confirmed,
                "run even when the run is estimated at more than 6 h or 10 GB of output");
  run->add_option("--resume", resume_dir, "continue the stopped run in RUN_DIR from its checkpoint")
      ->excludes(site_option, preset_option, dx_option, duration_option, closure_option,
                 alpha_option, out_option, eta_max_option, viscous_option, tolerance_option,
                 force_option);
  run->callback([&] {
    if (site_file.empty() && resume_dir.empty()) throw CLI::RequiredError("SITE or --resume");
  });

  int command_exit = 0;
  app::add_assessment_commands(cli, command_exit);

  try {
    cli.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = cli.exit(e);
    return code == 0 ? 0 : app::kExitBadInput;
  }
  if (const std::optional<int> code = accuracy_commands.run_parsed()) return *code;
  if (!run->parsed()) return command_exit;
  request.site_file = site_file;
  if (*preset_option) request.preset = app::parse_preset(preset, "--preset");
  if (*dx_option) request.dx_m = dx_m;
  if (*duration_option) request.duration_s = duration_s;
  if (*closure_option) request.closure = app::parse_closure(closure, "--closure");
  if (*alpha_option) request.artificial_viscosity_alpha = alpha;
  if (*eta_max_option) request.eta_max_Pa_s = eta_max;
  if (*viscous_option)
    request.viscous_scheme = app::parse_viscous_scheme(viscous_step, "--viscous-step");
  if (*tolerance_option) request.implicit_tolerance = tolerance;
  if (*out_option) request.out_dir = out_dir;
  if (*checkpoint_option) request.checkpoint_interval_min = checkpoint_min;
  return run_command(request, resume_dir);
}
