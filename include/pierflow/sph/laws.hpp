#pragma once
// Constitutive and interaction laws (docs/theory.md §1, §3): small stateless inline functions,
// apart from the neighbour loops that call them.
#include <algorithm>
#include <cmath>

namespace pierflow::sph {

// r^N for an integer N >= 0 by repeated squaring, r^N = (r^(N/2))^2 (times r for an odd N), so
// that r^7 is (r^2 r)^2 r: exact integer powers on the hot path, without std::pow.
template <int N>
constexpr double integer_power(double r) {
  static_assert(N >= 0, "a non-negative exponent");
  if constexpr (N == 0) {
    return 1.0;
  } else if constexpr (N == 1) {
    return r;
  } else {
    const double s = integer_power<N / 2>(r);
    if constexpr (N % 2 == 0)
      return s * s;
    else
      return s * s * r;
  }
}

// Tait equation of state, eq. 5: p = B [(rho / rho0)^chi - 1], B = c0^2 rho0 / chi, chi = 7. The
// exponent is set here only: the pressure, B and the inverse density() all take it from chi.
struct TaitEos {
  static constexpr int chi = 7;

  TaitEos(double rho0_kg_m3, double c0_m_s)
      : rho0(rho0_kg_m3), inv_rho0(1.0 / rho0_kg_m3), b(c0_m_s * c0_m_s * rho0_kg_m3 / chi) {}

  // Pa
  double pressure(double rho) const { return b * (integer_power<chi>(rho * inv_rho0) - 1.0); }
  // Inverse of pressure(): the density at pressure p (Pa), kg/m^3.
  double density(double p) const { return rho0 * std::pow(1.0 + p / b, 1.0 / chi); }

  double rho0;      // reference density, kg/m^3
  double inv_rho0;  // m^3/kg
  double b;         // stiffness B, Pa
};

// Regularised Bingham viscosity with a Drucker–Prager yield stress, eqs. 1, 2 and 6.
//   tau_y   = c + mu max(p, 0)                                        (6)
//   eta_eff = eta_b + tau_y (1 - exp(-m' gamma_dot)) / gamma_dot      (Papanastasiou 1987)
//   eta_eff = min(eta_eff, eta_max)                                   (cap)
// with m' = max(m, k eta_max / tau_y), k = 10: the exponent never holds an unyielded plug below
// the cap. With k = 1 the law at rest would still tend to eta_max, but a layer held at 0.88 of its
// yield stress would settle where 1 - exp(-m' gamma_dot) = 0.88, at 0.42 eta_max; with k = 10 the
// cap governs up to 1 - exp(-10) of the yield stress (docs/theory.md §1). The exponent m (s) and
// the cap eta_max are settings.
struct BinghamDruckerPrager {
  double eta_b;     // Bingham (plastic) viscosity, Pa s
  double mu;        // equivalent internal friction coefficient, -
  double cohesion;  // c, Pa
  double m;         // Papanastasiou exponent, s (the least m' may be)
  double eta_max;   // cap on the effective viscosity, Pa s
  // m' tau_y >= plug_factor eta_max (see above)
  static constexpr double plug_factor = 10.0;

  double yield_stress(double p) const { return cohesion + mu * std::max(p, 0.0); }

  // Effective viscosity (Pa s) at shear rate gamma_dot (1/s) and pressure p (Pa).
  double viscosity(double gamma_dot, double p) const {
    const double tau_y = yield_stress(p);
    if (!(tau_y > 0.0)) return std::min(eta_b, eta_max);  // no yield stress here: Newtonian
    const double m_tau = std::max(m * tau_y, plug_factor * eta_max);  // m' tau_y, Pa s
    const double x = m_tau / tau_y * gamma_dot;                       // m' gamma_dot
    // tau_y (1 - exp(-x)) / gamma_dot = m' tau_y (1 - exp(-x)) / x; the series keeps it exact
    // near x = 0.
    const double g = x > 1e-6 ? -std::expm1(-x) / x : 1.0 - 0.5 * x;
    return std::min(eta_b + m_tau * g, eta_max);
  }
};

// The friction law of a yield-stress fluid at the walls, eq. 6b: the viscosity of fluid
// particle i's pairs with boundary particles. The Morris wall operator's force on i is
// 2 eta V_i S_i |v_i| (S_i its Morris wall weight); for a particle at distance d_i from the
// wall surface it slips over at u_i (its speed along the walls, each wall pair's weighted by
// its Morris weight, so that the acoustic noise of the normal velocity in a resting deposit does
// not count as slip), the slip rate is gamma_s = k u_i / d_i and the stress acts on
// the area A_i = 2 V_i S_i d_i / k, k = S_flat dx^2 the weight of a particle resting on a flat
// wall half a spacing above it (flat_wall_weight, pair_terms.hpp; about 0.9), so that such a
// particle has A_i = dx^2. The yield stress takes the walls' normal stress there,
// p_w = F_n / A_i (F_n the normal force of the walls on i, from their pressure and repulsion),
// and the shear rate is the larger of the particle's own and gamma_s. Slipping at its base (a
// plug, or a layer one particle thick), the particle's own rate, centred half a spacing above the
// wall, misses the shear in between: gamma_s is the larger (about twice), and the wall force is
// the Coulomb friction of the wall's normal force plus the Bingham stress,
//   |F_t| = c A_i + mu F_n (1 - exp(-m' gamma_s)) + eta_b gamma_s A_i   (below the cap),
// where the own viscosity gave 1.84 times the yield stress (cubic spline; 1.90 Wendland). Sheared
// up to the wall, the own rate is about as large, and the wall pairs take about the viscosity of
// the fluid pairs (docs/theory.md §1).
struct WallFriction {
  double k;        // S_flat dx^2, -
  double d_min_m;  // the least distance a slip rate is taken over (a quarter spacing), m

  // The normal stress of the walls at a particle of volume vol_i (m^3), Morris wall weight s_i
  // (1/m^2) and distance d_i (m) from the wall, on which the walls' normal force is f_n (N),
  // Pa; 0 where it touches no wall or is pulled towards it.
  double wall_pressure(double vol_i, double s_i, double d_i, double f_n) const {
    const double area = 2.0 * vol_i * s_i * std::max(d_i, d_min_m) / k;
    return area > 0.0 ? std::max(f_n, 0.0) / area : 0.0;
  }
  // The slip rate gamma_s of a particle slipping at u_i (m/s) at distance d_i (m), 1/s.
  double slip_rate(double speed, double d_i) const { return k * speed / std::max(d_i, d_min_m); }
};

// Sub-particle-scale turbulence closure: the Smagorinsky (1963) eddy viscosity in the SPH form
// of Gotoh, Shibahara & Sakai (2001) and Dalrymple & Rogers (2006),
//   nu_t = (C_s dx)^2 |S|,  |S| = sqrt(2 S_ab S_ab) = gamma_dot (eq. 2),
// added to the laminar effective viscosity as rho nu_t. Dalrymple & Rogers use C_s = 0.12 with
// the particle spacing as the filter width. The isotropic part of their SPS stress
// (C_I = 0.0066) is left to the pressure, as is usual for weakly-compressible SPH.
struct SmagorinskyClosure {
  double cs_dx2;  // (C_s dx)^2, m^2

  // Eddy viscosity rho nu_t (Pa s) at density rho (kg/m^3) and shear rate gamma_dot (1/s).
  double viscosity(double rho, double gamma_dot) const { return rho * cs_dx2 * gamma_dot; }
};

// Monaghan (1992) artificial viscosity term Pi_ij (m^5 / (kg s^2)): enters the momentum sum as
// -m_j Pi_ij grad_i W_ij. Only approaching pairs (v_ij . x_ij < 0) are damped.
//   Pi_ij = -alpha c0 mu_ij / rho_mean,  mu_ij = h v_ij . x_ij / (r^2 + 0.01 h^2)
inline double artificial_viscosity(double alpha, double c0, double h, double vx_dot_x, double r2,
                                   double rho_mean) {
  return -alpha * c0 * h * std::min(vx_dot_x, 0.0) / ((r2 + 0.01 * h * h) * rho_mean);
}

// No-slip factor of Morris, Fox & Zhu (1997) for the viscous terms between fluid particle i at
// distance d_fluid from a wall surface and boundary particle j at depth d_wall below it: j
// carries the mirrored velocity v_j' = -(d_wall / d_fluid) v_i (for a wall at rest), so that
// the velocity vanishes on the surface; v_i - v_j' = beta v_i with beta = 1 + d_wall / d_fluid,
// capped at beta_max for particles close to the wall. The paper capped at 1.5; 3 is measured
// better on Poiseuille flow (docs/theory.md §3).
inline double no_slip_factor(double d_fluid, double d_wall) {
  constexpr double beta_max = 3.0;
  if (d_fluid * (beta_max - 1.0) <= d_wall) return beta_max;
  return 1.0 + d_wall / d_fluid;
}

// Boundary repulsion, eq. 19: acceleration factor (1/s^2) such that the acceleration of the
// fluid particle is factor * x_ij, with x_ij pointing from the boundary particle to the fluid.
//   a = D_r (l0 / l - 1) x_ij / l   for l < l0, 0 beyond; l > 0.
inline double repulsion_factor(double d_r, double l0, double l) {
  return d_r * std::max(l0 / l - 1.0, 0.0) / l;
}

}  // namespace pierflow::sph
