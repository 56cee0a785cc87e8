#include "reader.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <stdexcept>

#include <fmt/format.h>

#include "key_path.hpp"

namespace pierflow::site::detail {
namespace {

std::string lower(std::string_view s) {
  std::string out(s);
  std::transform(out.begin(), out.end(), out.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return out;
}

// Levenshtein distance.
std::size_t edit_distance(std::string_view a, std::string_view b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t above = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diagonal = above;
    }
  }
  return row[b.size()];
}

bool plain(const YAML::Node& scalar) {
  const std::string& tag = scalar.Tag();
  return tag == "?" || tag == "tag:yaml.org,2002:float" || tag == "tag:yaml.org,2002:int";
}

// Words of a space-separated list.
std::vector<std::string_view> tokens(std::string_view s) {
  std::vector<std::string_view> out;
  std::size_t start = 0;
  while (start < s.size()) {
    const std::size_t end = std::min(s.find(' ', start), s.size());
    if (end > start) out.push_back(s.substr(start, end - start));
    start = end + 1;
  }
  return out;
}

// True when `list` (keys.hpp applies_to) shares a token with `context`; an empty `list` matches
// everything.
bool applies(std::string_view list, std::string_view context) {
  if (list.empty()) return true;
  const auto wanted = tokens(context);
  for (std::string_view token : tokens(list)) {
    if (std::find(wanted.begin(), wanted.end(), token) != wanted.end()) return true;
  }
  return false;
}

// "scene.trough_width_m" -> ("scene", "trough_width_m"); "site" -> ("", "site").
std::pair<std::string_view, std::string_view> split_path(std::string_view path) {
  const std::size_t dot = path.rfind('.');
  if (dot == std::string_view::npos) return {{}, path};
  return {path.substr(0, dot), path.substr(dot + 1)};
}

std::string with_unit(double value, std::string_view unit) {
  return unit.empty() ? fmt::format("{}", value) : fmt::format("{} {}", value, unit);
}

}  // namespace

void Diagnostics::error(const YAML::Mark& mark, std::string path, std::string message) {
  const bool known = mark.line >= 0;
  list_.push_back({file_, known ? mark.line + 1 : 1, known ? mark.column + 1 : 1, std::move(path),
                   std::move(message)});
}

std::vector<Diagnostic> Diagnostics::take() {
  std::stable_sort(list_.begin(), list_.end(), [](const Diagnostic& a, const Diagnostic& b) {
    return a.line != b.line ? a.line < b.line : a.column < b.column;
  });
  return std::move(list_);
}

bool Diagnostics::clean(std::string_view path) const {
  return std::none_of(list_.begin(), list_.end(), [&](const Diagnostic& d) {
    if (d.path.size() < path.size() || d.path.compare(0, path.size(), path) != 0) return false;
    return d.path.size() == path.size() || d.path[path.size()] == '.' || d.path[path.size()] == '[';
  });
}

KeyPositions Diagnostics::positions() const {
  KeyPositions out;
  for (const auto& [path, mark] : marks_) {
    if (mark.line >= 0) out.add(path, {mark.line + 1, mark.column + 1});
  }
  return out;
}

YAML::Mark Diagnostics::mark_of(std::string path) const {
  const YAML::Mark* mark = find_enclosing(marks_, std::move(path));
  return mark ? *mark : YAML::Mark();
}

MapReader::MapReader(Diagnostics& diagnostics, const YAML::Node& map, std::string section,
                     std::string path, const YAML::Mark& where)
    : diagnostics_(diagnostics),
      section_(std::move(section)),
      path_(std::move(path)),
      where_(where) {
  if (!path_.empty()) diagnostics_.remember(path_, where_);
  for (const auto& pair : map) {
    const YAML::Node key = pair.first;
    if (!key.IsScalar()) {
      diagnostics_.error(key.Mark(), path_,
                         fmt::format("a key must be a name, found {}", describe(key)));
      continue;
    }
    if (const Entry* first = find(key.Scalar())) {
      diagnostics_.error(key.Mark(), path_of(key.Scalar()),
                         fmt::format("duplicate key `{}` (first given at line {})", key.Scalar(),
                                     first->key_node.Mark().line + 1));
      continue;
    }
    entries_.push_back({key.Scalar(), key, pair.second});
  }
}

MapReader::Entry* MapReader::find(std::string_view key) {
  for (Entry& e : entries_) {
    if (e.key == key) return &e;
  }
  return nullptr;
}

const MapReader::Entry* MapReader::find(std::string_view key) const {
  return const_cast<MapReader*>(this)->find(key);
}

std::string MapReader::path_of(std::string_view key) const {
  return path_.empty() ? std::string(key) : fmt::format("{}.{}", path_, key);
}

const KeySpec& MapReader::spec(std::string_view key) const {
  const std::string full =
      section_.empty() ? std::string(key) : fmt::format("{}.{}", section_, key);
  const KeySpec* s = find_key(full);
  if (s == nullptr) throw std::logic_error("site key missing from the key table: " + full);
  return *s;
}

void MapReader::missing(std::string_view key, std::string_view for_what, std::string_view hint) {
  const KeySpec& s = spec(key);
  // A misspelling of the key is reported by finish() with the key's name; say it once.
  for (const Entry& e : entries_) {
    if (find_key(section_.empty() ? e.key : section_ + "." + e.key) == nullptr &&
        suggest(e.key, {key}) == std::optional<std::string>(key)) {
      return;
    }
  }
  const std::string_view what =
      s.kind == KeyKind::section || s.kind == KeyKind::list ? "section" : "key";
  std::string message = for_what.empty()
                            ? fmt::format("required {} is missing", what)
                            : fmt::format("required {} is missing for {}", what, for_what);
  if (!hint.empty()) message += fmt::format("; {}", hint);
  diagnostics_.error(where_, path_of(key), std::move(message));
}

std::optional<std::string> MapReader::scalar(Entry& entry, std::string_view expected) {
  entry.read = true;
  const std::string path = path_of(entry.key);
  const YAML::Mark mark = value_mark(entry.key_node, entry.value);
  diagnostics_.remember(path, mark);
  if (!entry.value.IsScalar()) {
    diagnostics_.error(mark, path,
                       fmt::format("expected {}, found {}", expected, describe(entry.value)));
    return std::nullopt;
  }
  return entry.value.Scalar();
}

std::optional<double> MapReader::number(std::string_view key) {
  Entry* entry = find(key);
  if (entry == nullptr) return std::nullopt;
  const KeySpec& s = spec(key);
  const std::string expected = s.unit.empty() ? "a number" : fmt::format("a number in {}", s.unit);
  const std::optional<std::string> text = scalar(*entry, expected);
  if (!text) return std::nullopt;
  const std::string path = path_of(key);
  const YAML::Mark mark = value_mark(entry->key_node, entry->value);
  double value = 0.0;
  if (!plain(entry->value) || !YAML::convert<double>::decode(entry->value, value)) {
    diagnostics_.error(mark, path,
                       fmt::format("expected {}, found {}", expected, describe(entry->value)));
    return std::nullopt;
  }
  if (!std::isfinite(value)) {
    diagnostics_.error(mark, path, fmt::format("expected a finite number, found `{}`", *text));
    return std::nullopt;
  }
  const Range& r = s.range;
  std::string problem;
  if (value < r.min || (value == r.min && !r.min_included)) {
    problem = fmt::format("must be {} {}", r.min_included ? "at least" : "greater than",
                          with_unit(r.min, s.unit));
  } else if (value > r.max || (value == r.max && !r.max_included)) {
    problem = fmt::format("must be {} {}", r.max_included ? "at most" : "less than",
                          with_unit(r.max, s.unit));
  }
  if (!problem.empty()) {
    diagnostics_.error(mark, path, fmt::format("{}, got {}", problem, *text));
    return std::nullopt;
  }
  return value;
}

std::optional<double> MapReader::required_number(std::string_view key, std::string_view for_what) {
  if (!has(key)) {
    missing(key, for_what);
    return std::nullopt;
  }
  return number(key);
}

std::optional<std::string> MapReader::text(std::string_view key) {
  Entry* entry = find(key);
  if (entry == nullptr) return std::nullopt;
  return scalar(*entry, "text");
}

std::optional<std::string> MapReader::required_text(std::string_view key) {
  if (!has(key)) {
    missing(key);
    return std::nullopt;
  }
  return text(key);
}

std::optional<std::string> MapReader::choice_name(std::string_view key,
                                                  const std::vector<std::string_view>& names) {
  Entry* entry = find(key);
  if (entry == nullptr) return std::nullopt;
  const std::string allowed = fmt::format("{}", fmt::join(names, ", "));
  const std::optional<std::string> name = scalar(*entry, fmt::format("one of {}", allowed));
  if (!name) return std::nullopt;
  if (std::find(names.begin(), names.end(), *name) != names.end()) return name;
  const std::optional<std::string> near = suggest(*name, names);
  diagnostics_.error(value_mark(entry->key_node, entry->value), path_of(key),
                     fmt::format("unknown value `{}`{}; allowed: {}", *name,
                                 near ? fmt::format(" (did you mean `{}`?)", *near) : "", allowed));
  return std::nullopt;
}

YAML::Mark MapReader::key_mark(std::string_view key) const {
  const Entry* entry = find(key);
  return entry != nullptr ? entry->key_node.Mark() : where_;
}

std::optional<YAML::Node> MapReader::node(std::string_view key) {
  Entry* entry = find(key);
  if (entry == nullptr) return std::nullopt;
  entry->read = true;
  diagnostics_.remember(path_of(key), value_mark(entry->key_node, entry->value));
  return entry->value;
}

void MapReader::finish(std::string_view context, std::string_view context_label) {
  std::vector<std::string_view> here;  // names of the keys of this section that apply
  for (const KeySpec& k : site_keys()) {
    const auto [parent, name] = split_path(k.path);
    if (parent == section_ && applies(k.applies_to, context)) here.push_back(name);
  }
  for (const Entry& e : entries_) {
    if (e.read) continue;
    const std::string full = section_.empty() ? e.key : fmt::format("{}.{}", section_, e.key);
    const std::string path = path_of(e.key);
    // A key of the table, given in this section under its own name (a key spelt like a path,
    // `piers[].y_m:` at the top level, is no key of any section).
    const KeySpec* k = find_key(full);
    if (k != nullptr && split_path(k->path).second == e.key) {
      // A key of this section that was not read: it belongs to another scene type or shape, or
      // an error already reported kept it from being read.
      if (!applies(k->applies_to, context)) {
        diagnostics_.error(e.key_node.Mark(), path,
                           fmt::format("`{}` does not apply to {} (only to: {})", e.key,
                                       context_label, fmt::join(tokens(k->applies_to), ", ")));
      } else if (diagnostics_.clean(path_)) {
        throw std::logic_error("site key in the key table but never read: " + full);
      }
      continue;
    }
    const std::string_view what = section_.empty() ? "section" : "key";
    std::string message = fmt::format("unknown {} `{}`", what, e.key);
    if (const std::optional<std::string> near = suggest(e.key, here)) {
      message += fmt::format(" (did you mean `{}`?)", *near);
    } else {
      std::string elsewhere;
      for (const KeySpec& k : site_keys()) {
        const auto [parent, name] = split_path(k.path);
        if (name == e.key && !parent.empty()) elsewhere = std::string(parent);
      }
      if (!elsewhere.empty()) {
        if (elsewhere.ends_with("[]")) elsewhere.resize(elsewhere.size() - 2);
        message += fmt::format(" here; it belongs under `{}`", elsewhere);
      } else {
        message += fmt::format("; valid {}s here: {}", what, fmt::join(here, ", "));
      }
    }
    diagnostics_.error(e.key_node.Mark(), path, std::move(message));
  }
}

std::optional<std::string> suggest(std::string_view wrong,
                                   const std::vector<std::string_view>& candidates) {
  const std::string w = lower(wrong);
  std::optional<std::string> best;
  std::size_t best_distance = 0;
  for (std::string_view c : candidates) {
    const std::string lc = lower(c);
    // A name given without its unit suffix ("diameter" for "diameter_m") is a near miss too.
    const bool unit_left_out =
        lc.size() > w.size() && lc.compare(0, w.size(), w) == 0 && lc[w.size()] == '_';
    const std::size_t d = unit_left_out ? 1 : edit_distance(w, lc);
    if (!best || d < best_distance) {
      best = std::string(c);
      best_distance = d;
    }
  }
  if (best && best_distance <= std::max<std::size_t>(2, w.size() / 3)) return best;
  return std::nullopt;
}

YAML::Mark value_mark(const YAML::Node& key, const YAML::Node& value) {
  return value.IsNull() || value.Mark().line < 0 ? key.Mark() : value.Mark();
}

std::string describe(const YAML::Node& node) {
  switch (node.Type()) {
    case YAML::NodeType::Map:
      return "a mapping";
    case YAML::NodeType::Sequence:
      return "a list";
    case YAML::NodeType::Scalar:
      return plain(node) ? fmt::format("`{}`", node.Scalar())
                         : fmt::format("the quoted text \"{}\"", node.Scalar());
    case YAML::NodeType::Null:
    case YAML::NodeType::Undefined:
      break;
  }
  return "no value";
}

}  // namespace pierflow::site::detail
