#pragma once
// Checks every scene must pass (docs/scenes.md): spacing, normals, depths, piers clear of fluid.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <functional>
#include <unordered_map>
#include <vector>

#include "pierflow/scene/pier.hpp"
#include "pierflow/scene/scene.hpp"
#include "pierflow/sph/settings.hpp"

namespace pierflow::scene::testing {

// Particles binned in cubic cells of side `cell_m`, to visit all pairs closer than that.
class Bins {
 public:
  Bins(const sph::ParticleSet& p, double cell_m) : p_(p), cell_(cell_m) {
    for (std::size_t i = 0; i < p.size(); ++i) bins_[key(p.x[i], p.y[i], p.z[i])].push_back(i);
  }
  // Calls f(j, r) for every particle j != i within `radius_m` (<= cell_m) of particle i.
  void near(std::size_t i, double radius_m,
            const std::function<void(std::size_t, double)>& f) const {
    const long ci = cell(p_.x[i]), cj = cell(p_.y[i]), ck = cell(p_.z[i]);
    for (long k = ck - 1; k <= ck + 1; ++k)
      for (long j = cj - 1; j <= cj + 1; ++j)
        for (long l = ci - 1; l <= ci + 1; ++l) {
          const auto it = bins_.find(pack(l, j, k));
          if (it == bins_.end()) continue;
          for (std::size_t q : it->second) {
            if (q == i) continue;
            const double r = std::hypot(p_.x[q] - p_.x[i], p_.y[q] - p_.y[i], p_.z[q] - p_.z[i]);
            if (r < radius_m) f(q, r);
          }
        }
  }

 private:
  long cell(double v) const { return static_cast<long>(std::floor(v / cell_)); }
  static std::int64_t pack(long i, long j, long k) {
    return ((i + (1 << 20)) & 0x1FFFFF) | (((j + (1 << 20)) & 0x1FFFFFll) << 21) |
           (((k + (1 << 20)) & 0x1FFFFFll) << 42);
  }
  std::int64_t key(double x, double y, double z) const { return pack(cell(x), cell(y), cell(z)); }

  const sph::ParticleSet& p_;
  double cell_;
  std::unordered_map<std::int64_t, std::vector<std::size_t>> bins_;
};

// `below_floor(x, y, z)`: true where a point lies under the scene's floor or bed surface.
inline void expect_scene_invariants(
    const Scene& scene, const std::function<bool(double, double, double)>& below_floor) {
  const sph::ParticleSet& p = scene.particles;
  const double dx = scene.settings.dx_m;
  const Bins bins(p, 1.5 * dx);
  std::size_t close_pairs = 0, bad_normals = 0, facing_away = 0, under_floor = 0, in_pier = 0;
  std::size_t wall_pairs = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    bins.near(i, 0.5 * dx, [&](std::size_t, double) { ++close_pairs; });
    if (p.kind[i] == sph::Kind::boundary) {
      const double n = std::hypot(p.nx[i], p.ny[i], p.nz[i]);
      if (std::abs(n - 1.0) > 1e-9 || !(p.depth[i] > 0.0)) ++bad_normals;
      EXPECT_NE(p.group[i], 0) << "boundary particle " << i << " in the fluid group";
      continue;
    }
    EXPECT_EQ(p.group[i], 0);
    if (below_floor(p.x[i], p.y[i], p.z[i])) ++under_floor;
    for (const PierRegion& r : scene.piers)
      if (distance_to_pier(r.pier, r.top_z_m, {p.x[i], p.y[i], p.z[i]}) < 0.5 * dx * (1 - 1e-9))
        ++in_pier;
    bins.near(i, 1.5 * dx, [&](std::size_t b, double) {
      if (p.kind[b] != sph::Kind::boundary) return;
      ++wall_pairs;
      const double dot =
          (p.x[i] - p.x[b]) * p.nx[b] + (p.y[i] - p.y[b]) * p.ny[b] + (p.z[i] - p.z[b]) * p.nz[b];
      if (!(dot > 0.0)) ++facing_away;
    });
  }
  std::printf("fluid-boundary pairs within 1.5 dx checked: %zu\n", wall_pairs);
  EXPECT_GT(wall_pairs, 0u);
  EXPECT_EQ(close_pairs, 0u) << "ordered pairs closer than dx/2";
  EXPECT_EQ(bad_normals, 0u) << "boundary particles without a unit normal or a positive depth";
  EXPECT_EQ(facing_away, 0u) << "fluid-boundary pairs within 1.5 dx with (x_f - x_b).n_b <= 0";
  EXPECT_EQ(under_floor, 0u) << "fluid particles below the floor or bed";
  EXPECT_EQ(in_pier, 0u) << "fluid particles in a pier or closer than dx/2 to it";

  // Every particle inside the domain; c0 from the speed estimate (docs/theory.md eq. 5).
  const sph::Domain& d = scene.settings.domain;
  for (std::size_t i = 0; i < p.size(); ++i) {
    ASSERT_TRUE(p.x[i] > d.lo[0] && p.x[i] < d.hi[0] && p.y[i] > d.lo[1] && p.y[i] < d.hi[1] &&
                p.z[i] > d.lo[2] && p.z[i] < d.hi[2]);
  }
  EXPECT_NEAR(scene.settings.c0_m_s, 10.0 * scene.expected_max_speed_m_s, 1e-12);
  // The reported decisions are the ones the solver will make from the settings.
  const sph::EffectSet fx = sph::EffectSet::from(scene.settings);
  EXPECT_EQ(scene.effects.size(), sph::kEffectNames.size() + 1) << "every effect and the probes";
  for (const EffectDecision& e : scene.effects) {
    const auto named = std::find_if(sph::kEffectNames.begin(), sph::kEffectNames.end(),
                                    [&](const sph::EffectName& n) { return n.name == e.name; });
    if (named != sph::kEffectNames.end()) {
      EXPECT_EQ(e.on, fx.*(named->flag)) << e.name;
    } else if (e.name == "pier_probes") {
      EXPECT_EQ(e.on, !scene.piers.empty());
    } else {
      ADD_FAILURE() << "unknown effect " << e.name;
    }
    EXPECT_FALSE(e.reason.empty()) << e.name;
  }
}

// Pier particles: `layers` layers under the outline and the top, each depth (l + 1/2) dx.
inline void expect_pier_layers(const Scene& scene, int layers) {
  const sph::ParticleSet& p = scene.particles;
  const double dx = scene.settings.dx_m;
  for (const PierRegion& r : scene.piers) {
    std::size_t n = 0;
    double min_depth = 1e300, max_depth = 0.0;
    for (std::size_t i = 0; i < p.size(); ++i) {
      if (p.group[i] != r.group) continue;
      ++n;
      min_depth = std::min(min_depth, p.depth[i]);
      max_depth = std::max(max_depth, p.depth[i]);
      // The depth is the distance to the nearer of the outline and the top.
      const double side = -nearest_outline_point(r.pier, p.x[i], p.y[i]).distance_m;
      EXPECT_NEAR(p.depth[i], std::min(side, r.top_z_m - p.z[i]), 1e-6 * dx);
      EXPECT_GT(p.z[i], r.base_z_m);
      EXPECT_LT(p.z[i], r.top_z_m);
    }
    std::printf("pier group %u (%s): %zu particles, depth %.3f .. %.3f dx\n", r.group,
                std::string(site::to_string(r.pier.shape)).c_str(), n, min_depth / dx,
                max_depth / dx);
    EXPECT_GT(n, 0u);
    // The innermost layer lies at (layers - 1/2) dx; a pier too narrow for `layers` outlines
    // ends within dx/2 of its medial line, which may itself lie up to dx/2 deeper.
    EXPECT_NEAR(min_depth, 0.5 * dx, 1e-6 * dx);
    EXPECT_LE(max_depth, layers * dx * (1 + 1e-9));
    EXPECT_GE(max_depth, std::min((layers - 0.5) * dx, 0.5 * (r.pier.width_m - dx)) * (1 - 1e-9));
  }
}

}  // namespace pierflow::scene::testing
