// Tank scenes: column, still layer and every pier shape, with the invariants of
// scene_invariants.hpp and three-layer piers.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "pierflow/material/material.hpp"
#include "pierflow/scene/scene.hpp"
#include "pierflow/site/site.hpp"
#include "scene_invariants.hpp"

namespace {

namespace ps = pierflow::scene;
using pierflow::sph::Kind;

// Wet-bed dam break among three piers, one of each shape, two of them turned.
constexpr const char* kWetTank = R"(
site: {name: wet-tank}
debris: {class: sub-viscous, unit_weight_kN_m3: 16.4}
scene:
  type: tank
  tank_length_m: 2.0
  tank_width_m: 0.8
  tank_height_m: 0.5
  column_length_m: 0.4
  column_height_m: 0.3
  still_depth_m: 0.06
piers:
  - {shape: cylinder, diameter_m: 0.12, x_m: 0.9, y_m: 0.2, height_m: 0.4}
  - {shape: rectangle, width_m: 0.1, length_m: 0.2, orientation_deg: 30, x_m: 1.2, y_m: 0.55}
  - {shape: round-ended, width_m: 0.1, length_m: 0.25, orientation_deg: -45, x_m: 1.6, y_m: 0.3}
simulation: {dx_m: 0.02}
)";

// Narrow column on a dry floor, spacing not a divisor of the sizes, a pier flush against a wall.
constexpr const char* kDryTank = R"(
site: {name: dry-tank}
debris: {class: low-viscous, unit_weight_kN_m3: 14.0}
scene:
  type: tank
  tank_length_m: 1.51
  tank_width_m: 0.67
  tank_height_m: 0.4
  column_length_m: 0.37
  column_width_m: 0.5
  column_height_m: 0.25
piers:
  - {shape: rectangle, width_m: 0.1, length_m: 0.2, x_m: 0.9, y_m: 0.05}
  - {shape: round-ended, width_m: 0.12, length_m: 0.3, orientation_deg: 90, x_m: 1.2, y_m: 0.4}
simulation: {dx_m: 0.03}
)";

struct Built {
  pierflow::site::Site site;
  ps::Scene scene;
};

Built build(const char* yaml) {
  Built b{pierflow::site::parse_site(yaml, "test.yaml"), {}};
  b.scene = ps::build_scene(b.site, pierflow::material::resolve_material(b.site.debris));
  return b;
}

double footprint_area_m2(const pierflow::site::Pier& p) {
  const double r = 0.5 * p.width_m;
  switch (p.shape) {
    case pierflow::site::PierShape::cylinder:
      return std::numbers::pi * r * r;
    case pierflow::site::PierShape::rectangle:
      return p.width_m * p.length_m;
    case pierflow::site::PierShape::round_ended:
      return std::numbers::pi * r * r + p.width_m * (p.length_m - p.width_m);
  }
  return 0.0;
}

void report(const char* name, const ps::Scene& s) {
  std::printf("%s, dx = %.3f m: %zu particles, %zu fluid, %zu boundary\n", name, s.settings.dx_m,
              s.particles.size(), s.particles.count(Kind::fluid),
              s.particles.count(Kind::boundary));
}

TEST(TankScene, WetBedWithEveryPierShape) {
  const Built b = build(kWetTank);
  const ps::Scene& s = b.scene;
  const auto& tank = std::get<pierflow::site::TankScene>(b.site.scene);
  report("wet tank", s);
  const double dx = s.settings.dx_m;
  // Column and still layer are whole multiples of dx here: the count is the volume less what the
  // piers take from the still layer (their footprints grown by the dx/2 clearance).
  double volume =
      tank.column_length_m * tank.tank_width_m * tank.column_height_m +
      (tank.tank_length_m - tank.column_length_m) * tank.tank_width_m * tank.still_depth_m;
  for (const auto& p : b.site.piers) volume -= footprint_area_m2(p) * tank.still_depth_m;
  const double target = volume / (dx * dx * dx);
  EXPECT_NEAR(static_cast<double>(s.particles.count(Kind::fluid)), target, 0.01 * target);

  ps::testing::expect_scene_invariants(s, [](double, double, double z) { return z <= 0.0; });
  ps::testing::expect_pier_layers(s, 3);
  ASSERT_EQ(s.piers.size(), 3u);
  // Fluid inside the tank; repulsion on the floor only; c0 from the column's fall.
  for (std::size_t i = 0; i < s.particles.size(); ++i) {
    if (s.particles.kind[i] != Kind::fluid) continue;
    EXPECT_GT(s.particles.x[i], 0.0);
    EXPECT_LT(s.particles.x[i], tank.tank_length_m);
    EXPECT_GT(s.particles.y[i], 0.0);
    EXPECT_LT(s.particles.y[i], tank.tank_width_m);
  }
  EXPECT_EQ(s.settings.repulsive_groups, std::uint64_t{1} << 1);
  EXPECT_EQ(s.group_names[1], "tank floor");
  EXPECT_NEAR(s.expected_max_speed_m_s, std::sqrt(2 * 9.81 * tank.column_height_m), 1e-9);
  EXPECT_EQ(s.release_surface_z_m, tank.column_height_m);
  EXPECT_EQ(s.platform_hi_m[0], tank.tank_length_m);
}

TEST(TankScene, DryFloorNarrowColumnAndPierAgainstAWall) {
  const Built b = build(kDryTank);
  const ps::Scene& s = b.scene;
  const auto& tank = std::get<pierflow::site::TankScene>(b.site.scene);
  report("dry tank", s);
  const double dx = s.settings.dx_m;
  // Each side of the column is rounded to whole spacings: within half a spacing per side.
  const double target =
      tank.column_length_m * tank.column_width_m * tank.column_height_m / (dx * dx * dx);
  const double slack =
      0.5 * dx * (1 / tank.column_length_m + 1 / tank.column_width_m + 1 / tank.column_height_m);
  EXPECT_NEAR(static_cast<double>(s.particles.count(Kind::fluid)), target, slack * target);
  ps::testing::expect_scene_invariants(s, [](double, double, double z) { return z <= 0.0; });
  ps::testing::expect_pier_layers(s, 3);
}

// The build names its stages as it starts them (for progress on large scenes), in order, and
// the scene is the same with or without someone listening.
TEST(TankScene, BuildReportsItsStages) {
  const Built b = build(kDryTank);
  std::vector<std::string> stages;
  ps::SceneOptions options;
  options.on_stage = [&stages](std::string_view stage) { stages.emplace_back(stage); };
  const ps::Scene s =
      ps::build_scene(b.site, pierflow::material::resolve_material(b.site.debris), options);
  EXPECT_EQ(stages, (std::vector<std::string>{"fluid and walls", "piers", "particles",
                                              "boundary density"}));
  EXPECT_EQ(s.particles.x, b.scene.particles.x);
  EXPECT_EQ(s.particles.rho, b.scene.particles.rho);
}

TEST(TankScene, YieldStressFollowsTheMaterial) {
  Built b{pierflow::site::parse_site(kDryTank, "test.yaml"), {}};
  auto material = pierflow::material::resolve_material(b.site.debris);
  material.friction = 0.0;
  material.cohesion_Pa = 0.0;
  const ps::Scene newtonian = ps::build_scene(b.site, material);
  for (const auto& e : newtonian.effects) {
    if (e.name == "yield_stress") {
      EXPECT_FALSE(e.on) << e.reason;
    }
  }
  material.cohesion_Pa = 50.0;
  const ps::Scene plastic = ps::build_scene(b.site, material);
  for (const auto& e : plastic.effects) {
    if (e.name == "yield_stress") {
      EXPECT_TRUE(e.on) << e.reason;
    }
  }
  // A yield stress steps the viscous term implicitly, with the default cap at which a plug at
  // the yield stress of the deepest fluid's base creeps at kPlugCreepRate_1_s (docs/scenes.md),
  // and never below the explicit step's own cap.
  const auto& st = plastic.settings;
  EXPECT_EQ(st.viscous_scheme, pierflow::sph::ViscousScheme::backward_euler);
  EXPECT_TRUE(pierflow::sph::EffectSet::from(st).implicit_viscosity);
  EXPECT_GE(st.eta_max_Pa_s, st.cohesion_Pa / ps::kPlugCreepRate_1_s);
  EXPECT_GE(st.eta_max_Pa_s, ps::matched_viscosity_Pa_s(st));
  // without a yield stress and with a low viscosity, the explicit step and its own cap
  const auto& sn = newtonian.settings;
  EXPECT_EQ(sn.viscous_scheme, pierflow::sph::ViscousScheme::explicit_step);
  const double h = sn.h_over_dx * sn.dx_m;
  EXPECT_GE(sn.cfl_viscous * sn.rho0_kg_m3 * h * h / sn.eta_max_Pa_s,
            sn.cfl_acoustic * h / sn.c0_m_s * (1 - 1e-12));
}

}  // namespace

// A material without yield stress and with water's viscosity gets the artificial viscosity that
// damps the acoustic noise (docs/scenes.md); the mapped water (mu = 0.08), a viscous Newtonian
// material, and an explicit request do not get the rule's value.
TEST(TankScene, NearInviscidNewtonianMaterialGetsNoiseDamping) {
  auto scene_of = [](const std::string& debris, std::optional<double> alpha = std::nullopt) {
    const std::string yaml = "site: {name: w}\ndebris: " + debris +
                             "\nscene: {type: tank, tank_length_m: 0.6, tank_width_m: 0.2, "
                             "tank_height_m: 0.3, column_length_m: 0.15, column_height_m: 0.15}\n"
                             "piers: []\nsimulation: {dx_m: 0.02}\n";
    const pierflow::site::Site site = pierflow::site::parse_site(yaml, "w.yaml");
    ps::SceneOptions options;
    options.artificial_viscosity_alpha = alpha;
    return ps::build_scene(site, pierflow::material::resolve_material(site.debris), options);
  };
  auto decision = [](const ps::Scene& s) {
    for (const ps::EffectDecision& e : s.effects) {
      if (e.name == "artificial_viscosity") return e;
    }
    return ps::EffectDecision{};
  };
  const ps::Scene water = scene_of("{class: low-viscous, unit_weight_kN_m3: 9.81, friction: 0}");
  EXPECT_EQ(water.settings.artificial_viscosity_alpha, ps::kNoiseDampingAlpha);
  EXPECT_TRUE(decision(water).on);
  EXPECT_NE(decision(water).reason.find("no yield stress"), std::string::npos)
      << decision(water).reason;
  EXPECT_TRUE(pierflow::sph::EffectSet::from(water.settings).artificial_viscosity);

  const ps::Scene mapped = scene_of("{class: low-viscous, unit_weight_kN_m3: 9.81}");
  EXPECT_EQ(mapped.settings.artificial_viscosity_alpha, 0.0);
  EXPECT_FALSE(decision(mapped).on);
  // nu = 10 / 1000 m^2/s is far above alpha h c0 / 10 = 8.9e-4 m^2/s (c0 = 17.2 m/s).
  const ps::Scene viscous =
      scene_of("{class: viscous, unit_weight_kN_m3: 9.81, viscosity_Pa_s: 10, friction: 0}");
  EXPECT_EQ(viscous.settings.artificial_viscosity_alpha, 0.0);
  const ps::Scene asked =
      scene_of("{class: low-viscous, unit_weight_kN_m3: 9.81, friction: 0}", 0.1);
  EXPECT_EQ(asked.settings.artificial_viscosity_alpha, 0.1);
  EXPECT_EQ(decision(asked).reason.rfind("requested", 0), 0u);
}

// The site key simulation.artificial_viscosity_alpha: 0 turns the near-inviscid rule's damping
// off (and the reason says that the noise is then undamped), a value is used as given, and a
// scene option overrides the key.
TEST(TankScene, SiteKeySetsTheArtificialViscosity) {
  auto scene_of = [](const std::string& debris, const std::string& alpha_key,
                     const ps::SceneOptions& options = {}) {
    const std::string yaml = "site: {name: w}\ndebris: " + debris +
                             "\nscene: {type: tank, tank_length_m: 0.6, tank_width_m: 0.2, "
                             "tank_height_m: 0.3, column_length_m: 0.15, column_height_m: 0.15}\n"
                             "piers: []\nsimulation: {dx_m: 0.02" +
                             alpha_key + "}\n";
    const pierflow::site::Site site = pierflow::site::parse_site(yaml, "w.yaml");
    return ps::build_scene(site, pierflow::material::resolve_material(site.debris), options);
  };
  auto decision = [](const ps::Scene& s) {
    for (const ps::EffectDecision& e : s.effects) {
      if (e.name == "artificial_viscosity") return e;
    }
    ADD_FAILURE() << "no artificial_viscosity decision";
    return ps::EffectDecision{};
  };
  const std::string water = "{class: low-viscous, unit_weight_kN_m3: 9.81, friction: 0}";
  const std::string debris = "{class: low-viscous, unit_weight_kN_m3: 14.1264}";

  const ps::Scene undamped = scene_of(water, ", artificial_viscosity_alpha: 0");
  EXPECT_EQ(undamped.settings.artificial_viscosity_alpha, 0.0);
  EXPECT_FALSE(pierflow::sph::EffectSet::from(undamped.settings).artificial_viscosity);
  const ps::EffectDecision off = decision(undamped);
  EXPECT_FALSE(off.on);
  EXPECT_EQ(off.reason.rfind("explicitly off", 0), 0u) << off.reason;
  EXPECT_NE(off.reason.find("undamped"), std::string::npos) << off.reason;
  EXPECT_NE(off.reason.find("docs/stability.md"), std::string::npos) << off.reason;

  // Off for a material its yield stress damps: nothing to warn of.
  const ps::EffectDecision plain_off =
      decision(scene_of(debris, ", artificial_viscosity_alpha: 0"));
  EXPECT_FALSE(plain_off.on);
  EXPECT_EQ(plain_off.reason.rfind("explicitly off", 0), 0u) << plain_off.reason;
  EXPECT_EQ(plain_off.reason.find("undamped"), std::string::npos) << plain_off.reason;

  const ps::Scene asked = scene_of(debris, ", artificial_viscosity_alpha: 0.05");
  EXPECT_EQ(asked.settings.artificial_viscosity_alpha, 0.05);
  EXPECT_TRUE(decision(asked).on);
  EXPECT_EQ(decision(asked).reason.rfind(
                "requested by the site's simulation.artificial_viscosity_alpha", 0),
            0u)
      << decision(asked).reason;

  // Without the key the rule decides; the reason names it.
  const ps::Scene ruled = scene_of(water, "");
  EXPECT_EQ(ruled.settings.artificial_viscosity_alpha, ps::kNoiseDampingAlpha);
  EXPECT_EQ(decision(ruled).reason.rfind("near-inviscid rule", 0), 0u) << decision(ruled).reason;

  ps::SceneOptions forced;
  forced.artificial_viscosity_alpha = 0.1;
  const ps::Scene overridden = scene_of(water, ", artificial_viscosity_alpha: 0", forced);
  EXPECT_EQ(overridden.settings.artificial_viscosity_alpha, 0.1);
  EXPECT_EQ(decision(overridden).reason.rfind("requested by the scene options", 0), 0u)
      << decision(overridden).reason;
}
