// The half neighbour lists hold every pair within the radius exactly once, their colour
// schedule never lets two tasks of one colour write the same particle and makes a task wait for
// the earlier ones that write its particles, and the threads' shares of a colour cover its tasks
// once, balanced by measured times (neighbour_list.hpp, task_balance.hpp).
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <random>
#include <set>
#include <span>
#include <utility>
#include <vector>

#include "pierflow/sph/neighbour_list.hpp"
#include "pierflow/sph/task_balance.hpp"
#include "pierflow/sph/traversal.hpp"

using namespace pierflow::sph;

namespace {

struct Case {
  std::array<bool, 3> periodic;
  std::array<double, 3> extent_m;  // cell counts odd and even, 3 and more
};

class NeighbourListTest : public ::testing::TestWithParam<Case> {};

double wrap_delta(double d, double len, bool periodic) {
  return periodic ? d - len * std::round(d / len) : d;
}

// Sorted positions as the solver keeps them: active fluid [0, nf), a gap of excluded fluid,
// boundary particles [wall_begin, n), each part sorted by the cells of its own grid.
struct Store {
  std::vector<double> x, y, z;
  std::size_t nf = 0, wall_begin = 0;
};

Store sorted_store(const Domain& dom, CellGrid& fg, CellGrid& wg, std::size_t nf, std::size_t nw) {
  std::mt19937 rng(7);
  auto draw = [&](std::size_t count, std::vector<double>& x, std::vector<double>& y,
                  std::vector<double>& z) {
    std::vector<double>* pos[3] = {&x, &y, &z};
    for (int a = 0; a < 3; ++a) {
      std::uniform_real_distribution<double> u(dom.lo[a], dom.hi[a]);
      pos[a]->resize(count);
      for (double& v : *pos[a]) v = u(rng);
    }
  };
  std::vector<double> fx, fy, fz, wx, wy, wz;
  draw(nf, fx, fy, fz);
  draw(nw, wx, wy, wz);
  fg.bin(fx, fy, fz);
  wg.bin(wx, wy, wz);
  Store s;
  s.nf = nf;
  s.wall_begin = nf + 5;
  s.x.assign(s.wall_begin + nw, 1e9), s.y.assign(s.wall_begin + nw, 1e9);
  s.z.assign(s.wall_begin + nw, 1e9);
  for (std::size_t k = 0; k < nf; ++k) {
    const std::uint32_t o = fg.order()[k];
    s.x[k] = fx[o], s.y[k] = fy[o], s.z[k] = fz[o];
  }
  for (std::size_t k = 0; k < nw; ++k) {
    const std::uint32_t o = wg.order()[k];
    s.x[s.wall_begin + k] = wx[o], s.y[s.wall_begin + k] = wy[o], s.z[s.wall_begin + k] = wz[o];
  }
  return s;
}

TEST_P(NeighbourListTest, HoldsEveryPairOnceAndColoursWriteDisjointParticles) {
  const Case c = GetParam();
  Domain dom;
  dom.lo = {-0.1, 0.2, 0.0};
  for (int a = 0; a < 3; ++a) dom.hi[a] = dom.lo[a] + c.extent_m[a];
  dom.periodic = c.periodic;
  const double radius = 0.1;
  CellGrid fg(dom, radius), wg(dom, radius);
  const Store s = sorted_store(dom, fg, wg, 2500, 800);
  NeighbourList list;
  list.build(s.x, s.y, s.z, s.nf, s.wall_begin, fg, wg, radius);

  auto distance2 = [&](std::size_t i, std::size_t j) {
    const double dx = wrap_delta(s.x[i] - s.x[j], dom.length(0), dom.periodic[0]);
    const double dy = wrap_delta(s.y[i] - s.y[j], dom.length(1), dom.periodic[1]);
    const double dz = wrap_delta(s.z[i] - s.z[j], dom.length(2), dom.periodic[2]);
    return dx * dx + dy * dy + dz * dz;
  };
  std::set<std::pair<std::size_t, std::size_t>> expected, found;
  for (std::size_t i = 0; i < s.nf; ++i) {
    for (std::size_t j = i + 1; j < s.nf; ++j)
      if (distance2(i, j) < radius * radius) expected.insert({i, j});
    for (std::size_t j = s.wall_begin; j < s.x.size(); ++j)
      if (distance2(i, j) < radius * radius) expected.insert({i, j});
  }
  const std::uint32_t* index = list.index();
  for (std::size_t i = 0; i < s.nf; ++i) {
    const std::uint8_t* image = list.images(i);
    for (std::uint32_t k = list.fluid_first(i); k < list.fluid_end(i); ++k) {
      const std::size_t j = index[k];
      const bool wall_entry = k >= list.wall_first(i);
      ASSERT_EQ(wall_entry, j >= s.wall_begin) << "fluid and boundary neighbours apart";
      if (!wall_entry) {
        ASSERT_GT(j, i) << "a fluid pair is listed by its lower index";
      }
      ASSERT_TRUE(found.insert({i, j}).second) << "pair " << i << ", " << j << " listed twice";
      // the stored image shift gives the true separation
      const std::array<double, 3> sh =
          image ? list.image_shift(image[k]) : std::array<double, 3>{0.0, 0.0, 0.0};
      const double dx = s.x[i] - (s.x[j] + sh[0]), dy = s.y[i] - (s.y[j] + sh[1]),
                   dz = s.z[i] - (s.z[j] + sh[2]);
      EXPECT_NEAR(dx * dx + dy * dy + dz * dz, distance2(i, j), 1e-12);
    }
  }
  EXPECT_GT(expected.size(), s.nf);
  EXPECT_EQ(found, expected);

  // Every active fluid particle is in exactly one task; within one colour no particle is
  // written (as i or as a listed neighbour) by two tasks.
  std::vector<int> visits(s.nf, 0);
  for (std::size_t colour = 0; colour < list.colours(); ++colour) {
    std::map<std::size_t, std::uint32_t> writer;  // particle -> task
    for (std::uint32_t t = list.colour_first(colour); t < list.colour_first(colour + 1); ++t) {
      for (const NeighbourList::Run& run : list.task_runs(t)) {
        for (std::uint32_t i = run.begin; i < run.end; ++i) {
          ++visits[i];
          auto claim = [&](std::size_t p) {
            const auto [it, fresh] = writer.emplace(p, t);
            ASSERT_TRUE(fresh || it->second == t) << "colour " << colour << ": tasks " << it->second
                                                  << " and " << t << " both write particle " << p;
          };
          claim(i);
          for (std::uint32_t k = list.fluid_first(i); k < list.fluid_end(i); ++k) claim(index[k]);
        }
      }
    }
  }
  for (std::size_t i = 0; i < s.nf; ++i) ASSERT_EQ(visits[i], 1) << "fluid particle " << i;
  EXPECT_GE(list.colours(), 2u);

  // A task waits for every task of an earlier colour that writes a particle it writes too (so
  // that each particle receives its terms colour by colour), and for no task of its own colour
  // or a later one.
  std::vector<std::vector<std::uint32_t>> writers(s.x.size());  // per particle, in task order
  std::size_t shared = 0;
  for (std::uint32_t t = 0; t < list.tasks(); ++t) {
    auto claim = [&](std::size_t p) {
      if (writers[p].empty() || writers[p].back() != t) writers[p].push_back(t);
    };
    for (const NeighbourList::Run& run : list.task_runs(t)) {
      for (std::uint32_t i = run.begin; i < run.end; ++i) {
        claim(i);
        for (std::uint32_t k = list.fluid_first(i); k < list.fluid_end(i); ++k) claim(index[k]);
      }
    }
  }
  for (std::size_t p = 0; p < writers.size(); ++p) {
    const std::vector<std::uint32_t>& w = writers[p];
    shared += w.size() > 1;
    for (std::size_t b = 1; b < w.size(); ++b) {
      const std::span<const std::uint32_t> waits = list.task_waits(w[b]);
      for (std::size_t a = 0; a < b; ++a)
        ASSERT_NE(std::find(waits.begin(), waits.end(), w[a]), waits.end())
            << "tasks " << w[a] << " and " << w[b] << " both write particle " << p
            << ", and the later does not wait for the earlier";
    }
  }
  EXPECT_GT(shared, 0u) << "no particle written by two tasks: the case tests nothing";
  for (std::size_t colour = 0; colour < list.colours(); ++colour) {
    for (std::uint32_t t = list.colour_first(colour); t < list.colour_first(colour + 1); ++t)
      for (const std::uint32_t u : list.task_waits(t))
        ASSERT_LT(u, list.colour_first(colour)) << "task " << t << " waits for task " << u;
  }
}

INSTANTIATE_TEST_SUITE_P(
    Domains, NeighbourListTest,
    ::testing::Values(Case{{false, false, false}, {0.95, 0.62, 0.41}},
                      Case{{false, false, false}, {0.95, 0.58, 0.41}},    // 10, 6, 5
                      Case{{true, false, false}, {0.705, 0.62, 0.41}},    // 7 periodic cells
                      Case{{true, false, false}, {0.905, 0.62, 0.41}},    // 9
                      Case{{false, true, false}, {0.95, 0.505, 0.41}},    // 5
                      Case{{true, true, false}, {0.305, 0.605, 0.41}},    // 3 and 6
                      Case{{true, true, true}, {0.805, 0.405, 1.005}},    // 8, 4, 10
                      Case{{true, true, true}, {0.505, 0.705, 0.305}},    // 5, 7, 3
                      Case{{true, true, true}, {0.705, 0.705, 0.705}}));  // 7: every axis cut

// A small domain still gives the threads tasks to share in every colour: a periodic cube of 7
// cells a side (about 1e4 particles at the benchmark's spacing) is cut 1 cell wide in 3 colours
// on every axis, 6 blocks per axis (the last 2 cells wide), so every one of its 27 colours has 8
// blocks. 2-cell columns would leave one per colour, and one thread working alone; 1-cell
// columns (the third axis uncut) 4 per colour.
TEST(NeighbourList, SmallDomainsGiveEveryColourTasksToShare) {
  Domain dom;
  dom.lo = {0.0, 0.0, 0.0};
  dom.hi = {0.705, 0.705, 0.705};
  dom.periodic = {true, true, true};
  const double radius = 0.1;
  CellGrid fg(dom, radius), wg(dom, radius);
  ASSERT_EQ(fg.cells(), (std::array<int, 3>{7, 7, 7}));
  const Store s = sorted_store(dom, fg, wg, 2500, 0);
  NeighbourList list;
  list.build(s.x, s.y, s.z, s.nf, s.wall_begin, fg, wg, radius);
  ASSERT_EQ(list.colours(), 27u);
  for (std::size_t c = 0; c < list.colours(); ++c)
    EXPECT_EQ(list.colour_first(c + 1) - list.colour_first(c), 8u) << "colour " << c;
}

// The balance hands every task of a colour to exactly one thread, in contiguous shares, and
// cuts them by the seconds the tasks' blocks took in the pass's last run, evening out the
// threads' loads over the colours.
TEST(TaskBalance, SharesCoverEachColourOnceAndFollowTheMeasuredTimes) {
  Domain dom;
  dom.lo = {-0.1, 0.2, 0.0};
  dom.hi = {0.85, 0.82, 0.41};
  const double radius = 0.1;
  CellGrid fg(dom, radius), wg(dom, radius);
  const Store s = sorted_store(dom, fg, wg, 2500, 800);
  NeighbourList list;
  list.build(s.x, s.y, s.z, s.nf, s.wall_begin, fg, wg, radius);
  ASSERT_GT(list.tasks(), 8u);
  std::set<std::uint32_t> blocks;
  for (std::uint32_t t = 0; t < list.tasks(); ++t) {
    ASSERT_LT(list.task_block(t), list.blocks());
    ASSERT_TRUE(blocks.insert(list.task_block(t)).second) << "two tasks of block " << t;
  }

  // planned for 1 to 4 threads, the shares cover each colour once, in thread order
  auto check_cover = [&](TaskBalance& balance) {
    for (unsigned nt = 1; nt <= 4; ++nt) {
      balance.plan(list, nt);
      for (std::size_t c = 0; c < list.colours(); ++c) {
        std::uint32_t next = list.colour_first(c);
        for (unsigned me = 0; me < nt; ++me) {
          const auto [first, end] = balance.share(c, me);
          ASSERT_EQ(first, next) << "colour " << c << ", thread " << me << " of " << nt;
          ASSERT_LE(first, end);
          next = end;
        }
        ASSERT_EQ(next, list.colour_first(c + 1)) << "colour " << c << ": a task left out";
      }
    }
  };
  TaskBalance balance;
  check_cover(balance);  // nothing measured yet: by work

  // One run in which the first task of every colour took a thousand times as long as any other.
  auto cost = [&](std::uint32_t t) {
    for (std::size_t c = 0; c < list.colours(); ++c)
      if (t == list.colour_first(c)) return 1000.0;
    return 1.0;
  };
  for (std::uint32_t t = 0; t < list.tasks(); ++t) balance.took(t, cost(t));
  balance.record(list);
  // Rebuilt from the same positions: the blocks keep their numbers and their times.
  list.build(s.x, s.y, s.z, s.nf, s.wall_begin, fg, wg, radius);
  check_cover(balance);
  balance.plan(list, 2);
  // The first thread's share of the first colour is its long task alone (by work it would be
  // about half the colour), and over all colours the two threads' measured loads differ by no
  // more than one long task, although no colour of one long and a few short tasks cuts evenly.
  ASSERT_GE(list.colour_first(1) - list.colour_first(0), 3u);
  EXPECT_EQ(balance.share(0, 0), std::make_pair(list.colour_first(0), list.colour_first(0) + 1));
  double load[2] = {0.0, 0.0};
  for (std::size_t c = 0; c < list.colours(); ++c) {
    for (unsigned me = 0; me < 2; ++me) {
      const auto [first, end] = balance.share(c, me);
      for (std::uint32_t t = first; t < end; ++t) load[me] += cost(t);
    }
  }
  EXPECT_LE(std::abs(load[0] - load[1]), 1000.0) << load[0] << " against " << load[1];
  EXPECT_GT(list.colours(), 2u);
}

// The passes' pair selection (detail::for_each_near, which compacts each chunk of list entries
// without a branch per entry) hands over exactly the listed pairs within the support, r2 > 0, in
// list order, with x_ij and r2 bitwise as computed one entry at a time, in chunks of at most its
// capacity: here some particles have more entries than a chunk holds, so that chunks fill.
TEST(PairSelection, HandsOverTheListedPairsWithinTheSupportInListOrder) {
  Domain dom;
  dom.lo = {-0.1, 0.2, 0.0};
  dom.hi = {0.85, 0.82, 0.41};
  const double radius = 0.1, support = radius / 1.15, support2 = support * support;
  CellGrid fg(dom, radius), wg(dom, radius);
  const Store s = sorted_store(dom, fg, wg, 20000, 3000);
  NeighbourList list;
  list.build(s.x, s.y, s.z, s.nf, s.wall_begin, fg, wg, radius);
  ParticleStore P;
  P.x.assign(s.x.begin(), s.x.end()), P.y.assign(s.y.begin(), s.y.end());
  P.z.assign(s.z.begin(), s.z.end());
  P.fluid_count = s.nf, P.wall_begin = s.wall_begin;
  std::uint32_t longest = 0;
  std::size_t pairs = 0;
  for (std::uint32_t i = 0; i < s.nf; ++i) {
    for (const auto& [b, e] : {std::pair{list.fluid_first(i), list.wall_first(i)},
                               std::pair{list.wall_first(i), list.fluid_end(i)}}) {
      longest = std::max(longest, e - b);
      std::uint32_t k = b;  // the next list entry to compare with
      detail::for_each_near(
          P, list, i, b, e, support2, [&](const detail::Near& nb, std::uint32_t m) {
            ASSERT_LE(m, detail::Near::capacity);
            for (std::uint32_t q = 0; q < m; ++q, ++k) {
              // the reference: the entries one at a time, those outside the support skipped
              double dx, dy, dz, r2;
              for (;; ++k) {
                ASSERT_LT(k, e) << "particle " << i << ": a pair handed over that is not listed";
                const std::uint32_t j = list.index()[k];
                dx = s.x[i] - s.x[j], dy = s.y[i] - s.y[j], dz = s.z[i] - s.z[j];
                r2 = dx * dx + dy * dy + dz * dz;
                if (r2 < support2 && r2 > 0.0) break;
              }
              ASSERT_EQ(nb.j[q], list.index()[k]) << "particle " << i << ", entry " << k;
              ASSERT_EQ(nb.dx[q], dx);
              ASSERT_EQ(nb.dy[q], dy);
              ASSERT_EQ(nb.dz[q], dz);
              ++pairs;
            }
          });
      if (::testing::Test::HasFatalFailure()) return;  // one report, not one per particle
      // no listed pair within the support left out after the last one handed over
      for (; k < e; ++k) {
        const std::uint32_t j = list.index()[k];
        const double dx = s.x[i] - s.x[j], dy = s.y[i] - s.y[j], dz = s.z[i] - s.z[j];
        const double r2 = dx * dx + dy * dy + dz * dz;
        ASSERT_FALSE(r2 < support2 && r2 > 0.0)
            << "particle " << i << ": entry " << k << " left out";
      }
    }
  }
  EXPECT_GT(longest, detail::Near::capacity);
  EXPECT_GT(pairs, 100000u);
}

}  // namespace
