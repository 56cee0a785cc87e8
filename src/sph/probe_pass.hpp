#pragma once
// The boundary probes (eqs. 22-23) of a sampling step: the force of the fluid on every particle
// of the probed groups, by the very pair law of the momentum pass (pair_terms.hpp), and the
// fluid velocity around each group.
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "pair_terms.hpp"
#include "pierflow/sph/cell_grid.hpp"
#include "pierflow/sph/kernels.hpp"
#include "pierflow/sph/particles.hpp"
#include "pierflow/sph/solver.hpp"
#include "step_kernel.hpp"

namespace pierflow::sph {

// Boundary probes at the start-of-step time: force of the fluid on every particle of each
// group (eq. 22: minus the sum over fluid i of m_i times the pair acceleration due to it), kept
// per boundary particle and summed per group, and the Shepard-weighted fluid velocity around
// the group (eq. 23). Serial gathers in sorted order: deterministic, and cheap because they
// run only on sampling steps. The group sum adds the pair terms in the same order as the
// per-particle sums do, not the per-particle sums themselves.
template <class Shape, class EffectsT>
inline void StepKernel<Shape, EffectsT>::probe_pass(Solver& s, const Law& law,
                                                    const Kernel<Shape>& K) {
  const ParticleStore& P = s.store_;
  const CellGrid& fg = s.fluid_grid_;
  const CellGrid& wg = s.wall_grid_;
  std::vector<BoundaryProbe>& out = s.probes_;
  out.assign(s.probe_groups_.size(), BoundaryProbe{});
  s.probed_forces_.assign(s.probe_sites_.size(), {0.0, 0.0, 0.0});
  std::vector<double> vel_num(3 * out.size(), 0.0);
  NeighbourRange rg[CellGrid::max_ranges];
  std::uint32_t cell = wg.cell_count();  // the cell whose ranges rg holds
  int nr = 0;
  for (std::size_t k = 0; k < s.probe_sites_.size(); ++k) {
    const Solver::ProbeSite& site = s.probe_sites_[k];
    const std::uint32_t j = site.index;
    if (site.cell != cell) cell = site.cell, nr = fg.neighbour_ranges(cell, rg);
    const std::size_t g = site.slot;
    BoundaryProbe& probe = out[g];
    std::array<double, 3>& on_j = s.probed_forces_[k];
    for (int r = 0; r < nr; ++r) {
      for (std::uint32_t i = rg[r].begin; i < rg[r].end; ++i) {
        // x_ij from boundary j to fluid i; the neighbour shift applies to i here
        const double dx = (P.x[i] + rg[r].sx) - P.x[j], dy = (P.y[i] + rg[r].sy) - P.y[j],
                     dz = (P.z[i] + rg[r].sz) - P.z[j];
        const double r2 = dx * dx + dy * dy + dz * dz;
        if (r2 >= K.support2 || r2 == 0.0) continue;
        const typename Law::Term t = law.template term<true>(law.own(i), j, dx, dy, dz, r2);
        probe.force_N[0] -= P.mass * t.ax;
        probe.force_N[1] -= P.mass * t.ay;
        probe.force_N[2] -= P.mass * t.az;
        on_j[0] -= P.mass * t.ax;
        on_j[1] -= P.mass * t.ay;
        on_j[2] -= P.mass * t.az;
        const double w = P.vol[i] * K.w(std::sqrt(r2));
        vel_num[3 * g] += w * P.vx[i];
        vel_num[3 * g + 1] += w * P.vy[i];
        vel_num[3 * g + 2] += w * P.vz[i];
        probe.fluid_weight += w;
      }
    }
  }
  for (std::size_t g = 0; g < out.size(); ++g) {
    if (out[g].fluid_weight <= 0.0) continue;
    for (int k = 0; k < 3; ++k) out[g].velocity_m_s[k] = vel_num[3 * g + k] / out[g].fluid_weight;
  }
  s.probe_time_s_ = s.time_s_;
}

}  // namespace pierflow::sph
