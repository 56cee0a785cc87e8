#pragma once
// Looking a key path up with its enclosing keys ("scene.inflow.x1_m", then "scene.inflow", then
// "scene"; "piers[0].x_m", then "piers[0]", then "piers").
#include <string>

namespace pierflow::site::detail {

// The entry of `map` for `path` or, failing that, for its nearest enclosing key; null if none.
template <class Map>
const typename Map::mapped_type* find_enclosing(const Map& map, std::string path) {
  while (!path.empty()) {
    if (const auto it = map.find(path); it != map.end()) return &it->second;
    const std::size_t cut = path.find_last_of(".[");
    path.resize(cut == std::string::npos ? 0 : cut);
  }
  return nullptr;
}

}  // namespace pierflow::site::detail
