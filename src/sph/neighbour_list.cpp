#include "pierflow/sph/neighbour_list.hpp"

#include <algorithm>
#include <stdexcept>

namespace pierflow::sph {

namespace {

constexpr std::uint8_t kNoImage = 13;  // image code of a zero shift

int sign(double v) {
  return (v > 0.0) - (v < 0.0);
}

std::uint8_t image_code(const NeighbourRange& r) {
  return static_cast<std::uint8_t>((sign(r.sx) + 1) + 3 * (sign(r.sy) + 1) + 9 * (sign(r.sz) + 1));
}

// Calls pair(i, j, image, wall_neighbour) for every listed pair: fluid particle i with its fluid
// neighbours j > i and all its boundary neighbours, particle by particle in store order within
// each cell, neighbours in the grids' range order; parallel over cells (each particle is visited
// by one thread only).
template <class Pair>
void visit_pairs(std::span<const double> x, std::span<const double> y, std::span<const double> z,
                 std::uint32_t wall_begin, const CellGrid& fg, const CellGrid& wg, double radius2,
                 Pair&& pair) {
  const std::uint32_t n_cells = fg.cell_count();
#pragma omp parallel
  {
    NeighbourRange fr[CellGrid::max_ranges], wr[CellGrid::max_ranges];
#pragma omp for schedule(dynamic, 16)
    for (std::uint32_t c = 0; c < n_cells; ++c) {
      const std::uint32_t fb = fg.cell_begin(c), fe = fg.cell_end(c);
      if (fb == fe) continue;
      const int nfr = fg.neighbour_ranges(c, fr);
      const int nwr = wg.neighbour_ranges(c, wr, wall_begin);
      auto scan = [&](std::uint32_t i, const NeighbourRange* rg, int nr, bool wall_neighbour) {
        for (int r = 0; r < nr; ++r) {
          const double sx = x[i] - rg[r].sx, sy = y[i] - rg[r].sy, sz = z[i] - rg[r].sz;
          const std::uint8_t code = image_code(rg[r]);
          for (std::uint32_t j = wall_neighbour ? rg[r].begin : std::max(rg[r].begin, i + 1);
               j < rg[r].end; ++j) {
            const double dx = sx - x[j], dy = sy - y[j], dz = sz - z[j];
            if (dx * dx + dy * dy + dz * dz < radius2) pair(i, j, code, wall_neighbour);
          }
        }
      };
      for (std::uint32_t i = fb; i < fe; ++i) {
        scan(i, fr, nfr, false);
        scan(i, wr, nwr, true);
      }
    }
  }
}

// The blocks of one grid axis: first cells (then the cell count) and colours. Blocks are 2 cells
// wide; on a periodic axis the last block takes an odd cell (3 wide), and of an odd number of
// blocks the last gets a third colour, so that two blocks of one colour are at least two cells
// apart across the wrap as well.
struct AxisBlocks {
  std::vector<int> first;
  std::vector<int> colour;
  int colours = 1;
};

AxisBlocks axis_blocks(int cells, bool periodic) {
  AxisBlocks a;
  const int nb = periodic ? std::max(1, cells / 2) : (cells + 1) / 2;
  for (int b = 0; b < nb; ++b) {
    a.first.push_back(2 * b);
    a.colour.push_back(b % 2);
  }
  a.first.push_back(cells);
  if (periodic && nb > 1 && nb % 2 == 1) a.colour.back() = 2;
  a.colours = *std::max_element(a.colour.begin(), a.colour.end()) + 1;
  return a;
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
  count_.assign(2 * nf, 0);
  visit_pairs(x, y, z, wb, fluid_grid, wall_grid, radius2,
              [&](std::uint32_t i, std::uint32_t, std::uint8_t, bool w) { ++count_[2 * i + w]; });

  // 2. offsets; count_ becomes each list's next free entry
  fluid_off_.resize(2 * nf + 1);
  std::uint64_t total = 0;
  for (std::size_t k = 0; k < 2 * nf; ++k) {
    fluid_off_[k] = static_cast<std::uint32_t>(total);
    const std::uint32_t c = count_[k];
    count_[k] = static_cast<std::uint32_t>(total);
    total += c;
  }
  if (total >= 0xFFFFFFFFull) throw std::length_error("too many neighbour pairs for the lists");
  fluid_off_[2 * nf] = static_cast<std::uint32_t>(total);

  // 3. fill, in the same visiting order
  index_.resize(total);
  image_.resize(periodic ? total : 0);
  wrapped_.assign(periodic ? nf : 0, 0);
  visit_pairs(x, y, z, wb, fluid_grid, wall_grid, radius2,
              [&](std::uint32_t i, std::uint32_t j, std::uint8_t code, bool w) {
                const std::uint32_t e = count_[2 * i + w]++;
                index_[e] = j;
                if (periodic) {
                  image_[e] = code;
                  if (code != kNoImage) wrapped_[i] = 1;
                }
              });
  build_schedule(fluid_grid);
}

void NeighbourList::build_schedule(const CellGrid& g) {
  const std::array<int, 3> n = g.cells();
  const Domain& dom = g.domain();
  // The axis with the fewest cells is not cut (blocks are columns along it): 4 colours rather
  // than 8, so half the synchronisation points, with tasks enough for the threads.
  int uncut = 2;
  for (int a = 1; a >= 0; --a)
    if (n[a] < n[uncut]) uncut = a;
  AxisBlocks ax[3];
  for (int a = 0; a < 3; ++a) {
    ax[a] = a == uncut ? AxisBlocks{{0, n[a]}, {0}, 1} : axis_blocks(n[a], dom.periodic[a]);
  }
  runs_.clear();
  task_off_.assign(1, 0);
  task_work_.assign(1, 0);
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
              // cells sorted x fastest: each (y, z) row of the block is one run of indices
              for (int cz = ax[2].first[bz]; cz < ax[2].first[bz + 1]; ++cz) {
                for (int cy = ax[1].first[by]; cy < ax[1].first[by + 1]; ++cy) {
                  const auto row = static_cast<std::uint32_t>(n[0] * (cy + n[1] * cz));
                  const std::uint32_t b = g.cell_begin(row + ax[0].first[bx]);
                  const std::uint32_t e = g.cell_end(row + ax[0].first[bx + 1] - 1);
                  if (b < e) runs_.push_back({b, e});
                }
              }
              if (runs_.size() > before) {
                task_off_.push_back(static_cast<std::uint32_t>(runs_.size()));
                // a task's work: its particles and their list entries
                std::uint64_t w = task_work_.back();
                for (std::size_t r = before; r < runs_.size(); ++r)
                  w += (runs_[r].end - runs_[r].begin) +
                       (fluid_off_[2 * runs_[r].end] - fluid_off_[2 * runs_[r].begin]);
                task_work_.push_back(w);
              }
            }
          }
        }
        colour_off_.push_back(static_cast<std::uint32_t>(task_off_.size() - 1));
      }
    }
  }
}

std::size_t NeighbourList::bytes() const {
  return sizeof(std::uint32_t) * (fluid_off_.capacity() + index_.capacity() + count_.capacity() +
                                  task_off_.capacity() + colour_off_.capacity()) +
         sizeof(Run) * runs_.capacity() + sizeof(std::uint64_t) * task_work_.capacity() +
         image_.capacity() + wrapped_.capacity();
}

}  // namespace pierflow::sph
