// A frictional pile slumping on a flat plate (cohesionless Drucker–Prager debris, tau_y = mu p,
// docs/theory.md §1, with the implicit viscous step, §4): a pile built steeper than its friction
// allows slumps until its flanks stand at tan(theta) = mu, the slope at which the shear stress of
// a layer, rho g h sin(theta), meets its yield stress, mu rho g h cos(theta) (the incline test's
// limit), and then rests: its flank slope within 10 % of mu, changing by less than 1 % over a
// further 10 s, and the pressure under its flanks the weight of the debris above within 5 %
// (3 to 5 spacings down).
// A quasi-2-D ridge: periodic across, 8 spacings wide.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include "harness.hpp"
#include "pierflow/scene/lattice.hpp"

using namespace pierflow;

namespace {

constexpr double kRho = 2000.0, kG = 9.81;

struct Pile {
  sph::SolverSettings settings;
  sph::ParticleSet particles;
  double dx = 0.0, width_y = 0.0;
};

// A symmetric ridge of height `height` (m) and flank slope `slope` centred on x = 0, periodic
// along y (8 spacings wide), on a 3-layer plate of half-length `plate`.
Pile make_pile(double mu, double slope, double height, double dx, double plate) {
  Pile P;
  P.dx = dx;
  P.width_y = 8 * dx;
  // c0 seven times the long-wave speed: the slump moves at a few cm/s, and the pile's own weight
  // compresses it by g H / c0^2 = 2 % at the base (the flume's 10 times takes 1.4 times the steps).
  const double c0 = 7.0 * std::sqrt(kG * height);
  sph::SolverSettings& s = P.settings;
  s.dx_m = dx;
  s.rho0_kg_m3 = kRho;
  s.eta_b_Pa_s = 1.0;
  s.c0_m_s = c0;
  s.friction = mu;
  s.papanastasiou_m_s = 100.0;
  s.eta_max_Pa_s = 1e6;
  s.viscous_scheme = sph::ViscousScheme::backward_euler;
  s.gravity_m_s2 = {0.0, 0.0, -kG};
  s.domain.lo = {-plate - 4 * dx, 0.0, -4 * dx};
  s.domain.hi = {plate + 4 * dx, P.width_y, 2.0 * height};
  s.domain.periodic = {false, true, false};
  const double half = height / slope;
  scene::for_each_lattice_point(
      {-half, 0.0, 0.0}, {half, P.width_y, height}, dx, [&](double x, double y, double z) {
        const double surface = height - slope * std::abs(x);
        if (z < surface) {
          P.particles.add_fluid(x, y, z, scene::hydrostatic_density(kRho, c0, kG, surface, z));
        }
      });
  scene::add_container(P.particles, {-plate, 0.0, 0.0}, {plate, P.width_y, height}, dx, 3, true,
                       s.domain.periodic, 1, kRho);
  return P;
}

// The pile's thickness (m) at x = -plate + (c + 1/2) dx, c = 0 .. 2 plate / dx: the fluid volume
// per unit area of plate, each particle's volume spread over a hat of half-width 2 dx along x
// (so that the thickness moves continuously with the particles).
std::vector<double> thickness_profile(const sph::Solver& solver, const Pile& P, double plate) {
  const auto& S = solver.particles();
  const int columns = static_cast<int>(std::lround(2.0 * plate / P.dx));
  std::vector<double> h(columns, 0.0);
  const double b = 2.0 * P.dx, per_particle = P.dx * P.dx * P.dx / P.width_y;
  for (std::size_t i = 0; i < S.size(); ++i) {
    if (S.kind[i] != sph::Kind::fluid) continue;
    const double u = (S.x[i] + plate) / P.dx - 0.5;  // in columns
    const int lo = static_cast<int>(std::ceil(u - b / P.dx)), hi = static_cast<int>(u + b / P.dx);
    for (int c = std::max(lo, 0); c <= std::min(hi, columns - 1); ++c) {
      h[c] += per_particle * std::max(0.0, 1.0 - std::abs(c - u) * P.dx / b) / b;
    }
  }
  return h;
}

// Mean flank slope: a least-squares line through the thickness of each flank over the middle
// half of its run from the crest (x = 0) to its toe (where the thickness falls below one
// spacing); the two slopes' magnitudes averaged.
double flank_slope(const std::vector<double>& h, double dx) {
  const std::size_t mid = h.size() / 2;
  double total = 0.0;
  for (int side : {-1, 1}) {
    auto at = [&](std::size_t k) { return h[side < 0 ? mid - 1 - k : mid + k]; };
    double toe = 0.0;  // m from the crest
    for (std::size_t k = 0; k + 1 < mid; ++k) {
      if (at(k) >= dx && at(k + 1) < dx) {
        toe = (k + (at(k) - dx) / (at(k) - at(k + 1)) + 0.5) * dx;
        break;
      }
    }
    double sx = 0, sy = 0, sxx = 0, sxy = 0;
    int n = 0;
    for (std::size_t k = 0; k < mid; ++k) {
      const double x = (k + 0.5) * dx;
      if (x < 0.25 * toe || x > 0.75 * toe) continue;
      sx += x, sy += at(k), sxx += x * x, sxy += x * at(k);
      ++n;
    }
    if (n < 3) return std::nan("");
    total += std::abs((n * sxy - sx * sy) / (n * sxx - sx * sx));
  }
  return 0.5 * total;
}

// Pressure over the lithostatic rho g d at depth d below the surface, in layers of one spacing
// (d in [k dx, (k + 1) dx)), over the fluid of the flanks' middle half: what the yield law of a
// resting pile sees.
std::vector<double> pressure_over_lithostatic(const sph::Solver& solver, const Pile& P,
                                              double plate, int layers) {
  const std::vector<double> h = thickness_profile(solver, P, plate);
  const double crest = *std::max_element(h.begin(), h.end());
  const auto& S = solver.particles();
  std::vector<double> sum(layers, 0.0), count(layers, 0.0);
  for (std::size_t i = 0; i < S.size(); ++i) {
    if (S.kind[i] != sph::Kind::fluid) continue;
    const int c = static_cast<int>(std::floor((S.x[i] + plate) / P.dx));
    if (c < 0 || c >= static_cast<int>(h.size()) || h[c] < 0.25 * crest || h[c] > 0.75 * crest) {
      continue;
    }
    const double d = h[c] - S.z[i];
    const int k = static_cast<int>(std::floor(d / P.dx));
    if (k < 1 || k >= layers) continue;  // the top layer's depth is not resolved
    sum[k] += S.p[i] / (kRho * kG * d);
    count[k] += 1.0;
  }
  for (int k = 0; k < layers; ++k) sum[k] = count[k] > 0.0 ? sum[k] / count[k] : std::nan("");
  return sum;
}

struct Slump {
  double slope_rested = 0.0;  // 4 s after release
  double slope_final = 0.0;   // 10 s later
  std::vector<double> pressure_ratio;
};

// A pile built 15 % steeper than its friction allows, 0.12 m high (8 spacings), released at t = 0.
Slump slump(double mu) {
  constexpr double height = 0.12, dx = 0.015, built = 1.15;
  const double plate = 1.4 * height / (built * mu);
  const Pile P = make_pile(mu, built * mu, height, dx, plate);
  sph::Solver solver(P.settings, P.particles);
  Slump out;
  auto slope_now = [&] { return flank_slope(thickness_profile(solver, P, plate), dx); };
  std::printf("pile, mu = %.2f: built with flanks at %.4f (%.3f mu as measured)\n", mu, slope_now(),
              slope_now() / mu);
  verification::run_until(solver, 4.0);
  out.slope_rested = slope_now();
  verification::run_until(solver, 14.0);
  out.slope_final = slope_now();
  out.pressure_ratio = pressure_over_lithostatic(solver, P, plate, 5);
  const auto& stats = solver.viscous_stats();
  std::printf(
      "pile, mu = %.2f: flanks at %.4f (%.3f mu) 4 s after release, %.4f (%+.2f %%) 10 s later; "
      "kinetic energy %.2e J/kg; %ld steps, %.1f CG iterations a step\n",
      mu, out.slope_rested, out.slope_rested / mu, out.slope_final,
      100.0 * (out.slope_final / out.slope_rested - 1.0),
      verification::specific_kinetic_energy(solver), solver.steps(),
      static_cast<double>(stats.total_iterations) / stats.solves);
  for (std::size_t k = 1; k < out.pressure_ratio.size(); ++k) {
    std::printf("  depth %zu-%zu dx: p / (rho g d) = %.3f\n", k, k + 1, out.pressure_ratio[k]);
  }
  return out;
}

void expect_pile_at_its_friction_slope(double mu) {
  const Slump s = slump(mu);
  EXPECT_NEAR(s.slope_final, mu, 0.1 * mu);
  EXPECT_LT(std::abs(s.slope_final / s.slope_rested - 1.0), 0.01);
  // The yield law sees the weight of the debris above, not acoustic noise (from 3 spacings down,
  // where the depth below the smoothed surface is known to a few per cent).
  for (std::size_t k = 3; k < s.pressure_ratio.size(); ++k) {
    EXPECT_NEAR(s.pressure_ratio[k], 1.0, 0.05) << "depth " << k << " dx";
  }
}

}  // namespace

TEST(Pile, SlumpsToItsFrictionSlopeLowFriction) {
  expect_pile_at_its_friction_slope(0.10);
}

TEST(Pile, SlumpsToItsFrictionSlopeViscousCaseFriction) {
  expect_pile_at_its_friction_slope(0.22);
}
