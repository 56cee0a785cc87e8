#pragma once
// Reading one YAML mapping of a site file against the key table (keys.hpp), collecting every
// problem as a Diagnostic instead of stopping at the first. Internal to the site module.
#include <yaml-cpp/yaml.h>

#include <array>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "pierflow/site/keys.hpp"
#include "pierflow/site/site.hpp"
#include "pierflow/site/site_error.hpp"

namespace pierflow::site::detail {

// Diagnostics of one file, and where each value that was read sits in it.
class Diagnostics {
 public:
  explicit Diagnostics(std::string file) : file_(std::move(file)) {}

  void error(const YAML::Mark& mark, std::string path, std::string message);
  bool empty() const { return list_.empty(); }
  // True when no error so far concerns `path` or a key below it.
  bool clean(std::string_view path) const;
  // The diagnostics, in the order of their position in the file.
  std::vector<Diagnostic> take();

  void remember(const std::string& path, const YAML::Mark& mark) { marks_[path] = mark; }
  bool has_mark(std::string_view path) const { return marks_.find(path) != marks_.end(); }
  // Position of the value read at `path`, else of the nearest enclosing key that was read.
  YAML::Mark mark_of(std::string path) const;
  // Every position remembered, 1-based.
  KeyPositions positions() const;

 private:
  std::string file_;
  std::vector<Diagnostic> list_;
  std::map<std::string, YAML::Mark, std::less<>> marks_;
};

// Keys of one mapping. `section` names its keys in the table ("scene", "piers[]"), `path` in
// messages ("scene", "piers[0]"); `where` is the position reported for a missing key.
class MapReader {
 public:
  MapReader(Diagnostics& diagnostics, const YAML::Node& map, std::string section, std::string path,
            const YAML::Mark& where);

  bool has(std::string_view key) const { return find(key) != nullptr; }
  // The value at `key`, after its kind and range are checked; nothing when the key is absent or
  // its value is wrong (the error is recorded). The required_ forms also report a missing key,
  // naming what needs it when `for_what` is given ("a tank scene").
  std::optional<double> number(std::string_view key);
  std::optional<double> required_number(std::string_view key, std::string_view for_what = {});
  std::optional<std::string> text(std::string_view key);
  std::optional<std::string> required_text(std::string_view key);
  template <class Enum, std::size_t N>
  std::optional<Enum> choice(std::string_view key, const std::array<std::string_view, N>& names);
  template <class Enum, std::size_t N>
  std::optional<Enum> required_choice(std::string_view key,
                                      const std::array<std::string_view, N>& names);
  // The raw value of a section or list key, marked as read.
  std::optional<YAML::Node> node(std::string_view key);
  // Position of `key` itself, or `where` (see the constructor) when it is absent.
  YAML::Mark key_mark(std::string_view key) const;
  // Reports the required `key` as missing, unless a misspelling of it is present (finish()
  // reports that one with the key's name). `hint`, when given, follows the message after "; ".
  void missing(std::string_view key, std::string_view for_what = {}, std::string_view hint = {});

  // Reports every key that was not read: a key of this section that belongs to another scene
  // type or pier shape ("does not apply to `context_label`"), or an unknown one with the nearest
  // valid name. `context` lists the tokens (keys.hpp applies_to) of the keys that apply here.
  void finish(std::string_view context, std::string_view context_label);

  // Path of `key` in messages, such as "piers[0].x_m".
  std::string path_of(std::string_view key) const;

 private:
  struct Entry {
    std::string key;
    YAML::Node key_node;
    YAML::Node value;
    bool read = false;
  };
  Entry* find(std::string_view key);
  const Entry* find(std::string_view key) const;
  const KeySpec& spec(std::string_view key) const;
  // The scalar text of `key`, or nothing with an error recorded when it is not a scalar.
  std::optional<std::string> scalar(Entry& entry, std::string_view expected);
  std::optional<std::string> choice_name(std::string_view key,
                                         const std::vector<std::string_view>& names);

  Diagnostics& diagnostics_;
  std::string section_;
  std::string path_;
  YAML::Mark where_;
  std::vector<Entry> entries_;
};

// The candidate closest to `wrong` (edit distance, ignoring case), when close enough to suggest.
std::optional<std::string> suggest(std::string_view wrong,
                                   const std::vector<std::string_view>& candidates);

// Position to report for a value: its own, or its key's when it has none (an empty value).
YAML::Mark value_mark(const YAML::Node& key, const YAML::Node& value);

// "a mapping", "a list", "the number `3`", ... for messages about a wrong kind of value.
std::string describe(const YAML::Node& node);

template <class Enum, std::size_t N>
std::optional<Enum> MapReader::choice(std::string_view key,
                                      const std::array<std::string_view, N>& names) {
  const std::optional<std::string> name =
      choice_name(key, std::vector<std::string_view>(names.begin(), names.end()));
  if (!name) return std::nullopt;
  for (std::size_t i = 0; i < N; ++i) {
    if (names[i] == *name) return static_cast<Enum>(i);
  }
  return std::nullopt;
}

template <class Enum, std::size_t N>
std::optional<Enum> MapReader::required_choice(std::string_view key,
                                               const std::array<std::string_view, N>& names) {
  if (!has(key)) {
    missing(key);
    return std::nullopt;
  }
  return choice<Enum>(key, names);
}

}  // namespace pierflow::site::detail
