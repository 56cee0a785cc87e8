#pragma once
// One pier site as read from sites/<site>.yaml (docs/site-format.md): plain data in SI units with
// every default applied and every value checked. Nothing here refers to YAML.
//
// The member initialisers are the defaults of the site file: FlumeScene{} is the study's flume
// (docs/scenes.md, the flume) and Pier{} its pier.
#include <array>
#include <filesystem>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "pierflow/material/material.hpp"
#include "pierflow/terrain/raster.hpp"

namespace pierflow::site {

enum class SceneType { flume, tank, terrain };
enum class PierShape { cylinder, rectangle, round_ended };
enum class Preset { quick, standard, fine, paper };
enum class Kernel { cubic_spline, wendland_c2 };
// The Smagorinsky sub-particle-scale closure (docs/scenes.md): `automatic` takes it when the
// estimated Reynolds number at the pier exceeds the lower critical 2320 (docs/theory.md eq. 24).
enum class TurbulenceClosure { automatic, on, off };

// Site-file spellings, indexed by the enum values.
inline constexpr std::array<std::string_view, 3> kSceneTypeNames = {"flume", "tank", "terrain"};
inline constexpr std::array<std::string_view, 3> kPierShapeNames = {"cylinder", "rectangle",
                                                                    "round-ended"};
inline constexpr std::array<std::string_view, 4> kPresetNames = {"quick", "standard", "fine",
                                                                 "paper"};
inline constexpr std::array<std::string_view, 2> kKernelNames = {"cubic-spline", "wendland-c2"};
inline constexpr std::array<std::string_view, 3> kTurbulenceClosureNames = {"auto", "on", "off"};

std::string_view to_string(SceneType type);
std::string_view to_string(PierShape shape);
std::string_view to_string(Preset preset);
std::string_view to_string(Kernel kernel);
std::string_view to_string(TurbulenceClosure closure);

// The numerical settings of each resolution preset, indexed by Preset (docs/accuracy.md). The
// kernel and h/dx are the defaults of the site keys `simulation.kernel` and `h_over_dx`; the
// Shepard interval is not a site key. The regularisation cap follows from dx by the rule of
// docs/scenes.md, and the boundary layers are the scene's (2 for walls, 3 for piers).
struct PresetSettings {
  double dx_m;           // particle spacing, m; `paper` is the study's spacing (docs/scenes.md)
  Kernel kernel;         // SPH kernel
  double h_over_dx;      // smoothing length over spacing
  int shepard_interval;  // steps between Shepard density re-initialisations (docs/theory.md eq. 18)
};
inline constexpr std::array<PresetSettings, 4> kPresets = {{
    {0.04, Kernel::cubic_spline, 1.3, 30},
    {0.02, Kernel::cubic_spline, 1.3, 30},
    {0.015, Kernel::cubic_spline, 1.3, 30},
    {0.01, Kernel::cubic_spline, 1.3, 30},
}};
// The presets share kernel and h/dx, so `--preset` (which replaces the spacing and the Shepard
// interval) never has to ask whether the site file set them; a preset with its own would.
static_assert(kPresets[0].kernel == kPresets[3].kernel &&
              kPresets[1].kernel == kPresets[2].kernel && kPresets[0].kernel == kPresets[1].kernel);
static_assert(kPresets[0].h_over_dx == kPresets[3].h_over_dx &&
              kPresets[1].h_over_dx == kPresets[2].h_over_dx &&
              kPresets[0].h_over_dx == kPresets[1].h_over_dx);
// Particle spacing of each resolution preset, m, indexed by Preset.
inline constexpr std::array<double, 4> kPresetSpacing_m = {kPresets[0].dx_m, kPresets[1].dx_m,
                                                           kPresets[2].dx_m, kPresets[3].dx_m};

// Which of the two release settings the site file gave; the other is derived from it.
enum class ReleaseGiven { volume, elevation };

// Trough with a release tank at its upper end, discharging onto a flat walled platform.
// Frame: origin on the platform surface at the trough outlet, on the platform centreline;
// x downstream along the centreline, y across (positive to the left looking downstream), z up.
// The platform covers 0 <= x <= platform_length_m, |y| <= platform_width_m / 2; the trough bed
// meets it at x = 0 and rises upstream (x < 0) at trough_slope_deg; the release tank continues
// the trough (same width, same bed slope) upstream of its upper end for release_tank_length_m.
struct FlumeScene {
  double platform_length_m = 3.0;       // along x
  double platform_width_m = 3.0;        // along y
  double platform_wall_height_m = 0.5;  // side walls along both long edges
  double trough_width_m = 0.38;
  double trough_length_m = 3.5;  // horizontal projection
  double trough_slope_deg = 8.65;
  double trough_wall_height_m = 0.4;   // above the trough bed
  double release_tank_length_m = 1.5;  // horizontal, upstream of the trough's upper end
  // Fluid at rest in the release tank at t = 0 with a flat top, held by a gate at the trough's
  // upper end. A site file gives the volume or the elevation of the fluid top; the volume is kept
  // here either way and `release_given` records which one the file gave.
  double release_volume_m3 = 0.0995;
  ReleaseGiven release_given = ReleaseGiven::volume;
};

// z of the trough bed at the gate (the trough's upper end), m.
double gate_floor_elevation_m(const FlumeScene& flume);
// z of the flat fluid top holding release_volume_m3 in the release tank, m.
double fluid_elevation_m(const FlumeScene& flume);
// Volume held in the release tank below a flat fluid top at `elevation_m`, m^3.
double release_volume_m3(const FlumeScene& flume, double elevation_m);

// Rectangular tank with a fluid column released at t = 0 (dam break). Frame: origin at the
// corner where the upstream wall, the floor and the side wall y = 0 meet; x along the tank's
// length (downstream), y across, z up (right-handed). The column stands against the upstream
// wall, centred across the tank; the optional still layer covers the rest of the floor.
struct TankScene {
  double tank_length_m = 0.0;
  double tank_width_m = 0.0;
  double tank_height_m = 0.0;
  double column_length_m = 0.0;  // along x from the upstream wall
  double column_width_m = 0.0;   // along y
  double column_height_m = 0.0;
  double still_depth_m = 0.0;  // layer of the same material at rest on the rest of the floor
};

// The sides of a terrain scene's clip window, as the site file names them.
enum class WindowSide { west, east, south, north };
inline constexpr std::array<std::string_view, 4> kWindowSideNames = {"west", "east", "south",
                                                                     "north"};

// A design hydrograph (docs/terrain.md): discharge against time, linear between the points and
// zero outside them. A triangular one is given by its peak discharge, volume and time to peak:
// (0, 0), (t_p, Q_p), (2 V / Q_p, 0).
struct Hydrograph {
  std::vector<std::array<double, 2>> points;  // (t s, Q m^3/s), t strictly increasing
  bool triangular = false;                    // made from peak, volume and time to peak
  double peak_m3_s = 0.0, volume_m3 = 0.0, time_to_peak_s = 0.0;  // as given (triangular)
};

// Where debris enters a terrain scene: a vertical section standing on the line between two map
// points, the debris crossing it towards the lower ground with the hydrograph's discharge
// (docs/terrain.md, the velocity rule).
struct Inflow {
  std::array<double, 2> from_m{0, 0}, to_m{0, 0};  // ends of the section line, map coordinates
  double max_velocity_m_s = 5.0;                   // V0 of the velocity rule
  Hydrograph hydrograph;
};

// The ground from a digital elevation model (docs/terrain.md). Coordinates are the model's own,
// in metres (raster.hpp converts feet): piers, windows and sections are given in them; the
// scene's frame is shifted so that its origin is the window's south-west corner at z = 0.
struct TerrainScene {
  std::string elevation_model;                 // as the site file gives it
  std::filesystem::path elevation_model_path;  // the file read
  std::shared_ptr<const terrain::Raster> raster;
  terrain::Window window;
  std::vector<WindowSide> walls;  // sides closed by a vertical wall
  double wall_height_m = 3.0;     // above the highest ground along each walled side
  std::optional<Inflow> inflow;
  // Debris at rest at t = 0 over every part of the pond's area (the window unless given) whose
  // ground is below this level.
  std::optional<double> pond_elevation_m;
  std::optional<terrain::Window> pond_area;
  // The direction the flow approaches the piers along, counter-clockwise from +x (east); unset =
  // the inflow's direction.
  std::optional<double> approach_direction_deg;
};

// A pier standing on the platform or tank floor. Its footprint is centred at (x_m, y_m) in the
// scene's frame; the long axis makes orientation_deg with +x (counter-clockwise seen from above).
// A cylinder has width_m = length_m = its diameter; a round-ended pier is a rectangle with
// semicircular ends of diameter width_m, length_m measured over the ends.
struct Pier {
  PierShape shape = PierShape::cylinder;
  double width_m = 0.30;   // across the long axis
  double length_m = 0.30;  // along the long axis, >= width_m
  double height_m = 0.6;
  double x_m = 0.54;
  double y_m = 0.0;
  double orientation_deg = 0.0;
};

// Bridge data used only by the assessment; absent values are not assessed.
struct Bridge {
  std::optional<double> deck_clearance_m;    // clear height from the bed to the deck soffit
  std::optional<double> opening_width_m;     // clear width of the opening under the bridge
  std::optional<double> foundation_depth_m;  // founding level below the bed
  std::optional<double> design_boulder_diameter_m;
};

// Partial factors on the loads, used only by the assessment (docs/site-format.md, `design`): the
// design load is the factor times the characteristic load. Absent, every factor is 1.0 and the
// reports state the loads as characteristic.
struct Design {
  bool given = false;                         // the site file has a design section
  double load_factor = 1.0;                   // every load kind without a factor of its own
  std::optional<double> dynamic_load_factor;  // peak loads, peak base shear and moment
  std::optional<double> static_load_factor;   // static loads of the deposit at rest
  double dynamic_factor() const { return dynamic_load_factor.value_or(load_factor); }
  double static_factor() const { return static_load_factor.value_or(load_factor); }
};

struct Simulation {
  Preset preset = Preset::standard;
  double dx_m = kPresetSpacing_m[static_cast<int>(Preset::standard)];  // particle spacing
  bool dx_from_preset = true;       // false when the site file set dx_m
  double duration_s = 10.0;         // simulated time
  double output_interval_s = 0.05;  // between snapshots
  Kernel kernel = kPresets[static_cast<int>(Preset::standard)].kernel;
  double h_over_dx = kPresets[static_cast<int>(Preset::standard)].h_over_dx;
  // From the preset (not a site key): steps between Shepard density re-initialisations.
  int shepard_interval = kPresets[static_cast<int>(Preset::standard)].shepard_interval;
  TurbulenceClosure turbulence_closure = TurbulenceClosure::automatic;
  // Monaghan (1992) alpha in [0, 1]; unset = the scene's choice (docs/scenes.md), 0 = off.
  std::optional<double> artificial_viscosity_alpha;
};

// Where the keys read from a site file stand in it (1-based line and column), for a stage
// after reading that finds a value it cannot use (KeyError, site_error.hpp).
struct KeyPosition {
  int line = 0, column = 0;  // 0: unknown
};
class KeyPositions {
 public:
  void add(std::string path, KeyPosition at) { positions_[std::move(path)] = at; }
  // The key's position, else its nearest enclosing key's ("scene" for "scene.inflow.x1_m").
  KeyPosition find(std::string path) const;

 private:
  std::map<std::string, KeyPosition, std::less<>> positions_;
};

struct Site {
  std::string name;
  std::string notes;
  material::DebrisInput debris;
  std::variant<FlumeScene, TankScene, TerrainScene> scene;
  std::vector<Pier> piers;
  Bridge bridge;
  Design design;
  Simulation simulation;
  KeyPositions key_positions;

  SceneType scene_type() const { return static_cast<SceneType>(scene.index()); }
};

// How a file without a `piers` section reads. A site file must name its piers (`piers: []` for
// none): without the section it is rejected. The copy `site.yaml` of a run directory that an
// earlier pierflow wrote may lack it; that pierflow read it as the study's pier in a flume and
// none in a tank, and `earlier_default` reads it so again (to assess or resume such a run).
enum class AbsentPiers { rejected, earlier_default };

// Reads and checks a site file; throws SiteError (site_error.hpp) listing every problem found.
// A terrain scene's elevation model is read too: a relative path from the site file's
// directory, or, when `elevation_model_dir` is given (a run directory's copy), by its file name
// from that directory.
Site load_site(const std::filesystem::path& file, AbsentPiers absent = AbsentPiers::rejected,
               const std::filesystem::path& elevation_model_dir = {});
// The same for text already in memory; `file_name` is used in the diagnostics and its directory
// to find a relative elevation model.
Site parse_site(std::string_view yaml_text, std::string_view file_name,
                AbsentPiers absent = AbsentPiers::rejected,
                const std::filesystem::path& elevation_model_dir = {});

}  // namespace pierflow::site
