#pragma once
// Progress of a run while it steps (docs/running.md): on a terminal one line refreshed in place
// at most five times a second; otherwise a plain line at every 5 % of the simulated time, or
// after 30 s of wall time without one.
#include <chrono>
#include <cstddef>
#include <ostream>
#include <string>
#include <string_view>

#include "pierflow/driver/run.hpp"
#include "pierflow/sph/solver.hpp"

namespace pierflow::driver {

class ProgressReporter {
 public:
  // start_time_s, start_steps: where this session starts (a resumed run's checkpoint), so that
  // the ETA and the rate count this session's simulated time and steps only.
  ProgressReporter(std::ostream* out, ProgressStyle style, double duration_s,
                   double start_time_s = 0.0, long start_steps = 0);

  // Call after every step; cheap when nothing is due.
  void update(const sph::Solver& solver);
  // Prints the final state and ends a refreshed line.
  void finish(const sph::Solver& solver);

 private:
  using Clock = std::chrono::steady_clock;
  std::string line(const sph::Solver& solver, Clock::time_point now) const;

  std::ostream* out_;
  ProgressStyle style_;
  double duration_s_;
  double start_time_s_;
  long start_steps_;
  Clock::time_point start_;
  Clock::time_point last_print_;
  double next_fraction_ = 0.05;  // lines style: next share of the duration to report
  long printed_step_ = -1;       // step of the last line printed
};

// What a run does before its first step on a scene of millions of particles (building the
// scene, setting up the solver, writing the fixed boundary and the first snapshot), which takes
// minutes there: on a terminal one line refreshed in place, naming the task, its current stage
// and the time since the task began, and ended with the task's time, or wiped when the task took
// less than a second; with no terminal (`out` null) nothing (docs/running.md).
class StageProgress {
 public:
  explicit StageProgress(std::ostream* terminal) : out_(terminal) {}
  ~StageProgress() { abandon(); }
  StageProgress(const StageProgress&) = delete;
  StageProgress& operator=(const StageProgress&) = delete;

  // Starts a task ("building the scene"), ending the one before.
  void begin(std::string task);
  // The current stage of the task ("piers").
  void stage(std::string_view stage);
  // Ends the task: "<task>: done in 12s" on its own line, or nothing after less than a second.
  void end();
  // Wipes the line of a task that did not end (an error follows).
  void abandon();

 private:
  using Clock = std::chrono::steady_clock;
  void print(std::string_view text);

  std::ostream* out_;
  std::string task_;
  bool open_ = false;
  Clock::time_point start_;
};

// "1h02m", "4m12s", "38s".
std::string format_duration(double seconds);

}  // namespace pierflow::driver
