// Reading each section of a site file (docs/site-format.md). Defaults come from the member
// initialisers of site.hpp; ranges from the key table (keys.cpp) through MapReader.
#include <algorithm>
#include <span>

#include <fmt/format.h>

#include "sections.hpp"

namespace pierflow::site::detail {
namespace {

// Every name as one space-separated context (reader.hpp MapReader::finish).
std::string every_name(std::span<const std::string_view> names) {
  return fmt::format("{}", fmt::join(names, " "));
}

// The mapping at `key` of `parent`, or nothing (with an error when it is required or is not a
// mapping). An empty value reads as an empty mapping.
std::optional<MapReader> open_section(MapReader& parent, Diagnostics& diagnostics,
                                      std::string_view key, bool required) {
  const std::optional<YAML::Node> node = parent.node(key);
  if (!node) {
    if (required) parent.missing(key);
    return std::nullopt;
  }
  const YAML::Mark where = parent.key_mark(key);
  if (node->IsNull()) {
    return MapReader(diagnostics, YAML::Node(YAML::NodeType::Map), std::string(key),
                     std::string(key), where);
  }
  if (!node->IsMap()) {
    diagnostics.error(node->Mark(), std::string(key),
                      fmt::format("expected a mapping of keys, found {}", describe(*node)));
    return std::nullopt;
  }
  return MapReader(diagnostics, *node, std::string(key), std::string(key), where);
}

void read_site_info(MapReader& r, Site& site, Diagnostics& diagnostics) {
  if (const auto name = r.required_text("name")) {
    // The name makes the run directory <name>-<resolution> (docs/running.md): one directory
    // name, inside the output directory.
    const bool unsafe = std::any_of(name->begin(), name->end(), [](char c) {
      return c == '/' || c == '\\' || static_cast<unsigned char>(c) < 0x20 || c == 0x7f;
    });
    if (name->empty()) {
      diagnostics.error(diagnostics.mark_of(r.path_of("name")), r.path_of("name"),
                        "must not be empty");
    } else if (unsafe || name->front() == '.') {
      diagnostics.error(diagnostics.mark_of(r.path_of("name")), r.path_of("name"),
                        fmt::format("'{}' cannot name a run directory: use no '/', '\\' or "
                                    "control characters, and do not start it with '.'",
                                    *name));
    }
    site.name = *name;
  }
  site.notes = r.text("notes").value_or("");
  r.finish("", "");
}

void read_debris(MapReader& r, Site& site) {
  material::DebrisInput& d = site.debris;
  d.debris_class = r.required_choice<material::DebrisClass>("class", material::kDebrisClassNames)
                       .value_or(d.debris_class);
  d.unit_weight_kN_m3 = r.required_number("unit_weight_kN_m3").value_or(0.0);
  d.density_kg_m3 = r.number("density_kg_m3");
  d.viscosity_Pa_s = r.number("viscosity_Pa_s");
  d.friction = r.number("friction");
  d.cohesion_Pa = r.number("cohesion_Pa");
  d.pore_pressure_ratio = r.number("pore_pressure_ratio");
  d.mapping = r.choice<material::RheologyMapping>("mapping", material::kRheologyMappingNames)
                  .value_or(d.mapping);
  const std::string_view mapping = material::to_string(d.mapping);
  if (d.mapping == material::RheologyMapping::obrien_julien) {
    d.sediment = r.required_choice<std::size_t>("sediment", material::kSedimentNames)
                     .value_or(d.sediment);
    d.solids_density_kg_m3 = r.number("solids_density_kg_m3").value_or(d.solids_density_kg_m3);
    d.concentration = r.number("concentration");
  }
  r.finish(mapping, fmt::format("the {} mapping", mapping));
}

FlumeScene read_flume(MapReader& r, Diagnostics& diagnostics) {
  FlumeScene f;
  auto set = [&r](std::string_view key, double& value) { value = r.number(key).value_or(value); };
  set("platform_length_m", f.platform_length_m);
  set("platform_width_m", f.platform_width_m);
  set("platform_wall_height_m", f.platform_wall_height_m);
  set("trough_width_m", f.trough_width_m);
  set("trough_length_m", f.trough_length_m);
  set("trough_slope_deg", f.trough_slope_deg);
  set("trough_wall_height_m", f.trough_wall_height_m);
  set("release_tank_length_m", f.release_tank_length_m);
  const std::optional<double> volume = r.number("release_volume_m3");
  const std::optional<double> elevation = r.number("fluid_elevation_m");
  const std::string elevation_path = r.path_of("fluid_elevation_m");
  if (r.has("release_volume_m3") && r.has("fluid_elevation_m")) {
    diagnostics.error(diagnostics.mark_of(elevation_path), elevation_path,
                      "give either release_volume_m3 or fluid_elevation_m, not both");
  } else if (volume) {
    f.release_volume_m3 = *volume;
  } else if (elevation && diagnostics.clean("scene")) {
    const double gate_m = gate_floor_elevation_m(f);
    if (*elevation <= gate_m) {
      diagnostics.error(diagnostics.mark_of(elevation_path), elevation_path,
                        fmt::format("the fluid top at z = {} m is not above the trough bed at the "
                                    "gate (z = {:.4g} m), so the release tank would be empty",
                                    *elevation, gate_m));
    } else {
      f.release_volume_m3 = release_volume_m3(f, *elevation);
      f.release_given = ReleaseGiven::elevation;
    }
  }
  return f;
}

TankScene read_tank(MapReader& r, Diagnostics& diagnostics) {
  const std::string_view needs = "a tank scene";
  TankScene t;
  const auto length = r.required_number("tank_length_m", needs);
  const auto width = r.required_number("tank_width_m", needs);
  const auto height = r.required_number("tank_height_m", needs);
  const auto column_length = r.required_number("column_length_m", needs);
  const auto column_width = r.number("column_width_m");
  const auto column_height = r.required_number("column_height_m", needs);
  t.tank_length_m = length.value_or(0.0);
  t.tank_width_m = width.value_or(0.0);
  t.tank_height_m = height.value_or(0.0);
  t.column_length_m = column_length.value_or(0.0);
  t.column_width_m = column_width.value_or(t.tank_width_m);
  t.column_height_m = column_height.value_or(0.0);
  t.still_depth_m = r.number("still_depth_m").value_or(t.still_depth_m);
  // Each bound needs both of its keys valid.
  auto bound = [&](std::string_view key, bool ok, double value, bool strict, double limit,
                   std::string_view limit_key) {
    if (!ok || !diagnostics.clean(r.path_of(key)) || !diagnostics.clean(r.path_of(limit_key))) {
      return;
    }
    if (strict ? value < limit : value <= limit) return;
    const std::string path = r.path_of(key);
    diagnostics.error(diagnostics.mark_of(path), path,
                      fmt::format("must be {} {} ({} m), got {} m",
                                  strict ? "less than" : "at most", limit_key, limit, value));
  };
  bound("column_length_m", column_length && length, t.column_length_m, true, t.tank_length_m,
        "tank_length_m");
  bound("column_width_m", column_width && width, t.column_width_m, false, t.tank_width_m,
        "tank_width_m");
  bound("column_height_m", column_height && height, t.column_height_m, false, t.tank_height_m,
        "tank_height_m");
  bound("still_depth_m", r.has("still_depth_m") && column_height, t.still_depth_m, true,
        t.column_height_m, "column_height_m");
  return t;
}

// Reads the scene; returns its type when that is known.
std::optional<SceneType> read_scene(MapReader& r, Site& site, Diagnostics& diagnostics) {
  const std::optional<SceneType> type = r.required_choice<SceneType>("type", kSceneTypeNames);
  if (!type) {
    // Without a type no key can be read; only names outside both scene types are reported.
    r.finish(every_name(kSceneTypeNames), "");
    return std::nullopt;
  }
  if (*type == SceneType::flume) {
    site.scene = read_flume(r, diagnostics);
    r.finish("flume", "a flume scene");
  } else {
    site.scene = read_tank(r, diagnostics);
    r.finish("tank", "a tank scene");
  }
  return type;
}

Pier read_pier(MapReader& r, Diagnostics& diagnostics, std::optional<SceneType> scene_type,
               const Site& site) {
  Pier p;
  const std::optional<PierShape> shape = r.choice<PierShape>("shape", kPierShapeNames);
  const bool shape_known = shape || !r.has("shape");
  if (shape) p.shape = *shape;
  const std::string label = fmt::format("a {} pier", to_string(p.shape));
  if (shape_known && p.shape == PierShape::cylinder) {
    if (const auto d = r.number("diameter_m")) p.width_m = p.length_m = *d;
  } else if (shape_known) {
    const auto width = r.required_number("width_m", label);
    const auto length = r.required_number("length_m", label);
    if (width && length && *length < *width) {
      const std::string path = r.path_of("length_m");
      diagnostics.error(diagnostics.mark_of(path), path,
                        fmt::format("must be at least width_m ({} m), got {} m; turn the pier "
                                    "with orientation_deg instead",
                                    *width, *length));
    }
    p.width_m = width.value_or(p.width_m);
    p.length_m = length.value_or(p.length_m);
    p.orientation_deg = r.number("orientation_deg").value_or(p.orientation_deg);
  }
  const bool tank = scene_type == SceneType::tank;
  const double tank_height_m = tank ? std::get<TankScene>(site.scene).tank_height_m : 0.0;
  p.height_m =
      r.number("height_m").value_or(tank && tank_height_m > 0.0 ? tank_height_m : p.height_m);
  if (tank) {
    p.x_m = r.required_number("x_m", "a pier in a tank scene").value_or(p.x_m);
    p.y_m = r.required_number("y_m", "a pier in a tank scene").value_or(p.y_m);
  } else {
    p.x_m = r.number("x_m").value_or(p.x_m);
    p.y_m = r.number("y_m").value_or(p.y_m);
  }
  r.finish(shape_known ? std::string(to_string(p.shape)) : every_name(kPierShapeNames), label);
  return p;
}

void read_piers(MapReader& root, Diagnostics& diagnostics, std::optional<SceneType> scene_type,
                AbsentPiers absent, Site& site) {
  const std::optional<YAML::Node> list = root.node("piers");
  if (!list) {
    if (absent == AbsentPiers::earlier_default) {
      // a run directory's copy read as the pierflow that wrote it read it (site.hpp)
      if (scene_type != SceneType::tank) site.piers = {Pier{}};
      return;
    }
    // A site names its piers: an absent list is an omission, not the study's pier.
    root.missing("piers", {},
                 "list the site's piers (docs/site-format.md), or write `piers: []` for a scene "
                 "without one");
    return;
  }
  if (list->IsNull()) return;
  if (!list->IsSequence()) {
    diagnostics.error(list->Mark(), "piers",
                      fmt::format("expected a list of piers, found {}", describe(*list)));
    return;
  }
  for (std::size_t i = 0; i < list->size(); ++i) {
    const YAML::Node item = (*list)[i];
    const std::string path = fmt::format("piers[{}]", i);
    if (!item.IsMap()) {
      diagnostics.error(item.Mark(), path,
                        fmt::format("expected a mapping of pier keys, found {}", describe(item)));
      continue;
    }
    MapReader r(diagnostics, item, "piers[]", path, item.Mark());
    site.piers.push_back(read_pier(r, diagnostics, scene_type, site));
  }
}

void read_bridge(MapReader& r, Site& site) {
  Bridge& b = site.bridge;
  b.deck_clearance_m = r.number("deck_clearance_m");
  b.opening_width_m = r.number("opening_width_m");
  b.foundation_depth_m = r.number("foundation_depth_m");
  b.design_boulder_diameter_m = r.number("design_boulder_diameter_m");
  r.finish("", "");
}

void read_design(MapReader& r, Site& site) {
  Design& d = site.design;
  d.given = true;
  d.load_factor = r.number("load_factor").value_or(d.load_factor);
  d.dynamic_load_factor = r.number("dynamic_load_factor");
  d.static_load_factor = r.number("static_load_factor");
  r.finish("", "");
}

void read_simulation(MapReader& r, Site& site, Diagnostics& diagnostics) {
  Simulation& s = site.simulation;
  s.preset = r.choice<Preset>("preset", kPresetNames).value_or(s.preset);
  const PresetSettings& preset = kPresets[static_cast<std::size_t>(s.preset)];
  s.dx_m = preset.dx_m;
  s.shepard_interval = preset.shepard_interval;
  if (const auto dx = r.number("dx_m")) {
    s.dx_m = *dx;
    s.dx_from_preset = false;
  }
  const auto duration = r.number("duration_s");
  const auto interval = r.number("output_interval_s");
  s.duration_s = duration.value_or(s.duration_s);
  s.output_interval_s = interval.value_or(s.output_interval_s);
  if (s.output_interval_s > s.duration_s && (duration || interval) &&
      diagnostics.clean(r.path_of("duration_s")) &&
      diagnostics.clean(r.path_of("output_interval_s"))) {
    const std::string path = r.path_of("output_interval_s");
    diagnostics.error(diagnostics.mark_of(path), path,
                      fmt::format("must be at most duration_s ({} s), got {} s{}", s.duration_s,
                                  s.output_interval_s, interval ? "" : " (the default)"));
  }
  s.kernel = r.choice<Kernel>("kernel", kKernelNames).value_or(preset.kernel);
  s.h_over_dx = r.number("h_over_dx").value_or(preset.h_over_dx);
  s.turbulence_closure = r.choice<TurbulenceClosure>("turbulence_closure", kTurbulenceClosureNames)
                             .value_or(s.turbulence_closure);
  s.artificial_viscosity_alpha = r.number("artificial_viscosity_alpha");
  r.finish("", "");
}

}  // namespace

Site read_site(const YAML::Node& root, Diagnostics& diagnostics, AbsentPiers absent) {
  Site site;
  MapReader top(diagnostics, root, "", "", YAML::Mark());
  if (auto r = open_section(top, diagnostics, "site", true)) read_site_info(*r, site, diagnostics);
  if (auto r = open_section(top, diagnostics, "debris", true)) read_debris(*r, site);
  std::optional<SceneType> scene_type;
  if (auto r = open_section(top, diagnostics, "scene", true)) {
    scene_type = read_scene(*r, site, diagnostics);
  }
  read_piers(top, diagnostics, scene_type, absent, site);
  if (auto r = open_section(top, diagnostics, "bridge", false)) read_bridge(*r, site);
  if (auto r = open_section(top, diagnostics, "design", false)) read_design(*r, site);
  if (auto r = open_section(top, diagnostics, "simulation", false)) {
    read_simulation(*r, site, diagnostics);
  }
  top.finish("", "");
  if (scene_type) check_site(site, diagnostics);
  return site;
}

}  // namespace pierflow::site::detail
