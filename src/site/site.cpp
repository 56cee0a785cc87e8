// Loading a site file: YAML syntax, then every section key by key, then the checks that combine
// several keys (sections.hpp). Nothing is written anywhere.
#include "pierflow/site/site.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <numbers>
#include <optional>
#include <sstream>
#include <vector>

#include <fmt/format.h>

#include "key_path.hpp"
#include "pierflow/site/site_error.hpp"
#include "reader.hpp"
#include "sections.hpp"

namespace pierflow::site {
namespace {

double tan_deg(double angle_deg) {
  return std::tan(angle_deg * std::numbers::pi / 180.0);
}

std::string join_lines(const std::vector<Diagnostic>& diagnostics) {
  std::string out;
  for (const Diagnostic& d : diagnostics) {
    if (!out.empty()) out += '\n';
    out += to_string(d);
  }
  return out;
}

// The first tab in the leading white space of lines up to `last_line` (0-based), if any:
// yaml-cpp reports such a tab only vaguely, at a later position.
std::optional<YAML::Mark> indenting_tab(std::string_view text, int last_line) {
  int line = 0;
  std::size_t start = 0;
  while (start <= text.size() && line <= last_line) {
    const std::size_t end = std::min(text.find('\n', start), text.size());
    const std::string_view row = text.substr(start, end - start);
    const std::size_t indent = row.find_first_not_of(" \t");
    const std::size_t tab = row.find('\t');
    if (tab != std::string_view::npos && (indent == std::string_view::npos || tab < indent)) {
      YAML::Mark mark;
      mark.line = line;
      mark.column = static_cast<int>(tab);
      return mark;
    }
    start = end + 1;
    ++line;
  }
  return std::nullopt;
}

}  // namespace

std::string_view to_string(SceneType type) {
  return kSceneTypeNames[static_cast<int>(type)];
}
std::string_view to_string(PierShape shape) {
  return kPierShapeNames[static_cast<int>(shape)];
}
std::string_view to_string(Preset preset) {
  return kPresetNames[static_cast<int>(preset)];
}
std::string_view to_string(Kernel kernel) {
  return kKernelNames[static_cast<int>(kernel)];
}
std::string_view to_string(TurbulenceClosure closure) {
  return kTurbulenceClosureNames[static_cast<int>(closure)];
}

std::string to_string(const Diagnostic& d) {
  std::string out = d.file;
  if (d.line > 0) out += fmt::format(":{}:{}", d.line, d.column);
  out += ": ";
  if (!d.path.empty()) out += d.path + ": ";
  return out + d.message;
}

SiteError::SiteError(std::vector<Diagnostic> diagnostics)
    : std::runtime_error(join_lines(diagnostics)), diagnostics_(std::move(diagnostics)) {}

KeyError::KeyError(std::string path, std::string message)
    : std::invalid_argument(path + ": " + message),
      path_(std::move(path)),
      message_(std::move(message)) {}

KeyPosition KeyPositions::find(std::string path) const {
  const KeyPosition* at = detail::find_enclosing(positions_, std::move(path));
  return at ? *at : KeyPosition{};
}

double gate_floor_elevation_m(const FlumeScene& flume) {
  return flume.trough_length_m * tan_deg(flume.trough_slope_deg);
}

// The release tank floor rises from z0 at the gate to z1 at the upstream wall over the tank's
// horizontal length L; a flat fluid top at z first fills a wedge against the gate, then, once it
// reaches the upstream wall, a trapezoid. Volumes are width x the area of that side section.
double release_volume_m3(const FlumeScene& flume, double elevation_m) {
  const double slope = tan_deg(flume.trough_slope_deg);
  const double length = flume.release_tank_length_m;
  const double z0 = gate_floor_elevation_m(flume);
  const double z1 = z0 + length * slope;
  if (elevation_m <= z0) return 0.0;
  if (elevation_m >= z1) return flume.trough_width_m * length * (elevation_m - 0.5 * (z0 + z1));
  return flume.trough_width_m * (elevation_m - z0) * (elevation_m - z0) / (2.0 * slope);
}

double fluid_elevation_m(const FlumeScene& flume) {
  const double slope = tan_deg(flume.trough_slope_deg);
  const double length = flume.release_tank_length_m;
  const double width = flume.trough_width_m;
  const double z0 = gate_floor_elevation_m(flume);
  const double wedge_m3 = 0.5 * width * length * length * slope;
  if (flume.release_volume_m3 < wedge_m3) {
    return z0 + std::sqrt(2.0 * flume.release_volume_m3 * slope / width);
  }
  return z0 + 0.5 * length * slope + flume.release_volume_m3 / (width * length);
}

namespace {

// Where a second YAML document starts: a `---` line after content, or content after a `...`
// line (YAML 1.2 §9.2: both markers stand at the start of a line). yaml-cpp's YAML::Load reads
// the first document only, and its LoadAll does not end on some malformed inputs (a lone `,`),
// so the markers are looked for in the text.
std::optional<YAML::Mark> second_document(std::string_view text) {
  auto marker = [](std::string_view line, std::string_view m) {
    return line.starts_with(m) && (line.size() == 3 || line[3] == ' ' || line[3] == '\t');
  };
  auto is_content = [](std::string_view line) {
    const std::size_t first = line.find_first_not_of(" \t");
    return first != std::string_view::npos && line[first] != '#' && line[0] != '%';
  };
  auto at = [](int line) {
    YAML::Mark mark;
    mark.line = line;
    return mark;
  };
  bool content = false, ended = false;
  int number = 0;
  for (std::size_t start = 0; start < text.size(); ++number) {
    std::size_t end = text.find('\n', start);
    if (end == std::string_view::npos) end = text.size();
    std::string_view line = text.substr(start, end - start);
    if (line.ends_with('\r')) line.remove_suffix(1);
    start = end + 1;
    if (marker(line, "---")) {
      if (content || ended) return at(number);
      content = is_content(line.substr(3));  // `--- {site: ...}` starts with content
    } else if (marker(line, "...")) {
      ended = content || ended;
    } else if (is_content(line)) {
      if (ended) return at(number);
      content = true;
    }
  }
  return std::nullopt;
}

}  // namespace

Site parse_site(std::string_view yaml_text, std::string_view file_name, AbsentPiers absent,
                const std::filesystem::path& elevation_model_dir) {
  detail::Diagnostics diagnostics{std::string(file_name)};
  YAML::Node root;
  try {
    root = YAML::Load(std::string(yaml_text));
  } catch (const YAML::ParserException& e) {
    if (const std::optional<YAML::Mark> tab = indenting_tab(yaml_text, e.mark.line)) {
      diagnostics.error(*tab, "",
                        "YAML syntax error: a tab in the indentation (YAML indents "
                        "with spaces only)");
    } else {
      diagnostics.error(e.mark, "", "YAML syntax error: " + e.msg);
    }
    throw SiteError(diagnostics.take());
  }
  // One site a file: a second document would otherwise be dropped unread.
  if (const std::optional<YAML::Mark> second = second_document(yaml_text)) {
    diagnostics.error(*second, "",
                      "a second YAML document starts here: a site file holds one (its sections "
                      "under one mapping, with no `---` between them)");
    throw SiteError(diagnostics.take());
  }
  if (!root.IsMap()) {
    diagnostics.error(YAML::Mark(), "",
                      root.IsNull()
                          ? std::string("the file holds no site; a site file is a "
                                        "mapping with the sections site, debris, scene, piers")
                          : fmt::format("a site file is a mapping of sections (site, "
                                        "debris, scene, ...), found {}",
                                        detail::describe(root)));
    throw SiteError(diagnostics.take());
  }
  const detail::ModelLookup lookup{std::filesystem::path(file_name).parent_path(),
                                   elevation_model_dir};
  Site site = detail::read_site(root, diagnostics, absent, lookup);
  if (!diagnostics.empty()) throw SiteError(diagnostics.take());
  site.key_positions = diagnostics.positions();
  return site;
}

Site load_site(const std::filesystem::path& file, AbsentPiers absent,
               const std::filesystem::path& elevation_model_dir) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(file, ec)) {
    throw SiteError({{file.string(), 0, 0, "",
                      std::filesystem::exists(file, ec) ? "not a regular file" : "no such file"}});
  }
  std::ifstream in(file, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  if (!in) throw SiteError({{file.string(), 0, 0, "", "cannot read the file"}});
  return parse_site(text.str(), file.string(), absent, elevation_model_dir);
}

}  // namespace pierflow::site
