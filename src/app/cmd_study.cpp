// `pierflow study SITE.yaml --dx A,B,C ... --out DIR` (docs/accuracy.md): a resolution ladder of
// one site and its convergence table.
#include <unistd.h>

#include <iostream>
#include <map>

#include <fmt/format.h>

#include "pierflow/study/study.hpp"
#include "stop_signal.hpp"
#include "subcommand.hpp"

namespace pierflow::app {

namespace {

struct StudyOptions {
  StudyRequest request;
  std::string site_file, out_dir;
  std::vector<std::string> kernels, closures;
  double duration_s = 0.0;
};

site::Kernel parse_kernel(const std::string& name) {
  static const std::map<std::string, site::Kernel> names{
      {"cubic", site::Kernel::cubic_spline},
      {"cubic-spline", site::Kernel::cubic_spline},
      {"wendland", site::Kernel::wendland_c2},
      {"wendland-c2", site::Kernel::wendland_c2}};
  const auto it = names.find(name);
  if (it == names.end()) {
    throw InputError(fmt::format(
        "--kernel: unknown kernel '{}'; use cubic (cubic-spline) or wendland (wendland-c2)", name));
  }
  return it->second;
}

int run_study_command(StudyOptions& o) {
  StudyRequest& r = o.request;
  r.site_file = o.site_file;
  r.out_dir = o.out_dir;
  for (const std::string& k : o.kernels) r.kernels.push_back(parse_kernel(k));
  for (const std::string& c : o.closures) r.closures.push_back(parse_closure(c, "--closure"));
  StudyControl control;
  control.out = &std::cout;
  control.progress = &std::cerr;
  control.progress_style = ::isatty(STDERR_FILENO) ? ProgressStyle::terminal : ProgressStyle::lines;
  control.stop_signal = &stop_signal();
  install_stop_handlers();
  const std::unique_ptr<FigureSource> figures = default_figure_source();
  return report_study_outcome(r, run_study(r, *figures, control), std::cout);
}

}  // namespace

Subcommand register_study_command(CLI::App& cli) {
  auto o = std::make_shared<StudyOptions>();
  CLI::App* study = cli.add_subcommand(
      "study", "run a resolution ladder of one site and tabulate the convergence of its figures");
  study->add_option("SITE", o->site_file, "site file (YAML, docs/site-format.md)")->required();
  study->add_option("--dx", o->request.dx_m, "particle spacings, m (at least 2, comma-separated)")
      ->required()
      ->delimiter(',')
      ->check(positive());
  study->add_option("--kernel", o->kernels, "kernels to compare: cubic, wendland")->delimiter(',');
  study
      ->add_option("--h-over-dx", o->request.h_over_dx,
                   fmt::format("smoothing length over spacing, in [{:g}, {:g}]", sph::kMinHOverDx,
                               sph::kMaxHOverDx))
      ->delimiter(',')
      ->check(in_range(sph::kMinHOverDx, sph::kMaxHOverDx));
  study
      ->add_option("--regularisation", o->request.eta_max_Pa_s,
                   "regularisation caps eta_max, Pa s (default: docs/scenes.md)")
      ->delimiter(',')
      ->check(positive());
  study
      ->add_option("--solver-tolerance", o->request.implicit_tolerance,
                   "implicit viscous solve tolerances, in g (default 1e-3)")
      ->delimiter(',')
      ->check(in_range(sph::kMinImplicitTolerance_g, sph::kMaxImplicitTolerance_g));
  study->add_option("--closure", o->closures, "turbulence closures to compare: on, off, auto")
      ->delimiter(',');
  CLI::Option* duration =
      study->add_option("--duration", o->duration_s, "simulated time of every run, s")
          ->check(positive());
  study->add_option("--threads", o->request.threads, "OpenMP threads")->check(positive());
  study->add_flag("--yes", o->request.confirmed,
                  "run rungs estimated at more than 6 h or 10 GB of output");
  study->add_option("--out", o->out_dir, "study directory, one run directory per rung inside")
      ->required();
  study->add_flag("--force", o->request.force, "replace the completed runs of an earlier study");
  return {study, [=] {
            if (*duration) o->request.duration_s = o->duration_s;
            return run_guarded([&] { return run_study_command(*o); });
          }};
}

}  // namespace pierflow::app
