#pragma once
// Continuity (eq. 15) of fluid and boundary particles and momentum (eq. 17) of the fluid, one
// evaluation of the pair law (pair_terms.hpp) per listed pair; with the implicit viscous step it
// assembles the matrix of the solve (viscous_solve.hpp) instead of adding the viscous term.
#include <omp.h>

#include <array>
#include <cstddef>
#include <cstdint>

#include "pair_terms.hpp"
#include "pierflow/sph/kernels.hpp"
#include "pierflow/sph/neighbour_list.hpp"
#include "pierflow/sph/particles.hpp"
#include "pierflow/sph/settings.hpp"
#include "pierflow/sph/task_balance.hpp"
#include "pierflow/sph/traversal.hpp"
#include "solver_state.hpp"
#include "step_kernel.hpp"
#include "viscous_solve.hpp"

namespace pierflow::sph {

// Continuity (eq. 15) of fluid and boundary particles and momentum (eq. 17) of the fluid, one
// evaluation per pair: the fluid neighbour j receives the opposite acceleration and its own
// continuity term; a boundary particle (dynamic boundary) receives its continuity term only.
// With the implicit viscous step the momentum leaves out the viscous term and the pass stores
// its coefficients instead, the matrix of the solve (viscous_solve.hpp): c_ij = -kv_ij in row
// i for each fluid pair, and the row sums d_i with the walls' pairs.
template <class Shape, class EffectsT>
inline void StepKernel<Shape, EffectsT>::forces_pass(ParticleStore& P, Solver::Impl& im,
                                                     const Law& law, const Kernel<Shape>& K,
                                                     const SolverSettings& st) {
  const NeighbourList& L = im.list;
  TaskBalance& balance = im.forces_balance;
  const double gx = st.gravity_m_s2[0], gy = st.gravity_m_s2[1], gz = st.gravity_m_s2[2];
  const std::size_t n = P.size(), wall_begin = P.wall_begin;
  double* ax = P.ax.data();
  double* ay = P.ay.data();
  double* az = P.az.data();
  double* cont = P.drho.data();  // sum of V_j v_ij . grad_i W_ij, then rho_i times it
  ViscousMatrix& C = im.viscous_matrix;
  if constexpr (EffectsT::implicit) {
    C.col.resize(L.entries()), C.coef.resize(L.entries());
    C.count.resize(P.fluid_count), C.diag.resize(P.fluid_count);
  }
  std::uint32_t* col = C.col.data();
  double* coef = C.coef.data();
  std::uint32_t* count = C.count.data();
  double* diag = C.diag.data();
#pragma omp parallel
  {
#pragma omp single
    balance.plan(L, static_cast<unsigned>(omp_get_num_threads()));
    const std::array<double*, 4> sums{ax, ay, az, cont};
    detail::for_each_owned(
        L, balance,
        [&](std::uint32_t i) {
          ax[i] = ay[i] = az[i] = cont[i] = 0.0;
          if constexpr (EffectsT::implicit) diag[i] = 0.0;
        },
        sums);
    // only live walls are listed (the others' sums stay zero)
    for_each_live_wall(im, wall_begin, n, [&](std::size_t i) { cont[i] = 0.0; });
    detail::for_each_coloured(L, balance, [&](std::uint32_t i) {
      const typename Law::Own o = law.own(i);
      double a[3] = {0.0, 0.0, 0.0};
      double cont_i = 0.0;
      double d_i = 0.0;                      // implicit step: the row sum of i
      std::uint32_t row = L.fluid_first(i);  // and where its next entry goes
      // per chunk: the pair terms into buffers (SIMD lanes), then the sums in list order
      typename Law::Terms t;
      detail::for_each_near(P, L, i, L.fluid_first(i), L.wall_first(i), K.support2,
                            [&](const detail::Near& nb, std::uint32_t m) {
                              Law::template terms<false>(law, o, nb, m, t);
                              // in registers: the scatter cannot alias them
                              double a0 = a[0], a1 = a[1], a2 = a[2], c_i = cont_i;
                              for (std::uint32_t k = 0; k < m; ++k) {
                                const std::uint32_t j = nb.j[k];
                                a0 += t.ax[k], a1 += t.ay[k], a2 += t.az[k];
                                ax[j] -= t.ax[k], ay[j] -= t.ay[k], az[j] -= t.az[k];
                                c_i += t.ci[k], cont[j] += t.cj[k];
                              }
                              a[0] = a0, a[1] = a1, a[2] = a2, cont_i = c_i;
                              if constexpr (EffectsT::implicit) {
                                for (std::uint32_t k = 0; k < m; ++k) {
                                  const std::uint32_t j = nb.j[k];
                                  col[row + k] = j, coef[row + k] = -t.kv[k];
                                  d_i -= t.kv[k], diag[j] -= t.kv[k];
                                }
                                row += m;
                              }
                            });
      detail::for_each_near(P, L, i, L.wall_first(i), L.fluid_end(i), K.support2,
                            [&](const detail::Near& nb, std::uint32_t m) {
                              Law::template terms<true>(law, o, nb, m, t);
                              double a0 = a[0], a1 = a[1], a2 = a[2], c_i = cont_i;
                              for (std::uint32_t k = 0; k < m; ++k) {
                                a0 += t.ax[k], a1 += t.ay[k], a2 += t.az[k];
                                c_i += t.ci[k], cont[nb.j[k]] += t.cj[k];
                              }
                              a[0] = a0, a[1] = a1, a[2] = a2, cont_i = c_i;
                              if constexpr (EffectsT::implicit)
                                for (std::uint32_t k = 0; k < m; ++k) d_i -= t.kv[k];
                            });
      ax[i] += a[0], ay[i] += a[1], az[i] += a[2];
      cont[i] += cont_i;
      if constexpr (EffectsT::implicit) {
        diag[i] += d_i;
        count[i] = row - L.fluid_first(i);
      }
    });
    detail::for_each_owned(
        L, balance,
        [&](std::uint32_t i) {
          ax[i] += gx, ay[i] += gy, az[i] += gz;
          cont[i] *= P.rho[i];
        },
        sums);
    for_each_live_wall(im, wall_begin, n, [&](std::size_t i) { cont[i] *= P.rho[i]; });
  }
}

}  // namespace pierflow::sph
