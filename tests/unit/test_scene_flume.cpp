// The study's flume (docs/scenes.md) as a scene: counts, release volume, and the invariants of
// scene_invariants.hpp at two spacings.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <numbers>
#include <sstream>
#include <string>

#include "pierflow/material/material.hpp"
#include "pierflow/scene/scene.hpp"
#include "pierflow/site/site.hpp"
#include "scene_invariants.hpp"

namespace {

namespace ps = pierflow::scene;
using pierflow::sph::Kind;

struct Case {
  pierflow::site::Site site;
  pierflow::material::ResolvedMaterial material;
};

Case load_case(const char* file) {
  Case c{pierflow::site::load_site(std::string(PIERFLOW_SOURCE_DIR "/sites/") + file), {}};
  c.material = pierflow::material::resolve_material(c.site.debris);
  return c;
}

Case case1() {
  return load_case("flume-case1.yaml");
}

ps::SceneOptions spacing(double dx) {
  ps::SceneOptions o;
  o.dx_m = dx;
  return o;
}

class FlumeCase1 : public ::testing::TestWithParam<double> {};

TEST_P(FlumeCase1, MatchesTheReleaseAndHoldsTheInvariants) {
  const double dx = GetParam();
  const Case c = case1();
  const auto& flume = std::get<pierflow::site::FlumeScene>(c.site.scene);
  const ps::Scene scene = ps::build_scene(c.site, c.material, spacing(dx));
  const auto& p = scene.particles;
  const std::size_t fluid = p.count(Kind::fluid), boundary = p.count(Kind::boundary);
  const double target = flume.release_volume_m3 / (dx * dx * dx);
  std::printf(
      "flume case 1, dx = %.3f m: %zu particles, %zu fluid (volume / dx^3 = %.1f), %zu "
      "boundary; release top z = %.4f m (site: %.4f m); c0 = %.2f m/s\n",
      dx, p.size(), fluid, target, boundary, scene.release_surface_z_m,
      pierflow::site::fluid_elevation_m(flume), scene.settings.c0_m_s);
  for (std::size_t g = 1; g < scene.group_names.size(); ++g) {
    std::size_t n = 0;
    for (std::size_t i = 0; i < p.size(); ++i) n += p.group[i] == g;
    std::printf("  group %zu %-16s %zu\n", g, scene.group_names[g].c_str(), n);
  }
  // One z-level of the tilted lattice is one row across the trough: the count is within half a
  // row of the target, at most 1 %.
  EXPECT_NEAR(static_cast<double>(fluid), target, 0.01 * target);
  // The flat top lies within a spacing of the site's elevation (whose gate and upstream wall are
  // vertical planes, the scene's upstream wall is normal to the bed).
  EXPECT_NEAR(scene.release_surface_z_m, pierflow::site::fluid_elevation_m(flume), dx);

  const double theta = flume.trough_slope_deg * std::numbers::pi / 180.0;
  ps::testing::expect_scene_invariants(scene, [&](double x, double, double z) {
    // Above the platform (x >= 0) or the bed z = -x tan(theta) (x < 0), measured normal to it.
    return x >= 0.0 ? z <= 0.0 : x * std::sin(theta) + z * std::cos(theta) <= 0.0;
  });
  ps::testing::expect_pier_layers(scene, 3);

  // Fluid only in the release tank, upstream of the gate, at rest.
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (p.kind[i] != Kind::fluid) continue;
    EXPECT_LT(p.x[i], -flume.trough_length_m);
    EXPECT_EQ(p.vx[i], 0.0);
  }
  // The settings the study's numerics call for (docs/theory.md §1, §3, §4).
  const auto& s = scene.settings;
  EXPECT_EQ(s.dx_m, dx);
  EXPECT_EQ(s.rho0_kg_m3, c.material.density_kg_m3);
  EXPECT_EQ(s.eta_b_Pa_s, c.material.viscosity_Pa_s);
  // the friction on the total pressure (docs/material.md)
  EXPECT_EQ(s.friction, c.material.effective_friction());
  EXPECT_NEAR(c.material.pore_pressure_ratio, 1000.0 / c.material.density_kg_m3, 1e-12);
  EXPECT_EQ(s.kernel, pierflow::sph::KernelKind::cubic_spline);
  EXPECT_EQ(s.shepard_interval, 30);
  EXPECT_EQ(s.artificial_viscosity_alpha, 0.0);
  EXPECT_NEAR(scene.expected_max_speed_m_s, std::sqrt(2.0 * 9.81 * scene.release_surface_z_m),
              1e-12);
  EXPECT_EQ(s.repulsion_l0_m, dx);
  EXPECT_NEAR(s.repulsion_D_m_s2, 0.5 * 9.81 * scene.release_surface_z_m / dx, 1e-9);
  // Repulsion on the trough bed and the platform floor only.
  for (std::size_t g = 1; g < scene.group_names.size(); ++g) {
    const bool floor =
        scene.group_names[g] == "trough bed" || scene.group_names[g] == "platform floor";
    EXPECT_EQ(((s.repulsive_groups >> g) & 1u) != 0, floor) << scene.group_names[g];
  }
  EXPECT_GE(s.eta_max_Pa_s, 100.0 * s.eta_b_Pa_s);
  ASSERT_EQ(scene.piers.size(), 1u);
  EXPECT_EQ(scene.piers[0].base_z_m, 0.0);
  EXPECT_EQ(scene.platform_hi_m[0], flume.platform_length_m);
}

INSTANTIATE_TEST_SUITE_P(Spacings, FlumeCase1, ::testing::Values(0.04, 0.02));

// Where the tilted trough bed meets the platform nothing lets fluid through: every point of the
// floor surface across the trough outlet has a boundary particle within a spacing below it.
TEST(FlumeJunction, HasNoGap) {
  const Case c = case1();
  const double dx = 0.02;
  const ps::Scene scene = ps::build_scene(c.site, c.material, spacing(dx));
  const auto& p = scene.particles;
  const double theta = 8.65 * std::numbers::pi / 180.0;
  for (double x = -0.2; x <= 0.2; x += 0.25 * dx) {
    for (double y = -0.15; y <= 0.15; y += 0.25 * dx) {
      const double z_surface = x < 0.0 ? -x * std::tan(theta) : 0.0;
      double nearest = 1e300;
      for (std::size_t i = 0; i < p.size(); ++i) {
        if (p.kind[i] != Kind::boundary || p.z[i] > z_surface) continue;
        nearest = std::min(nearest, std::hypot(p.x[i] - x, p.y[i] - y, p.z[i] - z_surface));
      }
      EXPECT_LT(nearest, dx) << "at x = " << x << ", y = " << y;
    }
  }
}

TEST(FlumeOptions, ArtificialViscosityOnlyWhenAsked) {
  const Case c = case1();
  const ps::Scene quiet = ps::build_scene(c.site, c.material, spacing(0.04));
  ps::SceneOptions asked = spacing(0.04);
  asked.artificial_viscosity_alpha = 0.02;
  const ps::Scene damped = ps::build_scene(c.site, c.material, asked);
  auto decision = [](const ps::Scene& s) {
    for (const auto& e : s.effects)
      if (e.name == "artificial_viscosity") return e.on;
    return false;
  };
  EXPECT_FALSE(decision(quiet));
  EXPECT_TRUE(decision(damped));
  EXPECT_EQ(damped.settings.artificial_viscosity_alpha, 0.02);
  EXPECT_THROW(ps::build_scene(c.site, c.material, spacing(-0.01)), std::invalid_argument);
  ps::SceneOptions no_walls = spacing(0.04);
  no_walls.wall_layers = 0;
  EXPECT_THROW(ps::build_scene(c.site, c.material, no_walls), std::invalid_argument);
}

}  // namespace

// docs/theory.md eq. 24: the dilute case 1 is turbulent at the pier, the viscous case 4 laminar;
// `auto` takes the closure for exactly the first, and on / off override the estimate.
TEST(FlumeOptions, ClosureFollowsTheReynoldsNumber) {
  auto closure = [](const ps::Scene& scene) {
    for (const ps::EffectDecision& e : scene.effects)
      if (e.name == "turbulence_closure") return e.on;
    ADD_FAILURE() << "no turbulence_closure decision";
    return false;
  };
  const Case dilute = case1(), viscous = load_case("flume-case4.yaml");
  const ps::Scene s1 = ps::build_scene(dilute.site, dilute.material, spacing(0.04));
  const ps::Scene s4 = ps::build_scene(viscous.site, viscous.material, spacing(0.04));
  std::printf("estimated Re at the pier: case 1 %.3g, case 4 %.3g\n", s1.regime.reynolds,
              s4.regime.reynolds);
  EXPECT_GT(s1.regime.reynolds, ps::kLowerCriticalReynolds);
  EXPECT_LT(s4.regime.reynolds, ps::kLowerCriticalReynolds);
  EXPECT_TRUE(closure(s1));
  // C_s = 0.12 of Dalrymple & Rogers (2006), as the scene sets it
  EXPECT_EQ(s1.settings.smagorinsky_cs, 0.12);
  EXPECT_TRUE(pierflow::sph::EffectSet::from(s1.settings).turbulence_closure);
  EXPECT_FALSE(closure(s4));
  EXPECT_FALSE(pierflow::sph::EffectSet::from(s4.settings).turbulence_closure);

  ps::SceneOptions off = spacing(0.04), on = spacing(0.04);
  off.closure = pierflow::site::TurbulenceClosure::off;
  on.closure = pierflow::site::TurbulenceClosure::on;
  EXPECT_FALSE(closure(ps::build_scene(dilute.site, dilute.material, off)));
  EXPECT_TRUE(closure(ps::build_scene(viscous.site, viscous.material, on)));
}

// The site key simulation.turbulence_closure, appended to the study cases' files: `auto` takes
// the closure for case 1 and not for case 4, `on` and `off` force it either way, the reason says
// which, and a scene option overrides the key.
TEST(FlumeOptions, SiteKeyChoosesTheClosure) {
  namespace site = pierflow::site;
  auto file_text = [](const std::string& file) {
    std::ifstream in(std::string(PIERFLOW_SOURCE_DIR "/sites/") + file);
    std::ostringstream text;
    text << in.rdbuf();
    return text.str();
  };
  auto closure = [](const ps::Scene& scene) {
    for (const ps::EffectDecision& e : scene.effects)
      if (e.name == "turbulence_closure") return e;
    ADD_FAILURE() << "no turbulence_closure decision";
    return ps::EffectDecision{};
  };
  struct Expected {
    const char* file;
    bool automatic_on;
  };
  for (const Expected& c :
       {Expected{"flume-case1.yaml", true}, Expected{"flume-case4.yaml", false}}) {
    const std::string text = file_text(c.file);
    ASSERT_FALSE(text.empty()) << c.file;
    for (std::size_t k = 0; k < site::kTurbulenceClosureNames.size(); ++k) {
      const std::string name(site::kTurbulenceClosureNames[k]);
      SCOPED_TRACE(std::string(c.file) + ", turbulence_closure: " + name);
      // `simulation:` is the last section of both files.
      const site::Site st = site::parse_site(text + "  turbulence_closure: " + name + "\n", c.file);
      const auto mode = static_cast<site::TurbulenceClosure>(k);
      ASSERT_EQ(st.simulation.turbulence_closure, mode);
      const ps::Scene scene =
          ps::build_scene(st, pierflow::material::resolve_material(st.debris), spacing(0.04));
      const bool on = mode == site::TurbulenceClosure::automatic
                          ? c.automatic_on
                          : mode == site::TurbulenceClosure::on;
      EXPECT_EQ(scene.settings.smagorinsky_cs, on ? ps::kSmagorinskyConstant : 0.0);
      const ps::EffectDecision d = closure(scene);
      EXPECT_EQ(d.on, on);
      const std::string start =
          mode == site::TurbulenceClosure::automatic
              ? "auto: estimated Re"
              : "requested " + name + " by the site's simulation.turbulence_closure";
      EXPECT_EQ(d.reason.rfind(start, 0), 0u) << d.reason;
    }
  }
  const site::Site off =
      site::parse_site(file_text("flume-case1.yaml") + "  turbulence_closure: off\n", "case1");
  ps::SceneOptions forced = spacing(0.04);
  forced.closure = site::TurbulenceClosure::on;
  const ps::Scene scene =
      ps::build_scene(off, pierflow::material::resolve_material(off.debris), forced);
  EXPECT_EQ(scene.settings.smagorinsky_cs, ps::kSmagorinskyConstant);
  EXPECT_EQ(closure(scene).reason.rfind("requested on by the scene options", 0), 0u)
      << closure(scene).reason;
}
