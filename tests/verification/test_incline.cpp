// A Bingham layer on an incline (periodic along and across the slope, free surface on top):
// below yield it stays at rest, above yield its plug moves at the analytic velocity
//   u_p = rho g sin(theta) (h - h_p)^2 / (2 eta),  h_p = tau_y / (rho g sin(theta)).
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "harness.hpp"
#include "incline_layer.hpp"
#include "thin_layer.hpp"

using namespace pierflow;

namespace {

constexpr double kRho = 1000.0, kEta = 1.0, kDepth = 0.016, kG = 9.81;
const double kTheta = 10.0 * std::numbers::pi / 180.0;

using Layer = verification::InclineLayer;

// Layer of depth `depth` (m) and density rho on a 3-layer floor, gravity tilted by theta about y.
Layer make_layer(int layers, double c0, double depth = kDepth, double rho = kRho,
                 double theta = kTheta) {
  return verification::make_incline_layer(layers, c0, depth, rho, theta, kEta, kG);
}

// Mean along-slope velocity of the top fluid layer (m/s).
double surface_velocity(const sph::Solver& solver, double depth, double dx) {
  const auto& P = solver.particles();
  double sum = 0.0;
  int n = 0;
  for (std::size_t i = 0; i < P.size(); ++i) {
    if (P.kind[i] != sph::Kind::fluid || P.z[i] < depth - dx) continue;
    sum += P.vx[i];
    ++n;
  }
  return n > 0 ? sum / n : 0.0;
}

// Largest along-slope displacement of a fluid particle (m) after t_end.
double max_displacement(Layer L, double t_end) {
  sph::Solver solver(L.settings, L.particles);
  verification::run_until(solver, t_end);
  const auto& P = solver.particles();
  const double side = L.settings.domain.length(0);
  double worst = 0.0;
  for (std::size_t i = 0; i < P.size(); ++i) {
    if (P.kind[i] != sph::Kind::fluid) continue;
    double d = P.x[i] - L.particles.x[P.id[i]];
    d -= side * std::round(d / side);  // periodic wrap; displacements here are far below side/2
    worst = std::max(worst, std::abs(d));
  }
  return worst;
}

}  // namespace

TEST(Incline, BelowYieldStaysAtRest) {
  // Drucker–Prager yield with a friction just above the slope, mu = 0.25 = 1.42 tan(theta), and
  // c = 1 Pa: the shear stress rho g sin(theta) d stays below tau_y = c + mu rho g cos(theta) d at
  // every depth d (at most 0.7 of it). Over 0.1 s the free layer would slide
  // g sin(theta) t^2 / 2 = 8.5 mm; held, it must creep less than 0.25 dx. The cap
  // eta_max = 100 Pa s bounds the creep rate of the regularised law where it holds to
  // rho g sin(theta) h^2 / (2 eta_max). At half the friction, mu / 2 = 0.71 tan(theta), the layer
  // yields below 1 dx and must flow, more than 0.5 dx and 4 times as far as the held layer: the
  // friction term of eq. 6 is what holds it.
  const int layers = 8;
  const double dx = kDepth / layers, t_end = 0.1, mu = 0.25;
  auto yield_layer = [&](double friction) {
    Layer L = make_layer(layers, 4.0);
    L.settings.friction = friction;
    L.settings.cohesion_Pa = 1.0;
    L.settings.papanastasiou_m_s = 1000.0;
    L.settings.eta_max_Pa_s = 100.0;
    return L;
  };
  const double d_held = max_displacement(yield_layer(mu), t_end);
  const double d_half = max_displacement(yield_layer(0.5 * mu), t_end);
  // the same layer without yield stress, for contrast
  const double d_free = max_displacement(make_layer(layers, 4.0), t_end);
  std::printf(
      "incline below yield: largest displacement %.2e m = %.3f dx (at half the friction: "
      "%.2e m = %.2f dx; without yield stress: %.2e m = %.2f dx)\n",
      d_held, d_held / dx, d_half, d_half / dx, d_free, d_free / dx);
  EXPECT_LT(d_held, 0.25 * dx);
  EXPECT_GT(d_half, 0.5 * dx);
  EXPECT_GT(d_half, 4.0 * d_held);
  EXPECT_GT(d_free, 10.0 * d_held);
}

namespace {

// Relative error of the plug velocity of a cohesive layer (mu = 0, plug over the top 30 % of the
// depth) against u_p = rho g sin(theta) (h - h_p)^2 / (2 eta), after 3 h^2 / nu (the slowest mode
// of the free-surface layer decayed by exp(-7)), with the cap eta_max and the viscous step given.
double plug_velocity_error(double eta_max, sph::ViscousScheme scheme, const char* label) {
  const int layers = 12;
  const double dx = kDepth / layers;
  const double drive = kRho * kG * std::sin(kTheta);  // shear stress gradient, Pa/m
  const double h_p = 0.3 * kDepth, tau_y = drive * h_p;
  const double u_plug = drive * (kDepth - h_p) * (kDepth - h_p) / (2.0 * kEta);
  Layer L = make_layer(layers, 10.0 * std::sqrt(kG * kDepth));
  L.settings.cohesion_Pa = tau_y;
  L.settings.papanastasiou_m_s = 1000.0;
  L.settings.eta_max_Pa_s = eta_max;
  L.settings.viscous_scheme = scheme;
  sph::Solver solver(L.settings, L.particles);
  verification::run_until(solver, 3.0 * kDepth * kDepth * kRho / kEta);
  const auto& P = solver.particles();
  double sum = 0.0;
  int n = 0;
  for (std::size_t i = 0; i < P.size(); ++i) {
    if (P.kind[i] != sph::Kind::fluid || P.z[i] < kDepth - h_p + dx) continue;
    sum += P.vx[i];
    ++n;
  }
  EXPECT_GT(n, 0);
  const double u = sum / n, rel = (u - u_plug) / u_plug;
  std::printf("%s: plug velocity %.5f m/s, analytic %.5f m/s (%+.2f %%), %ld steps\n", label, u,
              u_plug, 100 * rel, solver.steps());
  return rel;
}

}  // namespace

TEST(Incline, AboveYieldPlugVelocity) {
  EXPECT_LT(std::abs(plug_velocity_error(10.0 * kEta, sph::ViscousScheme::explicit_step,
                                         "incline above yield")),
            0.05);
}

TEST(Incline, FrictionalLayerHeldByTheImplicitStep) {
  // A frictional layer (c = 0, mu = 0.2 > tan(10 deg) = 0.176), 0.1 m deep, rho = 1500 kg/m^3,
  // with the implicit viscous step: held, it creeps as a layer of the capped viscosity, its
  // surface at rho g sin(theta) H^2 / (2 eta_max) (within 10 % at eta_max = 1e5 Pa s), and at
  // eta_max = 1e6 Pa s its surface moves at less than 1e-4 m/s. The same layer without friction
  // would reach 0.37 m/s at its surface within the 0.5 s.
  constexpr double depth = 0.1, rho = 1500.0, t_end = 0.5;
  const int layers = 10;
  const double dx = depth / layers, c0 = 20.0 * std::sqrt(kG * depth);
  for (double eta_max : {1e5, 1e6}) {
    Layer L = make_layer(layers, c0, depth, rho);
    L.settings.friction = 0.2;
    L.settings.papanastasiou_m_s = 100.0;
    L.settings.eta_max_Pa_s = eta_max;
    L.settings.viscous_scheme = sph::ViscousScheme::backward_euler;
    sph::Solver solver(L.settings, L.particles);
    verification::run_until(solver, t_end);
    const double u = surface_velocity(solver, depth, dx);
    const double creep = rho * kG * std::sin(kTheta) * depth * depth / (2.0 * eta_max);
    const auto& stats = solver.viscous_stats();
    std::printf(
        "frictional layer, eta_max = %.0e Pa s: surface %.4e m/s, creep formula %.4e m/s "
        "(%+.1f %%); %ld steps, %.1f iterations a step (at most %d)\n",
        eta_max, u, creep, 100.0 * (u / creep - 1.0), solver.steps(),
        static_cast<double>(stats.total_iterations) / stats.solves, stats.max_iterations);
    if (eta_max == 1e5) {
      EXPECT_NEAR(u, creep, 0.1 * creep);
    } else {
      EXPECT_LT(std::abs(u), 1e-4);
    }
  }
}

TEST(Incline, AboveYieldPlugVelocityWithTheImplicitStep) {
  // the implicit viscous step with a cap of 1e3 eta_b: a rigid plug
  EXPECT_LT(std::abs(plug_velocity_error(1e3 * kEta, sph::ViscousScheme::backward_euler,
                                         "implicit step, above yield")),
            0.05);
}

TEST(Incline, ThinFrictionalLayersAboveTheirYieldAngleSlide) {
  // Case 4's material (mu = 0.1048) on the flume's slope (tan(8.65 deg) = 0.152), one to ten
  // particles thick: every layer slides. From two particles on, within 15 % of the analytic
  // film's mean velocity after 1 s (thin_layer.hpp). One particle spans the film's whole viscous
  // profile and cannot carry its internal shear: it slides as a block on the friction law of the
  // walls (eq. 6b), faster than the film and slower than a block with friction alone,
  // g (sin(theta) - mu cos(theta)) t (docs/validation.md, "Thin frictional layers").
  namespace tl = verification::thin_layer;
  constexpr double t_end = 1.0, tolerance = 0.15;
  for (int layers : {1, 2, 3, 10}) {
    const double u = tl::layer_mean_velocity(layers, t_end);
    const double film = tl::film_mean_velocity(layers * tl::kDx, t_end);
    std::printf(
        "sliding thin layer of %2d particles (%.2f m): mean velocity %.4f m/s at %.1f s, "
        "film %.4f m/s (%+.1f %%)\n",
        layers, layers * tl::kDx, u, t_end, film, 100.0 * (u / film - 1.0));
    if (layers == 1) {
      const double block = tl::kG * (std::sin(tl::kTheta) - tl::kMu * std::cos(tl::kTheta)) * t_end;
      EXPECT_GT(u, film);
      EXPECT_LT(u, block);
    } else {
      EXPECT_NEAR(u, film, tolerance * film) << layers << " particles";
    }
  }
}

TEST(Incline, ThinFrictionalLayersInsideTheirYieldAngleStay) {
  // Case 4's material on the flume's slope with a friction 5 % above it (mu = 0.16 against
  // tan(8.65 deg) = 0.152), one to ten particles thick: held, every layer's mean velocity stays
  // below 1e-3 m/s over 1 s (without friction they reach 1.1 to 1.4 m/s). The other side of
  // ThinFrictionalLayersAboveTheirYieldAngleSlide.
  for (int layers : {1, 2, 3, 10}) {
    const double u = verification::thin_layer::layer_mean_velocity(layers, 1.0, 0.16);
    std::printf("held thin layer of %2d particles: mean velocity %.2e m/s at 1 s\n", layers, u);
    EXPECT_LT(std::abs(u), 1e-3) << layers << " particles";
  }
}
