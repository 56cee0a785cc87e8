#pragma once
// Cell-linked list: a regular grid of cubic-ish cells no smaller than the kernel support, with
// particles sorted by cell so that a particle's neighbours lie in a few contiguous index ranges.
// The cells are numbered along the axis with the fewest cells fastest (the first such of x, y, z),
// then along the other two in x, y, z order: the pair passes walk columns of cells along that
// axis (neighbour_list.hpp), which then hold runs of consecutive particles as long as the column
// (docs/performance.md). Non-periodic axes clamp outlying particles into the edge cells (clamping
// never separates two particles closer than a cell, so no pair is lost); periodic axes wrap.
#include <array>
#include <cstdint>
#include <span>
#include <vector>

namespace pierflow::sph {

struct Domain {
  std::array<double, 3> lo{0, 0, 0};  // m
  std::array<double, 3> hi{1, 1, 1};  // m
  std::array<bool, 3> periodic{false, false, false};

  double length(int axis) const { return hi[axis] - lo[axis]; }
};

// A contiguous run of sorted particle indices [begin, end) whose positions must be shifted by
// `shift` (m, non-zero only across a periodic wrap) before taking x_i - x_j.
struct NeighbourRange {
  std::uint32_t begin, end;
  double sx, sy, sz;
};

class CellGrid {
 public:
  static constexpr int max_ranges = 27;

  CellGrid(const Domain& domain, double min_cell_size_m);

  // Bins the particles and computes the stable counting-sort permutation `order()`:
  // sorted index k holds the particle that was at order()[k]. Positions on periodic axes must
  // already be wrapped into [lo, hi).
  void bin(std::span<const double> x, std::span<const double> y, std::span<const double> z);

  std::span<const std::uint32_t> order() const { return order_; }
  // After the caller applied order(): the particles of cell c are [cell_begin(c), cell_end(c)).
  std::uint32_t cell_begin(std::uint32_t c) const { return start_[c]; }
  std::uint32_t cell_end(std::uint32_t c) const { return start_[c + 1]; }
  std::uint32_t cell_count() const { return static_cast<std::uint32_t>(start_.size() - 1); }
  std::array<int, 3> cells() const { return n_; }
  // The axes of the cell numbering (0 x, 1 y, 2 z), fastest first.
  const std::array<int, 3>& axes() const { return axes_; }
  std::array<double, 3> cell_size() const { return size_; }
  const Domain& domain() const { return domain_; }
  // Heap bytes held.
  std::size_t bytes() const {
    return sizeof(std::uint32_t) *
           (start_.capacity() + cell_.capacity() + fill_.capacity() + order_.capacity());
  }

  // The (x, y, z) cell coordinates of cell c, and the cell of given coordinates.
  std::array<int, 3> cell_coords(std::uint32_t c) const {
    const int nf = n_[axes_[0]], nm = n_[axes_[1]];
    std::array<int, 3> q;
    q[axes_[0]] = static_cast<int>(c % nf);
    q[axes_[1]] = static_cast<int>(c / nf % nm);
    q[axes_[2]] = static_cast<int>(c / (nf * nm));
    return q;
  }
  std::uint32_t cell_index(int cx, int cy, int cz) const {
    return static_cast<std::uint32_t>(cx) * stride_[0] +
           static_cast<std::uint32_t>(cy) * stride_[1] +
           static_cast<std::uint32_t>(cz) * stride_[2];
  }
  std::uint32_t cell_of(double px, double py, double pz) const;

  // Fills `out` with the neighbour ranges of cell c (itself and its up to 26 neighbours), each
  // index shifted by `offset` (where the binned particles start in the caller's arrays); returns
  // how many. Deterministic order: along the slowest axis of the numbering, then the middle one,
  // then the fastest.
  int neighbour_ranges(std::uint32_t c, NeighbourRange* out, std::uint32_t offset = 0) const;

 private:
  int axis_cell(int axis, double v) const;

  Domain domain_;
  std::array<int, 3> n_{};
  std::array<int, 3> axes_{0, 1, 2};       // axes of the numbering, fastest first
  std::array<std::uint32_t, 3> stride_{};  // per axis (x, y, z): cell number step of one cell
  std::array<double, 3> size_{};
  std::array<double, 3> inv_size_{};
  std::vector<std::uint32_t> start_;  // cell_count + 1 prefix offsets
  std::vector<std::uint32_t> cell_;   // cell of each particle (input order) during bin()
  std::vector<std::uint32_t> fill_;   // next free slot per cell during bin()
  std::vector<std::uint32_t> order_;
};

}  // namespace pierflow::sph
