#include "pierflow/sph/cell_grid.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace pierflow::sph {

CellGrid::CellGrid(const Domain& domain, double min_cell_size_m) : domain_(domain) {
  if (!(min_cell_size_m > 0.0)) throw std::invalid_argument("cell size must be positive");
  for (int a = 0; a < 3; ++a) {
    const double len = domain.length(a);
    if (!(len > 0.0))
      throw std::invalid_argument("domain must have a positive extent on every axis");
    if (domain.periodic[a]) {
      n_[a] = static_cast<int>(std::floor(len / min_cell_size_m));
      if (n_[a] < 3) {
        throw std::invalid_argument(
            "a periodic axis needs at least 3 cells of the kernel support (" +
            std::to_string(3 * min_cell_size_m) + " m); it has " + std::to_string(len) + " m");
      }
      size_[a] = len / n_[a];
    } else {
      n_[a] = std::max(1, static_cast<int>(std::ceil(len / min_cell_size_m)));
      size_[a] = min_cell_size_m;
    }
    inv_size_[a] = 1.0 / size_[a];
  }
  const std::size_t cells = static_cast<std::size_t>(n_[0]) * n_[1] * n_[2];
  if (cells > 0xFFFFFFF0u) throw std::invalid_argument("too many cells for the domain");
  // fastest the axis of fewest cells (the first of a tie), then the other two in order
  const int fast = static_cast<int>(std::min_element(n_.begin(), n_.end()) - n_.begin());
  axes_ = {fast, fast == 0 ? 1 : 0, fast == 2 ? 1 : 2};
  std::uint32_t step = 1;
  for (const int a : axes_) stride_[a] = step, step *= static_cast<std::uint32_t>(n_[a]);
  start_.assign(cells + 1, 0);
}

int CellGrid::axis_cell(int axis, double v) const {
  const double s = (v - domain_.lo[axis]) * inv_size_[axis];
  // Clamp before the cast: outlying (or non-finite) positions go to the edge cells.
  if (!(s >= 0.0)) return 0;
  if (s >= n_[axis]) return n_[axis] - 1;
  return static_cast<int>(s);
}

std::uint32_t CellGrid::cell_of(double px, double py, double pz) const {
  return cell_index(axis_cell(0, px), axis_cell(1, py), axis_cell(2, pz));
}

void CellGrid::bin(std::span<const double> x, std::span<const double> y,
                   std::span<const double> z) {
  const std::size_t n = x.size();
  cell_.resize(n);
  order_.resize(n);
  std::fill(start_.begin(), start_.end(), 0u);
  for (std::size_t i = 0; i < n; ++i) {
    const std::uint32_t c = cell_of(x[i], y[i], z[i]);
    cell_[i] = c;
    ++start_[c + 1];
  }
  for (std::size_t c = 1; c < start_.size(); ++c) start_[c] += start_[c - 1];
  // Stable scatter: within a cell particles keep their previous relative order, so the
  // permutation, and with it every gather sum, is independent of the thread count.
  fill_.assign(start_.begin(), start_.end() - 1);
  for (std::size_t i = 0; i < n; ++i) order_[fill_[cell_[i]]++] = static_cast<std::uint32_t>(i);
}

int CellGrid::neighbour_ranges(std::uint32_t c, NeighbourRange* out, std::uint32_t offset) const {
  const std::array<int, 3> q = cell_coords(c);
  const int f = axes_[0], m = axes_[1], s = axes_[2];
  int count = 0;
  // the cells [first, last] of the row at the given shift (m) of the neighbour positions
  auto push = [&](std::uint32_t first_cell, std::uint32_t last_cell, std::array<double, 3> sh) {
    const std::uint32_t b = start_[first_cell], e = start_[last_cell + 1];
    if (b != e) out[count++] = {b + offset, e + offset, sh[0], sh[1], sh[2]};
  };
  // the neighbour coordinate on axis a at offset d and the shift across a periodic wrap; false
  // past a non-periodic side
  auto step = [&](int a, int d, int& k, double& shift) {
    k = q[a] + d;
    shift = 0.0;
    if (k >= 0 && k < n_[a]) return true;
    if (!domain_.periodic[a]) return false;
    shift = k < 0 ? -domain_.length(a) : domain_.length(a);
    k = (k + n_[a]) % n_[a];
    return true;
  };
  const int qf = q[f], nf = n_[f];
  for (int ds = -1; ds <= 1; ++ds) {
    std::array<double, 3> sh{0.0, 0.0, 0.0};
    int ks;
    if (!step(s, ds, ks, sh[s])) continue;
    for (int dm = -1; dm <= 1; ++dm) {
      int km;
      if (!step(m, dm, km, sh[m])) continue;
      const std::uint32_t row =
          static_cast<std::uint32_t>(km) * stride_[m] + static_cast<std::uint32_t>(ks) * stride_[s];
      sh[f] = 0.0;
      if (!domain_.periodic[f]) {
        push(row + std::max(qf - 1, 0), row + std::min(qf + 1, nf - 1), sh);
      } else if (qf >= 1 && qf <= nf - 2) {
        push(row + qf - 1, row + qf + 1, sh);
      } else {
        for (int df = -1; df <= 1; ++df) {
          int kf;
          step(f, df, kf, sh[f]);
          push(row + static_cast<std::uint32_t>(kf), row + static_cast<std::uint32_t>(kf), sh);
        }
      }
    }
  }
  return count;
}

}  // namespace pierflow::sph
