// Terrain scenes (docs/terrain.md): the ground following the elevation model without gaps on
// steep cells, its normals and depths, walls on the listed sides only, a pond, the inflow
// section and piers standing on sloping ground, in the frame shifted to the window's corner.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <functional>
#include <string>
#include <string_view>

#include "esri_grid.hpp"
#include "pierflow/material/material.hpp"
#include "pierflow/scene/scene.hpp"
#include "pierflow/site/site.hpp"
#include "report_scratch_dir.hpp"
#include "scene_invariants.hpp"
#include "terrain_keys.hpp"

namespace {

namespace ps = pierflow::scene;
namespace site = pierflow::site;
using pierflow::report::test::ScratchDir;
using pierflow::sph::Kind;

constexpr double kX0 = 5000.0, kY0 = 7000.0;  // the grids' south-west corner, map coordinates

// An ESRI ASCII grid of nx x ny cells of `cell` m over (kX0, kY0) with z = f(x, y) at the cell
// centres (map coordinates).
void write_grid(const std::filesystem::path& file, int nx, int ny, double cell,
                const std::function<double(double, double)>& f) {
  pierflow::test::write_esri_grid(file, nx, ny, cell, kX0, kY0, f);
}

struct Built {
  site::Site site;
  ps::Scene scene;
};

Built build(const ScratchDir& dir, const std::string& scene_keys, const std::string& piers,
            double dx) {
  const std::string yaml =
      "site: {name: t}\ndebris: {class: low-viscous, unit_weight_kN_m3: 14}\nscene:\n"
      "  type: terrain\n  elevation_model: ground.asc\n" +
      scene_keys + piers + "simulation: {dx_m: " + std::to_string(dx) + "}\n";
  std::ofstream(dir / "site.yaml") << yaml;
  Built b{site::load_site(dir / "site.yaml"), {}};
  b.scene = ps::build_scene(b.site, pierflow::material::resolve_material(b.site.debris));
  return b;
}

// The scene without piers over a model of nx x ny cells of the particle spacing dx.
Built build_on_cells(const ScratchDir& dir, int nx, int ny, double dx,
                     const std::function<double(double, double)>& ground,
                     const std::string& scene_keys) {
  write_grid(dir / "ground.asc", nx, ny, dx, ground);
  return build(dir, scene_keys, "piers: []\n", dx);
}

// The window, or another area key, from offsets to the grids' corner.
std::string area(std::string_view key, double x0, double x1, double y0, double y1) {
  return pierflow::test::area_keys(key, kX0 + x0, kX0 + x1, kY0 + y0, kY0 + y1);
}
std::string window(double x0, double x1, double y0, double y1) {
  return area("window", x0, x1, y0, y1);
}

// An inflow section across x = kX0 + x from kY0 + y1 to kY0 + y2.
std::string inflow_across(double x, double y1, double y2, double max_velocity,
                          std::string_view hydrograph) {
  return pierflow::test::inflow_keys(kX0 + x, kY0 + y1, kX0 + x, kY0 + y2, max_velocity,
                                     hydrograph);
}

// A channel between y0 and y1 (offsets from the grids' corner) whose bed falls east from z0 at
// `slope`, cut `bank` m into the ground beside it.
double sloped_channel(double x, double y, double z0, double slope, double y0, double y1,
                      double bank) {
  const double bed = z0 - slope * (x - kX0), yy = y - kY0;
  return yy > y0 && yy < y1 ? bed : bed + bank;
}

// A slope of 0.3 falling east, a cliff 0.35 m high at x = 1.0 m, a flat floor beyond.
double slope_and_cliff(double x, double) {
  const double s = x - kX0;
  return s < 1.0 ? 2.0 - 0.3 * s : 2.0 - 0.3 - 0.35;
}

}  // namespace

TEST(SceneTerrain, TheGroundHasNoGapsOnASteepStep) {
  ScratchDir dir;
  write_grid(dir / "ground.asc", 40, 12, 0.05, slope_and_cliff);
  const double dx = 0.05;
  const Built b =
      build(dir, window(0.1, 1.9, 0.1, 0.5) + "  pond_elevation_m: 1.5\n", "piers: []\n", dx);
  const pierflow::sph::ParticleSet& p = b.scene.particles;
  ASSERT_GT(p.count(Kind::boundary), 0u);
  // Every point below the ground, down to 1.5 spacings, has a ground particle within 0.9 dx:
  // without the columns continued down the cliff a strip of its face would have none.
  const ps::testing::Bins bins(p, dx);
  std::size_t probed = 0, bare = 0;
  const double lx = 1.8, ly = 0.4;
  for (double y = 2 * dx; y <= ly - 2 * dx; y += 0.5 * dx)
    for (double x = 2 * dx; x <= lx - 2 * dx; x += 0.25 * dx) {
      // the solid under the lattice: the ground of the nearest column, down to 1.5 dx below
      // the lowest ground of it and its neighbours (so the face of a step is probed too)
      auto column_ground = [&](double k) {
        return slope_and_cliff(kX0 + 0.1 + (k + 0.5) * dx, 0.0);
      };
      const double k = std::floor(x / dx);
      const double zs = column_ground(k);
      const double low = std::min({zs, column_ground(k - 1), column_ground(k + 1)});
      for (double z = zs - 0.5 * dx; z >= low - 1.5 * dx; z -= 0.25 * dx) {
        double nearest = 1e300;
        for (std::size_t i = 0; i < p.size(); ++i) {
          if (p.kind[i] != Kind::boundary || std::abs(p.x[i] - x) > dx ||
              std::abs(p.y[i] - y) > dx || std::abs(p.z[i] - z) > dx)
            continue;
          nearest = std::min(nearest, std::hypot(p.x[i] - x, p.y[i] - y, p.z[i] - z));
        }
        ++probed;
        if (nearest > 0.9 * dx) ++bare;
      }
    }
  EXPECT_GT(probed, 1000u);
  EXPECT_EQ(bare, 0u) << "points under the ground with no ground particle within 0.9 dx";
  // and the cliff's face is walled: columns at the cliff's top reach below the floor beyond it
  double lowest_at_top = 1e300;
  for (std::size_t i = 0; i < p.size(); ++i)
    if (p.kind[i] == Kind::boundary && std::abs(p.x[i] - (0.9 - 0.5 * dx)) < 0.1 * dx)
      lowest_at_top = std::min(lowest_at_top, p.z[i]);
  EXPECT_LT(lowest_at_top, 2.0 - 0.3 - 0.35 - dx);
  ps::testing::expect_scene_invariants(b.scene, [&](double x, double, double z) {
    return z < slope_and_cliff(kX0 + 0.1 + x, 0.0) - 1e-9;
  });
}

TEST(SceneTerrain, GroundNormalsAndDepthsFollowAPlaneAndTheFrameStartsAtTheWindowCorner) {
  ScratchDir dir;
  auto plane = [](double x, double y) { return 10.0 - 0.2 * (x - kX0) + 0.1 * (y - kY0); };
  write_grid(dir / "ground.asc", 30, 20, 0.1, plane);
  const double dx = 0.1;
  const Built b =
      build(dir, window(0.2, 2.8, 0.2, 1.8) + "  pond_elevation_m: 9.9\n", "piers: []\n", dx);
  EXPECT_EQ(b.scene.map_origin_m, (std::array<double, 2>{kX0 + 0.2, kY0 + 0.2}));
  const double norm = std::sqrt(1.0 + 0.04 + 0.01);
  const pierflow::sph::ParticleSet& p = b.scene.particles;
  std::size_t checked = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (p.kind[i] != Kind::boundary) continue;
    if (p.x[i] < 3 * dx || p.x[i] > 2.6 - 3 * dx || p.y[i] < 3 * dx || p.y[i] > 1.6 - 3 * dx)
      continue;  // away from the window's edges
    const double zs = plane(kX0 + 0.2 + p.x[i], kY0 + 0.2 + p.y[i]);
    EXPECT_NEAR(p.nx[i], 0.2 / norm, 1e-9);
    EXPECT_NEAR(p.ny[i], -0.1 / norm, 1e-9);
    EXPECT_NEAR(p.nz[i], 1.0 / norm, 1e-9);
    EXPECT_NEAR(p.depth[i], (zs - p.z[i]) / norm, 1e-9);
    ++checked;
  }
  EXPECT_GT(checked, 500u);
  ps::testing::expect_scene_invariants(b.scene, [&](double x, double y, double z) {
    return z < plane(kX0 + 0.2 + x, kY0 + 0.2 + y) - 1e-9;
  });
}

// A channel 0.5 m wide cut 0.4 m into a plane falling 0.15 east: the bed columns beside the
// banks keep the bed's normal and depth. A central difference across the bank (the step's
// slope, 4 here) would turn their normal to the side and their depth to a fifth, making the
// no-slip wall of the bed act on the fluid above them as if it stood beside it.
TEST(SceneTerrain, BedColumnsBesideAChannelsBanksKeepTheBedsNormal) {
  ScratchDir dir;
  auto channel = [](double x, double y) { return sloped_channel(x, y, 5.0, 0.15, 0.5, 1.0, 0.4); };
  const double dx = 0.05;
  const Built b = build_on_cells(dir, 40, 30, dx, channel,
                                 window(0.1, 1.9, 0.1, 1.4) + "  pond_elevation_m: 4.9\n" +
                                     area("pond_area", 0.1, 1.9, 0.5, 1.0));
  const double norm = std::sqrt(1.0 + 0.15 * 0.15);
  const pierflow::sph::ParticleSet& p = b.scene.particles;
  std::size_t checked = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (p.kind[i] != Kind::boundary || p.x[i] < 2 * dx || p.x[i] > 1.8 - 2 * dx) continue;
    const double ym = kY0 + 0.1 + p.y[i];  // map y
    const bool beside_bank =
        std::abs(ym - (kY0 + 0.525)) < 1e-6 || std::abs(ym - (kY0 + 0.975)) < 1e-6;
    const double bed = 5.0 - 0.15 * (0.1 + p.x[i]);
    if (!beside_bank || p.z[i] < bed - dx) continue;  // the top particle of those columns
    EXPECT_NEAR(p.nx[i], 0.15 / norm, 1e-9) << "at y = " << ym - kY0;
    EXPECT_NEAR(p.ny[i], 0.0, 1e-9);
    EXPECT_NEAR(p.nz[i], 1.0 / norm, 1e-9);
    EXPECT_NEAR(p.depth[i], (bed - p.z[i]) / norm, 1e-9);
    ++checked;
  }
  EXPECT_EQ(checked, 2u * 32u);  // the two bed columns beside the banks, 32 columns along x
}

TEST(SceneTerrain, ParticlesAtTheFootOfAStepPointAtItsCorner) {
  ScratchDir dir;
  // a level bed at z = 1 for y < 0.5 m and a bank 0.4 m higher beyond (map offsets)
  auto bank = [](double, double y) { return y - kY0 < 0.5 ? 1.0 : 1.4; };
  const double dx = 0.05;
  const Built b = build_on_cells(dir, 30, 20, dx, bank,
                                 window(0.1, 1.4, 0.1, 0.9) + "  pond_elevation_m: 1.1\n" +
                                     area("pond_area", 0.1, 1.4, 0.1, 0.5));
  const pierflow::sph::ParticleSet& p = b.scene.particles;
  std::size_t below_bed = 0, beside_channel = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (p.kind[i] != Kind::boundary || p.x[i] < 3 * dx || p.x[i] > 1.3 - 3 * dx) continue;
    const double ym = 0.1 + p.y[i];             // map y less kY0
    if (std::abs(ym - 0.525) > 1e-6) continue;  // the bank's column next to the channel
    if (p.z[i] < 1.0) {
      // below the bed's level: at the channel's bottom edge (y = 0.5, z = 1), diagonally
      const double ey = 0.025, ez = 1.0 - p.z[i], d = std::hypot(ey, ez);
      EXPECT_NEAR(p.depth[i], d, 1e-9) << "at z = " << p.z[i];
      EXPECT_NEAR(p.nx[i], 0.0, 1e-12);
      EXPECT_NEAR(p.ny[i], -ey / d, 1e-9);
      EXPECT_NEAR(p.nz[i], ez / d, 1e-9);
      ++below_bed;
    } else {
      // the bank's face: across to the channel (the top particle is as near its own surface)
      EXPECT_NEAR(p.depth[i], 0.025, 1e-9) << "at z = " << p.z[i];
      if (p.z[i] < 1.4 - dx) {
        EXPECT_NEAR(p.ny[i], -1.0, 1e-9) << "at z = " << p.z[i];
      }
      ++beside_channel;
    }
  }
  // 20 columns along x: 8 face particles (1.375 .. 1.025 m) and, down to 2 layers below the
  // bed, 2 below it
  EXPECT_EQ(beside_channel, 20u * 8u);
  EXPECT_EQ(below_bed, 20u * 2u);
}

TEST(SceneTerrain, APondHoldsTheModelsVolumeBelowItsLevel) {
  ScratchDir dir;
  // a release tank like the flume's: a channel 0.4 m wide falling at 0.152 between banks 0.6 m
  // higher, ponded from x = 0.1 to 1.6 m up to 0.29 m deep at its lower end
  auto tank = [](double x, double y) { return sloped_channel(x, y, 2.0, 0.152, 0.4, 0.8, 0.6); };
  const double dx = 0.04, level = 2.0 - 0.152 * 1.6 + 0.29;
  const Built b = build_on_cells(dir, 50, 30, dx, tank,
                                 window(0.08, 1.92, 0.08, 1.12) +
                                     "  pond_elevation_m: " + std::to_string(level) + "\n" +
                                     area("pond_area", 0.09, 1.59, 0.41, 0.79));
  // the model's volume below the level over the ponded columns, centred on the grid's cells
  // (x = 0.10 .. 1.58 m, y = 0.42 .. 0.78 m)
  double model = 0.0;
  for (int j = 0; j < 10; ++j)
    for (int i = 0; i < 38; ++i)
      model += std::max(0.0, level - tank(kX0 + 0.1 + i * dx, kY0 + 0.42 + j * dx)) * dx * dx;
  std::size_t fluid = 0;
  for (std::size_t i = 0; i < b.scene.particles.size(); ++i)
    fluid += b.scene.particles.kind[i] == Kind::fluid;
  // cells wholly below the level would fall short by half a cell per column (14 % here)
  EXPECT_NEAR(fluid * dx * dx * dx, model, 0.02 * model) << fluid << " particles";
  EXPECT_GT(fluid, 1000u);
}

TEST(SceneTerrain, APondFillsTheGroundBelowItsLevelAndWallsStandOnTheListedSidesOnly) {
  ScratchDir dir;
  // a bowl: z = r^2 / 4 around (1.5, 1.0)
  auto bowl = [](double x, double y) {
    const double u = x - kX0 - 1.5, v = y - kY0 - 1.0;
    return 100.0 + 0.25 * (u * u + v * v);
  };
  write_grid(dir / "ground.asc", 30, 20, 0.1, bowl);
  const double dx = 0.1, level = 100.2;
  const Built b =
      build(dir, window(0.1, 2.9, 0.1, 1.9) + "  pond_elevation_m: 100.2\n" + "  walls: [north]\n",
            "piers: []\n", dx);
  const pierflow::sph::ParticleSet& p = b.scene.particles;
  std::size_t fluid = 0, expected = 0;
  for (double y = 0.5 * dx; y < 1.8; y += dx)
    for (double x = 0.5 * dx; x < 2.8; x += dx) {
      const double zs = bowl(kX0 + 0.1 + x, kY0 + 0.1 + y);
      if (level > zs)
        expected += static_cast<std::size_t>(std::floor((level - zs) / dx + 0.5 + 1e-9));
    }
  bool north = false;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (p.kind[i] == Kind::fluid) {
      ++fluid;
      EXPECT_LT(p.z[i], level);
      EXPECT_GT(p.z[i], bowl(kX0 + 0.1 + p.x[i], kY0 + 0.1 + p.y[i]));
    } else {
      north = north || p.y[i] > 1.8;
      EXPECT_GE(p.y[i], 0.0) << "a wall on the south side, which is open";
      EXPECT_GE(p.x[i], 0.0) << "a wall on the west side, which is open";
      EXPECT_LE(p.x[i], 2.8) << "a wall on the east side, which is open";
    }
  }
  EXPECT_EQ(fluid, expected);
  EXPECT_GT(fluid, 50u);
  EXPECT_TRUE(north) << "no wall on the north side";
  // the domain ends at the open sides and goes past the walled one
  EXPECT_EQ(b.scene.settings.domain.lo[1], 0.0);
  EXPECT_GT(b.scene.settings.domain.hi[1], 1.8);
}

TEST(SceneTerrain, APierOnASlopeStandsOnTheGroundAtItsCentreAndReachesBelowItsLowSide) {
  ScratchDir dir;
  auto plane = [](double x, double) { return 50.0 - 0.25 * (x - kX0); };
  write_grid(dir / "ground.asc", 40, 20, 0.1, plane);
  const double dx = 0.1;
  const Built b = build(dir, window(0.1, 3.9, 0.1, 1.9) + "  pond_elevation_m: 49.5\n",
                        "piers:\n  - {x_m: " + std::to_string(kX0 + 2.0) + ", y_m: " +
                            std::to_string(kY0 + 1.0) + ", diameter_m: 0.6, height_m: 1.0}\n",
                        dx);
  ASSERT_EQ(b.scene.piers.size(), 1u);
  const ps::PierRegion& r = b.scene.piers[0];
  EXPECT_NEAR(r.pier.x_m, 1.9, 1e-9);  // in the scene's frame
  EXPECT_NEAR(r.base_z_m, plane(kX0 + 2.0, 0.0), 1e-9);
  EXPECT_NEAR(r.top_z_m, r.base_z_m + 1.0, 1e-9);
  double lowest = 1e300;
  for (std::size_t i = 0; i < b.scene.particles.size(); ++i)
    if (b.scene.particles.group[i] == r.group) lowest = std::min(lowest, b.scene.particles.z[i]);
  // the footprint's low side is 0.3 m east of the centre, 0.075 m lower
  EXPECT_LT(lowest, plane(kX0 + 2.3, 0.0) - dx);
}

TEST(SceneTerrain, TheInflowSectionFacesDownhillAndHoldsThePeakAtMaxVelocity) {
  ScratchDir dir;
  // a trapezoidal channel falling east at 0.1: bed 0.4 m wide, banks rising 1:1 to 0.5 m
  auto channel = [](double x, double y) {
    const double off = std::abs(y - kY0 - 1.0);
    return 20.0 - 0.1 * (x - kX0) + std::clamp(off - 0.2, 0.0, 0.5);
  };
  write_grid(dir / "ground.asc", 60, 40, 0.05, channel);
  const double dx = 0.05;
  const std::string inflow = inflow_across(
      0.6, 0.35, 1.65, 1.5, "{peak_discharge_m3_s: 0.06, volume_m3: 0.6, time_to_peak_s: 2}");
  const Built b = build(dir, window(0.05, 2.95, 0.05, 0.95 + 1.0) + inflow, "piers: []\n", dx);
  const pierflow::sph::InletSettings& in = b.scene.settings.inlet;
  ASSERT_TRUE(in.enabled());
  EXPECT_NEAR(in.direction[0], 1.0, 1e-12);  // east, downhill
  EXPECT_NEAR(in.direction[1], 0.0, 1e-12);
  EXPECT_NEAR(in.bed_slope, 0.1, 1e-6);
  // N = ceil(Q_p / (V0 dx^2)) = ceil(0.06 / (1.5 * 0.0025)) = 16 points, lowest first
  EXPECT_EQ(in.points.size(), 16u);
  EXPECT_TRUE(std::is_sorted(in.points.begin(), in.points.end(),
                             [](const auto& a, const auto& c) { return a[1] < c[1]; }));
  EXPECT_EQ(in.discharge.size(), 3u);
  EXPECT_EQ(b.scene.approach_direction, (std::array<double, 2>{1.0, 0.0}));
  // a peak the section cannot carry below its banks is refused
  const std::string flood = inflow_across(
      0.6, 0.35, 1.65, 0.2, "{peak_discharge_m3_s: 3, volume_m3: 30, time_to_peak_s: 2}");
  try {
    build(dir, window(0.05, 2.95, 0.05, 1.95) + flood, "piers: []\n", dx);
    ADD_FAILURE() << "an overtopping inflow was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("would overtop the section's ends"), std::string::npos)
        << e.what();
  }
}

TEST(SceneTerrain, TheInflowSectionsLayerIsTheLowestPointsOfTheSectionUpItsBanks) {
  ScratchDir dir;
  // a channel falling east at 0.1: bed 0.2 m wide, banks rising 1:1 to 0.15 m; at dx = 0.02 m
  // the section's lowest points are 10 on the bed at +dx/2, 2 on the first bank columns at +dx,
  // 10 on the bed at +3 dx/2, then 2 at +2 dx and 2 higher up each bank
  auto channel = [](double x, double y) {
    const double off = std::abs(y - kY0 - 0.3);
    return 20.0 - 0.1 * (x - kX0) + std::clamp(off - 0.1, 0.0, 0.15);
  };
  write_grid(dir / "ground.asc", 80, 30, 0.02, channel);
  const double dx = 0.02;
  const std::string inflow = inflow_across(
      0.2, 0.12, 0.48, 1.0, "{peak_discharge_m3_s: 0.006, volume_m3: 0.012, time_to_peak_s: 1}");
  const Built b = build(dir, window(0.02, 1.58, 0.02, 0.58) + inflow, "piers: []\n", dx);
  const pierflow::sph::InletSettings& in = b.scene.settings.inlet;
  ASSERT_EQ(in.points.size(), 15u);  // ceil(0.006 / (1.0 * 0.02^2))
  const double bed = 20.0 - 0.1 * 0.2;
  // 10 + 2 + 3: the layer's highest point on the bed at +3 dx/2, none up the banks above it
  EXPECT_NEAR(in.points.back()[1], bed + 1.5 * dx, 1e-6);
  for (const auto& p : in.points) EXPECT_LE(p[1], bed + 1.5 * dx + 1e-6);
  EXPECT_NEAR(in.points.front()[1], bed + 0.5 * dx, 1e-6);
}
