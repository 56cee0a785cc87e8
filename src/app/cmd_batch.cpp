// `pierflow batch SITE... --out DIR [--shard i/n]`: a portfolio of sites (docs/running.md).
#include <iostream>

#include "commands.hpp"
#include "pierflow/driver/batch.hpp"
#include "stop_signal.hpp"

namespace pierflow::app {
namespace {

struct BatchOptions {
  std::vector<std::string> sites;
  std::string out, shard, preset, closure, resume;
  double dx_m = 0.0, duration_s = 0.0, alpha = 0.0;
  int threads = 0;
  bool force = false;
  bool confirmed = false;
  CLI::Option *shard_option = nullptr, *preset_option = nullptr, *dx_option = nullptr,
              *duration_option = nullptr, *closure_option = nullptr, *alpha_option = nullptr;
};

}  // namespace

void add_batch_command(CLI::App& cli, int& exit_code) {
  CLI::App* cmd = cli.add_subcommand(
      "batch", "run and assess a portfolio of sites; one index page links the reports");
  auto o = std::make_shared<BatchOptions>();
  CLI::Option* sites = cmd->add_option("SITE", o->sites, "site files (YAML)")->expected(1, -1);
  CLI::Option* out =
      cmd->add_option("--out", o->out, "directory for the run directories and the index");
  o->shard_option = cmd->add_option(
      "--shard", o->shard, "i/n: run only the i-th of n deterministic subsets (1 <= i <= n)");
  o->preset_option = cmd->add_option("--preset", o->preset, "resolution preset for every site")
                         ->check(CLI::IsMember({"quick", "standard", "fine", "paper"}));
  o->dx_option = cmd->add_option("--dx", o->dx_m, "particle spacing, m, for every site")
                     ->check(positive());
  o->duration_option =
      cmd->add_option("--duration", o->duration_s, "simulated time, s, for every site")
          ->check(positive());
  o->closure_option =
      cmd->add_option("--closure", o->closure, "turbulence closure for every site: auto, on, off")
          ->check(CLI::IsMember({"auto", "on", "off"}));
  o->alpha_option = cmd->add_option("--artificial-viscosity", o->alpha,
                                    "Monaghan alpha in [0, 1] for every site, 0 = off")
                        ->check(in_range(0.0, 1.0));
  cmd->add_option("--threads", o->threads, "OpenMP threads")->check(positive());
  cmd->add_flag("--force", o->force, "replace the completed runs of the sites in DIR");
  CLI::Option* yes = cmd->add_flag(
      "--yes", o->confirmed,
      "run every site even when its run is estimated at more than 6 h or 10 GB");
  CLI::Option* force = cmd->get_option("--force");
  cmd->add_option("--resume", o->resume,
                  "continue the stopped batch (with --shard: shard) in DIR: completed sites kept, "
                  "stopped runs resumed")
      ->excludes(sites, out, o->preset_option, o->dx_option, o->duration_option,
                 o->closure_option, o->alpha_option, force, yes);
  cmd->callback([o, &exit_code] {
    exit_code = run_command_body<InputError>([&] {
      if (o->resume.empty() && (o->sites.empty() || o->out.empty())) {
        throw InputError("batch: give the site files and --out, or --resume DIR");
      }
      std::optional<Shard> shard;
      if (*o->shard_option) shard = parse_shard(o->shard);
      install_stop_handlers();
      if (!o->resume.empty()) {
        return run_batch(resume_batch(o->resume, shard, o->threads), std::cout, std::cerr,
                         &stop_signal());
      }
      BatchRequest request;
      for (const std::string& s : o->sites) request.sites.emplace_back(s);
      request.out_dir = o->out;
      request.shard = shard;
      if (*o->preset_option) request.overrides.preset = parse_preset(o->preset, "--preset");
      if (*o->dx_option) request.overrides.dx_m = o->dx_m;
      if (*o->duration_option) request.overrides.duration_s = o->duration_s;
      if (*o->closure_option) request.overrides.closure = parse_closure(o->closure, "--closure");
      if (*o->alpha_option) request.overrides.artificial_viscosity_alpha = o->alpha;
      request.overrides.threads = o->threads;
      request.overrides.force = o->force;
      request.overrides.confirmed = o->confirmed;
      return run_batch(request, std::cout, std::cerr, &stop_signal());
    });
  });
}

}  // namespace pierflow::app
