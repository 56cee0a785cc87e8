// Throughput benchmark: a 3-D dam break of about 100k particles (the tank of the LAMMPS peer
// case: interior 1.6 x 0.675 x 0.4 m, water column 0.4 x 0.675 x 0.3 m, dp = 0.0125 m, three
// wall layers, open top). Prints particle-steps per second per effect set and thread count, the
// share of time per pass, memory per particle and the cost of each effect set relative to the
// Newtonian one. Not a test: timings depend on the machine (docs/performance.md).
//
// usage: bench_dam_break [--steps N] [--threads 1,2] [--effects SET[,SET...]]
//                        [--kernel cubic-spline|wendland-c2] [--h-over-dx X] [--dp M] [--skin S]
//                        [--box N|NX,NY,NZ] [--rounds R]
//        bench_dam_break --site FILE [--preset P | --dx M] [--closure C] [--artificial-viscosity A]
//                        [--after S] [--steps N] [--threads 1,2] [--rounds R]
// SET: newtonian, artificial-viscosity (the peer's physics), repulsion, bingham, closure,
// bingham-closure, bingham-implicit (bingham with the implicit viscous step at a cap of
// 5.8e5 Pa s), or all. --dp changes the spacing (default 0.0125 m, the peer's): the particle
// count scales as dp^-3, for the scaling curve. --skin sets the Verlet skin (share of the
// support). --box N replaces the tank by a fully periodic cube of N^3 fluid particles (NX,NY,NZ:
// a box of NX x NY x NZ), no walls and no gravity, set moving as a Taylor-Green vortex (1 m/s):
// the same composition at every size, for the solver's scaling alone. --site FILE times a site's
// own scene instead, as `pierflow run FILE` builds it (its particles, settings and effect set at
// t = 0; --preset, --dx, --closure and --artificial-viscosity as for the run) with no outputs: the
// benchmark figure that a whole run of the site is compared with (docs/performance.md); --after S
// runs S seconds of simulated time untimed first (a scene whose debris enters over time). --rounds
// R makes the solvers of all the thread counts at once and runs them in turn, R rounds of steps / R
// steps each, and prints the speed-up of each thread count over the first one round by round:
// adjacent in time, its rounds see the machine at about one speed. Each round also times the
// machine's own ceiling: one loop of arithmetic run alone and then on each of the threads at once
// (in L1, nothing shared), whose speed-up falls below the thread count when the host runs the vCPUs
// on one physical core or takes cycles away; and, between the rounds, how long a cache line takes
// from one thread to the other and back (how far apart the host placed the two), by which the
// speed-ups are also given apart for the rounds run with the vCPUs close and far apart.
#include <omp.h>
#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <memory>
#include <numbers>
#include <optional>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "pierflow/driver/run.hpp"
#include "pierflow/scene/lattice.hpp"
#include "pierflow/sph/solver.hpp"
#include "pierflow/study/plan.hpp"

using namespace pierflow;

namespace {

std::vector<std::string> split(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream ss(s);
  for (std::string t; std::getline(ss, t, ',');) out.push_back(t);
  return out;
}

const std::vector<std::string> kSets = {
    "newtonian", "artificial-viscosity", "repulsion",       "bingham",
    "closure",   "bingham-closure",      "bingham-implicit"};

// The settings of one effect set on the peer's water (rho0 1000 kg/m^3, c0 = 20 sqrt(g hw)).
bool configure(const std::string& set, sph::SolverSettings& s, double dp) {
  s.rho0_kg_m3 = 1000.0;
  s.c0_m_s = 34.31;
  s.eta_b_Pa_s = 1e-3;
  if (set == "newtonian") return true;
  if (set == "artificial-viscosity") {
    // the peer case's physics: inviscid, Monaghan alpha = 0.1, its fixed step scaled with dp
    s.eta_b_Pa_s = 0.0;
    s.artificial_viscosity_alpha = 0.1;
    s.fixed_dt_s = 9.5e-5 * dp / 0.0125;
    return true;
  }
  if (set == "repulsion") {
    s.repulsion_D_m_s2 = 0.5 * 9.81 * 0.3 / dp;  // eq. 19 on the tank, as scenes set it
    s.repulsion_l0_m = dp;
    s.repulsive_groups = std::uint64_t{1} << 1;
    return true;
  }
  const bool bingham = set == "bingham" || set == "bingham-closure" || set == "bingham-implicit";
  if (bingham) {
    s.rho0_kg_m3 = 1910.0;  // case 4 of docs/material.md
    s.eta_b_Pa_s = 1.0;
    s.friction = 0.22;
    s.eta_max_Pa_s = 10.0;
  }
  if (set == "bingham-implicit") {
    // the implicit viscous step at the flume's default cap for case 4 (docs/scenes.md), at the
    // same acoustic step as `bingham`
    s.viscous_scheme = sph::ViscousScheme::backward_euler;
    s.eta_max_Pa_s = 5.8e5;
  }
  if (set == "closure" || set == "bingham-closure") s.smagorinsky_cs = 0.12;
  return bingham || set == "closure";
}

// A solver at one thread count, warmed up by one step (the first touch of every array), with the
// wall time of its timed steps, in total and per round.
struct Timed {
  int threads;
  std::unique_ptr<sph::Solver> solver;
  std::size_t bytes_start;
  long rebuilds_start;
  sph::PassTimes before;
  double wall = 0.0;
  std::vector<double> round_s;

  // `after_s`: simulated seconds run untimed first (at least one step)
  Timed(int t, const sph::SolverSettings& s, const sph::ParticleSet& particles, double after_s)
      : threads(t), solver(std::make_unique<sph::Solver>(s, particles)) {
    do solver->step();
    while (solver->time() < after_s);
    bytes_start = solver->memory_bytes();
    rebuilds_start = solver->list_rebuilds();
    before = solver->pass_times();
  }

  void advance(int steps) {
    const double t0 = omp_get_wtime();
    for (int k = 0; k < steps; ++k) solver->step();
    round_s.push_back(omp_get_wtime() - t0);
    wall += round_s.back();
  }
};

// Seconds for `threads` threads to run `reps` sweeps each of one loop of arithmetic on an array
// of their own in L1: no memory traffic and nothing shared, so on cores of their own they take
// the time of one thread.
double arithmetic_s(int threads, long reps) {
  omp_set_num_threads(threads);
  const double t0 = omp_get_wtime();
  double sum = 0.0;
#pragma omp parallel reduction(+ : sum)
  {
    double a[256];
    for (int i = 0; i < 256; ++i) a[i] = 1.0 + 1e-3 * i;
    for (long r = 0; r < reps; ++r) {
#pragma omp simd
      for (int i = 0; i < 256; ++i) a[i] = 0.999999 * a[i] + 1e-6 * std::sqrt(a[i]);
    }
    for (const double v : a) sum += v;
  }
  const double seconds = omp_get_wtime() - t0;
  if (!(sum > 0.0)) std::abort();  // uses the sums, so that the loops are not optimised away
  return seconds;
}

// Nanoseconds for a cache line to pass from one thread to another and back (two threads spinning
// on one atomic): how far apart the host placed the cores (docs/performance.md, scaling).
double round_trip_ns(long passes) {
  alignas(64) std::atomic<long> ball{0};
  double seconds = 0.0;
#pragma omp parallel num_threads(2)
  {
    const long me = omp_get_thread_num();
    if (omp_get_num_threads() == 2) {
      const double t0 = omp_get_wtime();
      for (long k = 0; k < passes; ++k) {
        // thread 0 holds the ball at even counts, thread 1 at odd ones
        for (long spins = 0; ball.load(std::memory_order_acquire) != 2 * k + me; ++spins)
          if (spins > 100000) std::this_thread::yield();
        ball.store(2 * k + me + 1, std::memory_order_release);
      }
      if (me == 0) seconds = omp_get_wtime() - t0;
    }
  }
  return 1e9 * seconds / passes;
}

// The host has placed the two vCPUs either close (a round trip of 60-125 ns) or far apart
// (300-800 ns), nothing between (docs/performance.md): a round is counted at one placement when
// the round trips before and after it lie on the same side of this.
constexpr double far_trip_ns = 200.0;

// The median of values (not empty).
double median_of(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t m = v.size() / 2;
  return v.size() % 2 ? v[m] : 0.5 * (v[m - 1] + v[m]);
}

void report(const Timed& run, std::size_t n, int steps) {
  const sph::Solver& solver = *run.solver;
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  const sph::PassTimes& pt = solver.pass_times();
  const sph::PassTimes& before = run.before;
  const double total = pt.total() - before.total();
  auto share = [&](double now, double then) { return 100.0 * (now - then) / total; };
  const int t = run.threads;
  std::printf(
      "threads %d: %.3e particle-steps/s (%.2f s for %d steps, simulated %.4f s); "
      "time share: sort+lists %.1f %%, shepard %.1f %%, eos %.1f %%, rates %.1f %%, "
      "forces %.1f %%, viscous solve %.1f %%, integrate %.1f %%\n",
      t, double(n) * steps / run.wall, run.wall, steps, solver.time(),
      share(pt.sort_s, before.sort_s), share(pt.shepard_s, before.shepard_s),
      share(pt.eos_s, before.eos_s), share(pt.rates_s, before.rates_s),
      share(pt.forces_s, before.forces_s), share(pt.solve_s, before.solve_s),
      share(pt.integrate_s, before.integrate_s));
  if (const sph::Solver::ViscousStats& v = solver.viscous_stats(); v.solves > 0)
    std::printf(
        "threads %d: implicit viscous step: %.2f conjugate-gradient iterations a step "
        "(at most %d)\n",
        t, double(v.total_iterations) / double(v.solves), v.max_iterations);
  std::printf(
      "threads %d: memory %.0f bytes/particle before the timed steps, %.0f after them "
      "(store, grids, lists; peak resident %.0f bytes/particle%s); %.1f list entries per "
      "particle, %ld list rebuilds in %d steps\n",
      t, double(run.bytes_start) / n, double(solver.memory_bytes()) / n,
      1024.0 * double(usage.ru_maxrss) / n, run.round_s.size() > 1 ? ", all solvers" : "",
      double(solver.neighbour_entries()) / n, solver.list_rebuilds() - run.rebuilds_start, steps);
}

}  // namespace

int main(int argc, char** argv) {
  int steps = 300;
  std::vector<int> threads = {1, 2};
  std::vector<std::string> sets = {"newtonian"};
  sph::KernelKind kernel = sph::KernelKind::cubic_spline;
  double h_over_dx = 1.3, dp = 0.0125, skin = -1.0;
  std::array<int, 3> box{0, 0, 0};  // particles per axis of the periodic box, 0 for the tank
  int rounds = 1;
  double after_s = 0.0;             // simulated time run before the timed steps
  driver::RunRequest site_request;  // --site: the run of that site instead of the dam break
  for (int a = 1; a + 1 < argc; a += 2) {
    const std::string key = argv[a], value = argv[a + 1];
    if (key == "--site") {
      site_request.site_file = value;
    } else if (key == "--preset" || key == "--closure") {
      try {
        if (key == "--preset")
          site_request.preset = driver::parse_preset(value, "--preset");
        else
          site_request.closure = driver::parse_closure(value, "--closure");
      } catch (const std::exception& e) {
        std::fprintf(stderr, "%s\n", e.what());
        return 2;
      }
    } else if (key == "--after") {
      after_s = std::atof(value.c_str());
    } else if (key == "--artificial-viscosity") {
      site_request.artificial_viscosity_alpha = std::atof(value.c_str());
    } else if (key == "--steps") {
      steps = std::atoi(value.c_str());
    } else if (key == "--threads") {
      threads.clear();
      for (const std::string& t : split(value)) threads.push_back(std::atoi(t.c_str()));
    } else if (key == "--effects") {
      sets = value == "all" ? kSets : split(value);
    } else if (key == "--kernel") {
      kernel =
          value == "wendland-c2" ? sph::KernelKind::wendland_c2 : sph::KernelKind::cubic_spline;
    } else if (key == "--h-over-dx") {
      h_over_dx = std::atof(value.c_str());
    } else if (key == "--dp") {
      dp = std::atof(value.c_str());
    } else if (key == "--dx") {
      site_request.dx_m = std::atof(value.c_str());
    } else if (key == "--skin") {
      skin = std::atof(value.c_str());
    } else if (key == "--box") {
      const std::vector<std::string> n = split(value);
      if (n.size() != 1 && n.size() != 3) {
        std::fprintf(stderr, "--box takes N or NX,NY,NZ\n");
        return 2;
      }
      for (int a = 0; a < 3; ++a) box[a] = std::atoi(n[n.size() == 1 ? 0 : a].c_str());
      if (*std::min_element(box.begin(), box.end()) < 1) {
        std::fprintf(stderr, "--box needs at least one particle along every axis, not %s\n",
                     value.c_str());
        return 2;
      }
    } else if (key == "--rounds") {
      rounds = std::atoi(value.c_str());
    } else {
      std::fprintf(stderr, "unknown option %s\n", key.c_str());
      return 2;
    }
  }

  if (steps < 1 || rounds < 1 || steps % rounds != 0 || threads.empty()) {
    std::fprintf(stderr,
                 "need --steps a multiple of --rounds (>= 1) and at least one thread count\n");
    return 2;
  }

  // a box too big for the machine is refused rather than left to the out-of-memory killer (peak
  // resident 650-900 bytes per particle and solver in the 1e5-1e6 boxes; 900 to be safe)
  const double box_n = double(box[0]) * box[1] * box[2];
  const double box_bytes = box_n * 900.0 * (rounds > 1 ? threads.size() : 1);
  const double ram = double(sysconf(_SC_PHYS_PAGES)) * double(sysconf(_SC_PAGE_SIZE));
  if (box_bytes > 0.8 * ram) {
    std::fprintf(stderr, "--box: %.3g particles need about %.1f GiB, the machine has %.1f\n", box_n,
                 box_bytes / 1073741824.0, ram / 1073741824.0);
    return 2;
  }

  // --site: the run's own scene, whose effect set is the one set timed
  std::optional<driver::PreparedRun> site_run;
  if (!site_request.site_file.empty()) {
    try {
      site_run = driver::prepare_run(site_request);
    } catch (const std::exception& e) {
      std::fprintf(stderr, "--site: %s\n", e.what());
      return 2;
    }
    const std::string key = study::scheme_key(site_run->scene.settings);
    sets = {key.substr(0, key.find(','))};  // the effects, without the kernel and h/dx
  }

  const double g = 9.81, hw = 0.3;
  std::map<std::pair<std::string, int>, double> rate;  // particle-steps/s by set and threads
  for (const std::string& set : sets) {
    sph::SolverSettings s;
    s.dx_m = dp;
    s.h_over_dx = h_over_dx;
    s.kernel = kernel;
    if (!site_run && !configure(set, s, dp)) {
      std::fprintf(stderr, "unknown effect set %s\n", set.c_str());
      return 2;
    }
    sph::ParticleSet set_particles;
    if (site_run) {
      s = site_run->scene.settings;
      set_particles = site_run->scene.particles;
    } else if (box_n > 0) {
      const std::array<double, 3> len{box[0] * dp, box[1] * dp, box[2] * dp};
      std::array<double, 3> k;
      for (int a = 0; a < 3; ++a) k[a] = 2.0 * std::numbers::pi / len[a];
      s.domain.lo = {0.0, 0.0, 0.0};
      s.domain.hi = len;
      s.domain.periodic = {true, true, true};
      s.gravity_m_s2 = {0.0, 0.0, 0.0};
      scene::add_fluid_box(set_particles, {0, 0, 0}, len, dp, [&](double) { return s.rho0_kg_m3; });
      // divergence-free: kx vx_amplitude + ky vy_amplitude = 0
      for (std::size_t i = 0; i < set_particles.size(); ++i) {
        const double x = k[0] * set_particles.x[i], y = k[1] * set_particles.y[i],
                     z = k[2] * set_particles.z[i];
        set_particles.vx[i] = std::sin(x) * std::cos(y) * std::cos(z);
        set_particles.vy[i] = -(k[0] / k[1]) * std::cos(x) * std::sin(y) * std::cos(z);
      }
    } else {
      s.domain.lo = {-4 * dp, -4 * dp, -4 * dp};
      s.domain.hi = {1.6 + 4 * dp, 0.675 + 4 * dp, 0.6};
      scene::add_fluid_box(set_particles, {0, 0, 0}, {0.4, 0.675, hw}, dp, [&](double z) {
        return scene::hydrostatic_density(s.rho0_kg_m3, s.c0_m_s, g, hw, z);
      });
      scene::add_container(set_particles, {0, 0, 0}, {1.6, 0.675, 0.4}, dp, 3, true,
                           {false, false, false}, 1, s.rho0_kg_m3);
    }
    if (skin >= 0.0) s.neighbour_skin = skin;
    const std::size_t n = set_particles.size();
    std::printf(
        "%s: %zu particles (%zu fluid), dp = %.4f m, kernel %s, h/dx = %.2f, "
        "effects %s, %d steps\n",
        site_run    ? site_run->site.name.c_str()
        : box_n > 0 ? "periodic box"
                    : "dam break",
        n, set_particles.count(sph::Kind::fluid), s.dx_m,
        std::string(sph::to_string(s.kernel)).c_str(), s.h_over_dx, set.c_str(), steps);
    // One solver per thread count. With --rounds 1 each runs its steps in turn, made and freed
    // one after the other; with more rounds all are made first and take turns, steps / rounds at
    // a time, so that the machine's drift in speed (tens of percent within minutes on a shared
    // host) falls on every thread count alike.
    std::vector<Timed> runs;
    runs.reserve(threads.size());
    auto start = [&](int t) {
      omp_set_num_threads(t);
      runs.emplace_back(t, s, set_particles, after_s);
    };
    if (rounds > 1)
      for (int t : threads) start(t);
    // the speed-ups round by round, with the machine's ceiling and round trip beside them
    const bool compare = rounds > 1 && threads.size() > 1;
    // round trips before each round and after the last: a short measure (some 2-8 ms) between
    // the rounds, a long one (200,000 passes) before and after them all
    std::vector<double> trip;
    if (compare) trip.push_back(round_trip_ns(200000));
    // the ceiling's sweeps: about 20 ms of arithmetic on one thread
    long reps = 1000;
    if (compare) reps = std::max(1L, std::lround(reps * 0.02 / arithmetic_s(1, reps)));
    std::vector<std::vector<double>> ceiling(threads.size());  // per thread count and round
    for (int r = 0; r < rounds; ++r) {
      if (compare) {
        const double alone = arithmetic_s(threads[0], reps) / threads[0];
        for (std::size_t k = 1; k < threads.size(); ++k)
          ceiling[k].push_back(threads[k] * alone / arithmetic_s(threads[k], reps));
      }
      for (std::size_t k = 0; k < threads.size(); ++k) {
        if (rounds == 1) start(threads[k]);
        Timed& run = runs[k];
        omp_set_num_threads(run.threads);
        run.advance(steps / rounds);
        if (rounds == 1) {
          report(run, n, steps);
          run.solver.reset();
        }
      }
      if (compare) trip.push_back(round_trip_ns(r + 1 < rounds ? 20000 : 200000));
    }
    for (Timed& run : runs) {
      if (rounds > 1) report(run, n, steps);
      rate[{set, run.threads}] = double(n) * steps / run.wall;
    }
    if (compare) {
      for (std::size_t k = 1; k < runs.size(); ++k) {
        std::vector<double> ratio;
        for (int r = 0; r < rounds; ++r) ratio.push_back(runs[0].round_s[r] / runs[k].round_s[r]);
        const auto [lo, hi] = std::minmax_element(ratio.begin(), ratio.end());
        std::printf(
            "threads %d over threads %d, round by round (%d rounds of %d steps): median %.3f "
            "(%.3f-%.3f);",
            runs[k].threads, runs[0].threads, rounds, steps / rounds, median_of(ratio), *lo, *hi);
        for (const double q : ratio) std::printf(" %.3f", q);
        std::printf("\n");
        if (k == 1) {
          std::printf(
              "  a cache line from one thread to the other and back: %.0f ns before the rounds, "
              "%.0f ns after; between them",
              trip.front(), trip.back());
          for (std::size_t r = 1; r + 1 < trip.size(); ++r) std::printf(" %.0f", trip[r]);
          std::printf("\n");
        }
        // the rounds by placement: close, far apart, or moved during the round
        std::vector<double> close, far;
        for (int r = 0; r < rounds; ++r) {
          const bool far_before = trip[r] > far_trip_ns, far_after = trip[r + 1] > far_trip_ns;
          if (far_before == far_after) (far_before ? far : close).push_back(ratio[r]);
        }
        auto placed = [](const std::vector<double>& v) {
          if (v.empty())
            std::printf(" none;");
          else
            std::printf(" %zu, median %.3f;", v.size(), median_of(v));
        };
        std::printf("  rounds at a round trip under %.0f ns before and after:", far_trip_ns);
        placed(close);
        std::printf(" over it:");
        placed(far);
        std::printf(" moved during the round: %zu\n", rounds - close.size() - far.size());
        const std::vector<double>& c = ceiling[k];
        std::printf("  the machine's ceiling in those rounds (arithmetic alone): median %.3f;",
                    median_of(c));
        for (const double q : c) std::printf(" %.3f", q);
        std::printf("\n");
      }
    }
  }
  if (sets.size() > 1 && rate.count({"newtonian", threads.front()})) {
    std::printf("cost per particle-step relative to the Newtonian set:\n");
    for (int t : threads) {
      for (const std::string& set : sets)
        std::printf("  threads %d  %-22s %.2f\n", t, set.c_str(),
                    rate[{"newtonian", t}] / rate[{set, t}]);
    }
  }
  return 0;
}
