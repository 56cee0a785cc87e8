#include "pierflow/driver/progress.hpp"

#include <fmt/format.h>

#include <cmath>
#include <utility>

namespace pierflow::driver {

namespace {

constexpr auto kTerminalRefresh = std::chrono::milliseconds(200);
constexpr auto kQuietLimit = std::chrono::seconds(30);
constexpr double kLineFraction = 0.05;

}  // namespace

std::string format_duration(double seconds) {
  if (!std::isfinite(seconds) || seconds < 0.0) return "?";
  const long s = std::lround(seconds);
  if (s >= 3600) return fmt::format("{}h{:02d}m", s / 3600, (s % 3600) / 60);
  if (s >= 60) return fmt::format("{}m{:02d}s", s / 60, s % 60);
  return fmt::format("{}s", s);
}

ProgressReporter::ProgressReporter(std::ostream* out, ProgressStyle style, double duration_s,
                                   double start_time_s, long start_steps)
    : out_(out),
      style_(out ? style : ProgressStyle::quiet),
      duration_s_(duration_s),
      start_time_s_(start_time_s),
      start_steps_(start_steps),
      start_(Clock::now()),
      last_print_(start_) {}

std::string ProgressReporter::line(const sph::Solver& solver, Clock::time_point now) const {
  const double wall_s = std::chrono::duration<double>(now - start_).count();
  const double t = solver.time(), done_s = t - start_time_s_;  // simulated in this session
  const double eta_s = done_s > 0.0 ? wall_s * std::max(duration_s_ - t, 0.0) / done_s : NAN;
  const double rate = wall_s > 0.0 ? static_cast<double>(solver.steps() - start_steps_) *
                                         static_cast<double>(solver.particles().size()) / wall_s
                                   : 0.0;
  std::string solve;  // the implicit viscous step's conjugate-gradient iterations
  if (const sph::Solver::ViscousStats& v = solver.viscous_stats(); v.solves > 0)
    solve = fmt::format("  CG {} it/step (mean {:.1f})", v.last_iterations,
                        static_cast<double>(v.total_iterations) / static_cast<double>(v.solves));
  return fmt::format(
      "t = {:.4f} / {:g} s ({:4.1f} %)  step {}  dt {:.3g} s{}  ETA {}  {:.3g} "
      "particle-steps/s",
      t, duration_s_, 100.0 * std::min(t / duration_s_, 1.0), solver.steps(), solver.last_dt(),
      solve, format_duration(eta_s), rate);
}

void ProgressReporter::update(const sph::Solver& solver) {
  if (style_ == ProgressStyle::quiet) return;
  const Clock::time_point now = Clock::now();
  if (style_ == ProgressStyle::terminal) {
    if (now - last_print_ < kTerminalRefresh) return;
    *out_ << '\r' << line(solver, now) << "\x1b[K" << std::flush;
    printed_step_ = solver.steps();
    last_print_ = now;
    return;
  }
  const double fraction = solver.time() / duration_s_;
  if (fraction < next_fraction_ && now - last_print_ < kQuietLimit) return;
  *out_ << line(solver, now) << '\n' << std::flush;
  while (next_fraction_ <= fraction) next_fraction_ += kLineFraction;
  printed_step_ = solver.steps();
  last_print_ = now;
}

void ProgressReporter::finish(const sph::Solver& solver) {
  if (style_ == ProgressStyle::quiet) return;
  const Clock::time_point now = Clock::now();
  if (style_ == ProgressStyle::terminal) {
    *out_ << '\r' << line(solver, now) << "\x1b[K\n" << std::flush;
  } else if (printed_step_ != solver.steps()) {
    *out_ << line(solver, now) << '\n' << std::flush;
  }
  printed_step_ = solver.steps();
}

void StageProgress::begin(std::string task) {
  end();
  if (!out_) return;
  task_ = std::move(task);
  open_ = true;
  start_ = Clock::now();
  print(task_ + " ...");
}

void StageProgress::stage(std::string_view stage) {
  if (!open_) return;
  const double s = std::chrono::duration<double>(Clock::now() - start_).count();
  print(fmt::format("{}: {} ... ({})", task_, stage, format_duration(s)));
}

void StageProgress::end() {
  if (!open_) return;
  open_ = false;
  const double s = std::chrono::duration<double>(Clock::now() - start_).count();
  if (s < 1.0) {
    *out_ << "\r\x1b[K" << std::flush;  // a task that took no time leaves no line
  } else {
    *out_ << fmt::format("\r{}: done in {}\x1b[K\n", task_, format_duration(s)) << std::flush;
  }
}

void StageProgress::abandon() {
  if (!open_) return;
  open_ = false;
  *out_ << "\r\x1b[K" << std::flush;
}

void StageProgress::print(std::string_view text) {
  *out_ << '\r' << text << "\x1b[K" << std::flush;
}

}  // namespace pierflow::driver
