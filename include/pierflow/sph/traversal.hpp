#pragma once
// How the passes walk particles and pairs: the listed neighbours of a particle a chunk at a time
// (for_each_near), the particles of the cells near a point (for_each_in_ranges), the fluid in the
// colour schedule of the neighbour lists (for_each_coloured, docs/theory.md §5) and the
// per-particle loops that keep each particle on the thread that works on it (for_each_owned,
// for_each_part). No physics: the passes (the pass headers of src/sph, viscous_solve.cpp) call
// these with their own pair terms. Internal to the solver (namespace detail); public so that the
// tests can check the pair selection against the lists.
#include <omp.h>

#include <algorithm>
#include <array>
#include <cassert>
#include <cstdint>
#include <span>
#include <tuple>
#include <vector>

#include "pierflow/sph/cell_grid.hpp"
#include "pierflow/sph/neighbour_list.hpp"
#include "pierflow/sph/particles.hpp"
#include "pierflow/sph/task_balance.hpp"

namespace pierflow::sph::detail {

// The listed neighbours of one particle within the support, a chunk at a time: x_ij = x_i -
// (x_j + image shift), 0 < |x_ij|^2 < support^2, in list order. The squared distance is not
// stored (one store less per entry in the compaction): the pair loops recompute it in their SIMD
// lanes with the same operations, so bitwise the same.
struct Near {
  static constexpr std::uint32_t capacity = 128;
  std::uint32_t j[capacity];
  double dx[capacity], dy[capacity], dz[capacity];
  double r2(std::uint32_t k) const { return dx[k] * dx[k] + dy[k] * dy[k] + dz[k] * dz[k]; }
};

// Calls f(near, m) for the listed neighbours of particle i, entries [b, e), within the support,
// m <= Near::capacity at a time, in list order. Each chunk of entries is first compacted into the
// ones within the support, without a branch per entry (which list entries lie in the skin is
// close to random), so that the pair terms run over a dense buffer without branching on the
// distance, and can run in SIMD lanes.
template <class F>
inline void for_each_near(const ParticleStore& P, const NeighbourList& L, std::uint32_t i,
                          std::uint32_t b, std::uint32_t e, double support2, F&& f) {
  Near near;
  const double* x = P.x.data();
  const double* y = P.y.data();
  const double* z = P.z.data();
  const std::uint32_t* idx = L.index();
  const std::uint8_t* image = L.images(i);
  const double xi = x[i], yi = y[i], zi = z[i];
  for (std::uint32_t kb = b; kb < e; kb += Near::capacity) {
    const std::uint32_t ke = std::min(e, kb + Near::capacity);
    std::uint32_t m = 0;
    auto keep = [&](std::uint32_t j, double dx, double dy, double dz) {
      const double r2 = dx * dx + dy * dy + dz * dz;
      near.j[m] = j, near.dx[m] = dx, near.dy[m] = dy, near.dz[m] = dz;
      m += static_cast<std::uint32_t>((r2 < support2) & (r2 > 0.0));
    };
    if (image) {
      for (std::uint32_t k = kb; k < ke; ++k) {
        const std::uint32_t j = idx[k];
        const std::array<double, 3>& sh = L.image_shift(image[k]);
        keep(j, xi - (x[j] + sh[0]), yi - (y[j] + sh[1]), zi - (z[j] + sh[2]));
      }
    } else {
      for (std::uint32_t k = kb; k < ke; ++k) {
        const std::uint32_t j = idx[k];
        keep(j, xi - x[j], yi - y[j], zi - z[j]);
      }
    }
    f(near, m);
  }
}

// Calls f(near, m) for the particles j of the ranges within the support of the point
// (xi, yi, zi), r2 < support^2 (a particle of the ranges at the point itself included), m <=
// Near::capacity at a time, in range order; x_ij = (dx, dy, dz) = x_i - (x_j + shift).
template <class F>
inline void for_each_in_ranges(const ParticleStore& P, double xi, double yi, double zi,
                               const NeighbourRange* rg, int nr, double support2, F&& f) {
  Near near;
  std::uint32_t m = 0;
  for (int r = 0; r < nr; ++r) {
    const double sx = xi - rg[r].sx, sy = yi - rg[r].sy, sz = zi - rg[r].sz;
    for (std::uint32_t j = rg[r].begin; j < rg[r].end; ++j) {
      const double dx = sx - P.x[j], dy = sy - P.y[j], dz = sz - P.z[j];
      const double r2 = dx * dx + dy * dy + dz * dz;
      near.j[m] = j, near.dx[m] = dx, near.dy[m] = dy, near.dz[m] = dz;
      m += static_cast<std::uint32_t>(r2 < support2);
      if (m == Near::capacity) f(near, m), m = 0;
    }
  }
  if (m > 0) f(near, m);
}

// Calls visit(i) for the fluid particles of task t, in order.
template <class F>
inline void for_each_in_task(const NeighbourList& L, std::uint32_t t, F& visit) {
  for (const NeighbourList::Run& run : L.task_runs(t)) {
    for (std::uint32_t i = run.begin; i < run.end; ++i) visit(i);
  }
}

// Calls visit(i) for every active fluid particle in the colour schedule of the lists: the tasks
// of one colour shared among the threads by the pass's balance (task_balance.hpp, planned for
// these lists and the threads of this parallel region), colour by colour, each task once the close
// tasks of earlier colours it waits for have finished (a thread first runs those of its share that
// are ready, then the others as they become so); the balance learns what each task took. Must be
// called by every thread of a parallel region, after a barrier that follows the plan; ends with a
// barrier.
template <class F>
inline void for_each_coloured(const NeighbourList& L, TaskBalance& balance, F&& visit) {
  const auto me = static_cast<unsigned>(omp_get_thread_num());
  auto run = [&](std::uint32_t t) {
    const double t0 = omp_get_wtime();
    for_each_in_task(L, t, visit);
    balance.took(t, omp_get_wtime() - t0);
    balance.finish(t);
  };
  std::vector<std::uint32_t> later;  // tasks of the colour not ready when first reached
  for (std::size_t c = 0; c < L.colours(); ++c) {
    const auto [first, end] = balance.share(c, me);
    later.clear();
    for (std::uint32_t t = first; t < end; ++t) {
      if (balance.ready(L, t))
        run(t);
      else
        later.push_back(t);
    }
    for (const std::uint32_t t : later) {
      balance.wait_for(L, t);
      run(t);
    }
  }
#pragma omp barrier
#pragma omp single
  balance.record(L);
}

// How far ahead of its stores a per-particle loop on several threads claims the lines it will
// write (for_each_owned, for_each_part), in cache lines of 8 doubles.
inline constexpr unsigned claim_ahead_lines = 4;

// The calling thread's shares of the balance, task by task in the order for_each_owned visits
// them, in pieces [begin, end) that each lie within one run and within one cache line of a field
// of doubles (8 values).
class OwnedLines {
 public:
  OwnedLines(const NeighbourList& L, const TaskBalance& balance, unsigned me)
      : L_(L), balance_(balance), me_(me) {
    if (L_.colours() == 0) return;
    std::tie(t_, end_) = balance_.share(0, me_);
    if (t_ < end_) enter_task();
  }
  bool next(std::uint32_t& begin, std::uint32_t& end) {
    for (;;) {
      if (r_ < runs_.size()) {
        const std::uint32_t run_end = runs_[r_].end;
        if (pos_ < run_end) {
          begin = pos_;
          end = std::min((pos_ | 7u) + 1u, run_end);
          pos_ = end;
          return true;
        }
        if (++r_ < runs_.size()) pos_ = runs_[r_].begin;
        continue;
      }
      if (c_ >= L_.colours()) return false;
      ++t_;
      while (t_ >= end_) {
        if (++c_ >= L_.colours()) return false;
        std::tie(t_, end_) = balance_.share(c_, me_);
      }
      enter_task();
    }
  }

 private:
  void enter_task() {
    runs_ = L_.task_runs(t_);
    r_ = 0;
    if (!runs_.empty()) pos_ = runs_[0].begin;
  }
  const NeighbourList& L_;
  const TaskBalance& balance_;
  unsigned me_;
  std::size_t c_ = 0;
  std::uint32_t t_ = 0, end_ = 0;
  std::span<const NeighbourList::Run> runs_;
  std::size_t r_ = 0;
  std::uint32_t pos_ = 0;
};

// Calls visit(i) for the active fluid particles of the tasks that the calling thread runs in the
// balance's shares (planned for these lists and the threads of this parallel region), every
// colour, without waiting: a per-particle loop that keeps each particle on the thread that works
// on it in the pair passes, and in that thread's cache. A per-particle loop gives the same
// results on any partition.
//
// written: the fields the loop writes, Per values a particle. Some of their lines are held by the
// other cores, which read those particles as neighbours in the last pair pass or added to their
// sums, and a store to such a line waits for it to be handed over: on two cores a cache line's
// round trip apart (some 350-400 ns), a loop over a thread's own particles ran at half its
// single-thread speed per particle (docs/performance.md). The walk therefore asks for the lines
// it will write a few lines ahead, with intent to write (PREFETCHW where the build has it, a read
// prefetch otherwise), so that the hand-overs overlap. Prefetches change no result.
template <unsigned Per = 1, std::size_t W = 0, class F>
inline void for_each_owned(const NeighbourList& L, const TaskBalance& balance, F&& visit,
                           const std::array<double*, W>& written = {}) {
  assert(static_cast<unsigned>(omp_get_num_threads()) == balance.threads());
  const auto me = static_cast<unsigned>(omp_get_thread_num());
  if constexpr (W == 0) {
    for (std::size_t c = 0; c < L.colours(); ++c) {
      const auto [first, end] = balance.share(c, me);
      for (std::uint32_t t = first; t < end; ++t) for_each_in_task(L, t, visit);
    }
  } else if (balance.threads() == 1) {
    for_each_owned(L, balance, visit);  // a single thread's lines are its own
  } else {
    OwnedLines walk(L, balance, me), lead(L, balance, me);
    std::uint32_t b, e;
    auto claim = [&] {
      if (lead.next(b, e))
        for (const double* f : written)
          for (unsigned k = 0; k < Per; ++k) __builtin_prefetch(f + Per * b + 8 * k, 1, 3);
    };
    for (unsigned k = 0; k < claim_ahead_lines; ++k) claim();
    std::uint32_t begin, end;
    while (walk.next(begin, end)) {
      claim();
      for (std::uint32_t i = begin; i < end; ++i) visit(i);
    }
  }
}

// Calls visit(i) for i in [0, n), cut into one contiguous part per thread of the enclosing
// parallel region, with the lines of the fields written claimed a few lines ahead as in
// for_each_owned.
template <std::size_t W, class F>
inline void for_each_part(std::size_t n, F&& visit, const std::array<double*, W>& written) {
  const auto threads = static_cast<std::size_t>(omp_get_num_threads());
  const auto me = static_cast<std::size_t>(omp_get_thread_num());
  const std::size_t first = n * me / threads, end = n * (me + 1) / threads;
  if (threads == 1) {
    for (std::size_t i = first; i < end; ++i) visit(i);  // a single thread's lines are its own
    return;
  }
  constexpr std::size_t ahead = 8 * claim_ahead_lines;  // values
  for (std::size_t b = first; b < end;) {
    const std::size_t e = std::min((b | 7u) + 1u, end);
    if (b + ahead < end)
      for (const double* f : written) __builtin_prefetch(f + b + ahead, 1, 3);
    for (std::size_t i = b; i < e; ++i) visit(i);
    b = e;
  }
}

}  // namespace pierflow::sph::detail
