// The plan model (pierflow/study/plan.hpp) and its throughput calibration (calibration.hpp): the
// fit, the store's round trip, the store's location, a real (tiny) calibration and a plan of a
// scene.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <numbers>

#include "pierflow/probe/snapshot_writer.hpp"
#include "pierflow/report/atomic_file.hpp"
#include "pierflow/report/vtu.hpp"
#include "pierflow/site/site.hpp"
#include "pierflow/study/calibration.hpp"
#include "pierflow/study/plan.hpp"
#include "report_scratch_dir.hpp"

using namespace pierflow;
using namespace pierflow::study;
namespace fs = std::filesystem;

namespace {

// A sample whose processor time follows the model exactly.
CalibrationSample exact(std::size_t fluid, std::size_t boundary, double a_f, double a_b,
                        int threads) {
  CalibrationSample s;
  s.scene = "synthetic";
  s.fluid = fluid;
  s.boundary = boundary;
  s.steps = 100;
  s.cpu_s = threads * 100.0 * (a_f * fluid + a_b * boundary);
  s.wall_s = s.cpu_s / threads;
  return s;
}

Calibration calibration(const std::string& cpu, int threads, const std::string& scheme,
                        double a_f) {
  Calibration c;
  c.machine = {cpu, threads, "build 1"};
  c.scheme = scheme;
  c.model = {a_f, 0.25 * a_f};
  c.samples = {exact(1000, 2000, a_f, 0.25 * a_f, threads)};
  c.measured_utc = "2026-12-13T04:00:00Z";
  return c;
}

material::ResolvedMaterial tank_material() {
  material::DebrisInput in;
  in.debris_class = material::DebrisClass::viscous;
  in.unit_weight_kN_m3 = 18.7371;
  return material::resolve_material(in);
}

}  // namespace

TEST(ThroughputFit, RecoversBothCostsFromExactSamples) {
  const std::vector<CalibrationSample> samples{exact(8000, 9000, 3e-6, 2e-7, 2),
                                               exact(8000, 38000, 3e-6, 2e-7, 2),
                                               exact(24000, 18000, 3e-6, 2e-7, 2)};
  const ThroughputModel m = fit_throughput(samples, 2);
  EXPECT_NEAR(m.fluid_s, 3e-6, 1e-15);
  EXPECT_NEAR(m.boundary_s, 2e-7, 1e-15);
  EXPECT_NEAR(m.step_s(1000, 10000), 1000 * 3e-6 + 10000 * 2e-7, 1e-15);
}

TEST(ThroughputFit, ThreadCountDividesTheProcessorTime) {
  const std::vector<CalibrationSample> samples{exact(8000, 9000, 3e-6, 2e-7, 4),
                                               exact(24000, 18000, 3e-6, 2e-7, 4)};
  EXPECT_NEAR(fit_throughput(samples, 4).fluid_s, 3e-6, 1e-15);
  EXPECT_NEAR(fit_throughput(samples, 2).fluid_s, 6e-6, 1e-15);
}

TEST(ThroughputFit, NegativeBoundaryCostFallsBackToFluidOnly) {
  // More boundary, less time: the boundary term is noise and is dropped.
  std::vector<CalibrationSample> samples{exact(8000, 9000, 3e-6, 0, 1),
                                         exact(8000, 38000, 3e-6, 0, 1)};
  samples[1].cpu_s *= 0.9;
  const ThroughputModel m = fit_throughput(samples, 1);
  EXPECT_EQ(m.boundary_s, 0.0);
  const double t0 = samples[0].cpu_s / 100, t1 = samples[1].cpu_s / 100;
  EXPECT_NEAR(m.fluid_s, (8000 * t0 + 8000 * t1) / (2.0 * 8000 * 8000), 1e-15);
}

// A boundary-only scene slowed by other work on the machine measures a floor above what the
// fitted scenes took per particle: held there, a_b would leave a_f negative. The fit stands
// without the floor instead of refusing to calibrate.
TEST(ThroughputFit, AFloorThatLeavesNoFluidCostIsNotApplied) {
  std::vector<CalibrationSample> samples{exact(8000, 9792, 3e-6, 0, 1),
                                         exact(8000, 37952, 3e-6, 0, 1),
                                         exact(24000, 18112, 3e-6, 0, 1)};
  samples[1].cpu_s *= 0.98;
  const ThroughputModel unconstrained = fit_throughput(samples, 1);
  CalibrationSample slowed = exact(320, 37952, 0.0, 1e-5, 1);  // 1e-5 s a boundary particle
  slowed.boundary_only = true;
  samples.push_back(slowed);
  const ThroughputModel m = fit_throughput(samples, 1);
  EXPECT_EQ(m.boundary_s, unconstrained.boundary_s);
  EXPECT_EQ(m.fluid_s, unconstrained.fluid_s);
  EXPECT_GT(m.fluid_s, 0.0);
}

// Scenes dominated by their fluid, whose boundary is nearly all dry: the unconstrained fit
// gives a_b = 0 (the wide tank took no longer than the narrow one, as measured), which would make
// a flume of mostly boundary look cheaper than it is. The boundary-only scene (next to no fluid)
// measures what a boundary particle-step costs at least, and the fit holds a_b there, refitting
// a_f with it.
TEST(ThroughputFit, BoundaryCostIsHeldAtTheFloorTheBoundaryOnlySceneMeasures) {
  std::vector<CalibrationSample> samples{exact(8000, 9792, 3e-6, 0, 1),
                                         exact(8000, 37952, 3e-6, 0, 1),
                                         exact(24000, 18112, 3e-6, 0, 1)};
  samples[1].cpu_s *= 0.98;  // the wide tank a little faster
  const ThroughputModel unconstrained = fit_throughput(samples, 1);
  EXPECT_EQ(unconstrained.boundary_s, 0.0);
  // 0.3 ms per step for 37952 boundary particles and 320 fluid ones: about 8e-9 s each
  CalibrationSample boundary_only = exact(320, 37952, 0.0, 8e-9, 1);
  boundary_only.boundary_only = true;
  samples.push_back(boundary_only);
  EXPECT_DOUBLE_EQ(boundary_cost_floor_s(samples, 1), 8e-9);
  const ThroughputModel m = fit_throughput(samples, 1);
  EXPECT_DOUBLE_EQ(m.boundary_s, 8e-9);
  // a_f is the least-squares one with a_b held there (the boundary-only sample not in the fit)
  double ft = 0, ff = 0, fb = 0;
  for (std::size_t k = 0; k < 3; ++k) {
    const double f = static_cast<double>(samples[k].fluid);
    ft += f * samples[k].cpu_s / 100.0, ff += f * f, fb += f * samples[k].boundary;
  }
  EXPECT_NEAR(m.fluid_s, (ft - m.boundary_s * fb) / ff, 1e-18);
  EXPECT_LT(m.fluid_s, unconstrained.fluid_s);
  // The floor is what the boundary-only scene took, per boundary particle, at any thread count.
  EXPECT_DOUBLE_EQ(boundary_cost_floor_s(std::vector{exact(320, 37952, 0.0, 8e-9, 4)}, 4), 0.0);
  std::vector<CalibrationSample> four{exact(320, 37952, 0.0, 8e-9, 4)};
  four[0].boundary_only = true;
  EXPECT_DOUBLE_EQ(boundary_cost_floor_s(four, 4), 8e-9);
  // A fit above the floor is kept as it is.
  std::vector<CalibrationSample> clear{exact(8000, 9000, 3e-6, 2e-7, 1),
                                       exact(8000, 38000, 3e-6, 2e-7, 1),
                                       exact(24000, 18000, 3e-6, 2e-7, 1), boundary_only};
  EXPECT_NEAR(fit_throughput(clear, 1).boundary_s, 2e-7, 1e-15);
  EXPECT_NEAR(fit_throughput(clear, 1).fluid_s, 3e-6, 1e-15);
  // The boundary-only scene alone is no fit.
  EXPECT_THROW(fit_throughput(std::vector{boundary_only}, 1), std::invalid_argument);
}

TEST(ThroughputFit, RejectsWhatCannotBeFitted) {
  EXPECT_THROW(fit_throughput({}, 1), std::invalid_argument);
  std::vector<CalibrationSample> untimed{exact(8000, 9000, 3e-6, 0, 1)};
  untimed[0].cpu_s = 0.0;
  EXPECT_THROW(fit_throughput(untimed, 1), std::invalid_argument);
  EXPECT_THROW(fit_throughput(std::vector{exact(8000, 9000, 3e-6, 0, 1)}, 0),
               std::invalid_argument);
}

TEST(CalibrationStore, RoundTripAndReplacement) {
  report::test::ScratchDir dir;
  const fs::path store = dir / "cache" / "pierflow" / "throughput.json";
  EXPECT_TRUE(load_calibrations(store).empty());
  const Calibration a = calibration("cpu A", 2, "viscous+repulsion, cubic-spline, h/dx 1.3", 3e-6);
  const Calibration b = calibration("cpu A", 1, "viscous+repulsion, cubic-spline, h/dx 1.3", 5e-6);
  save_calibration(store, a);
  save_calibration(store, b);
  std::vector<Calibration> all = load_calibrations(store);
  ASSERT_EQ(all.size(), 2u);
  const std::optional<Calibration> found = find_calibration(all, a.machine, a.scheme);
  ASSERT_TRUE(found);
  EXPECT_EQ(found->model.fluid_s, 3e-6);
  EXPECT_EQ(found->model.boundary_s, 0.75e-6);
  EXPECT_EQ(found->measured_utc, a.measured_utc);
  ASSERT_EQ(found->samples.size(), 1u);
  EXPECT_EQ(found->samples[0].cpu_s, a.samples[0].cpu_s);
  EXPECT_EQ(found->samples[0].wall_s, a.samples[0].wall_s);
  EXPECT_EQ(found->samples[0].boundary, 2000u);
  EXPECT_FALSE(find_calibration(all, {"cpu B", 2, "build 1"}, a.scheme));
  EXPECT_FALSE(find_calibration(all, a.machine, "viscous+yield+repulsion, cubic-spline, h/dx 1.3"));
  // The same machine and scheme again replaces the entry.
  save_calibration(store, calibration("cpu A", 2, a.scheme, 4e-6));
  all = load_calibrations(store);
  ASSERT_EQ(all.size(), 2u);
  EXPECT_EQ(find_calibration(all, a.machine, a.scheme)->model.fluid_s, 4e-6);
  EXPECT_EQ(find_calibration(all, b.machine, b.scheme)->model.fluid_s, 5e-6);
  // Only the store itself is in the directory: no temporary left.
  std::size_t files = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(store.parent_path())) ++files;
  EXPECT_EQ(files, 1u);
}

TEST(CalibrationStore, ForeignFileIsRejectedWithItsName) {
  report::test::ScratchDir dir;
  const fs::path store = dir / "throughput.json";
  report::write_file_atomic(store, "{\"format\": 1, \"calibrations\": [{\"machine\": 3}]}\n");
  try {
    load_calibrations(store);
    FAIL() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(store.string()), std::string::npos) << e.what();
  }
  report::write_file_atomic(store, "{\"format\": 7, \"calibrations\": []}\n");
  EXPECT_THROW(load_calibrations(store), std::runtime_error);
}

TEST(CalibrationStore, LocationFollowsTheCacheVariables) {
  const char* old_xdg = std::getenv("XDG_CACHE_HOME");
  const std::string saved = old_xdg ? old_xdg : "";
  ::setenv("XDG_CACHE_HOME", "/some/cache", 1);
  EXPECT_EQ(calibration_store_path(), fs::path("/some/cache/pierflow/throughput.json"));
  ::unsetenv("XDG_CACHE_HOME");
  ::setenv("HOME", ::getenv("HOME") ? ::getenv("HOME") : "/home/x", 1);
  EXPECT_EQ(calibration_store_path(),
            fs::path(::getenv("HOME")) / ".cache" / "pierflow" / "throughput.json");
  if (old_xdg) ::setenv("XDG_CACHE_HOME", saved.c_str(), 1);
}

TEST(MachineKey, NamesTheProcessorTheThreadsAndTheBuild) {
  const MachineKey key = this_machine(3);
  EXPECT_EQ(key.threads, 3);
  EXPECT_FALSE(key.cpu.empty());
  EXPECT_NE(key.build.find("pierflow"), std::string::npos);
  EXPECT_EQ(this_machine(3), key);  // stable within one program
}

TEST(Calibrate, TimesThreeScenesOfTheRunsScheme) {
  CalibrationOptions options;
  options.dx_m = 0.05;  // a few hundred particles: the numbers are not a calibration, the path is
  options.warmup_steps = 1;
  options.timed_steps = 6;  // 3 blocks of 2
  site::Simulation numerics;
  const Calibration c = calibrate(this_machine(1), tank_material(), numerics, {}, options, nullptr);
  ASSERT_EQ(c.samples.size(), 4u);
  for (const CalibrationSample& s : c.samples) {
    EXPECT_GT(s.fluid, 0u);
    EXPECT_GT(s.boundary, 0u);
    EXPECT_EQ(s.steps, 2);
    EXPECT_GT(s.wall_s, 0.0);
  }
  EXPECT_EQ(c.samples[0].fluid, c.samples[1].fluid);
  EXPECT_GT(c.samples[1].boundary, 2 * c.samples[0].boundary);
  EXPECT_GT(c.samples[2].fluid, 2 * c.samples[0].fluid);
  // the fourth is the boundary-only scene: the wide tank with next to no fluid, the floor of a_b
  EXPECT_FALSE(c.samples[0].boundary_only || c.samples[1].boundary_only ||
               c.samples[2].boundary_only);
  EXPECT_TRUE(c.samples[3].boundary_only);
  EXPECT_EQ(c.samples[3].boundary, c.samples[1].boundary);
  EXPECT_LT(20 * c.samples[3].fluid, c.samples[1].fluid);
  EXPECT_GT(c.model.boundary_s, 0.0);
  // held at the floor unless the floor would leave no positive fluid cost (timings of a busy
  // machine): then the fluid cost refitted with a_b at the floor is not positive
  const double floor_s = boundary_cost_floor_s(c.samples, 1);
  if (c.model.boundary_s < floor_s) {
    double ff = 0.0, ft = 0.0, fb = 0.0;
    for (const CalibrationSample& s : c.samples) {
      if (s.boundary_only) continue;
      const double f = static_cast<double>(s.fluid), t = s.cpu_s / static_cast<double>(s.steps);
      ff += f * f, ft += f * t, fb += f * static_cast<double>(s.boundary);
    }
    EXPECT_LE(ft - floor_s * fb, 0.0) << "the floor was dropped though it leaves a positive a_f";
  }
  EXPECT_EQ(c.scheme, "viscous+yield+repulsion+implicit-viscosity, cubic-spline, h/dx 1.3");
  EXPECT_GT(c.model.fluid_s, 0.0);
  EXPECT_GE(c.model.boundary_s, 0.0);
  EXPECT_FALSE(c.measured_utc.empty());

  numerics.kernel = site::Kernel::wendland_c2;
  numerics.h_over_dx = 1.5;
  options.timed_steps = 1;
  EXPECT_EQ(calibrate(this_machine(1), tank_material(), numerics, {}, options, nullptr).scheme,
            "viscous+yield+repulsion+implicit-viscosity, wendland-c2, h/dx 1.5");
}

namespace {

// A 0.6 x 0.2 x 0.3 m tank with a 0.2 m cube of fluid at dx = 0.02 m: 1000 fluid particles.
scene::Scene small_tank() {
  site::Site site;
  site.name = "plan";
  site::TankScene tank;
  tank.tank_length_m = 0.6;
  tank.tank_width_m = 0.2;
  tank.tank_height_m = 0.3;
  tank.column_length_m = 0.2;
  tank.column_width_m = 0.2;
  tank.column_height_m = 0.2;
  site.scene = tank;
  site.simulation.dx_m = 0.02;
  return scene::build_scene(site, tank_material());
}

}  // namespace

TEST(Plan, CountsMemoryStepsAndWallTimeOfABuiltScene) {
  const scene::Scene scene = small_tank();
  const sph::Solver solver(scene.settings, scene.particles);
  const ThroughputModel model{4e-6, 1e-7};
  const RunPlan plan = plan_run(scene, solver, 2.0, 0.5, model);
  EXPECT_EQ(plan.fluid, 1000u);  // 10 x 10 x 10
  EXPECT_EQ(plan.boundary, scene.particles.count(sph::Kind::boundary));
  EXPECT_EQ(plan.dt_estimate_s, solver.dt_estimate());
  EXPECT_EQ(plan.steps, std::ceil(kMeanStepFactor * 2.0 / solver.dt_estimate()));
  ASSERT_TRUE(plan.wall_time_s);
  EXPECT_DOUBLE_EQ(*plan.wall_time_s, plan.steps * (4e-6 * 1000 + 1e-7 * plan.boundary));
  // 23 double fields, kind, group, id, two cell-list indices, the sort scratch and the
  // repulsion flag per particle, 16 bytes per grid cell.
  EXPECT_EQ(solver_bytes_per_particle(solver.particles()), 23u * 8 + 1 + 2 + 4 + 8 + 8 + 4);
  // and per fluid particle 4 bytes per half-list entry (half the lattice points within the
  // lists' reach, 2 h (1 + skin)) and, with the yield stress, 9 doubles of the pair passes'
  // accumulators and the wall viscosity
  const double reach = 2.0 * solver.smoothing_length() * (1.0 + scene.settings.neighbour_skin);
  const sph::CellGrid grid(scene.settings.domain, reach);
  const double entries = 2.0 / 3.0 * std::numbers::pi * std::pow(reach / plan.dx_m, 3);
  EXPECT_EQ(plan.memory_bytes, 211u * scene.particles.size() + 16u * grid.cell_count() +
                                   static_cast<std::size_t>((4.0 * entries + 72.0) * 1000.0));
  EXPECT_EQ(plan.scheme, "viscous+yield+repulsion+implicit-viscosity, cubic-spline, h/dx 1.3");
  EXPECT_FALSE(plan_run(scene, solver, 2.0, 0.5, std::nullopt).wall_time_s);
}

// The disk rule (docs/running.md): outputs at 0, 0.5, ..., 2 s, and one more for the final state
// when the duration is not a whole number of intervals; the fluid in every snapshot, the walls
// once; no pier, so no series; the VTU sizes those of the snapshot writer's layouts.
TEST(Plan, CountsTheDiskOfTheRun) {
  const scene::Scene scene = small_tank();
  const sph::Solver solver(scene.settings, scene.particles);
  const DiskEstimate d = plan_run(scene, solver, 2.0, 0.5, std::nullopt).disk;
  EXPECT_EQ(d.snapshots, 5u);
  EXPECT_EQ(plan_run(scene, solver, 2.1, 0.5, std::nullopt).disk.snapshots, 6u);
  EXPECT_EQ(plan_run(scene, solver, 0.3, 0.5, std::nullopt).disk.snapshots, 2u);
  EXPECT_EQ(d.snapshot_particles, 1000u);
  EXPECT_EQ(d.boundary_particles, scene.particles.count(sph::Kind::boundary));
  EXPECT_EQ(d.series_rows, 0u);
  EXPECT_EQ(d.series_bytes(), 0u);
  EXPECT_EQ(d.snapshot_bytes(),
            report::vtu_file_bytes(probe::SnapshotWriter::snapshot_layout(1000)));
  EXPECT_EQ(d.boundary_bytes(),
            report::vtu_file_bytes(probe::SnapshotWriter::boundary_layout(d.boundary_particles)));
  // two grids of 2 dx cells over the 0.6 x 0.2 m floor at each output
  EXPECT_EQ(d.deposit_cells, 15u * 5u);
  EXPECT_EQ(d.total_bytes(),
            5 * d.snapshot_bytes() + d.boundary_bytes() + d.deposit_bytes() + d.other_bytes());
  // a checkpoint keeps 15 doubles, kind, group and id per particle
  EXPECT_EQ(d.checkpoint_bytes(), scene.particles.size() * (15u * 8 + 1 + 2 + 4));
}
