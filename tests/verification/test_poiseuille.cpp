// Plane Poiseuille flow between two plates (periodic in x and y, driven by a body force along x):
// the steady velocity profile against the analytic solution, Newtonian (the parabola) and
// Bingham (the plug solution), at three resolutions with the observed order of convergence; and
// with the Smagorinsky eddy viscosity against the semi-analytic profile of that closure.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <vector>

#include "harness.hpp"
#include "pierflow/scene/lattice.hpp"

using namespace pierflow;

namespace {

constexpr double kRho = 1000.0;  // kg/m^3
constexpr double kEta = 1.0;     // Pa s
constexpr double kGap = 0.02;    // plate distance, m
constexpr double kG = 0.2;       // body force per unit mass along x, m/s^2

// Steady plane Poiseuille profile of a Bingham fluid (tau_y = 0: the Newtonian parabola).
// s: distance from the mid-plane; the plug is |s| < s0 = tau_y / (rho g).
double exact_velocity(double z, double tau_y) {
  const double half = 0.5 * kGap, s = std::abs(z - half), s0 = tau_y / (kRho * kG);
  const double a = kRho * kG / (2.0 * kEta);
  if (s <= s0) return a * (half - s0) * (half - s0);
  return a * ((half - s0) * (half - s0) - (s - s0) * (s - s0));
}

// Steady profile with the eddy viscosity rho l^2 gamma_dot (l = C_s dx, laws.hpp): the shear
// stress rho g s balances (eta + rho l^2 gamma_dot) gamma_dot, so
//   gamma_dot(s) = (sqrt(eta^2 + 4 rho^2 l^2 g s) - eta) / (2 rho l^2),
// and u(s) is its integral from the wall (Simpson's rule, 2000 intervals).
double eddy_velocity(double z, double l) {
  const double half = 0.5 * kGap, s = std::abs(z - half);
  auto gamma = [&](double q) {
    return (std::sqrt(kEta * kEta + 4.0 * kRho * kRho * l * l * kG * q) - kEta) /
           (2.0 * kRho * l * l);
  };
  const int n = 2000;
  const double h = (half - s) / n;
  double sum = gamma(s) + gamma(half);
  for (int k = 1; k < n; ++k) sum += (k % 2 ? 4.0 : 2.0) * gamma(s + k * h);
  return sum * h / 3.0;
}

// The steady profile for a yield stress tau_y (Pa) or a mixing length l (m) (not both).
double exact_profile(double z, double tau_y, double l) {
  return l > 0.0 ? eddy_velocity(z, l) : exact_velocity(z, tau_y);
}

// The channel of `layers` fluid layers between the plates, settings and particles.
struct Channel {
  sph::SolverSettings settings;
  sph::ParticleSet particles;
};
Channel make_channel(int layers, double tau_y, double eta_max, double mixing_length_m) {
  const double dx = kGap / layers;
  Channel ch;
  sph::SolverSettings& s = ch.settings;
  s.dx_m = dx;
  s.rho0_kg_m3 = kRho;
  s.eta_b_Pa_s = kEta;
  s.cohesion_Pa = tau_y;
  // a steep Papanastasiou exponent
  s.papanastasiou_m_s = 1000.0;
  s.eta_max_Pa_s = eta_max;
  s.smagorinsky_cs = mixing_length_m / dx;
  const double u_max = exact_velocity(0.5 * kGap, 0.0);
  s.c0_m_s = 10.0 * u_max;
  s.gravity_m_s2 = {kG, 0.0, 0.0};
  const double side = 8 * dx;
  s.domain.lo = {0.0, 0.0, -4 * dx};
  s.domain.hi = {side, side, kGap + 4 * dx};
  s.domain.periodic = {true, true, false};
  scene::add_fluid_box(ch.particles, {0, 0, 0}, {side, side, kGap}, dx,
                       [](double) { return kRho; });
  scene::add_container(ch.particles, {0, 0, 0}, {side, side, kGap}, dx, 3, false, s.domain.periodic,
                       1, kRho);
  return ch;
}

// 1.2 gap^2 / nu: the slowest Newtonian mode has decayed by exp(-12).
constexpr double kSteadyTime_s = 1.2 * kGap * kGap * kRho / kEta;

// Layer averages of the fluid's height and streamwise velocity.
struct Profile {
  std::vector<double> z, u;
};
Profile layer_profile(const sph::Solver& solver, int layers) {
  const double dx = kGap / layers;
  std::vector<double> sum(layers, 0.0), zsum(layers, 0.0);
  std::vector<int> count(layers, 0);
  const auto& P = solver.particles();
  for (std::size_t i = 0; i < P.size(); ++i) {
    if (P.kind[i] != sph::Kind::fluid) continue;
    EXPECT_GT(P.z[i], 0.0);
    EXPECT_LT(P.z[i], kGap);
    const int k = std::min(layers - 1, std::max(0, static_cast<int>(P.z[i] / dx)));
    sum[k] += P.vx[i], zsum[k] += P.z[i], ++count[k];
  }
  Profile out;
  for (int k = 0; k < layers; ++k)
    out.z.push_back(zsum[k] / count[k]), out.u.push_back(sum[k] / count[k]);
  return out;
}

// L2 error of the layer-averaged velocity profile, relative to the L2 norm of the exact one;
// with mixing_length_m > 0 the run carries the Smagorinsky closure of that length C_s dx.
// A yield stress runs with the implicit viscous step and a cap of 1e3 eta_b, nearly the ideal
// Bingham law (the explicit step at such a cap would take a hundred times the steps).
double profile_error(int layers, double tau_y, double mixing_length_m = 0.0) {
  Channel ch = make_channel(layers, tau_y, tau_y > 0.0 ? 1e3 * kEta : 10.0 * kEta, mixing_length_m);
  if (tau_y > 0.0) ch.settings.viscous_scheme = sph::ViscousScheme::backward_euler;
  sph::Solver solver(ch.settings, ch.particles);
  verification::run_until(solver, kSteadyTime_s);
  const Profile pr = layer_profile(solver, layers);
  double e2 = 0.0, n2 = 0.0;
  for (int k = 0; k < layers; ++k) {
    const double z = pr.z[k], u = pr.u[k], ue = exact_profile(z, tau_y, mixing_length_m);
    e2 += (u - ue) * (u - ue), n2 += ue * ue;
    if (std::getenv("PF_PROFILE")) std::printf("  z=%.5f u=%.6f exact=%.6f\n", z, u, ue);
  }
  std::printf("tau_y = %.2f Pa, l = %.4f m, %2d layers: %6ld steps, L2 error %.4f\n", tau_y,
              mixing_length_m, layers, solver.steps(), std::sqrt(e2 / n2));
  return std::sqrt(e2 / n2);
}

void check_convergence(double tau_y, const std::vector<int>& layers, double finest_tolerance) {
  std::vector<double> err;
  for (int n : layers) err.push_back(profile_error(n, tau_y));
  for (std::size_t k = 1; k < err.size(); ++k) {
    const double order =
        std::log(err[k - 1] / err[k]) / std::log(double(layers[k]) / layers[k - 1]);
    std::printf("observed order %d -> %d layers: %.2f\n", layers[k - 1], layers[k], order);
    EXPECT_LT(err[k], err[k - 1]) << "the error must decrease with resolution";
  }
  EXPECT_LT(err.back(), finest_tolerance);
}

}  // namespace

TEST(Poiseuille, NewtonianParabola) {
  check_convergence(0.0, {10, 20, 30}, 0.014);
}

TEST(Poiseuille, BinghamPlug) {
  // Yield stress giving a plug over 30 % of the half gap: the error falls with the resolution,
  // to about 2 % at 27 layers, where the rest is the plug's speed from the SPH strain rate
  // smoothing the yield surface over a kernel support (docs/validation.md); the yield surface
  // itself is checked by BinghamRigidCoreWithImplicitViscosity.
  check_convergence(0.3 * kRho * kG * 0.5 * kGap, {8, 12, 18, 27}, 0.025);
}

TEST(Poiseuille, SmagorinskyClosure) {
  // A mixing length giving an eddy viscosity equal to eta_b at the walls (far larger than
  // C_s = 0.12 would give here, so that the closure shapes the profile): the profile must follow
  // the closure's own steady solution, and must not be the laminar parabola.
  const double tau_wall = kRho * kG * 0.5 * kGap;
  const double gamma_wall = (std::sqrt(5.0) - 1.0) / 2.0 * tau_wall / kEta;  // eddy = eta there
  const double l = std::sqrt(kEta / (kRho * gamma_wall));
  const double err = profile_error(20, 0.0, l);
  EXPECT_LT(err, 0.03);
  const double laminar_gap =
      std::abs(eddy_velocity(0.5 * kGap, l) / exact_velocity(0.5 * kGap, 0.0) - 1.0);
  std::printf("centre-line speed with the closure differs from the laminar one by %.1f %%\n",
              100.0 * laminar_gap);
  EXPECT_GT(laminar_gap, 0.15) << "the case must tell the closure from the laminar flow";
}

TEST(Poiseuille, BinghamRigidCoreWithImplicitViscosity) {
  // The implicit viscous step (backward Euler, no viscous step limit) with a cap 1e4 times eta_b:
  // a rigid core. In the sheared layers the strain rate is (rho g / eta_b) (s - s0), so a line
  // through the layers' strain rates there crosses zero at the core's half-width s0 =
  // tau_y / (rho g); inside the core, farther than a kernel support from its edge (the SPH
  // strain rate smooths the yield surface over a support), the strain rate must stay below 1e-3
  // of the wall's.
  const int layers = 30;
  const double half = 0.5 * kGap, s0 = 0.4 * half, tau_y = kRho * kG * s0;
  Channel ch = make_channel(layers, tau_y, 1e4 * kEta, 0.0);
  ch.settings.viscous_scheme = sph::ViscousScheme::backward_euler;
  sph::Solver solver(ch.settings, ch.particles);
  ASSERT_TRUE(solver.effects().implicit_viscosity);
  verification::run_until(solver, kSteadyTime_s);
  const Profile pr = layer_profile(solver, layers);
  // strain rate of layer k by central differences, at its distance s from the mid-plane
  std::vector<double> s_k, gamma_k;
  for (int k = 1; k + 1 < layers; ++k) {
    s_k.push_back(std::abs(pr.z[k] - half));
    gamma_k.push_back(std::abs((pr.u[k + 1] - pr.u[k - 1]) / (pr.z[k + 1] - pr.z[k - 1])));
  }
  const double dx = kGap / layers, gamma_wall = kRho * kG * half / kEta;
  // least-squares line gamma = a (s - s_fit) over the sheared layers clear of core and walls
  double n = 0, sx = 0, sy = 0, sxx = 0, sxy = 0, plug_gamma = 0.0;
  for (std::size_t k = 0; k < s_k.size(); ++k) {
    if (s_k[k] > s0 + 1.5 * dx && s_k[k] < half - 2.5 * dx) {
      n += 1, sx += s_k[k], sy += gamma_k[k], sxx += s_k[k] * s_k[k], sxy += s_k[k] * gamma_k[k];
    }
    if (s_k[k] < s0 - 2.6 * dx) plug_gamma = std::max(plug_gamma, gamma_k[k]);
    if (std::getenv("PF_PROFILE")) std::printf("  s=%.5f gamma=%.5f\n", s_k[k], gamma_k[k]);
  }
  const double slope = (n * sxy - sx * sy) / (n * sxx - sx * sx);
  const double s_fit = (slope * sx - sy) / (n * slope);
  const auto& stats = solver.viscous_stats();
  std::printf(
      "rigid core: half-width %.4f mm (tau_y / (rho g) = %.4f mm, %+.2f %%), strain-rate slope "
      "%.1f (rho g / eta_b = %.1f) 1/(m s), core strain rate %.2e of the wall's; %ld steps, "
      "%.1f iterations a step (at most %d)\n",
      1e3 * s_fit, 1e3 * s0, 100.0 * (s_fit / s0 - 1.0), slope, kRho * kG / kEta,
      plug_gamma / gamma_wall, solver.steps(),
      static_cast<double>(stats.total_iterations) / stats.solves, stats.max_iterations);
  EXPECT_NEAR(s_fit, s0, 0.02 * s0);
  EXPECT_LT(plug_gamma, 1e-3 * gamma_wall);
}

TEST(Poiseuille, WallForceCarriesTheBodyForce) {
  // In the steady flow the force of the fluid on the plates (eq. 22, the probe of their group)
  // carries the whole body force on the fluid, N m g along x: a purely viscous force, which the
  // probe has only through the velocity terms of the pair law. With the artificial viscosity
  // (alpha = 5, of the order of the physical viscosity here) part of it comes through that term.
  for (const double alpha : {0.0, 5.0}) {
    Channel c = make_channel(10, 0.0, 10.0 * kEta, 0.0);
    c.settings.artificial_viscosity_alpha = alpha;
    sph::Solver solver(c.settings, c.particles);
    verification::run_until(solver, kSteadyTime_s);
    solver.set_probe_groups({1});
    solver.request_probe();
    solver.step();
    const sph::BoundaryProbe& probe = solver.probes().at(0);
    const double body = solver.particles().mass * c.particles.count(sph::Kind::fluid) * kG;
    std::printf(
        "alpha %.1f: force on the plates (%.6f, %.2e, %.2e) N, body force %.6f N (%+.3f %%)\n",
        alpha, probe.force_N[0], probe.force_N[1], probe.force_N[2], body,
        100.0 * (probe.force_N[0] / body - 1.0));
    EXPECT_NEAR(probe.force_N[0], body, 0.02 * body) << "alpha " << alpha;
    EXPECT_NEAR(probe.force_N[1], 0.0, 1e-3 * body) << "alpha " << alpha;
    EXPECT_NEAR(probe.force_N[2], 0.0, 1e-3 * body) << "alpha " << alpha;
  }
}
