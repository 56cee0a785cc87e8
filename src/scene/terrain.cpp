// Terrain scene (docs/terrain.md): the ground of an elevation model over a clip window as
// boundary particles following it, optional vertical walls on the window's sides, a pond at rest
// and an inflow section, with the piers standing on the ground.
#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include <fmt/format.h>

#include "builders.hpp"
#include "pierflow/scene/pier.hpp"
#include "pierflow/site/site_error.hpp"

namespace pierflow::scene::detail {
namespace {

// The slope of the surface at a column from its neighbours' elevations before and after it
// (NaN past the window's edge): of the two one-sided differences the one smaller in size, and 0
// where they differ in sign (minmod, docs/terrain.md). On a smooth slope it is the slope; in a
// column beside a step (a bed column under a channel's wall) it is its own side's, so that the
// column keeps the normal of its own surface and not the step's.
double limited_slope(double before, double at, double after, double dx) {
  const double back = std::isnan(before) ? NAN : (at - before) / dx;
  const double ahead = std::isnan(after) ? NAN : (after - at) / dx;
  if (std::isnan(back)) return std::isnan(ahead) ? 0.0 : ahead;
  if (std::isnan(ahead)) return back;
  if (back * ahead <= 0.0) return 0.0;
  return std::abs(back) < std::abs(ahead) ? back : ahead;
}

// The ground on the particle lattice: column (i, j) at (i + 1/2, j + 1/2) dx in the scene's
// frame, its surface elevation, unit normal and the lowest ground within `reach` columns.
class Ground {
 public:
  Ground(const terrain::Surface& s, double dx, int reach) : s_(s), dx_(dx) {
    nx_ = s.nx, ny_ = s.ny;
    normal_.resize(nx_ * ny_);
    low_.resize(nx_ * ny_);
    for (std::size_t j = 0; j < ny_; ++j)
      for (std::size_t i = 0; i < nx_; ++i) {
        const double gx =
            limited_slope(i > 0 ? z(i - 1, j) : NAN, z(i, j), i + 1 < nx_ ? z(i + 1, j) : NAN, dx);
        const double gy =
            limited_slope(j > 0 ? z(i, j - 1) : NAN, z(i, j), j + 1 < ny_ ? z(i, j + 1) : NAN, dx);
        const double norm = std::sqrt(1.0 + gx * gx + gy * gy);
        normal_[j * nx_ + i] = {-gx / norm, -gy / norm, 1.0 / norm};
        double low = z(i, j);
        for_near(i, j, reach, [&](std::size_t p, std::size_t q) { low = std::min(low, z(p, q)); });
        low_[j * nx_ + i] = low;
      }
  }

  std::size_t nx() const { return nx_; }
  std::size_t ny() const { return ny_; }
  double x(std::size_t i) const { return (i + 0.5) * dx_; }
  double y(std::size_t j) const { return (j + 0.5) * dx_; }
  double z(std::size_t i, std::size_t j) const { return s_.z_m[j * nx_ + i]; }
  const Vec3& normal(std::size_t i, std::size_t j) const { return normal_[j * nx_ + i]; }
  double lowest_near(std::size_t i, std::size_t j) const { return low_[j * nx_ + i]; }
  // Ground elevation at (x, y) of the scene's frame, between the columns (the surface's first
  // node is column (0, 0), half a spacing from the frame's origin).
  double elevation(double xs, double ys) const {
    return s_.elevation(s_.window.x_min_m - 0.5 * dx_ + xs, s_.window.y_min_m - 0.5 * dx_ + ys);
  }

  template <class F>
  void for_near(std::size_t i, std::size_t j, int reach, F&& f) const {
    const long r = reach;
    for (long q = static_cast<long>(j) - r; q <= static_cast<long>(j) + r; ++q)
      for (long p = static_cast<long>(i) - r; p <= static_cast<long>(i) + r; ++p)
        if (p >= 0 && q >= 0 && p < static_cast<long>(nx_) && q < static_cast<long>(ny_))
          f(static_cast<std::size_t>(p), static_cast<std::size_t>(q));
  }

  // The nearest point of the region above the ground from a particle of column (i, j) at
  // elevation zp: below its own column's surface along the normal, or in the cell of a nearby
  // column whose ground lies below zp (a step on steep ground: across to the cell's side) or
  // more than half a spacing below the own surface continued along its slope (the foot of a
  // step such as a channel's bank: up to the corner where the lower ground meets the step, as at
  // a flume's corner, docs/terrain.md).
  WallPoint nearest(std::size_t i, std::size_t j, double zp, int reach) const {
    const Vec3& n = normal(i, j);
    WallPoint best{(z(i, j) - zp) * n[2], n};
    const double half = 0.5 * dx_;
    for_near(i, j, reach, [&](std::size_t p, std::size_t q) {
      if (p == i && q == j) return;
      const double ox = (double(p) - double(i)) * dx_, oy = (double(q) - double(j)) * dx_;
      const double continued = z(i, j) - (n[0] * ox + n[1] * oy) / n[2];
      if (z(p, q) <= zp || continued - z(p, q) > half) {
        const double ex = std::max(0.0, std::abs(ox) - half);
        const double ey = std::max(0.0, std::abs(oy) - half);
        const double ez = std::max(0.0, z(p, q) - zp);
        const double d = std::sqrt(ex * ex + ey * ey + ez * ez);
        if (d < best.depth_m && d > 0.0) {
          const double sx = p > i ? 1.0 : (p < i ? -1.0 : 0.0);
          const double sy = q > j ? 1.0 : (q < j ? -1.0 : 0.0);
          best = {d, {sx * ex / d, sy * ey / d, ez / d}};
        }
      }
    });
    return best;
  }

 private:
  const terrain::Surface& s_;
  double dx_;
  std::size_t nx_ = 0, ny_ = 0;
  std::vector<Vec3> normal_;
  std::vector<double> low_;
};

// Ground particles: each column from half a spacing below its surface down, every spacing, to
// `layers` spacings measured along its normal, and further to `layers` spacings below the lowest
// ground within `layers` columns, so that a steep step is walled as thick as a gentle slope.
void add_ground(Layout& layout, const Ground& g, int layers, double dx, std::uint16_t group) {
  for (std::size_t j = 0; j < g.ny(); ++j)
    for (std::size_t i = 0; i < g.nx(); ++i) {
      const double top = g.z(i, j);
      const double along = std::ceil(layers / g.normal(i, j)[2] - 1e-9);
      const double step = std::ceil((top - g.lowest_near(i, j)) / dx - 1e-9) + layers;
      const long count = static_cast<long>(std::max(along, step));
      for (long k = 0; k < count; ++k) {
        const double zp = top - (k + 0.5) * dx;
        const WallPoint w = g.nearest(i, j, zp, layers + 1);
        layout.boundary.add({g.x(i), g.y(j), zp}, group, w.normal, w.depth_m);
      }
    }
}

// Vertical walls on the listed sides of the window: `layers` layers outside it, from below the
// lowest ground along the side to wall_height_m above the highest; corners walled when both
// sides are.
void add_walls(Layout& layout, const Ground& g, const site::TerrainScene& t, int layers, double dx,
               std::uint16_t group) {
  const double lx = g.nx() * dx, ly = g.ny() * dx;
  auto walled = [&](site::WindowSide side) {
    return std::find(t.walls.begin(), t.walls.end(), side) != t.walls.end();
  };
  const int west = walled(site::WindowSide::west) ? layers : 0;
  const int east = walled(site::WindowSide::east) ? layers : 0;
  const int south = walled(site::WindowSide::south) ? layers : 0;
  const int north = walled(site::WindowSide::north) ? layers : 0;
  double low = kInf, high = -kInf;
  for (std::size_t j = 0; j < g.ny(); ++j)
    for (std::size_t i = 0; i < g.nx(); ++i) {
      const bool edge = i == 0 || j == 0 || i + 1 == g.nx() || j + 1 == g.ny();
      if (!edge) continue;
      low = std::min(low, g.z(i, j));
      high = std::max(high, g.z(i, j));
    }
  const double z0 = low - (2 * layers + 0.5) * dx, z1 = high + t.wall_height_m;
  std::vector<double> zs;
  for (double z = z0; z <= z1; z += dx) zs.push_back(z);
  const std::vector<double> xs = walled_axis(0.0, lx, dx, west, east);
  const std::vector<double> ys = walled_axis(0.0, ly, dx, south, north);
  FluidRegion region;
  region.add({Frame{}, {0.0, 0.0, -kInf}, {lx, ly, kInf}});
  for_each_tensor_point(xs, ys, zs, [&](double x, double y, double z) {
    const bool out_x = x < 0.0 || x > lx, out_y = y < 0.0 || y > ly;
    if (!out_x && !out_y) return;  // inside the window: the ground's
    // below the ground next to the wall there is ground already; keep the wall above that
    const double ground = g.elevation(std::clamp(x, 0.0, lx), std::clamp(y, 0.0, ly));
    if (z < ground - (2 * layers + 0.5) * dx) return;
    layout.boundary.add_outside(region, {x, y, z}, group);
  });
}

// The debris at rest at t = 0: every column in the area (scene frame) whose ground lies below
// the level, filled with the lattice cells whose centres lie below it (so that the particles'
// volume is the model's volume below the level to within half a cell per column, not biased
// low).
void add_pond(Layout& layout, const Ground& g, double level, const terrain::Window& area,
              double dx) {
  for (std::size_t j = 0; j < g.ny(); ++j)
    for (std::size_t i = 0; i < g.nx(); ++i) {
      if (g.x(i) < area.x_min_m || g.x(i) > area.x_max_m || g.y(j) < area.y_min_m ||
          g.y(j) > area.y_max_m)
        continue;
      const long n = static_cast<long>(std::floor((level - g.z(i, j)) / dx + 0.5 + 1e-9));
      for (long k = 0; k < n; ++k) {
        layout.fluid.push_back({g.x(i), g.y(j), g.z(i, j) + (k + 0.5) * dx});
        layout.fluid_surface_z.push_back(level);
      }
    }
}

// The inflow section (docs/terrain.md): its lattice points across the channel, the direction
// down the ground and the buffer behind it, checked to lie on the ground inside the window.
sph::InletSettings inflow_section(const site::Inflow& in, const Ground& g,
                                  const std::array<double, 2>& origin, double dx, double& top_z,
                                  double& depth) {
  const double ax = in.from_m[0] - origin[0], ay = in.from_m[1] - origin[1];
  const double bx = in.to_m[0] - origin[0], by = in.to_m[1] - origin[1];
  const double width = std::hypot(bx - ax, by - ay);
  const std::array<double, 2> e0{(bx - ax) / width, (by - ay) / width};
  const std::array<double, 2> mid{0.5 * (ax + bx), 0.5 * (ay + by)};
  const double lx = g.nx() * dx, ly = g.ny() * dx;
  auto inside = [&](double x, double y) { return x >= 0.0 && y >= 0.0 && x <= lx && y <= ly; };
  // the normal towards the lower ground, judged over the buffer's length either side
  sph::InletSettings s;
  const double probe = (s.buffer_layers + 1) * dx;
  const std::vector<double> offsets = centred_columns(-0.5 * width, 0.5 * width, dx);
  std::array<double, 2> d{-e0[1], e0[0]};
  auto mean_ground = [&](double sign) {
    double sum = 0.0;
    int n = 0;
    for (double o : offsets) {
      const double x = mid[0] + o * e0[0] + sign * probe * d[0];
      const double y = mid[1] + o * e0[1] + sign * probe * d[1];
      if (inside(x, y)) sum += g.elevation(x, y), ++n;
    }
    return n > 0 ? sum / n : std::numeric_limits<double>::quiet_NaN();
  };
  const double ahead = mean_ground(1.0), behind = mean_ground(-1.0);
  if (!(std::isfinite(ahead) && std::isfinite(behind))) {
    throw site::KeyError(
        "scene.inflow",
        fmt::format("the buffer behind the section ({} particle layers, {:.3g} m) or the ground "
                    "ahead of it leaves the window; move the section at least {:.3g} m inside",
                    s.buffer_layers, probe, probe));
  }
  if (ahead > behind) d = {-d[0], -d[1]};
  d = {d[0] + 0.0, d[1] + 0.0};  // no negative zero in what the reports print
  const double rise = std::abs(ahead - behind) / (2.0 * probe);  // bed slope along d
  if (rise * 2.0 * probe < 0.1 * dx) {
    throw site::KeyError("scene.inflow",
                         "the ground is level across the section, so it does not tell which way "
                         "the debris flows; place the section where the channel falls");
  }
  // the bed of the section's columns at the section
  double lowest = kInf;
  std::vector<double> bed;
  for (double o : offsets) {
    bed.push_back(g.elevation(mid[0] + o * e0[0], mid[1] + o * e0[1]));
    lowest = std::min(lowest, bed.back());
  }
  const double peak = [&] {
    double q = 0.0;
    for (const auto& p : in.hydrograph.points) q = std::max(q, p[1]);
    return q;
  }();
  const auto needed = static_cast<std::size_t>(std::ceil(peak / (in.max_velocity_m_s * dx * dx)));
  // lattice points above the bed, row by row, until the peak's layer is covered and no later
  // row holds a point lower than the layer's highest (up sloping banks a row's points climb
  // above the next rows' in the channel)
  std::vector<std::array<double, 2>> points;
  const double banks = std::min(bed.front(), bed.back());
  for (long m = 0;; ++m) {
    if (points.size() >= std::max<std::size_t>(needed, 1)) {
      std::vector<double> zs;
      for (const auto& p : points) zs.push_back(p[1]);
      const std::size_t last = std::max<std::size_t>(needed, 1) - 1;
      std::nth_element(zs.begin(), zs.begin() + last, zs.end());
      if (lowest + (m + 0.5) * dx > zs[last]) break;
    }
    for (std::size_t k = 0; k < offsets.size(); ++k) {
      const double z = bed[k] + (m + 0.5) * dx;
      points.push_back({offsets[k], z});
    }
  }
  std::sort(points.begin(), points.end(),
            [](const auto& a, const auto& b) { return a[1] != b[1] ? a[1] < b[1] : a[0] < b[0]; });
  points.resize(std::max<std::size_t>(needed, 1));
  const double top = points.back()[1] + 0.5 * dx;
  if (top > banks) {
    throw site::KeyError(
        "scene.inflow",
        fmt::format("the peak discharge {:g} m^3/s at max_velocity_m_s = {:g} m/s needs a flow "
                    "{:.3g} m deep at the section, whose surface (z = {:.4g} m) would overtop "
                    "the section's ends (ground z = {:.4g} and {:.4g} m); extend the section "
                    "bank to bank or raise max_velocity_m_s",
                    peak, in.max_velocity_m_s, top - lowest, top, bed.front(), bed.back()));
  }
  top_z = top;
  depth = top - lowest;
  s.origin_m = mid;
  s.direction = d;
  s.points = std::move(points);
  s.discharge = in.hydrograph.points;
  s.max_velocity_m_s = in.max_velocity_m_s;
  s.bed_slope = rise;
  return s;
}

}  // namespace

TerrainLayout terrain_layout(const site::TerrainScene& t, const std::vector<site::Pier>& piers,
                             double dx, const SceneOptions& options) {
  const int nl = options.wall_layers;
  // the lattice's column centres are the surface's nodes
  const terrain::Window cells{t.window.x_min_m + 0.5 * dx, t.window.x_max_m - 0.5 * dx,
                              t.window.y_min_m + 0.5 * dx, t.window.y_max_m - 0.5 * dx};
  if (!(cells.x_max_m > cells.x_min_m && cells.y_max_m > cells.y_min_m)) {
    throw site::KeyError("scene.window",
                         fmt::format("narrower than two particle spacings ({:g} m)", 2.0 * dx));
  }
  const terrain::Surface surface = terrain::resample(*t.raster, cells, dx);
  const Ground g(surface, dx, nl);
  TerrainLayout out(dx);
  Layout& layout = out.layout;
  out.map_origin_m = {t.window.x_min_m, t.window.y_min_m};

  const std::uint16_t ground = layout.new_group("ground");
  layout.floor_groups = {ground};
  layout.floor_description = "the ground";
  add_ground(layout, g, nl, dx, ground);
  if (!t.walls.empty()) add_walls(layout, g, t, nl, dx, layout.new_group("window walls"));
  for (site::WindowSide side : t.walls) out.open_side[static_cast<int>(side)] = false;

  double lowest = kInf, highest = -kInf;
  for (double z : surface.z_m) lowest = std::min(lowest, z), highest = std::max(highest, z);
  double source_top = lowest;
  if (t.pond_elevation_m) {
    const terrain::Window a = t.pond_area.value_or(t.window);
    const terrain::Window local{a.x_min_m - out.map_origin_m[0], a.x_max_m - out.map_origin_m[0],
                                a.y_min_m - out.map_origin_m[1], a.y_max_m - out.map_origin_m[1]};
    add_pond(layout, g, *t.pond_elevation_m, local, dx);
    if (layout.fluid.empty() && !t.inflow) {
      throw site::KeyError(
          "scene.pond_elevation_m",
          fmt::format("the level {:g} m stands less than half a particle spacing ({:g} m) above "
                      "the ground everywhere in the pond's area: no debris stands in it",
                      *t.pond_elevation_m, 0.5 * dx));
    }
    source_top = std::max(source_top, *t.pond_elevation_m);
    layout.release_surface_z_m = *t.pond_elevation_m;
  }
  if (t.inflow) {
    double top = 0.0;
    out.inlet = inflow_section(*t.inflow, g, out.map_origin_m, dx, top, out.inflow_depth_m);
    source_top = std::max(source_top, top);
  }
  out.highest_source_z_m = source_top;
  out.approach_direction = t.inflow ? out.inlet.direction : std::array<double, 2>{1.0, 0.0};
  if (t.approach_direction_deg) {
    const double a = *t.approach_direction_deg * std::numbers::pi / 180.0;
    out.approach_direction = {std::cos(a), std::sin(a)};
  }

  // piers in the scene's frame, on the ground at their centre, down past the lowest ground under
  // their footprint
  for (const site::Pier& p : piers) {
    site::Pier local = p;
    local.x_m -= out.map_origin_m[0];
    local.y_m -= out.map_origin_m[1];
    PierFooting f;
    f.base_z_m = g.elevation(local.x_m, local.y_m);
    f.bottom_z_m = f.base_z_m;
    const double reach = 0.5 * std::max(local.length_m, local.width_m) + dx;
    for (double oy = -reach; oy <= reach; oy += 0.5 * dx)
      for (double ox = -reach; ox <= reach; ox += 0.5 * dx) {
        const double x = local.x_m + ox, y = local.y_m + oy;
        if (nearest_outline_point(local, x, y).distance_m > 0.0) continue;
        f.bottom_z_m = std::min(f.bottom_z_m, g.elevation(x, y));
      }
    out.piers.push_back(local);
    out.footings.push_back(f);
  }
  layout.drop_height_m = std::max(source_top - lowest, dx);
  layout.floor_z_m = lowest;
  layout.platform_lo = {0.0, 0.0, lowest};
  layout.platform_hi = {g.nx() * dx, g.ny() * dx,
                        highest + (t.walls.empty() ? 0.0 : t.wall_height_m)};
  return out;
}

}  // namespace pierflow::scene::detail
