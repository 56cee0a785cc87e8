// The study's flume (docs/scenes.md, the flume): release tank and trough on one lattice tilted
// by the bed slope, platform and its walls on the scene's axis-aligned lattice.
#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include <fmt/format.h>

#include "builders.hpp"
#include "pierflow/site/site_error.hpp"

namespace pierflow::scene::detail {
namespace {

// The layer coordinates -(k + 1/2) dx, k < layers, below a surface at 0, ascending.
std::vector<double> below(double dx, int layers) {
  std::vector<double> out;
  for (int k = layers - 1; k >= 0; --k) out.push_back(-(k + 0.5) * dx);
  return out;
}

// below(dx, layers) followed by the lattice (k + 1/2) dx up to `height`.
std::vector<double> below_and_up_to(double dx, int layers, double height) {
  std::vector<double> out = below(dx, layers);
  for (long k = 0; k < lattice_count(0.0, height, dx); ++k) out.push_back((k + 0.5) * dx);
  return out;
}

struct Release {
  std::vector<Vec3> fluid;  // m
  double surface_z_m;       // flat top, m
};

// Fluid at rest in the release tank: the points of the tilted lattice (s = s_up + (i + 1/2) dx,
// n = (k + 1/2) dx, fitted columns across) upstream of the gate plane x = x_gate, filled from the
// lowest up to the flat top level whose count comes nearest to volume / dx^3.
Release fill_release(const site::FlumeScene& flume, const Frame& bed, double s_up, double dx) {
  const double x_gate = -flume.trough_length_m;
  const double st = std::sin(bed.angle_rad), ct = std::cos(bed.angle_rad);
  const long target = std::lround(flume.release_volume_m3 / (dx * dx * dx));
  const std::vector<double> ys =
      fitted_columns(-0.5 * flume.trough_width_m, 0.5 * flume.trough_width_m, dx);
  // Bed-normal depth at the gate of the site's flat top, a first guess of how deep to look.
  const double n_gate = site::fluid_elevation_m(flume) * ct + x_gate * st;
  long nk = static_cast<long>(std::ceil(1.5 * n_gate / dx)) + 4;
  for (;;) {
    std::vector<std::pair<double, Vec3>> candidates;  // (z, point)
    double s_max = s_up;
    for (long i = 0; s_up + (i + 0.5) * dx < x_gate / ct; ++i) {
      const double s = s_up + (i + 0.5) * dx;
      for (long k = 0; k < nk; ++k)
        for (double y : ys) {
          const Vec3 g = bed.to_global({s, y, (k + 0.5) * dx});
          if (g[0] >= x_gate) continue;
          candidates.push_back({g[2], g});
          s_max = std::max(s_max, s);
        }
    }
    if (candidates.empty()) {
      throw site::KeyError("scene.release_volume_m3",
                           fmt::format("the release tank holds no particle at dx = {:g} m", dx));
    }
    std::sort(candidates.begin(), candidates.end(),
              [](const auto& a, const auto& b) { return a.first < b.first; });
    // Cut between two levels (all points of one z or none): the count nearest the target.
    const std::size_t size = candidates.size();
    const auto off = [&](std::size_t n) { return std::labs(static_cast<long>(n) - target); };
    std::size_t best = 0;
    for (std::size_t n = 0; n < size;) {
      std::size_t m = n + 1;
      while (m < size && candidates[m].first - candidates[n].first <= 1e-9 * dx) ++m;
      if (off(m) < off(best)) best = m;
      if (static_cast<long>(m) >= target) break;
      n = m;
    }
    // The lattice rows k >= nk left out lie at or above z_excluded: the cut is final when the
    // chosen points and the next level lie below it.
    const double z_excluded = -s_max * st + (nk + 0.5) * dx * ct;
    const bool next_known =
        static_cast<long>(best) >= target || (best < size && candidates[best].first < z_excluded);
    if (best > 0 && candidates[best - 1].first < z_excluded && next_known) {
      Release r;
      for (std::size_t n = 0; n < best; ++n) r.fluid.push_back(candidates[n].second);
      const double z_next = best < size ? std::min(candidates[best].first, z_excluded) : z_excluded;
      r.surface_z_m = 0.5 * (candidates[best - 1].first + z_next);
      return r;
    }
    nk *= 2;
  }
}

}  // namespace

Layout flume_layout(const site::FlumeScene& flume, double dx, const SceneOptions& options) {
  Layout layout(dx);
  const int nl = options.wall_layers;
  const double theta = flume.trough_slope_deg * std::numbers::pi / 180.0;
  const double ct = std::cos(theta);
  const double w = flume.trough_width_m, wp = flume.platform_width_m;
  const double lp = flume.platform_length_m;
  const double x_gate = -flume.trough_length_m;
  const Frame bed{{0.0, 0.0, 0.0}, theta};
  // Upstream end wall of the release tank, perpendicular to the bed (s along the bed).
  const double s_up = -(flume.trough_length_m + flume.release_tank_length_m) / ct;

  FluidRegion region;
  region.add({bed, {s_up, -0.5 * w, 0.0}, {0.0, 0.5 * w, kInf}});
  region.add({Frame{}, {0.0, -0.5 * wp, 0.0}, {kInf, 0.5 * wp, kInf}});

  // Release.
  Release release = fill_release(flume, bed, s_up, dx);
  layout.fluid = std::move(release.fluid);
  layout.fluid_surface_z.assign(layout.fluid.size(), release.surface_z_m);
  layout.release_surface_z_m = release.surface_z_m;
  layout.drop_height_m = release.surface_z_m;  // down to the platform at z = 0
  // Release-tank walls: the trough's, or higher where the fluid at the gate stands deeper.
  const double n_gate = release.surface_z_m * ct + x_gate * std::sin(theta);
  const double tank_wall_m =
      std::max(flume.trough_wall_height_m, n_gate + std::max(0.25 * n_gate, 2.0 * dx));

  const std::uint16_t bed_group = layout.new_group("trough bed");
  const std::uint16_t trough_walls = layout.new_group("trough walls");
  const std::uint16_t floor_group = layout.new_group("platform floor");
  const std::uint16_t platform_walls = layout.new_group("platform walls");
  layout.floor_groups = {bed_group, floor_group};
  layout.floor_description = "the trough bed with the release-tank floor and the platform floor";
  BoundaryBuilder& b = layout.boundary;

  // Platform floor first: where the tilted bed runs under it, the bed fills only the gaps.
  const std::vector<double> xs_platform = centred_columns(0.0, lp, dx);
  const std::vector<double> ys_platform = centred_columns(-0.5 * wp, 0.5 * wp, dx);
  for_each_tensor_point(xs_platform, ys_platform, below(dx, nl), [&](double x, double y, double z) {
    b.add_outside(region, {x, y, z}, floor_group);
  });

  // Trough bed and release-tank floor on the tilted lattice, continued nl spacings past the
  // outlet under the platform so that the junction has no gap.
  std::vector<double> s_bed;
  for (long i = 0; s_up + (i + 0.5) * dx < nl * dx; ++i) s_bed.push_back(s_up + (i + 0.5) * dx);
  const std::vector<double> ys_bed = centred_columns(-0.5 * w, 0.5 * w, dx);
  for_each_tensor_point(s_bed, ys_bed, below(dx, nl), [&](double s, double y, double n) {
    b.add_outside(region, bed.to_global({s, y, n}), bed_group);
  });

  // Trough and release-tank side walls and the upstream end wall, on the tilted lattice and up
  // to the vertical plane x = 0, where the platform's upstream wall takes over.
  std::vector<double> s_walls = below(dx, nl);
  for (double& s : s_walls) s += s_up;
  for (double s : s_bed)
    if (s < 0.0) s_walls.push_back(s);
  const std::vector<double> ys_walls = walled_axis(-0.5 * w, 0.5 * w, dx, nl, nl);
  for_each_tensor_point(
      s_walls, ys_walls, below_and_up_to(dx, nl, tank_wall_m), [&](double s, double y, double n) {
        if (std::abs(y) < 0.5 * w && s > s_up) return;  // bed or channel
        const double top = s * ct < x_gate ? tank_wall_m : flume.trough_wall_height_m;
        if (n > top) return;
        const Vec3 g = bed.to_global({s, y, n});
        if (g[0] >= 0.0) return;
        b.add_outside(region, g, n < 0.0 ? bed_group : trough_walls);
      });

  // Platform side walls (open downstream edge) and the upstream wall beside the trough outlet.
  std::vector<double> xs_sides = below(dx, nl);
  xs_sides.insert(xs_sides.end(), xs_platform.begin(), xs_platform.end());
  std::vector<double> ys_sides;
  for (int l = 0; l < nl; ++l) {
    ys_sides.push_back(-0.5 * wp - (l + 0.5) * dx);
    ys_sides.push_back(0.5 * wp + (l + 0.5) * dx);
  }
  const std::vector<double> zs_platform_walls =
      below_and_up_to(dx, nl, flume.platform_wall_height_m);
  auto add_platform_wall = [&](double x, double y, double z) {
    b.add_outside(region, {x, y, z}, z < 0.0 ? floor_group : platform_walls);
  };
  for_each_tensor_point(xs_sides, ys_sides, zs_platform_walls, add_platform_wall);
  std::vector<double> ys_upstream;
  for (double y : ys_platform)
    if (std::abs(y) > 0.5 * w) ys_upstream.push_back(y);
  for_each_tensor_point(below(dx, nl), ys_upstream, zs_platform_walls, add_platform_wall);

  layout.floor_z_m = 0.0;
  layout.platform_lo = {0.0, -0.5 * wp, 0.0};
  layout.platform_hi = {lp, 0.5 * wp, flume.platform_wall_height_m};
  return layout;
}

}  // namespace pierflow::scene::detail
