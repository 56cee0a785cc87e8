#include "plan.hpp"

#include <cmath>
#include <numbers>

#include <fmt/format.h>

namespace pierflow::app {

std::size_t solver_bytes_per_particle(const sph::ParticleStore& P) {
  std::size_t bytes = 0;
  auto add = [&](const auto& v) {
    if (!v.empty()) bytes += sizeof(v[0]);
  };
  P.for_each_persistent(add);
  P.for_each_derived(add);
  return bytes + 2 * sizeof(std::uint32_t) + sizeof(double) + sizeof(float);
}

std::string scheme_key(const sph::SolverSettings& s) {
  const sph::EffectSet e = sph::EffectSet::from(s);
  std::string key;
  for (const sph::EffectName& n : sph::kEffectNames) {
    if (!(e.*n.flag)) continue;
    if (!key.empty()) key += '+';
    key += n.key;
  }
  if (key.empty()) key = "inviscid";
  return fmt::format("{}, {}, h/dx {:g}", key, sph::to_string(s.kernel), s.h_over_dx);
}

RunPlan plan_run(const scene::Scene& scene, const sph::Solver& solver, double duration_s,
                 const std::optional<ThroughputModel>& model) {
  RunPlan plan;
  plan.dx_m = scene.settings.dx_m;
  plan.fluid = scene.particles.count(sph::Kind::fluid);
  plan.boundary = scene.particles.count(sph::Kind::boundary);
  // The grids' cells and the neighbour lists reach the kernel's support plus the Verlet skin.
  // The half lists hold about half the lattice points of that sphere per fluid particle (each
  // fluid pair once, every boundary neighbour), 4 bytes each; the pair passes add 6 doubles per
  // fluid particle (the strain rate of the rates pass; docs/performance.md).
  const double reach = sph::support_over_h(scene.settings.kernel) * solver.smoothing_length() *
                       (1.0 + scene.settings.neighbour_skin);
  const sph::CellGrid grid(scene.settings.domain, reach);
  const double entries = 0.5 * 4.0 / 3.0 * std::numbers::pi * std::pow(reach / plan.dx_m, 3);
  const double per_fluid = sizeof(std::uint32_t) * entries + 6 * sizeof(double);
  plan.memory_bytes = solver_bytes_per_particle(solver.particles()) * scene.particles.size() +
                      kSolverBytesPerCell * grid.cell_count() +
                      static_cast<std::size_t>(per_fluid * plan.fluid);
  plan.dt_estimate_s = solver.dt_estimate();
  plan.duration_s = duration_s;
  plan.steps = std::ceil(kMeanStepFactor * duration_s / plan.dt_estimate_s);
  if (model) plan.wall_time_s = plan.steps * model->step_s(plan.fluid, plan.boundary);
  plan.scheme = scheme_key(solver.settings());
  return plan;
}

}  // namespace pierflow::app
