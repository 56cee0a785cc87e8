#pragma once
// The Shepard density re-initialisation (eq. 18) of the fluid and of the walls near it, every
// shepard_interval steps: the filter's kernel weights of a chunk of pairs and the pass.
#include <omp.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "equation_of_state.hpp"
#include "pierflow/sph/cell_grid.hpp"
#include "pierflow/sph/kernels.hpp"
#include "pierflow/sph/laws.hpp"
#include "pierflow/sph/neighbour_list.hpp"
#include "pierflow/sph/particles.hpp"
#include "pierflow/sph/settings.hpp"
#include "pierflow/sph/task_balance.hpp"
#include "pierflow/sph/traversal.hpp"
#include "solver_state.hpp"
#include "step_kernel.hpp"

namespace pierflow::sph {

namespace detail {

// Kernel weights of a chunk of pairs (SIMD lanes, see PairLaw::terms): W_ij, W_ij / rho_j and
// the hydrostatic shift h_ij = kappa g . x_ij of the filter (shepard_pass), kappa g = hg.
struct Weights {
  double w[detail::Near::capacity], w_rho[detail::Near::capacity], h[detail::Near::capacity];
};
template <class Shape>
[[gnu::noinline]] void weights_loop(const Kernel<Shape> K, const std::array<double, 3> hg,
                                    std::uint32_t m, const detail::Near& __restrict nb,
                                    const double* __restrict rho, Weights& __restrict out) {
  for (std::uint32_t k = 0; k < m; ++k) {
    out.w[k] = K.w(std::sqrt(nb.r2(k)));
    out.w_rho[k] = out.w[k] / rho[nb.j[k]];
    out.h[k] = hg[0] * nb.dx[k] + hg[1] * nb.dy[k] + hg[2] * nb.dz[k];
  }
}

}  // namespace detail

// Shepard filter (eq. 18) of the fluid (over its half lists) and of the boundary particles
// with fluid within a cell of theirs (over the cells: the filter smooths walls among themselves
// too, which keeps the inner layers, out of the fluid's reach, in step with the outer ones that
// carry the wall pressure). [choice] Each neighbour's density enters shifted by the hydrostatic
// difference to i, rho_j + kappa g . x_ij with kappa = rho0 / c0^2 (the density difference of
// a fluid at rest, to first order, eq. 5), so that the filter leaves a fluid at rest at rest
// where the support is cut by the free surface or a wall; the plain eq. 18 pulled the density
// of a resting layer's surface up and of its bottom down (docs/theory.md §3).
template <class Shape, class EffectsT>
inline void StepKernel<Shape, EffectsT>::shepard_pass(ParticleStore& P, Solver::Impl& im,
                                                      const CellGrid& fg, const CellGrid& wg,
                                                      const Kernel<Shape>& K,
                                                      const SolverSettings& st) {
  const double rho0 = st.rho0_kg_m3;
  const TaitEos eos(rho0, st.c0_m_s);
  const double kappa = rho0 / (st.c0_m_s * st.c0_m_s);  // kg s^2 / m^5
  const std::array<double, 3> hg{kappa * st.gravity_m_s2[0], kappa * st.gravity_m_s2[1],
                                 kappa * st.gravity_m_s2[2]};
  const NeighbourList& L = im.list;
  TaskBalance& balance = im.shepard_balance;
  Field<double>& filtered = im.scratch;
  Field<double>& acc = im.acc;
  const std::uint32_t nf = static_cast<std::uint32_t>(P.fluid_count);
  const std::uint32_t wall_offset = static_cast<std::uint32_t>(P.wall_begin);
  const std::size_t n = P.size();
  filtered.resize(n);
  acc.resize(2 * std::size_t{nf});
  // sum of W_ij (rho_j + h_ij) / rho_j (m cancels), then of W_ij / rho_j
  double* num = acc.data();
  double* den = acc.data() + nf;
  const double w0 = K.w(0.0);
  const double* rho = P.rho.data();
#pragma omp parallel
  {
#pragma omp single
    balance.plan(L, static_cast<unsigned>(omp_get_num_threads()));
#pragma omp for schedule(static)
    for (std::uint32_t i = 0; i < nf; ++i) num[i] = w0, den[i] = w0 / P.rho[i];
    detail::Weights wt;
    detail::for_each_coloured(L, balance, [&](std::uint32_t i) {
      const double inv_rho_i = 1.0 / P.rho[i];
      double num_i = 0.0, den_i = 0.0;
      // j's density at i is rho_j + h_ij, i's at j rho_i - h_ij
      detail::for_each_near(P, L, i, L.fluid_first(i), L.wall_first(i), K.support2,
                            [&](const detail::Near& nb, std::uint32_t m) {
                              detail::weights_loop(K, hg, m, nb, rho, wt);
                              double nu = num_i, de = den_i;  // in registers
                              for (std::uint32_t k = 0; k < m; ++k) {
                                const double w = wt.w[k], w_rho = wt.w_rho[k], h = wt.h[k];
                                nu += w + h * w_rho, de += w_rho;
                                num[nb.j[k]] += w - h * w * inv_rho_i;
                                den[nb.j[k]] += w * inv_rho_i;
                              }
                              num_i = nu, den_i = de;
                            });
      detail::for_each_near(P, L, i, L.wall_first(i), L.fluid_end(i), K.support2,
                            [&](const detail::Near& nb, std::uint32_t m) {
                              detail::weights_loop(K, hg, m, nb, rho, wt);
                              for (std::uint32_t k = 0; k < m; ++k)
                                num_i += wt.w[k] + wt.h[k] * wt.w_rho[k], den_i += wt.w_rho[k];
                            });
      num[i] += num_i, den[i] += den_i;
    });
#pragma omp for schedule(static) nowait
    for (std::uint32_t i = 0; i < nf; ++i) filtered[i] = num[i] / den[i];
    double wnum = 0.0, wden = 0.0;
    auto add = [&](const detail::Near& nb, std::uint32_t m) {
      detail::weights_loop(K, hg, m, nb, rho, wt);
      for (std::uint32_t k = 0; k < m; ++k)
        wnum += wt.w[k] + wt.h[k] * wt.w_rho[k], wden += wt.w_rho[k];
    };
    NeighbourRange fr[CellGrid::max_ranges], wr[CellGrid::max_ranges];
    // the wall cells, and which have fluid within a cell, as the last list build found them
    const std::vector<std::uint32_t>& cells = im.wall_cells;
    const std::uint8_t* wet = im.wet_cells.data();
#pragma omp for schedule(dynamic, 16)
    for (std::size_t k = 0; k < cells.size(); ++k) {
      const std::uint32_t c = cells[k];
      const std::uint32_t wb = wg.cell_begin(c) + wall_offset, we = wg.cell_end(c) + wall_offset;
      if ((wet[k] & 1u) == 0) {
        // no fluid within a cell, where a wall's density acts on nothing: it stays as it is
        // until fluid comes near (docs/theory.md)
        std::copy(P.rho.begin() + wb, P.rho.begin() + we, filtered.begin() + wb);
        continue;
      }
      const int nfr = fg.neighbour_ranges(c, fr);
      const int nwr = wg.neighbour_ranges(c, wr, wall_offset);
      for (std::uint32_t i = wb; i < we; ++i) {
        wnum = wden = 0.0;  // itself comes with the wall ranges
        detail::for_each_in_ranges(P, P.x[i], P.y[i], P.z[i], fr, nfr, K.support2, add);
        detail::for_each_in_ranges(P, P.x[i], P.y[i], P.z[i], wr, nwr, K.support2, add);
        filtered[i] = wnum / wden;
      }
    }
  }
#pragma omp parallel
  {
#pragma omp for schedule(static) nowait
    for (std::size_t i = 0; i < nf; ++i) {
      P.rho_half[i] += filtered[i] - P.rho[i];
      P.rho[i] = filtered[i];
    }
    // a wall keeps its density at or above rho0 (docs/theory.md); the filter changes only live
    // walls (those with fluid within a cell), and a wall's pressure follows its density
    for_each_live_wall(im, P.wall_begin, n, [&](std::size_t i) {
      const double rho_new = std::max(filtered[i], rho0);
      P.rho_half[i] += rho_new - P.rho[i];
      P.rho[i] = rho_new;
      detail::set_pressure(P, eos, i);
    });
  }
}

}  // namespace pierflow::sph
