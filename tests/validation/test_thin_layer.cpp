// A frictional layer on an incline steeper than its friction, one to ten particles thick
// (docs/validation.md, "Validation"): every thickness slides, at the velocity of the analytic
// solution. With the Drucker-Prager yield stress on the lithostatic pressure,
// tau_y = mu rho g cos(theta) (h - z), the excess of the driving stress over the yield stress
// grows with depth as a body force does, so the yielded layer moves as a Newtonian film of
// viscosity eta_b under the reduced gravity g' = g (sin(theta) - mu cos(theta)), from rest, with
// no slip at the bed and no stress at the surface:
//   mean velocity u(t) = sum_n (2 g' / (nu h^2 k_n^4)) (1 - exp(-nu k_n^2 t)),
//   k_n = (2n - 1) pi / (2 h).
// The material is the study's case 4 (1910 kg/m^3, eta_b = 1 Pa s, the effective friction
// 0.1048 of docs/material.md) on the flume's slope (8.65 deg, tan = 0.152) at the quick preset's
// spacing, 0.04 m: the layers the flume's trough carries at that spacing.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>

#include "../verification/harness.hpp"
#include "../verification/incline_layer.hpp"

using namespace pierflow;

namespace {

constexpr double kRho = 1910.0, kEtaB = 1.0, kMu = 0.1048, kDx = 0.04, kG = 9.81;
const double kTheta = 8.65 * std::numbers::pi / 180.0;

// The analytic mean velocity of the film at time t (m/s), above.
double film_mean_velocity(double h, double t) {
  const double nu = kEtaB / kRho;
  const double g_reduced = kG * (std::sin(kTheta) - kMu * std::cos(kTheta));
  double u = 0.0;
  for (int n = 1; n <= 2000; ++n) {
    const double k = (2 * n - 1) * std::numbers::pi / (2.0 * h);
    u += 2.0 * g_reduced / (nu * h * h * k * k * k * k) * (1.0 - std::exp(-nu * k * k * t));
  }
  return u;
}

// Mean along-slope velocity of the fluid of a layer `layers` particles thick after t_end.
double layer_mean_velocity(int layers, double t_end) {
  verification::InclineLayer L =
      verification::make_incline_layer(layers, 40.0, layers * kDx, kRho, kTheta, kEtaB, kG);
  L.settings.friction = kMu;
  L.settings.papanastasiou_m_s = 100.0;
  L.settings.eta_max_Pa_s = 5.8e5;  // the flume's cap for case 4 at this spacing
  L.settings.viscous_scheme = sph::ViscousScheme::backward_euler;
  sph::Solver solver(L.settings, L.particles);
  verification::run_until(solver, t_end);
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

}  // namespace

TEST(ThinLayer, AFrictionalLayerAboveItsYieldAngleSlidesAtAnyThickness) {
  // Within 20 % of the film's mean velocity after 1 s, for a layer resolved by one to ten
  // particles (one particle spans the film's whole viscous profile).
  constexpr double t_end = 1.0, tolerance = 0.20;
  for (int layers : {1, 2, 3, 10}) {
    const double u = layer_mean_velocity(layers, t_end);
    const double exact = film_mean_velocity(layers * kDx, t_end);
    std::printf(
        "layer of %2d particles (%.2f m): mean velocity %.4f m/s at %.1f s, film %.4f "
        "m/s (%+.1f %%)\n",
        layers, layers * kDx, u, t_end, exact, 100.0 * (u / exact - 1.0));
    EXPECT_NEAR(u, exact, tolerance * exact) << layers << " particles";
  }
}
