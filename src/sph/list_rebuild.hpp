#pragma once
// The neighbour lists' rebuild: the re-sort of the active fluid by cell, the lists of its pairs
// within support + skin (neighbour_list.hpp), and the live walls those lists make (the boundary
// particles whose density can change until the next rebuild).
#include <omp.h>

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "pierflow/sph/cell_grid.hpp"
#include "pierflow/sph/neighbour_list.hpp"
#include "pierflow/sph/particles.hpp"
#include "pierflow/sph/solver.hpp"
#include "solver_state.hpp"
#include "step_kernel.hpp"

namespace pierflow::sph {

namespace detail {

// A finite position beyond a non-periodic side of the domain.
inline bool outside(const Domain& dom, double x, double y, double z) {
  const double q[3] = {x, y, z};
  for (int a = 0; a < 3; ++a)
    if (!dom.periodic[a] && (q[a] < dom.lo[a] || q[a] > dom.hi[a])) return true;
  return false;
}

// Fluid that left the domain (over an open edge, say) takes no further part from the next
// rebuild of the lists on, where it is marked excluded and moved to the front of the excluded
// part, scanning in index order, so that the new order does not depend on the threads. The move
// keeps the store's layout (particles.hpp): the leaving particle changes places with the last
// active one, then with the last of an inlet's reserve, which so takes the slot at the front of
// the reserve; without a reserve the second exchange is with itself. Until that rebuild (due once
// some particle has moved half the skin, or a new inflow layer entered) it moves on as before,
// so that outflow forces no rebuild of its own; Solver::excluded_count counts those marked.
inline void exclude_outflow(ParticleStore& P, const Domain& dom) {
  std::size_t i = 0;
  while (i < P.fluid_count) {
    if (outside(dom, P.x[i], P.y[i], P.z[i])) {
      --P.fluid_count;
      P.swap_particles(i, P.fluid_count);
      --P.reserve_end;
      if (P.reserve_end != P.fluid_count) P.swap_particles(P.fluid_count, P.reserve_end);
      P.kind[P.reserve_end] = Kind::excluded;
    } else {
      ++i;
    }
  }
}

}  // namespace detail

// Excludes the fluid that left the domain, re-sorts the active fluid by cell and rebuilds the
// neighbour lists for pairs within radius_m (support + skin). Periodic coordinates are wrapped here
// only, so that the image shifts of the lists stay right until the next rebuild. After a checkpoint
// load the lists are rebuilt from the saved build positions, exactly as the saved run had them.
template <class Shape, class EffectsT>
inline void StepKernel<Shape, EffectsT>::rebuild_lists(Solver& s, double radius_m) {
  ParticleStore& P = s.store_;
  Solver::Impl& im = *s.impl_;
  const Domain& dom = s.fluid_grid_.domain();
  if (!im.keep_listed) detail::exclude_outflow(P, dom);
  const std::size_t nf = P.fluid_count;
  if (!im.keep_listed) {
    Field<double>* pos[3] = {&P.x, &P.y, &P.z};
    for (int a = 0; a < 3; ++a) {
      if (!dom.periodic[a]) continue;
      const double lo = dom.lo[a], len = dom.length(a);
      double* q = pos[a]->data();
#pragma omp parallel for schedule(static)
      for (std::size_t i = 0; i < nf; ++i) {
        if (q[i] < lo)
          q[i] += len;
        else if (q[i] >= lo + len)
          q[i] -= len;
      }
    }
    std::copy_n(P.x.begin(), nf, im.xb.begin());
    std::copy_n(P.y.begin(), nf, im.yb.begin());
    std::copy_n(P.z.begin(), nf, im.zb.begin());
  }
  s.fluid_grid_.bin(std::span(im.xb).first(nf), std::span(im.yb).first(nf),
                    std::span(im.zb).first(nf));
  const std::span<const std::uint32_t> order = s.fluid_grid_.order();
  P.permute(order, 0, im.scratch);
  for (Field<double>* v : {&im.xb, &im.yb, &im.zb}) {
    im.scratch.resize(nf);
    for (std::size_t k = 0; k < nf; ++k) im.scratch[k] = (*v)[order[k]];
    std::copy_n(im.scratch.begin(), nf, v->begin());
  }
  im.list.build(im.xb, im.yb, im.zb, nf, P.wall_begin, s.fluid_grid_, s.wall_grid_, radius_m);
  mark_live_walls(s);
  if (im.keep_listed) {
    // the saved run's lists restored: the displacement since they were built stays as saved,
    // so that the next rebuild falls on the step it fell on in the saved run
    im.keep_listed = false;
    return;
  }
  im.rebuild = false;
  im.max_move2 = 0.0;
  ++im.rebuilds;
}

// Marks the live walls for the lists just built: the boundary particles of the wall cells with
// fluid within a cell now, or at the build before. Only walls of the first kind are listed
// (the list radius is no larger than a cell) and filtered by Shepard; the second kind, no
// longer listed, settle in the first step after this build (their continuity sums are zero, so
// rho = rho_half). Every other wall is settled, and integrating it would leave it bitwise as it
// is: the passes skip it. On the flume scene most walls lie under the dry platform.
template <class Shape, class EffectsT>
inline void StepKernel<Shape, EffectsT>::mark_live_walls(Solver& s) {
  Solver::Impl& im = *s.impl_;
  const CellGrid& fg = s.fluid_grid_;
  const CellGrid& wg = s.wall_grid_;
  // the walls never move: their cells are found once (a scene may have none)
  if (im.wall_cells.empty() && s.store_.wall_begin < s.store_.size()) {
    for (std::uint32_t c = 0; c < wg.cell_count(); ++c)
      if (wg.cell_begin(c) != wg.cell_end(c)) im.wall_cells.push_back(c);
  }
  const std::vector<std::uint32_t>& cells = im.wall_cells;
  im.wet_cells.resize(cells.size(), 0);
  std::uint8_t* wet = im.wet_cells.data();
#pragma omp parallel for schedule(dynamic, 256)
  for (std::size_t k = 0; k < cells.size(); ++k) {
    NeighbourRange fr[CellGrid::max_ranges];
    const bool now = fg.neighbour_ranges(cells[k], fr) > 0;
    wet[k] = static_cast<std::uint8_t>(((wet[k] & 1u) << 1) | (now ? 1u : 0u));
  }
  // the walls of each cell are contiguous, in cell order: runs of consecutive live cells,
  // cut near a fixed length so that the threads' static shares of the runs are even
  constexpr std::uint32_t run_length = 1024;
  const auto offset = static_cast<std::uint32_t>(s.store_.wall_begin);
  std::vector<NeighbourList::Run>& runs = im.live_walls;
  runs.clear();
  for (std::size_t k = 0; k < cells.size(); ++k) {
    if (wet[k] == 0) continue;
    const std::uint32_t b = wg.cell_begin(cells[k]) + offset, e = wg.cell_end(cells[k]) + offset;
    if (!runs.empty() && runs.back().end == b && runs.back().end - runs.back().begin < run_length)
      runs.back().end = e;
    else
      runs.push_back({b, e});
  }
}

}  // namespace pierflow::sph
