#pragma once
// Verlet neighbour lists with a skin (Verlet 1967; Allen & Tildesley, Computer Simulation of
// Liquids, 2nd ed. 2017, §5.3): every pair closer than the kernel support plus a skin when the
// lists are built. The lists stay complete, and the pair loops need not test the candidates of
// 27 cells, until some particle has moved half the skin; the solver then re-sorts and rebuilds.
//
// The lists are half lists: each pair is listed once, so a pass evaluates it once and adds its
// equal and opposite parts to both particles (Newton's third law). Fluid particle i lists its
// fluid neighbours j > i and all its boundary neighbours; boundary particles list nothing
// (boundary-boundary pairs change nothing, and a fluid-boundary pair is the fluid's).
//
// Adding to the neighbour j from the thread that handles i would race, so the passes follow a
// colour schedule (docs/theory.md §5): the fluid grid is cut into columns of 2 x 2 cells along
// its shortest axis, the axis it numbers its cells along fastest (1 cell wide across a short axis,
// so that a small domain still has columns to share in every colour; in a domain too small for 8
// columns in every colour, the shortest axis is cut too, into blocks), and the columns are coloured
// so that two of one colour are at least two cells apart. A pair reaches at most one cell out of
// the column of i, so the tasks of one colour write disjoint particles and run in parallel. A task
// of a later colour shares particles only with the tasks of earlier colours whose columns lie
// within two cells of its own: it waits for those (not for a whole colour), so that a thread that
// finished its share of a colour goes on with the next. Every particle therefore receives its pair
// terms in one fixed order (colour, task, list order), whatever the number of threads: the sums are
// bitwise independent of the thread count.
#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "pierflow/sph/cell_grid.hpp"

namespace pierflow::sph {

class NeighbourList {
 public:
  // A contiguous run of sorted fluid indices [begin, end).
  struct Run {
    std::uint32_t begin, end;
  };

  // Lists the pairs closer than radius_m among positions (x, y, z) of a store whose active fluid
  // is [0, fluid_count) and whose boundary particles are [wall_begin, x.size()). Both grids must
  // have been binned with these positions (the fluid part sorted by cell) and have cells no
  // smaller than radius_m. A particle is never its own neighbour.
  void build(std::span<const double> x, std::span<const double> y, std::span<const double> z,
             std::size_t fluid_count, std::size_t wall_begin, const CellGrid& fluid_grid,
             const CellGrid& wall_grid, double radius_m);

  // Fluid particle i: fluid neighbours j > i at entries [fluid_first(i), wall_first(i)),
  // boundary neighbours at [wall_first(i), fluid_end(i)).
  std::uint32_t fluid_first(std::size_t i) const { return fluid_off_[2 * i]; }
  std::uint32_t wall_first(std::size_t i) const { return fluid_off_[2 * i + 1]; }
  std::uint32_t fluid_end(std::size_t i) const { return fluid_off_[2 * i + 2]; }

  // Neighbour index of every entry.
  const std::uint32_t* index() const { return index_.data(); }
  // Periodic image code of every entry of particle i (see image_shift()), or nullptr when none of
  // its neighbours lies across a periodic side (always, in a domain without periodic axes).
  const std::uint8_t* images(std::size_t store_index) const {
    return wrapped_.empty() || !wrapped_[store_index] ? nullptr : image_.data();
  }
  // The shift (m) to add to a neighbour's position for image code k (0..26).
  const std::array<double, 3>& image_shift(std::uint8_t k) const { return shift_[k]; }

  // The colour schedule: colours 0 .. colours() - 1, run in order; colour c has the tasks
  // [colour_first(c), colour_first(c + 1)); task t covers the fluid runs task_runs(t), in order.
  std::size_t colours() const { return colour_off_.size() - 1; }
  std::uint32_t colour_first(std::size_t c) const { return colour_off_[c]; }
  std::span<const Run> task_runs(std::uint32_t t) const {
    return std::span(runs_).subspan(task_off_[t], task_off_[t + 1] - task_off_[t]);
  }
  std::uint32_t tasks() const { return colour_off_.back(); }
  // The work of task t: its particles plus their list entries.
  std::uint64_t task_work(std::uint32_t t) const { return task_work_[t]; }
  // The block of the fluid grid that task t covers, 0 .. blocks() - 1: the same block keeps its
  // number from one rebuild to the next.
  std::uint32_t task_block(std::uint32_t t) const { return task_block_[t]; }
  std::uint32_t blocks() const { return blocks_; }
  // The tasks of earlier colours that write some particle task t can write too (their blocks
  // lie closer than two cells to its block on every axis): t must start after them.
  std::span<const std::uint32_t> task_waits(std::uint32_t t) const {
    return std::span(waits_).subspan(wait_off_[t], wait_off_[t + 1] - wait_off_[t]);
  }

  std::size_t entries() const { return index_.size(); }
  // Heap bytes the lists hold.
  std::size_t bytes() const;

 private:
  void build_schedule(const CellGrid& fluid_grid);

  std::vector<std::uint32_t> fluid_off_;  // 2 fluid_count + 1 offsets
  std::vector<std::uint32_t> index_;
  std::vector<std::uint8_t> image_;    // per entry, only in a periodic domain
  std::vector<std::uint8_t> wrapped_;  // per fluid index: 1 if any entry has a non-zero image
  std::vector<std::uint32_t> count_;   // scratch: entries per particle while building
  std::array<std::array<double, 3>, 27> shift_{};
  std::vector<Run> runs_;
  std::vector<std::uint32_t> task_off_;    // tasks + 1 offsets into runs_
  std::vector<std::uint64_t> task_work_;   // work of each task
  std::vector<std::uint32_t> colour_off_;  // colours + 1 offsets into the tasks
  std::vector<std::uint32_t> task_block_;  // block of each task
  std::vector<std::uint32_t> wait_off_;    // tasks + 1 offsets into waits_
  std::vector<std::uint32_t> waits_;
  std::uint32_t blocks_ = 0;
};

}  // namespace pierflow::sph
