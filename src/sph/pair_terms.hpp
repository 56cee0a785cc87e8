#pragma once
// The pair law of the momentum and continuity equations (eqs. 15, 17, 19 and the optional
// terms): the pressure term, the artificial viscosity, the Morris viscous factor and the boundary
// repulsion, each a function of its own, composed into one pair's terms (PairLaw::term) that the
// momentum pass (forces_pass.hpp) and the boundary probes (probe_pass.hpp, eq. 22) share, so that
// the pier force is exactly what the fluid feels; and the loop that evaluates them over a chunk
// of neighbours in SIMD lanes.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>

#include "pierflow/sph/kernels.hpp"
#include "pierflow/sph/laws.hpp"
#include "pierflow/sph/particles.hpp"
#include "pierflow/sph/settings.hpp"
#include "pierflow/sph/traversal.hpp"

namespace pierflow::sph {

// The sum of Morris wall weights (PairLaw::contact) of a fluid particle half a spacing above a
// flat wall of boundary particles on the lattice of spacing dx, at depths (k + 1/2) dx below the
// surface and of volume dx^3, eps2 as the pair law's (1/m^2): the wall contact of a particle
// resting on the bed, that a particle's own sum is measured against (eq. 6b).
template <class Shape>
double flat_wall_weight(const Kernel<Shape>& K, double dx, double eps2) {
  const int reach = static_cast<int>(K.support / dx) + 1;
  double sum = 0.0;
  for (int k = 0; (k + 0.5) * dx < K.support; ++k) {
    const double dz = (k + 1.0) * dx, beta = no_slip_factor(0.5 * dx, (k + 0.5) * dx);
    for (int a = -reach; a <= reach; ++a)
      for (int b = -reach; b <= reach; ++b) {
        const double r2 = (a * a + b * b) * dx * dx + dz * dz;
        if (r2 >= K.support2) continue;
        sum -= dx * dx * dx * K.grad_factor(std::sqrt(r2)) * beta * r2 / (r2 + eps2);
      }
  }
  return sum;
}

// The acceleration of fluid particle i due to particle j (eqs. 15, 17, 19 and the optional
// terms): one law shared by the momentum pass and the boundary probes (eq. 22), so that the
// pier force is exactly what the fluid feels.
template <class Shape, class EffectsT>
struct PairLaw {
  PairLaw(const ParticleStore& P, const SolverSettings& st, const Kernel<Shape>& K,
          const float* repels, const double* eta_wall)
      : K(K),
        vx(P.vx.data()),
        vy(P.vy.data()),
        vz(P.vz.data()),
        rho(P.rho.data()),
        vol(P.vol.data()),
        p_rho2(P.p_rho2.data()),
        eta(P.eta.data()),
        nx(P.nx.data()),
        ny(P.ny.data()),
        nz(P.nz.data()),
        depth(P.depth.data()),
        repels(repels),
        eta_wall(eta_wall),
        m(P.mass),
        alpha(st.artificial_viscosity_alpha),
        c0(st.c0_m_s),
        eta_b(st.eta_b_Pa_s),
        d_r(st.repulsion_D_m_s2),
        l0(st.repulsion_l0_m > 0.0 ? st.repulsion_l0_m : st.dx_m),
        eps2(0.01 * K.h * K.h) {}

  // The fields of fluid particle i the pair law reads, loaded once for all its pairs.
  struct Own {
    double vx, vy, vz, p_rho2, rho, eta, eta_wall, vol;
  };
  Own own(std::uint32_t i) const {
    const double e = EffectsT::strain_rate ? eta[i] : eta_b;
    return {vx[i], vy[i], vz[i], p_rho2[i], rho[i], e, EffectsT::yield ? eta_wall[i] : e, vol[i]};
  }

  // No-slip factor (laws.hpp) of fluid particle i and boundary particle j, x_ij = (dx, dy, dz).
  double wall_factor(std::uint32_t j, double dx, double dy, double dz) const {
    return no_slip_factor(dx * nx[j] + dy * ny[j] + dz * nz[j] - depth[j], depth[j]);
  }

  // The pressure term: the isotropic part of sigma_i / rho_i^2 + sigma_j / rho_j^2 (eq. 17),
  // Pa m^6/kg^2.
  double pressure_term(const Own& o, std::uint32_t j) const { return -(o.p_rho2 + p_rho2[j]); }

  // The artificial viscosity Pi_ij of the pair (laws.hpp), v_ij . x_ij = vdx: the isotropic part
  // takes it as -Pi_ij.
  double artificial_viscosity_term(const Own& o, std::uint32_t j, double vdx, double r2) const {
    return artificial_viscosity(alpha, c0, K.h, vdx, r2, 0.5 * (o.rho + rho[j]));
  }

  // The Morris viscous factor kv of the pair (kv <= 0, 1/s): its viscous acceleration is kv v_ij;
  // mf = m f, grad_i W_ij = f x_ij.
  template <bool Wall>
  double viscous_factor(const Own& o, std::uint32_t j, double mf, double dx, double dy, double dz,
                        double r2) const {
    // div(2 eta e_dot) / rho by the Morris et al. (1997) pair operator with twice the pair
    // viscosity, 2 eta_b or, where it varies, twice the harmonic mean 4 eta_i eta_j /
    // (eta_i + eta_j) (Cleary & Monaghan 1999; a wall pair takes the fluid's) and, for
    // walls, the no-slip factor: dissipative for every pair (docs/theory.md §2). With a yield
    // stress a wall pair takes the fluid's wall viscosity, the friction law of its contact with
    // the walls (eq. 6b, strain_rate_pass.hpp).
    double eta_sum = 2.0 * eta_b;
    if constexpr (EffectsT::strain_rate) {
      if constexpr (Wall) {
        eta_sum = 2.0 * o.eta_wall;
      } else {
        // (0 where both are 0: an eddy viscosity alone at rest)
        eta_sum =
            4.0 * o.eta * eta[j] / std::max(o.eta + eta[j], std::numeric_limits<double>::min());
      }
    }
    double kv = mf * eta_sum * r2 / (o.rho * rho[j] * (r2 + eps2));
    if constexpr (Wall) kv *= wall_factor(j, dx, dy, dz);
    return kv;
  }

  // The wall contact of fluid particle i (velocity v_i, p_i / rho_i^2 = p_rho2_i) and boundary
  // particle j (x_ij = (dx, dy, dz), r = |x_ij|, r2 = r^2, grad_i W_ij = f x_ij, no-slip factor
  // beta = wall_factor(j, dx, dy, dz)), for the friction law at the
  // walls (eq. 6b, laws.hpp): the pair's Morris weight s = -V_j f beta r^2 / (r^2 + eps^2)
  // (1/m^2), of which the wall pair's viscous acceleration is -2 eta s v_i / rho_i; n, the
  // component along j's wall normal of the acceleration of i due to j's pressure and repulsion
  // (m/s^2, > 0 pushing i off the wall); d, the distance of i from j's wall surface (m); and u,
  // the speed of i along that surface (m/s).
  struct Contact {
    double s, n, d, u;
  };
  Contact contact(const double v_i[3], double p_rho2_i, std::uint32_t j, double f, double beta,
                  double dx, double dy, double dz, double r, double r2) const {
    const double normal = dx * nx[j] + dy * ny[j] + dz * nz[j];
    const double s = -vol[j] * f * beta * r2 / (r2 + eps2);
    double kx = -m * f * (p_rho2_i + p_rho2[j]);
    if constexpr (EffectsT::repulsion) kx += repulsion_term(j, r);
    const double vn = v_i[0] * nx[j] + v_i[1] * ny[j] + v_i[2] * nz[j];
    const double v2 = v_i[0] * v_i[0] + v_i[1] * v_i[1] + v_i[2] * v_i[2];
    return {s, kx * normal, normal - depth[j], std::sqrt(std::max(v2 - vn * vn, 0.0))};
  }

  // The boundary repulsion of boundary particle j (eq. 19, laws.hpp) at distance rij: its
  // acceleration is this times x_ij, 1/s^2 (0 for a particle of a group that does not repel).
  double repulsion_term(std::uint32_t j, double rij) const {
    return repels[j] * repulsion_factor(d_r, l0, rij);
  }

  // One pair's terms: the acceleration (m/s^2) of fluid particle i due to j, and
  // c = v_ij . grad_i W_ij (1/(m^3 s)), the continuity term of either particle over the other's
  // volume (eq. 15). For a fluid j the acceleration of j due to i is exactly the negative.
  struct Term {
    double ax, ay, az, c;
    double kv;  // the viscous pair coefficient: its acceleration is kv v_ij (kv <= 0), 1/s
  };

  // The terms of fluid particle i (fields o) and particle j (a boundary particle when Wall),
  // x_ij = (dx, dy, dz), 0 < r2 < support^2. Written without branches, so that the passes can
  // evaluate a buffer of pairs in SIMD lanes. Viscous: the acceleration includes the viscous
  // term kv v_ij (the implicit step's momentum pass leaves it to the solve, which takes kv).
  template <bool Wall, bool Viscous = true>
  Term term(const Own& o, std::uint32_t j, double dx, double dy, double dz, double r2) const {
    const double rij = std::sqrt(r2);
    const double f = K.grad_factor(rij);  // grad_i W_ij = f x_ij
    // a boundary particle is at rest (checked when the solver is built): its velocity is not read
    const double dvx = Wall ? o.vx : o.vx - vx[j], dvy = Wall ? o.vy : o.vy - vy[j],
                 dvz = Wall ? o.vz : o.vz - vz[j];
    const double vdx = dvx * dx + dvy * dy + dvz * dz;
    // isotropic part of sigma_i / rho_i^2 + sigma_j / rho_j^2 (eq. 17)
    double iso = pressure_term(o, j);
    if constexpr (EffectsT::artificial_viscosity) iso -= artificial_viscosity_term(o, j, vdx, r2);
    const double mf = m * f;
    double kx = mf * iso;  // the acceleration is kx x_ij + kv v_ij
    double kv = 0.0;
    if constexpr (EffectsT::viscous) kv = viscous_factor<Wall>(o, j, mf, dx, dy, dz, r2);
    if constexpr (EffectsT::repulsion && Wall) kx += repulsion_term(j, rij);
    if constexpr (!Viscous) return {kx * dx, kx * dy, kx * dz, f * vdx, kv};
    return {kx * dx + kv * dvx, kx * dy + kv * dvy, kx * dz + kv * dvz, f * vdx, kv};
  }

  // The terms of fluid particle i (fields o) and each neighbour of a chunk, into buffers: a
  // loop without branches or stores the law reads, which the compiler runs in SIMD lanes.
  // The buffers also carry the continuity terms of i and of j, c V_j and c V_i.
  struct Terms {
    double ax[detail::Near::capacity], ay[detail::Near::capacity], az[detail::Near::capacity],
        ci[detail::Near::capacity], cj[detail::Near::capacity];
    double kv[EffectsT::implicit ? detail::Near::capacity : 1];  // the implicit step's coefficients
  };
  // The loop is a function apart: its restrict-qualified parameters tell the compiler that the
  // buffers alias nothing else, and the law comes by value.
  template <bool Wall>
  [[gnu::noinline]] static void terms(const PairLaw law, const Own o, const detail::Near& nb,
                                      std::uint32_t m, Terms& __restrict out) {
    for (std::uint32_t k = 0; k < m; ++k) {
      const std::uint32_t j = nb.j[k];
      const Term t = law.template term<Wall, !EffectsT::implicit>(o, j, nb.dx[k], nb.dy[k],
                                                                  nb.dz[k], nb.r2(k));
      out.ax[k] = t.ax, out.ay[k] = t.ay, out.az[k] = t.az;
      out.ci[k] = law.vol[j] * t.c, out.cj[k] = o.vol * t.c;
      if constexpr (EffectsT::implicit) out.kv[k] = t.kv;
    }
  }

  // Kept by value, with the fields as plain pointers: a pass's own buffers cannot alias them.
  const Kernel<Shape> K;
  const double *vx, *vy, *vz, *rho, *vol, *p_rho2, *eta, *nx, *ny, *nz, *depth;
  const float* repels;     // 1 for a boundary particle of a repulsive group, else 0
  const double* eta_wall;  // with a yield stress, the fluid's wall viscosity (eq. 6b), Pa s
  double m, alpha, c0, eta_b, d_r, l0, eps2;
};

}  // namespace pierflow::sph
