#pragma once
// The sections of a site file and the checks across keys. Internal to the site module.
#include <yaml-cpp/yaml.h>

#include "pierflow/site/site.hpp"
#include "reader.hpp"

namespace pierflow::site::detail {

// Reads every section of the mapping `root` key by key, then runs check_site(). Problems go to
// `diagnostics`; the Site returned is meaningful only when there are none.
Site read_site(const YAML::Node& root, Diagnostics& diagnostics, AbsentPiers absent);

// Checks that combine several keys (pier on the platform, piers apart, resolution against the
// geometry, particle count). Each runs only when the keys it combines were valid one by one.
void check_site(const Site& site, Diagnostics& diagnostics);

}  // namespace pierflow::site::detail
