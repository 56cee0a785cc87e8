#pragma once
// A frictional layer of the study's case 4 on the flume's slope at the quick preset's spacing,
// one to ten particles thick (docs/validation.md, "A thin frictional layer"): its mean
// along-slope velocity from rest, and the analytic velocity of the yielded layer. With the
// Drucker-Prager yield stress on the lithostatic pressure, tau_y = mu rho g cos(theta) (h - z),
// the excess of the driving stress over the yield stress grows with depth as a body force does,
// so the yielded layer moves as a Newtonian film of viscosity eta_b under the reduced gravity
// g' = g (sin(theta) - mu cos(theta)), from rest, with no slip at the bed and no stress at the
// surface:
//   mean velocity u(t) = sum_n (2 g' / (nu h^2 k_n^4)) (1 - exp(-nu k_n^2 t)),
//   k_n = (2n - 1) pi / (2 h).
// The material: 1910 kg/m^3, eta_b = 1 Pa s, the effective friction 0.1048 of
// docs/material.md; the slope 8.65 deg (tan = 0.152); dx = 0.04 m.
#include <cmath>
#include <numbers>

#include "harness.hpp"
#include "incline_layer.hpp"

namespace pierflow::verification::thin_layer {

inline constexpr double kRho = 1910.0, kEtaB = 1.0, kMu = 0.1048, kDx = 0.04, kG = 9.81;
inline const double kTheta = 8.65 * std::numbers::pi / 180.0;

// The analytic mean velocity of the yielded film h deep at time t (m/s), friction mu.
inline double film_mean_velocity(double h, double t, double mu = kMu) {
  const double nu = kEtaB / kRho;
  const double g_reduced = kG * (std::sin(kTheta) - mu * std::cos(kTheta));
  double u = 0.0;
  for (int n = 1; n <= 2000; ++n) {
    const double k = (2 * n - 1) * std::numbers::pi / (2.0 * h);
    u += 2.0 * g_reduced / (nu * h * h * k * k * k * k) * (1.0 - std::exp(-nu * k * k * t));
  }
  return u;
}

// Mean along-slope velocity of the fluid of a layer `layers` particles thick with friction mu,
// after t_end from rest (the flume's cap for case 4 at this spacing, the implicit step).
inline double layer_mean_velocity(int layers, double t_end, double mu = kMu) {
  InclineLayer L = make_incline_layer(layers, 40.0, layers * kDx, kRho, kTheta, kEtaB, kG);
  L.settings.friction = mu;
  L.settings.papanastasiou_m_s = 100.0;
  L.settings.eta_max_Pa_s = 5.8e5;
  L.settings.viscous_scheme = sph::ViscousScheme::backward_euler;
  sph::Solver solver(L.settings, L.particles);
  run_until(solver, t_end);
  const sph::ParticleStore& P = solver.particles();
  double sum = 0.0;
  int n = 0;
  for (std::size_t i = 0; i < P.size(); ++i) {
    if (P.kind[i] != sph::Kind::fluid) continue;
    sum += P.vx[i];
    ++n;
  }
  return sum / n;
}

}  // namespace pierflow::verification::thin_layer
