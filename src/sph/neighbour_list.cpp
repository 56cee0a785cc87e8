#include "pierflow/sph/neighbour_list.hpp"

#include <algorithm>
#include <atomic>
#include <limits>
#include <stdexcept>
#include <utility>

namespace pierflow::sph {

namespace {

constexpr std::uint8_t kNoImage = 13;  // image code of a zero shift

int sign(double v) {
  return (v > 0.0) - (v < 0.0);
}

std::uint8_t image_code(const NeighbourRange& r) {
  return static_cast<std::uint8_t>((sign(r.sx) + 1) + 3 * (sign(r.sy) + 1) + 9 * (sign(r.sz) + 1));
}

// Calls visit(i, fr, nfr, wr, nwr) for every fluid particle i, particle by particle in store
// order within each cell, with the fluid (fr) and boundary (wr) neighbour ranges of its cell;
// parallel over cells (each particle is visited by one thread only), each thread calling a copy
// of visit of its own (whose state, a buffer say, is then the thread's).
template <class Visit>
void for_each_fluid(std::uint32_t wall_begin, const CellGrid& fg, const CellGrid& wg,
                    const Visit& visit) {
  const std::uint32_t n_cells = fg.cell_count();
#pragma omp parallel
  {
    Visit own = visit;
    NeighbourRange fr[CellGrid::max_ranges], wr[CellGrid::max_ranges];
#pragma omp for schedule(dynamic, 16)
    for (std::uint32_t c = 0; c < n_cells; ++c) {
      const std::uint32_t fb = fg.cell_begin(c), fe = fg.cell_end(c);
      if (fb == fe) continue;
      const int nfr = fg.neighbour_ranges(c, fr);
      const int nwr = wg.neighbour_ranges(c, wr, wall_begin);
      for (std::uint32_t i = fb; i < fe; ++i) own(i, fr, nfr, wr, nwr);
    }
  }
}

// The first candidate of range r for fluid particle i: its fluid neighbours j > i only.
std::uint32_t first_candidate(const NeighbourRange& r, std::uint32_t i, bool wall_neighbour) {
  return wall_neighbour ? r.begin : std::max(r.begin, i + 1);
}

// How many of the particles [b, e) lie closer than sqrt(radius2) to (sx, sy, sz): a loop without
// branches, in SIMD lanes. The count is summed in doubles (SSE2 has no 64-bit integer compare),
// exactly: whole numbers far below 2^53, so the lanes' order does not matter.
std::uint32_t count_within(const double* __restrict x, const double* __restrict y,
                           const double* __restrict z, std::uint32_t b, std::uint32_t e, double sx,
                           double sy, double sz, double radius2) {
  double m = 0.0;
#pragma omp simd reduction(+ : m)
  for (std::uint32_t j = b; j < e; ++j) {
    const double dx = sx - x[j], dy = sy - y[j], dz = sz - z[j];
    m += dx * dx + dy * dy + dz * dz < radius2 ? 1.0 : 0.0;
  }
  return static_cast<std::uint32_t>(m);
}

// How many candidates of the ranges lie closer than sqrt(radius2) to particle i.
std::uint32_t count_near(const double* x, const double* y, const double* z, std::uint32_t i,
                         const NeighbourRange* rg, int nr, bool wall_neighbour, double radius2) {
  std::uint32_t m = 0;
  for (int r = 0; r < nr; ++r) {
    m += count_within(x, y, z, first_candidate(rg[r], i, wall_neighbour), rg[r].end,
                      x[i] - rg[r].sx, y[i] - rg[r].sy, z[i] - rg[r].sz, radius2);
  }
  return m;
}

// Writes the candidates of the ranges closer than sqrt(radius2) to particle i, in range order,
// to index (and their image codes to image, when not null); returns how many. Every candidate
// is written and the cursor advances only past the near ones (no branch per candidate), so
// index and image need room for all candidates.
std::uint32_t fill_near(const double* x, const double* y, const double* z, std::uint32_t i,
                        const NeighbourRange* rg, int nr, bool wall_neighbour, double radius2,
                        std::uint32_t* index, std::uint8_t* image) {
  std::uint32_t m = 0;
  for (int r = 0; r < nr; ++r) {
    const double sx = x[i] - rg[r].sx, sy = y[i] - rg[r].sy, sz = z[i] - rg[r].sz;
    const std::uint32_t first = m;
    for (std::uint32_t j = first_candidate(rg[r], i, wall_neighbour); j < rg[r].end; ++j) {
      const double dx = sx - x[j], dy = sy - y[j], dz = sz - z[j];
      index[m] = j;
      m += static_cast<std::uint32_t>(dx * dx + dy * dy + dz * dz < radius2);
    }
    if (image) std::fill(image + first, image + m, image_code(rg[r]));
  }
  return m;
}

// Candidates in the ranges: an upper bound of any particle's neighbours among them.
std::uint32_t candidates(const NeighbourRange* rg, int nr) {
  std::uint32_t c = 0;
  for (int r = 0; r < nr; ++r) c += rg[r].end - rg[r].begin;
  return c;
}

// The blocks of one grid axis: first cells (then the cell count) and colours. Two blocks of one
// colour must be at least two cells apart (across a periodic wrap too), as a pair reaches one
// cell beyond the block of i.
struct AxisBlocks {
  std::vector<int> first;
  std::vector<int> colour;
  int colours = 1;
};

void count_colours(AxisBlocks& a) {
  a.colours = *std::max_element(a.colour.begin(), a.colour.end()) + 1;
}

// Blocks 2 cells wide, coloured alternately 0, 1; on a periodic axis the last block takes an odd
// cell (3 wide), and of an odd number of blocks the last gets a third colour.
AxisBlocks two_cell_blocks(int cells, bool periodic) {
  AxisBlocks a;
  const int nb = periodic ? std::max(1, cells / 2) : (cells + 1) / 2;
  for (int b = 0; b < nb; ++b) {
    a.first.push_back(2 * b);
    a.colour.push_back(b % 2);
  }
  a.first.push_back(cells);
  if (periodic && nb > 1 && nb % 2 == 1) a.colour.back() = 2;
  count_colours(a);
  return a;
}

// Blocks 1 cell wide, coloured 0, 1, 2 in turn; on a periodic axis (3 cells or more, as the grid
// ensures) a multiple of 3 blocks, the last one or two taking the cells left over (2 wide).
AxisBlocks one_cell_blocks(int cells, bool periodic) {
  AxisBlocks a;
  const int nb = periodic ? cells / 3 * 3 : cells;
  const int wide_from = periodic ? nb - (cells - nb) : nb;  // blocks from here on are 2 wide
  for (int b = 0; b < nb; ++b) {
    a.first.push_back(b + std::max(0, b - wide_from));
    a.colour.push_back(b % 3);
  }
  a.first.push_back(cells);
  count_colours(a);
  return a;
}

// The fewest blocks of any colour.
int fewest_per_colour(const AxisBlocks& a) {
  std::vector<int> per(a.colours, 0);
  for (int c : a.colour) ++per[c];
  return *std::min_element(per.begin(), per.end());
}

// Whole cells between blocks b and o of an axis (-1 for the same block, 0 for neighbours), the
// shorter way round on a periodic axis of the given number of cells.
int cells_between(const AxisBlocks& a, int b, int o, int cells, bool periodic) {
  if (b == o) return -1;
  const int lo = std::min(b, o), hi = std::max(b, o);
  const int gap = a.first[hi] - a.first[lo + 1];
  return periodic ? std::min(gap, a.first[lo] + cells - a.first[hi + 1]) : gap;
}

// 2-cell blocks; on an axis of under 8 cells where some colour gets only one of them, 1-cell
// blocks in 3 colours if that gives every colour more, so that the threads have tasks to share
// in each colour of a small domain.
AxisBlocks axis_blocks(int cells, bool periodic) {
  AxisBlocks two = two_cell_blocks(cells, periodic);
  const int fewest = fewest_per_colour(two);
  if (cells >= 8 || fewest >= 2) return two;
  AxisBlocks one = one_cell_blocks(cells, periodic);
  return fewest_per_colour(one) > fewest ? one : two;
}

}  // namespace

void NeighbourList::build(std::span<const double> x, std::span<const double> y,
                          std::span<const double> z, std::size_t fluid_count,
                          std::size_t wall_begin, const CellGrid& fluid_grid,
                          const CellGrid& wall_grid, double radius_m) {
  const std::size_t nf = fluid_count;
  const Domain& dom = fluid_grid.domain();
  const bool periodic = dom.periodic[0] || dom.periodic[1] || dom.periodic[2];
  for (int k = 0; k < 27; ++k) {
    const int off[3] = {k % 3 - 1, (k / 3) % 3 - 1, k / 9 - 1};
    for (int a = 0; a < 3; ++a) shift_[k][a] = off[a] * dom.length(a);
  }
  const std::uint32_t wb = static_cast<std::uint32_t>(wall_begin);
  const double radius2 = radius_m * radius_m;

  // 1. count: fluid particle i at 2 i (fluid neighbours) and 2 i + 1 (boundary neighbours)
  const double* px = x.data();
  const double* py = y.data();
  const double* pz = z.data();
  count_.resize(2 * nf);
  for_each_fluid(
      wb, fluid_grid, wall_grid,
      [&](std::uint32_t i, const NeighbourRange* fr, int nfr, const NeighbourRange* wr, int nwr) {
        count_[2 * i] = count_near(px, py, pz, i, fr, nfr, false, radius2);
        count_[2 * i + 1] = count_near(px, py, pz, i, wr, nwr, true, radius2);
      });

  // 2. offsets
  fluid_off_.resize(2 * nf + 1);
  std::uint64_t total = 0;
  for (std::size_t k = 0; k < 2 * nf; ++k) {
    fluid_off_[k] = static_cast<std::uint32_t>(total);
    total += count_[k];
  }
  if (total >= 0xFFFFFFFFull) throw std::length_error("too many neighbour pairs for the lists");
  fluid_off_[2 * nf] = static_cast<std::uint32_t>(total);

  // 3. fill, in the same order: each particle's candidates go through a buffer with room for
  // all of them, then its near ones to its lists
  index_.resize(total);
  image_.resize(periodic ? total : 0);
  wrapped_.assign(periodic ? nf : 0, 0);
  std::vector<std::uint32_t> index;  // copied: one per thread
  std::vector<std::uint8_t> image;
  std::atomic<bool> disagree{false};
  for_each_fluid(
      wb, fluid_grid, wall_grid,
      [&, index, image](std::uint32_t i, const NeighbourRange* fr, int nfr,
                        const NeighbourRange* wr, int nwr) mutable {
        const std::uint32_t room = std::max(candidates(fr, nfr), candidates(wr, nwr));
        if (index.size() < room) index.resize(room), image.resize(periodic ? room : 0);
        std::uint8_t* im = periodic ? image.data() : nullptr;
        const std::pair<const NeighbourRange*, int> lists[2] = {{fr, nfr}, {wr, nwr}};
        for (int w = 0; w < 2; ++w) {
          const std::uint32_t m = fill_near(px, py, pz, i, lists[w].first, lists[w].second, w == 1,
                                            radius2, index.data(), im);
          const std::uint32_t e = fluid_off_[2 * i + w], listed = fluid_off_[2 * i + w + 1] - e;
          if (m != listed) disagree.store(true, std::memory_order_relaxed);
          const std::uint32_t kept = std::min(m, listed);  // never past the particle's slots
          std::copy_n(index.data(), kept, index_.data() + e);
          if (!periodic) continue;
          std::copy_n(im, kept, image_.data() + e);
          wrapped_[i] |= std::any_of(im, im + kept, [](std::uint8_t c) { return c != kNoImage; });
        }
      });
  if (disagree) throw std::logic_error("the neighbour lists' count and fill passes disagree");
  build_schedule(fluid_grid);
}

void NeighbourList::build_schedule(const CellGrid& g) {
  const std::array<int, 3> n = g.cells();
  const Domain& dom = g.domain();
  // The axis with the fewest cells, along which the grid numbers its cells, is not cut (blocks
  // are columns along it): 4 colours rather than 8, so half the synchronisation points, with
  // tasks enough for the threads, and each cell row of a column is one run of consecutive
  // particles. In a domain so small that the columns would leave some colour fewer than 8 blocks,
  // that axis is cut too when it gives every colour more: a colour's few unequal columns are not
  // shared evenly, and where nearly every column lies close to every other (a periodic cube of 7
  // cells) the waits hold the threads together after each colour (docs/performance-log.md).
  const std::array<int, 3>& axes = g.axes();
  const int uncut = axes[0];
  AxisBlocks ax[3];
  for (int a = 0; a < 3; ++a) {
    ax[a] = a == uncut ? AxisBlocks{{0, n[a]}, {0}, 1} : axis_blocks(n[a], dom.periodic[a]);
  }
  // (the uncut axis is one block of one colour: cutting it multiplies the blocks of the fewest
  // colour by the cut's fewest per colour)
  if (fewest_per_colour(ax[0]) * fewest_per_colour(ax[1]) * fewest_per_colour(ax[2]) < 8) {
    AxisBlocks cut = axis_blocks(n[uncut], dom.periodic[uncut]);
    if (fewest_per_colour(cut) > 1) ax[uncut] = std::move(cut);
  }
  const std::size_t nbx = ax[0].first.size() - 1, nby = ax[1].first.size() - 1;
  blocks_ = static_cast<std::uint32_t>(nbx * nby * (ax[2].first.size() - 1));
  task_block_.clear();
  runs_.clear();
  task_off_.assign(1, 0);
  task_work_.clear();
  colour_off_.assign(1, 0);
  for (int kz = 0; kz < ax[2].colours; ++kz) {
    for (int ky = 0; ky < ax[1].colours; ++ky) {
      for (int kx = 0; kx < ax[0].colours; ++kx) {
        for (std::size_t bz = 0; bz + 1 < ax[2].first.size(); ++bz) {
          if (ax[2].colour[bz] != kz) continue;
          for (std::size_t by = 0; by + 1 < ax[1].first.size(); ++by) {
            if (ax[1].colour[by] != ky) continue;
            for (std::size_t bx = 0; bx + 1 < ax[0].first.size(); ++bx) {
              if (ax[0].colour[bx] != kx) continue;
              const std::size_t before = runs_.size();
              // each row of the block along the grid's fastest axis is one run of indices
              const std::size_t bk[3] = {bx, by, bz};
              std::array<int, 3> lo, hi;
              for (int a = 0; a < 3; ++a)
                lo[a] = ax[a].first[bk[a]], hi[a] = ax[a].first[bk[a] + 1];
              std::array<int, 3> q;
              for (q[axes[2]] = lo[axes[2]]; q[axes[2]] < hi[axes[2]]; ++q[axes[2]]) {
                for (q[axes[1]] = lo[axes[1]]; q[axes[1]] < hi[axes[1]]; ++q[axes[1]]) {
                  q[axes[0]] = lo[axes[0]];
                  const std::uint32_t b = g.cell_begin(g.cell_index(q[0], q[1], q[2]));
                  q[axes[0]] = hi[axes[0]] - 1;
                  const std::uint32_t e = g.cell_end(g.cell_index(q[0], q[1], q[2]));
                  if (b < e) runs_.push_back({b, e});
                }
              }
              if (runs_.size() > before) {
                task_off_.push_back(static_cast<std::uint32_t>(runs_.size()));
                // a task's work: its particles and their list entries
                std::uint64_t w = 0;
                for (std::size_t r = before; r < runs_.size(); ++r)
                  w += (runs_[r].end - runs_[r].begin) +
                       (fluid_off_[2 * runs_[r].end] - fluid_off_[2 * runs_[r].begin]);
                task_work_.push_back(w);
                task_block_.push_back(static_cast<std::uint32_t>(bx + nbx * (by + nby * bz)));
              }
            }
          }
        }
        colour_off_.push_back(static_cast<std::uint32_t>(task_off_.size() - 1));
      }
    }
  }

  // What each task waits for: a pair of i reaches one cell beyond i's block, so two tasks can
  // write the same particle only if their blocks lie closer than two cells on every axis (two
  // blocks of one colour never do). Per axis, the blocks closer than that to each block:
  std::array<std::vector<std::vector<int>>, 3> close;
  for (int a = 0; a < 3; ++a) {
    const int nb = static_cast<int>(ax[a].first.size()) - 1;
    close[a].assign(nb, {});
    for (int b = 0; b < nb; ++b)
      for (int o = 0; o < nb; ++o)
        if (cells_between(ax[a], b, o, n[a], dom.periodic[a]) < 2) close[a][b].push_back(o);
  }
  constexpr std::uint32_t none = std::numeric_limits<std::uint32_t>::max();
  std::vector<std::uint32_t> task_of(blocks_, none);
  for (std::uint32_t t = 0; t < tasks(); ++t) task_of[task_block_[t]] = t;
  wait_off_.assign(1, 0);
  waits_.clear();
  for (std::uint32_t t = 0; t < tasks(); ++t) {
    const std::uint32_t b = task_block_[t];
    const auto bx = static_cast<int>(b % nbx), by = static_cast<int>(b / nbx % nby),
               bz = static_cast<int>(b / (nbx * nby));
    for (int oz : close[2][bz])
      for (int oy : close[1][by])
        for (int ox : close[0][bx]) {
          // tasks are numbered colour by colour: a close task numbered before t is of an
          // earlier colour (none is a task of no block, numbered after every task)
          const std::uint32_t u = task_of[ox + nbx * (oy + nby * oz)];
          if (u < t) waits_.push_back(u);
        }
    wait_off_.push_back(static_cast<std::uint32_t>(waits_.size()));
  }
}

std::size_t NeighbourList::bytes() const {
  return sizeof(std::uint32_t) * (fluid_off_.capacity() + index_.capacity() + count_.capacity() +
                                  task_off_.capacity() + colour_off_.capacity()) +
         sizeof(Run) * runs_.capacity() + sizeof(std::uint64_t) * task_work_.capacity() +
         sizeof(std::uint32_t) *
             (task_block_.capacity() + wait_off_.capacity() + waits_.capacity()) +
         image_.capacity() + wrapped_.capacity();
}

}  // namespace pierflow::sph
