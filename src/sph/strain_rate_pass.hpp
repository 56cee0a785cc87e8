#pragma once
// The strain rate (eqs. 2-4) and the effective viscosity (eqs. 1, 6 and the eddy viscosity) of
// every fluid particle, the pass of a run with a yield stress or the turbulence closure: the
// velocity-gradient terms of a chunk of pairs, their scatter in SIMD lanes, and the pass.
#include <omp.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <limits>

#include "pair_terms.hpp"
#include "pierflow/sph/kernels.hpp"
#include "pierflow/sph/laws.hpp"
#include "pierflow/sph/neighbour_list.hpp"
#include "pierflow/sph/particles.hpp"
#include "pierflow/sph/settings.hpp"
#include "pierflow/sph/task_balance.hpp"
#include "pierflow/sph/traversal.hpp"
#include "step_kernel.hpp"

namespace pierflow::sph {

namespace detail {

// Vectors of 4 and 2 doubles (GCC and Clang vector extensions): each operation acts lane by lane,
// rounded exactly as its scalar form, so that a sum kept in lanes is bitwise the sum kept in
// scalars. Lowered to SSE2 pairs or AVX registers as the build allows.
using V4 = double __attribute__((vector_size(4 * sizeof(double))));
using V2 = double __attribute__((vector_size(2 * sizeof(double))));

// The 6 symmetric velocity-gradient terms of a chunk of pairs, t = u x_ij with
// u = (v_j - v_i) f (grad_i W_ij = f x_ij): xx, yy, zz, xy + yx, xz + zx, yz + zy, which the
// scatter multiplies by the volume of j for i and, for a fluid j, by that of i for j. A wall's
// terms carry its volume and the no-slip factor of its mirrored velocity. SIMD lanes, as
// PairLaw::terms.
template <class EffectsT>
struct StrainRateTerms {
  double t[6][detail::Near::capacity];
  double vol_j[detail::Near::capacity];  // V_j of a fluid j (a wall's is in its t)
  // with a yield stress: W_ij and the contact (PairLaw::contact) of the wall pairs, for the
  // yield pressure and the friction law at the walls (strain_rate_pass)
  static constexpr std::uint32_t yield_capacity = EffectsT::yield ? detail::Near::capacity : 1;
  double w[yield_capacity], s[yield_capacity], n[yield_capacity], d[yield_capacity],
      su[yield_capacity];
};
template <bool Wall, class Shape, class EffectsT>
[[gnu::noinline]] void strain_rate_terms(const PairLaw<Shape, EffectsT> law, const double v_i[3],
                                         double p_rho2_i, const detail::Near& __restrict nb,
                                         std::uint32_t m,
                                         StrainRateTerms<EffectsT>& __restrict out) {
  const double vxi = v_i[0], vyi = v_i[1], vzi = v_i[2];
  for (std::uint32_t k = 0; k < m; ++k) {
    const std::uint32_t j = nb.j[k];
    const double dx = nb.dx[k], dy = nb.dy[k], dz = nb.dz[k];
    const double r = std::sqrt(nb.r2(k));
    double f = law.K.grad_factor(r);
    if constexpr (Wall) {
      const double beta = law.wall_factor(j, dx, dy, dz);
      if constexpr (EffectsT::yield) {
        out.w[k] = law.K.w(r);
        const auto c = law.contact(v_i, p_rho2_i, j, f, beta, dx, dy, dz, r, nb.r2(k));
        out.s[k] = c.s, out.n[k] = c.n, out.d[k] = c.d, out.su[k] = c.s * c.u;
      }
      f *= beta * law.vol[j];
    } else {
      out.vol_j[k] = law.vol[j];
    }
    // a boundary particle at rest: 0 - v_i, exactly as with its stored velocity 0
    const double vxj = Wall ? 0.0 : law.vx[j], vyj = Wall ? 0.0 : law.vy[j],
                 vzj = Wall ? 0.0 : law.vz[j];
    const double ux = (vxj - vxi) * f, uy = (vyj - vyi) * f, uz = (vzj - vzi) * f;
    out.t[0][k] = ux * dx, out.t[1][k] = uy * dy, out.t[2][k] = uz * dz;
    out.t[3][k] = ux * dy + uy * dx, out.t[4][k] = ux * dz + uz * dx;
    out.t[5][k] = uy * dz + uz * dy;
  }
}

// The sums of the fluid pairs of a chunk, in list order: i's (its lanes l4, l2, see detail::V4)
// over the neighbours' volumes, and each neighbour's over i's. A function apart, whose
// restrict-qualified parameters let i's sums stay in registers through the scatter: inlined,
// they were kept in memory, stored and reloaded for every pair.
// With a yield stress each particle also keeps, after its six sums, the two sums of its
// yield pressure (strain_rate_pass), which only its own pass adds to and which it replaces, at
// its end, by its yield pressure and the walls' normal stress at it.
template <class EffectsT>
inline constexpr std::size_t kStrainRateSums = EffectsT::yield ? 8 : 6;  // values per particle
template <class EffectsT>
[[gnu::noinline]] void strain_rate_scatter(const StrainRateTerms<EffectsT>& __restrict t,
                                           const detail::Near& __restrict nb, std::uint32_t m,
                                           double vol_i, double* __restrict sym,
                                           detail::V4& __restrict l4, detail::V2& __restrict l2) {
  detail::V4 li4 = l4;
  detail::V2 li2 = l2;
  for (std::uint32_t k = 0; k < m; ++k) {
    const detail::V4 t4 = {t.t[0][k], t.t[1][k], t.t[2][k], t.t[3][k]};
    const detail::V2 t2 = {t.t[4][k], t.t[5][k]};
    li4 += t.vol_j[k] * t4, li2 += t.vol_j[k] * t2;
    double* sj = sym + kStrainRateSums<EffectsT> * std::size_t{nb.j[k]};
    detail::V4 s4;
    detail::V2 s2;
    std::memcpy(&s4, sj, sizeof s4), std::memcpy(&s2, sj + 4, sizeof s2);
    s4 += vol_i * t4, s2 += vol_i * t2;
    std::memcpy(sj, &s4, sizeof s4), std::memcpy(sj + 4, &s2, sizeof s2);
  }
  l4 = li4, l2 = li2;
}

}  // namespace detail

// Strain rate (eqs. 2-4, SPH gradient of v) and the effective viscosity of every fluid
// particle: regularised Bingham / Drucker–Prager (eqs. 1, 6, laws.hpp) with a yield stress,
// plus the Smagorinsky eddy viscosity with the closure; walls enter with their no-slip
// mirrored velocity. Returns the largest effective viscosity (Pa s).
//
// [choice] The yield stress takes the pressure of the particle and of the walls within its
// support, p_i' = (V_i p_i W_0 + sum_w V_w p_w W_iw) / (V_i W_0 + sum_w V_w W_iw): the own
// pressure away from walls, and next to a wall the pressure the wall carries. The own pressure
// of a particle in a layer one or two particles thick is about zero whatever the layer weighs,
// so such a layer had no friction at its base and ran on down slopes far below its yield angle
// (docs/theory.md §1). The wall pairs take the wall viscosity of the friction law at the walls
// (eq. 6b, WallFriction in laws.hpp), written to eta_wall: the law at the larger of the
// particle's strain rate and its slip rate, on the walls' normal stress.
template <class Shape, class EffectsT>
inline double StepKernel<Shape, EffectsT>::strain_rate_pass(
    ParticleStore& P, const NeighbourList& L, TaskBalance& balance, const Law& pair,
    const Kernel<Shape>& K, const SolverSettings& st, Field<double>& acc, Field<double>& eta_wall) {
  const BinghamDruckerPrager law{st.eta_b_Pa_s, st.friction, st.cohesion_Pa, st.papanastasiou_m_s,
                                 st.eta_max_Pa_s};
  const SmagorinskyClosure closure{st.smagorinsky_cs * st.smagorinsky_cs * st.dx_m * st.dx_m};
  const std::uint32_t nf = static_cast<std::uint32_t>(P.fluid_count);
  // L_ab = dv_a / dx_b = sum_j V_j (v_j - v_i)_a (grad_i W_ij)_b; only its symmetric part
  // enters the strain rate, so each particle sums the 6 values L_aa and L_ab + L_ba. A fluid
  // pair gives them from u = (v_j - v_i) f and x_ij to both particles, over the other's volume.
  acc.resize(detail::kStrainRateSums<EffectsT> * std::size_t{nf});
  double* sym = acc.data();
  const double* p = P.p.data();
  const double w0 = K.w(0.0);
  // the flat wall's weight only with a yield stress, the one law that takes it
  const double k_flat =
      EffectsT::yield ? flat_wall_weight(K, st.dx_m, pair.eps2) * st.dx_m * st.dx_m : 0.0;
  const WallFriction wall{k_flat, 0.25 * st.dx_m};
  double eta_max = 0.0;
#pragma omp parallel reduction(max : eta_max)
  {
#pragma omp single
    balance.plan(L, static_cast<unsigned>(omp_get_num_threads()));
    detail::for_each_owned<detail::kStrainRateSums<EffectsT>>(
        L, balance,
        [&](std::uint32_t i) {
          double* si = sym + detail::kStrainRateSums<EffectsT> * std::size_t{i};
          std::fill_n(si, 6, 0.0);
          if constexpr (EffectsT::yield) si[6] = P.vol[i] * p[i] * w0, si[7] = P.vol[i] * w0;
        },
        std::array<double*, 1>{sym});
#pragma omp barrier
    detail::StrainRateTerms<EffectsT> t;
    detail::for_each_coloured(L, balance, [&](std::uint32_t i) {
      const double v_i[3] = {P.vx[i], P.vy[i], P.vz[i]};
      const double vol_i = P.vol[i], p_i2 = P.p_rho2[i];
      // the 6 sums of i as lanes xx, yy, zz, xy and xz, yz (see detail::V4), its yield
      // pressure's sums over the walls and its wall contact's, sum s_ij and sum n_ij
      detail::V4 l4 = {};
      detail::V2 l2 = {}, l2p = {}, l2c = {};
      double d_i = std::numeric_limits<double>::infinity();  // from the nearest wall surface
      double su = 0.0;  // sum s_ij u_ij: the speed along the walls, weighted as they act
      detail::for_each_near(P, L, i, L.fluid_first(i), L.wall_first(i), K.support2,
                            [&](const detail::Near& nb, std::uint32_t m) {
                              detail::strain_rate_terms<false>(pair, v_i, p_i2, nb, m, t);
                              detail::strain_rate_scatter(t, nb, m, vol_i, sym, l4, l2);
                            });
      detail::for_each_near(P, L, i, L.wall_first(i), L.fluid_end(i), K.support2,
                            [&](const detail::Near& nb, std::uint32_t m) {
                              detail::strain_rate_terms<true>(pair, v_i, p_i2, nb, m, t);
                              for (std::uint32_t k = 0; k < m; ++k) {
                                l4 += detail::V4{t.t[0][k], t.t[1][k], t.t[2][k], t.t[3][k]};
                                l2 += detail::V2{t.t[4][k], t.t[5][k]};
                                if constexpr (EffectsT::yield) {
                                  const double vw = pair.vol[nb.j[k]] * t.w[k];
                                  l2p += detail::V2{vw * p[nb.j[k]], vw};
                                  l2c += detail::V2{t.s[k], t.n[k]};
                                  su += t.su[k];
                                  d_i = std::min(d_i, t.d[k]);
                                }
                              }
                            });
      double* si = sym + detail::kStrainRateSums<EffectsT> * std::size_t{i};
      for (int k = 0; k < 4; ++k) si[k] += l4[k];
      for (int k = 0; k < 2; ++k) si[4 + k] += l2[k];
      if constexpr (EffectsT::yield) {
        // the sums are i's own: its yield pressure and the walls' normal stress, complete
        si[6] = (si[6] + l2p[0]) / (si[7] + l2p[1]);
        si[7] = wall.wall_pressure(vol_i, l2c[0], d_i, P.mass * l2c[1]);
        // the viscosity at the slip rate; the viscosity pass takes the smaller of it and that at
        // the own strain rate (the larger rate), once that is known
        const double slip = l2c[0] > 0.0 ? su / l2c[0] : 0.0;
        eta_wall[i] = law.viscosity(wall.slip_rate(slip, d_i), si[7]);
      }
    });
    auto viscosity = [&](std::uint32_t i) {
      const double* g = sym + detail::kStrainRateSums<EffectsT> * std::size_t{i};
      // deviatoric strain rate e_dot (eqs. 3-4) and gamma_dot = sqrt(2 e_dot : e_dot) (eq. 2)
      const double tr3 = (g[0] + g[1] + g[2]) / 3.0;
      const double exx = g[0] - tr3, eyy = g[1] - tr3, ezz = g[2] - tr3;
      const double exy = 0.5 * g[3], exz = 0.5 * g[4], eyz = 0.5 * g[5];
      const double e2 =
          exx * exx + eyy * eyy + ezz * ezz + 2.0 * (exy * exy + exz * exz + eyz * eyz);
      const double gamma_dot = std::sqrt(2.0 * e2);
      double eta = st.eta_b_Pa_s;
      if constexpr (EffectsT::yield) eta = law.viscosity(gamma_dot, g[6]);
      double eddy = 0.0;
      if constexpr (EffectsT::closure) eddy = closure.viscosity(P.rho[i], gamma_dot);
      P.eta[i] = eta + eddy;
      eta_max = std::max(eta_max, eta + eddy);
      if constexpr (EffectsT::yield) {
        eta_wall[i] = std::min(eta_wall[i], law.viscosity(gamma_dot, g[7])) + eddy;
        eta_max = std::max(eta_max, eta_wall[i]);
      }
    };
    if constexpr (EffectsT::yield) {
      detail::for_each_owned(L, balance, viscosity,
                             std::array<double*, 2>{P.eta.data(), eta_wall.data()});
    } else {
      detail::for_each_owned(L, balance, viscosity, std::array<double*, 1>{P.eta.data()});
    }
  }
  return eta_max;
}

}  // namespace pierflow::sph
