#pragma once
// Terrain scenes of the verification tier: an elevation model written by the test as an ESRI
// ASCII grid into a scratch directory beside its site file, and the scene the site builds.
#include <filesystem>
#include <fstream>
#include <functional>
#include <string>

#include "../unit/esri_grid.hpp"
#include "../unit/report_scratch_dir.hpp"
#include "../unit/terrain_keys.hpp"
#include "pierflow/material/material.hpp"
#include "pierflow/scene/scene.hpp"
#include "pierflow/site/site.hpp"

namespace pierflow::verification {

// The elevation models of the tests (../unit/esri_grid.hpp).
inline void write_grid(const std::filesystem::path& file, int nx, int ny, double cell, double x0,
                       double y0, const std::function<double(double, double)>& f) {
  test::write_esri_grid(file, nx, ny, cell, x0, y0, f);
}

struct TerrainCase {
  site::Site site;
  scene::Scene scene;
};

// Writes `yaml` as site.yaml in `dir` (its elevation model beside it), loads and builds it.
inline TerrainCase build_terrain(const report::test::ScratchDir& dir, const std::string& yaml,
                                 const scene::SceneOptions& options = {}) {
  std::ofstream(dir / "site.yaml") << yaml;
  TerrainCase c{site::load_site(dir / "site.yaml"), {}};
  c.scene = scene::build_scene(c.site, material::resolve_material(c.site.debris), options);
  return c;
}

}  // namespace pierflow::verification
