// Neighbour search equals brute force, with and without periodic axes.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <set>
#include <utility>
#include <vector>

#include "pierflow/sph/cell_grid.hpp"

using namespace pierflow::sph;

namespace {

struct Case {
  std::array<bool, 3> periodic;
  bool outliers;       // particles outside the domain on non-periodic axes
  double z_hi = 0.61;  // top of the domain: 0.61 m gives y the fewest cells, 0.45 m z
  int fast_axis = 1;   // the axis the grid then numbers fastest
};

class CellGridTest : public ::testing::TestWithParam<Case> {};

double wrap_delta(double d, double len, bool periodic) {
  if (!periodic) return d;
  return d - len * std::round(d / len);
}

TEST_P(CellGridTest, NeighboursEqualBruteForce) {
  const Case c = GetParam();
  Domain dom;
  dom.lo = {-0.1, 0.0, 0.2};
  dom.hi = {0.5, 0.37, c.z_hi};
  dom.periodic = c.periodic;
  const double support = 0.071;
  CellGrid grid(dom, support);
  // cells numbered along the axis of fewest cells fastest
  ASSERT_EQ(grid.axes()[0], c.fast_axis);
  for (std::uint32_t cidx = 0; cidx + 1 < grid.cell_count(); ++cidx) {
    std::array<int, 3> q = grid.cell_coords(cidx);
    ASSERT_EQ(grid.cell_index(q[0], q[1], q[2]), cidx);
    if (q[c.fast_axis] + 1 == grid.cells()[c.fast_axis]) continue;
    ++q[c.fast_axis];
    ASSERT_EQ(grid.cell_coords(cidx + 1), q) << "cell " << cidx;
  }
  std::mt19937 rng(42);
  const int n = 3000;
  std::vector<double> x(n), y(n), z(n);
  std::vector<double>* pos[3] = {&x, &y, &z};
  for (int a = 0; a < 3; ++a) {
    const double pad = (c.outliers && !c.periodic[a]) ? 0.2 : 0.0;
    std::uniform_real_distribution<double> u(dom.lo[a] - pad, dom.hi[a] + pad);
    for (auto& v : *pos[a]) v = u(rng);
  }
  // a cluster of coincident and near-coincident particles
  for (int i = 0; i < 10; ++i) x[i] = y[i] = 0.3, z[i] = 0.3 + 1e-9 * i;

  grid.bin(x, y, z);
  const auto order = grid.order();
  std::vector<std::uint32_t> sorted_order(order.begin(), order.end());
  std::sort(sorted_order.begin(), sorted_order.end());
  for (int i = 0; i < n; ++i) ASSERT_EQ(sorted_order[i], static_cast<std::uint32_t>(i));
  std::vector<double> sx(n), sy(n), sz(n);
  for (int k = 0; k < n; ++k) sx[k] = x[order[k]], sy[k] = y[order[k]], sz[k] = z[order[k]];
  // cells are contiguous and non-decreasing in sorted order
  for (std::uint32_t cidx = 0; cidx < grid.cell_count(); ++cidx)
    for (std::uint32_t k = grid.cell_begin(cidx); k < grid.cell_end(cidx); ++k)
      ASSERT_EQ(grid.cell_of(sx[k], sy[k], sz[k]), cidx);

  std::set<std::pair<int, int>> found, expected;
  NeighbourRange ranges[CellGrid::max_ranges];
  for (std::uint32_t cidx = 0; cidx < grid.cell_count(); ++cidx) {
    const int nr = grid.neighbour_ranges(cidx, ranges);
    for (std::uint32_t i = grid.cell_begin(cidx); i < grid.cell_end(cidx); ++i)
      for (int r = 0; r < nr; ++r)
        for (std::uint32_t j = ranges[r].begin; j < ranges[r].end; ++j) {
          const double dx = sx[i] - (sx[j] + ranges[r].sx), dy = sy[i] - (sy[j] + ranges[r].sy),
                       dz = sz[i] - (sz[j] + ranges[r].sz);
          if (dx * dx + dy * dy + dz * dz < support * support) {
            const bool inserted = found.insert({order[i], order[j]}).second;
            ASSERT_TRUE(inserted) << "pair visited twice";
          }
        }
  }
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      const double dx = wrap_delta(x[i] - x[j], dom.length(0), c.periodic[0]);
      const double dy = wrap_delta(y[i] - y[j], dom.length(1), c.periodic[1]);
      const double dz = wrap_delta(z[i] - z[j], dom.length(2), c.periodic[2]);
      if (dx * dx + dy * dy + dz * dz < support * support) expected.insert({i, j});
    }
  EXPECT_GT(expected.size(), static_cast<std::size_t>(n));
  EXPECT_EQ(found, expected);
}

INSTANTIATE_TEST_SUITE_P(
    Axes, CellGridTest,
    ::testing::Values(Case{{false, false, false}, false}, Case{{false, false, false}, true},
                      Case{{true, false, false}, true}, Case{{false, true, false}, false},
                      Case{{true, true, false}, true}, Case{{true, true, true}, false},
                      Case{{false, false, false}, true, 0.45, 2},
                      Case{{true, false, true}, true, 0.45, 2},
                      Case{{true, true, true}, false, 0.45, 2}));

TEST(CellGrid, PeriodicAxisNeedsThreeCells) {
  Domain dom;
  dom.hi = {0.2, 1.0, 1.0};
  dom.periodic = {true, false, false};
  EXPECT_THROW(CellGrid(dom, 0.1), std::invalid_argument);
  EXPECT_NO_THROW(CellGrid(dom, 0.066));
}

}  // namespace
