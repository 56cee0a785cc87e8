#pragma once
// The JSON sections of parameters.json and summary.json (docs/running.md).
#include <nlohmann/json.hpp>
#include <span>
#include <vector>

#include "pierflow/material/material.hpp"
#include "pierflow/probe/pier_sampler.hpp"
#include "pierflow/scene/scene.hpp"
#include "pierflow/site/site.hpp"
#include "pierflow/sph/settings.hpp"
#include "pierflow/sph/solver.hpp"

namespace pierflow::driver {

// Class, unit weight, resolved values with their sources, extrapolation and warnings.
nlohmann::json material_json(const material::DebrisInput& input,
                             const material::ResolvedMaterial& material);
// Every solver setting, SI units in the key names.
nlohmann::json settings_json(const sph::SolverSettings& settings);
// The site's simulation section after the command-line overrides.
nlohmann::json simulation_json(const site::Simulation& simulation);
// Particle counts, groups, piers, the deposit box and the speeds the scene assumed.
nlohmann::json scene_json(const scene::Scene& scene);
// [{name, on, reason}, ...]
nlohmann::json effects_json(const std::vector<scene::EffectDecision>& effects);
// Per pier of the series: label, approach direction, base point, face width and the height
// bands of the face-pressure profile (parameters.json `probes.piers`)...
nlohmann::json pier_layouts_json(std::span<const probe::PierLoadLayout> layouts);
// ... and the particles on the pier and on its impact face (summary.json `outputs.series.piers`).
nlohmann::json pier_loads_json(const probe::PierSampler& sampler);
// Wall-clock seconds per solver pass and in total.
nlohmann::json pass_times_json(const sph::PassTimes& times);

}  // namespace pierflow::driver
