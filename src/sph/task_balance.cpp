#include "pierflow/sph/task_balance.hpp"

#include <algorithm>
#include <atomic>
#include <thread>
#include <utility>

namespace pierflow::sph {

void TaskBalance::plan(const NeighbourList& list, unsigned threads) {
  const std::uint32_t tasks = list.tasks();
  if (block_s_.size() != list.blocks()) block_s_.assign(list.blocks(), -1.0);
  took_.assign(tasks, -1.0);
  if (finished_.size() != tasks) finished_.assign(tasks, 0);
  ++run_;  // the tasks that finished in earlier runs are not finished in this one
  before_.resize(tasks + 1);
  before_[0] = 0.0;
  for (std::uint32_t t = 0; t < tasks; ++t) {
    const double known = block_s_[list.task_block(t)];
    const double work = static_cast<double>(list.task_work(t));
    // never zero, so that every task weighs in some thread's load
    before_[t + 1] = before_[t] + std::max(known >= 0.0 ? known : work * s_per_work_, 1e-12);
  }
  // Colour by colour, each thread in turn takes the next tasks while its load (the estimates of
  // what it took in this and the earlier colours) stays below the threads' mean after this colour
  // by more than half the task; the last thread takes the rest. A colour of a few unequal tasks
  // cannot be cut evenly, but the threads do not wait for one another between colours (only for
  // the tasks close to theirs), so what one thread takes too much in one colour it takes less in
  // the next.
  threads_ = std::max(threads, 1u);
  const std::size_t stride = threads_ + 1;
  cut_.resize(list.colours() * stride);
  load_.assign(threads_, 0.0);
  for (std::size_t c = 0; c < list.colours(); ++c) {
    const std::uint32_t tb = list.colour_first(c), te = list.colour_first(c + 1);
    double total = before_[te] - before_[tb];
    for (const double l : load_) total += l;
    const double mean = total / threads_;
    std::uint32_t* cut = cut_.data() + c * stride;
    std::uint32_t t = tb;
    cut[0] = tb;
    for (unsigned k = 0; k + 1 < threads_; ++k) {
      for (; t < te; ++t) {
        const double e = before_[t + 1] - before_[t];
        if (load_[k] + 0.5 * e >= mean) break;
        load_[k] += e;
      }
      cut[k + 1] = t;
    }
    load_[threads_ - 1] += before_[te] - before_[t];
    cut[threads_] = te;
  }
}

std::pair<std::uint32_t, std::uint32_t> TaskBalance::share(std::size_t c, unsigned me) const {
  const std::uint32_t* cut = cut_.data() + c * (threads_ + 1);
  return {cut[me], cut[me + 1]};
}

bool TaskBalance::ready(const NeighbourList& list, std::uint32_t t) {
  for (const std::uint32_t u : list.task_waits(t))
    if (std::atomic_ref<std::uint32_t>(finished_[u]).load(std::memory_order_acquire) != run_)
      return false;
  return true;
}

void TaskBalance::wait_for(const NeighbourList& list, std::uint32_t t) {
  // a wait is short (another thread is finishing a task next to this one): spin, and give the
  // core away only when it is long, as on a machine running more threads than cores
  for (long spins = 0; !ready(list, t);) {
    if (spins < 200000)
      ++spins;
    else
      std::this_thread::yield();
  }
}

void TaskBalance::finish(std::uint32_t t) {
  std::atomic_ref<std::uint32_t>(finished_[t]).store(run_, std::memory_order_release);
}

void TaskBalance::record(const NeighbourList& list) {
  double seconds = 0.0, work = 0.0;
  for (std::uint32_t t = 0; t < list.tasks(); ++t) {
    if (took_[t] < 0.0) continue;
    block_s_[list.task_block(t)] = took_[t];
    seconds += took_[t];
    work += static_cast<double>(list.task_work(t));
  }
  if (seconds > 0.0 && work > 0.0) s_per_work_ = seconds / work;
}

}  // namespace pierflow::sph
