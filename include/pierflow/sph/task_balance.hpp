#pragma once
// How the threads share the tasks of the neighbour lists' colour schedule (neighbour_list.hpp)
// in one pair pass, balanced by the seconds each task took in the pass's last run, and which
// tasks of the current run have finished.
#include <cstddef>
#include <cstdint>
#include <utility>
#include <vector>

#include "pierflow/sph/neighbour_list.hpp"

namespace pierflow::sph {

// How the threads share each colour's tasks in one pass: contiguous shares (a thread keeps to
// one part of the domain from colour to colour, and its particles stay in its own cache),
// balanced over the colours so far by the seconds each task's block took in the pass's last run,
// or by the tasks' work (particles plus list entries) until that is known. Measured times balance
// what a work count cannot tell apart (wall and fluid pairs, neighbours within the support or only
// in the skin, caches): on the flume scene the work count left one of 2 threads idle for a quarter
// of the pair passes (docs/performance.md). The shares decide only which thread runs a task: the
// tasks of one colour write disjoint particles, so the sums are bitwise the same for any shares.
// The balance also keeps, for one run of the pass, which tasks have finished (NeighbourList::
// task_waits).
class TaskBalance {
 public:
  // Before a pass: the estimates for the tasks of the lists, and the shares of the given number
  // of threads (one thread).
  void plan(const NeighbourList& list, unsigned threads);
  // The tasks [first, end) of colour c that thread me (of the threads planned for) runs.
  std::pair<std::uint32_t, std::uint32_t> share(std::size_t c, unsigned me) const;
  unsigned threads() const { return threads_; }
  // The seconds task t took; each task is run, and reported, by one thread.
  void took(std::uint32_t t, double seconds) { took_[t] = seconds; }
  // Whether every task of list.task_waits(t) has finished in this run of the pass; wait_for
  // returns once they have.
  bool ready(const NeighbourList& list, std::uint32_t t);
  void wait_for(const NeighbourList& list, std::uint32_t t);
  // Task t has finished in this run of the pass (called by the thread that ran it).
  void finish(std::uint32_t t);
  // After a pass: keeps what each block took (one thread).
  void record(const NeighbourList& list);

 private:
  std::vector<double> block_s_;          // seconds each block took in the last run, < 0 not known
  std::vector<double> took_;             // seconds per task in this run
  std::vector<double> before_;           // prefix sums of the tasks' estimates, tasks + 1
  double s_per_work_ = 1.0;              // seconds per unit of work in the last run
  std::vector<std::uint32_t> finished_;  // per task: the last run of the pass it finished in
  std::uint32_t run_ = 0;                // this run of the pass, counted by plan()
  unsigned threads_ = 1;                 // the threads planned for
  std::vector<std::uint32_t> cut_;       // per colour: threads + 1 bounds of the shares
  std::vector<double> load_;             // scratch of plan(): per thread, its estimates so far
};

}  // namespace pierflow::sph
