#include "pierflow/study/plan.hpp"

#include <cmath>
#include <numbers>

#include <fmt/format.h>

#include "pierflow/probe/deposit.hpp"
#include "pierflow/probe/pier_sampler.hpp"
#include "pierflow/probe/snapshot_writer.hpp"
#include "pierflow/report/vtu.hpp"

namespace pierflow::study {

namespace {

std::uintmax_t scaled(std::size_t count, double bytes_each) {
  return static_cast<std::uintmax_t>(std::ceil(static_cast<double>(count) * bytes_each));
}

}  // namespace

std::uintmax_t DiskEstimate::snapshot_bytes() const {
  return report::vtu_file_bytes(probe::SnapshotWriter::snapshot_layout(snapshot_particles));
}
std::uintmax_t DiskEstimate::boundary_bytes() const {
  return boundary_particles == 0
             ? 0
             : report::vtu_file_bytes(probe::SnapshotWriter::boundary_layout(boundary_particles));
}
std::uintmax_t DiskEstimate::series_bytes() const {
  return series_rows == 0 ? 0 : scaled(series_rows * series_columns, kSeriesBytesPerValue);
}
std::uintmax_t DiskEstimate::deposit_bytes() const {
  return snapshots * (kDepositHeaderBytes + scaled(deposit_cells, kDepositBytesPerCell));
}
std::uintmax_t DiskEstimate::other_bytes() const {
  return kRunFilesBytes + snapshots * kIndexBytesPerSnapshot;
}
std::uintmax_t DiskEstimate::total_bytes() const {
  return snapshots * snapshot_bytes() + boundary_bytes() + series_bytes() + deposit_bytes() +
         other_bytes();
}
std::uintmax_t DiskEstimate::checkpoint_bytes() const {
  return static_cast<std::uintmax_t>(particles) * checkpoint_bytes_per_particle;
}

DiskEstimate estimate_disk(const scene::Scene& scene, double duration_s, double output_interval_s,
                           std::size_t checkpoint_bytes_per_particle) {
  DiskEstimate d;
  // Outputs at k x interval for k = 0 .. while k x interval <= duration, and the final state
  // when the last due time falls short of the duration: ceil(duration / interval) + 1 in all.
  const double intervals = duration_s / output_interval_s;
  d.snapshots = static_cast<std::size_t>(std::ceil(intervals * (1.0 - 1e-12))) + 1;
  const sph::ParticleSet& P = scene.particles;
  d.particles = P.size();
  for (std::size_t i = 0; i < P.size(); ++i) {
    bool in_snapshots = P.kind[i] != sph::Kind::boundary;
    for (const scene::PierRegion& pier : scene.piers) in_snapshots |= P.group[i] == pier.group;
    (in_snapshots ? d.snapshot_particles : d.boundary_particles) += 1;
  }
  // an inflow's reserve is in the snapshots once it has entered
  if (scene.settings.inlet.enabled())
    d.snapshot_particles += scene.settings.inlet.reserve_count(scene.settings.dx_m);
  if (!scene.piers.empty()) {
    // a sample per millisecond from t = 0 to the last step's start, which is before the duration
    d.series_rows = static_cast<std::size_t>(std::floor(duration_s * probe::kSampleRate_Hz)) + 1;
    d.series_columns = probe::series_columns(probe::pier_load_layouts(scene)).size();
  }
  const double dx = scene.settings.dx_m;
  const probe::PlanRegion region =
      probe::PlanRegion::covering({scene.platform_lo_m[0], scene.platform_lo_m[1]},
                                  {scene.platform_hi_m[0], scene.platform_hi_m[1]},
                                  probe::kDepositCellOverDx * dx, scene.floor_z_m - dx);
  d.deposit_cells = region.nx * region.ny;
  d.checkpoint_bytes_per_particle = checkpoint_bytes_per_particle;
  return d;
}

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
                 double output_interval_s, const std::optional<ThroughputModel>& model) {
  RunPlan plan;
  plan.dx_m = scene.settings.dx_m;
  // the most fluid the run holds: an inflow's reserve enters over the hydrograph
  const sph::InletSettings& inlet = scene.settings.inlet;
  plan.fluid = scene.particles.count(sph::Kind::fluid) +
               (inlet.enabled() ? inlet.reserve_count(scene.settings.dx_m) : 0);
  plan.boundary = scene.particles.count(sph::Kind::boundary);
  // The grids' cells and the neighbour lists reach the kernel's support plus the Verlet skin.
  // The half lists hold about half the lattice points of that sphere per fluid particle (each
  // fluid pair once, every boundary neighbour), 4 bytes each; the pair passes add 6 doubles per
  // fluid particle (the strain rate of the rates pass; docs/performance.md), 9 with a yield
  // stress (its yield pressure, the walls' normal stress and the wall viscosity).
  const double reach = sph::support_over_h(scene.settings.kernel) * solver.smoothing_length() *
                       (1.0 + scene.settings.neighbour_skin);
  const sph::CellGrid grid(scene.settings.domain, reach);
  const double entries = 0.5 * 4.0 / 3.0 * std::numbers::pi * std::pow(reach / plan.dx_m, 3);
  const double rate_doubles = sph::EffectSet::from(scene.settings).yield_stress ? 9.0 : 6.0;
  const double per_fluid = sizeof(std::uint32_t) * entries + rate_doubles * sizeof(double);
  plan.memory_bytes = solver_bytes_per_particle(solver.particles()) * solver.particles().size() +
                      kSolverBytesPerCell * grid.cell_count() +
                      static_cast<std::size_t>(per_fluid * plan.fluid);
  plan.dt_estimate_s = solver.dt_estimate();
  plan.duration_s = duration_s;
  plan.steps = std::ceil(kMeanStepFactor * duration_s / plan.dt_estimate_s);
  if (model) plan.wall_time_s = plan.steps * model->step_s(plan.fluid, plan.boundary);
  plan.scheme = scheme_key(solver.settings());
  std::size_t persistent = 0;  // what a checkpoint keeps of each particle
  solver.particles().for_each_persistent([&](const auto& v) { persistent += sizeof(v[0]); });
  plan.disk = estimate_disk(scene, duration_s, output_interval_s, persistent);
  return plan;
}

}  // namespace pierflow::study
