// Probe stage without a long run: series columns and rows, the 1000 Hz sampling cadence on a
// small solver, deposit maps of hand-placed particles, and the snapshot files of one output.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <limits>
#include <optional>

#include "pierflow/probe/deposit.hpp"
#include "pierflow/probe/pier_sampler.hpp"
#include "pierflow/probe/snapshot_writer.hpp"
#include "pierflow/report/atomic_file.hpp"
#include "pierflow/report/csv.hpp"
#include "pierflow/report/grid.hpp"
#include "pierflow/report/vtu_read.hpp"
#include "pierflow/rundir/layout.hpp"
#include "report_scratch_dir.hpp"

using namespace pierflow;
using report::test::ScratchDir;

namespace {

// A 5 x 5 x 5 block of still fluid on a floor (group 1), beside a small block standing for a
// pier (group 2); fixed step of 0.4 ms.
struct SmallCase {
  sph::SolverSettings settings;
  sph::ParticleSet particles;
};

SmallCase small_case() {
  SmallCase c;
  const double dx = 0.02;
  c.settings.dx_m = dx;
  c.settings.c0_m_s = 10.0;
  c.settings.fixed_dt_s = 4e-4;
  c.settings.domain.lo = {-0.1, -0.1, -0.1};
  c.settings.domain.hi = {0.3, 0.2, 0.2};
  for (int k = 0; k < 5; ++k)
    for (int j = 0; j < 5; ++j)
      for (int i = 0; i < 5; ++i)
        c.particles.add_fluid((i + 0.5) * dx, (j + 0.5) * dx, (k + 0.5) * dx, 1000.0);
  for (int l = 0; l < 2; ++l)
    for (int j = -2; j < 8; ++j)
      for (int i = -2; i < 12; ++i)
        c.particles.add_boundary((i + 0.5) * dx, (j + 0.5) * dx, -(l + 0.5) * dx, 1, 1000.0, 0, 0,
                                 1, (l + 0.5) * dx);
  for (int k = 0; k < 5; ++k)
    for (int j = 0; j < 5; ++j)
      for (int i = 6; i < 8; ++i)
        c.particles.add_boundary((i + 0.5) * dx, (j + 0.5) * dx, (k + 0.5) * dx, 2, 1000.0, -1, 0,
                                 0, (i - 5.5) * dx);
  return c;
}

// The block (x 0.12-0.16 m, y 0-0.1 m, 0.1 m high) as a rectangular pier, long axis across the
// flow along +x.
probe::ProbedPier block_pier() {
  scene::PierRegion region;
  region.group = 2;
  region.pier.shape = site::PierShape::rectangle;
  region.pier.width_m = 0.04;
  region.pier.length_m = 0.1;
  region.pier.height_m = 0.1;
  region.pier.x_m = 0.14;
  region.pier.y_m = 0.05;
  region.pier.orientation_deg = 90.0;
  region.base_z_m = 0.0;
  region.top_z_m = 0.1;
  return {region.group, region.pier, probe::pier_load_layout(region, {1.0, 0.0}, 0.02)};
}

// A layout with `bands` height bands.
probe::PierLoadLayout layout_with(std::size_t bands) {
  probe::PierLoadLayout L;
  for (std::size_t k = 0; k <= bands; ++k) L.band_edges_z_m.push_back(0.04 * k);
  return L;
}

}  // namespace

TEST(Series, ColumnsBareForOnePierPrefixedForSeveral) {
  const std::vector<probe::PierLoadLayout> single{layout_with(3)};
  const std::vector<std::string> one = probe::series_columns(single);
  ASSERT_EQ(one.size(), 1u + 7u + 10u + 3u);
  EXPECT_EQ(one[0], "t_s");
  EXPECT_EQ(one[1], "Fx_N");  // the columns of format 1 first, as they were
  EXPECT_EQ(one[7], "v_impact_m_s");
  EXPECT_EQ(one[8], "face_Fx_N");
  EXPECT_EQ(one[11], "face_F_N");
  EXPECT_EQ(one[12], "face_M_N_m");
  EXPECT_EQ(one[13], "face_zR_m");
  EXPECT_EQ(one[14], "F_N");
  EXPECT_EQ(one[15], "shear_N");
  EXPECT_EQ(one[16], "M_N_m");
  EXPECT_EQ(one[17], "zR_m");
  EXPECT_EQ(one[18], "face_p1_Pa");
  EXPECT_EQ(one[20], "face_p3_Pa");
  const std::vector<probe::PierLoadLayout> pair{layout_with(1), layout_with(2)};
  const std::vector<std::string> two = probe::series_columns(pair);
  ASSERT_EQ(two.size(), 1u + 18u + 19u);
  EXPECT_EQ(two[1], "pier1_Fx_N");
  EXPECT_EQ(two[18], "pier1_face_p1_Pa");
  EXPECT_EQ(two[19], "pier2_Fx_N");
  EXPECT_EQ(two[25], "pier2_v_impact_m_s");
  EXPECT_EQ(two[37], "pier2_face_p2_Pa");
}

TEST(Series, RowHasNanVelocityAndHeightsWithoutFluid) {
  sph::BoundaryProbe wet;
  wet.force_N = {10.0, -2.0, 1.0};
  wet.velocity_m_s = {3.0, 0.0, 4.0};
  wet.fluid_weight = 0.5;
  const sph::BoundaryProbe dry;
  const std::vector<sph::BoundaryProbe> probes{wet, dry};
  probe::PierLoads wet_loads;
  wet_loads.face_N = {12.0, -1.0, 0.5};
  wet_loads.face_streamwise_N = 12.0;
  wet_loads.face_moment_N_m = 3.0;
  wet_loads.net_N = wet.force_N;
  wet_loads.streamwise_N = 10.0;
  wet_loads.base_shear_N = std::hypot(10.0, 2.0);
  wet_loads.moment_N_m = 2.0;
  wet_loads.band_pressure_Pa = {100.0, 50.0};
  probe::PierLoads dry_loads;
  dry_loads.band_pressure_Pa = {0.0};
  const std::vector<probe::PierLoads> loads{wet_loads, dry_loads};
  const std::vector<double> row = probe::series_row(0.25, probes, loads);
  ASSERT_EQ(row.size(), 1u + 19u + 18u);
  EXPECT_EQ(row[0], 0.25);
  EXPECT_EQ(row[1], 10.0);
  EXPECT_EQ(row[4], 3.0);
  EXPECT_EQ(row[7], 5.0);  // |(3, 0, 4)|
  EXPECT_EQ(row[8], 12.0);
  EXPECT_EQ(row[11], 12.0);
  EXPECT_EQ(row[12], 3.0);
  EXPECT_EQ(row[13], 0.25);  // 3 N m / 12 N
  EXPECT_EQ(row[14], 10.0);
  EXPECT_EQ(row[15], std::hypot(10.0, 2.0));
  EXPECT_EQ(row[16], 2.0);
  EXPECT_EQ(row[17], 0.2);  // 2 N m / 10 N
  EXPECT_EQ(row[18], 100.0);
  EXPECT_EQ(row[19], 50.0);
  EXPECT_EQ(row[20], 0.0);  // the dry pier's force
  for (int k = 23; k < 27; ++k) EXPECT_TRUE(std::isnan(row[k])) << k;
  EXPECT_TRUE(std::isnan(row[32])) << "face resultant height without a face force";
  EXPECT_TRUE(std::isnan(row[36])) << "resultant height without a streamwise force";
  EXPECT_THROW(probe::series_row(0.25, probes, std::vector<probe::PierLoads>{wet_loads}),
               std::invalid_argument);
}

TEST(PierSampler, SamplesTheFirstStepAtOrAfterEveryMillisecond) {
  ScratchDir dir;
  const SmallCase c = small_case();
  sph::Solver solver(c.settings, c.particles);
  const std::vector<std::string> comments{"test series"};
  probe::PierSampler sampler(solver, {block_pier()}, dir / "series.csv", comments);
  std::vector<double> step_starts;
  while (solver.time() < 0.02) {
    step_starts.push_back(solver.time());
    sampler.before_step();
    solver.step();
    sampler.after_step();
  }
  sampler.commit();
  const report::CsvSeries series = report::read_csv_series(dir / "series.csv");
  ASSERT_EQ(series.names, probe::series_columns(std::vector{block_pier().layout}));
  ASSERT_EQ(series.comments.size(), 1u);
  const auto t = series.column("t_s");
  // Due times 0, 1, ..., 20 ms: the last one is due only when the run has reached it.
  ASSERT_GE(t.size(), 20u);
  for (std::size_t k = 0; k < t.size(); ++k) {
    const double due = static_cast<double>(k) * 1e-3;
    EXPECT_GE(t[k], due) << k;
    // The sample is the first step start at or after the due time.
    std::size_t first = 0;
    while (step_starts[first] < due) ++first;
    EXPECT_EQ(t[k], step_starts[first]) << k;
  }
  EXPECT_EQ(sampler.samples(), t.size());
  // Still fluid next to the block: the velocity is defined, the block is pushed along +x.
  EXPECT_FALSE(std::isnan(series.column("v_impact_m_s")[0]));
  EXPECT_GT(series.column("Fx_N").back(), 0.0);
  // The still fluid stands against the block's upstream face (x = 0.12 m): that face carries the
  // push, the net force on the block is the face's and the part on its other particles.
  EXPECT_GT(series.column("face_F_N").back(), 0.0);
  EXPECT_EQ(series.column("F_N").back(), series.column("Fx_N").back());
  EXPECT_EQ(sampler.reducers().at(0).particles(), 50u);
  EXPECT_EQ(sampler.reducers().at(0).face_particles(), 25u);
}

TEST(PierSampler, SkipsDueTimesALongStepJumpsOver) {
  ScratchDir dir;
  SmallCase c = small_case();
  c.settings.fixed_dt_s = 2.5e-3;
  sph::Solver solver(c.settings, c.particles);
  probe::PierSampler sampler(solver, {block_pier()}, dir / "series.csv");
  for (int k = 0; k < 4; ++k) {
    sampler.before_step();
    solver.step();
    EXPECT_TRUE(sampler.after_step());
  }
  EXPECT_EQ(sampler.samples(), 4u);
}

TEST(Deposit, CountsFluidColumnsAsEquivalentThickness) {
  sph::ParticleStore P;
  const double dx = 0.1;
  auto add = [&](double x, double y, double z, sph::Kind kind) {
    P.x.push_back(x), P.y.push_back(y), P.z.push_back(z), P.kind.push_back(kind);
  };
  add(0.05, 0.05, 0.05, sph::Kind::fluid);     // cell (0, 0)
  add(0.15, 0.15, 0.15, sph::Kind::fluid);     // cell (0, 0), a second layer
  add(0.35, 0.05, 0.05, sph::Kind::fluid);     // cell (1, 0)
  add(0.35, 0.05, -0.5, sph::Kind::fluid);     // below z_min: not counted
  add(0.05, 0.05, 0.05, sph::Kind::boundary);  // not fluid
  add(-0.01, 0.05, 0.05, sph::Kind::fluid);    // outside the region
  add(0.5, 0.45, 0.05, sph::Kind::fluid);      // cell (2, 1), the solid cell
  probe::PlanRegion region = probe::PlanRegion::covering({0.0, 0.0}, {0.55, 0.4}, 0.2, -0.05);
  ASSERT_EQ(region.nx, 3u);
  ASSERT_EQ(region.ny, 2u);
  region.solid.assign(6, 0);
  region.solid[1 * 3 + 2] = 1;
  const probe::DepositMaps maps = probe::deposit_maps(P, region, dx, 1.5);
  const double per_particle = dx * dx * dx / (0.2 * 0.2);
  EXPECT_DOUBLE_EQ(maps.thickness.at(0, 0), 2 * per_particle);
  EXPECT_DOUBLE_EQ(maps.thickness.at(1, 0), per_particle);
  EXPECT_EQ(maps.thickness.at(2, 0), 0.0);
  EXPECT_TRUE(std::isnan(maps.thickness.at(2, 1)));
  EXPECT_EQ(maps.occupancy.at(0, 0), 1.0);
  EXPECT_EQ(maps.occupancy.at(1, 0), 1.0);
  EXPECT_EQ(maps.occupancy.at(0, 1), 0.0);
  EXPECT_TRUE(std::isnan(maps.occupancy.at(2, 1)));
  EXPECT_EQ(maps.thickness.quantity, "deposit_thickness_m");
  EXPECT_EQ(maps.occupancy.quantity, "occupancy");
}

TEST(Deposit, RegionIgnoresRoundingSliver) {
  const probe::PlanRegion region = probe::PlanRegion::covering({0.0, -1.5}, {3.0, 1.5}, 0.1, 0.0);
  EXPECT_EQ(region.nx, 30u);
  EXPECT_EQ(region.ny, 30u);
  EXPECT_THROW(probe::PlanRegion::covering({0.0, 0.0}, {0.0, 1.0}, 0.1, 0.0),
               std::invalid_argument);
}

TEST(SnapshotWriter, WritesSnapshotAndMapsPerInterval) {
  ScratchDir dir;
  const SmallCase c = small_case();
  sph::Solver solver(c.settings, c.particles);
  probe::SnapshotWriter writer(dir.path(), 2e-3,
                               probe::PlanRegion::covering({0.0, 0.0}, {0.2, 0.1}, 0.04, -0.02),
                               solver, {2});
  EXPECT_TRUE(std::filesystem::exists(dir / "snapshots.pvd"));
  EXPECT_TRUE(std::isnan(writer.last_time_s()));
  ASSERT_TRUE(writer.due(solver.time()));
  writer.write(solver);
  EXPECT_FALSE(writer.due(solver.time()));
  while (!writer.due(solver.time())) solver.step();
  EXPECT_GE(solver.time(), 2e-3);
  writer.write(solver);
  ASSERT_EQ(writer.count(), 2u);
  EXPECT_EQ(writer.last_time_s(), solver.time());
  for (std::size_t k = 0; k < 2; ++k) {
    EXPECT_TRUE(std::filesystem::exists(dir.path() / rundir::snapshot_file(k)));
    const report::PlanGrid deposit = report::read_plan_grid(dir.path() / rundir::deposit_file(k));
    EXPECT_EQ(deposit.nx, 5u);
    EXPECT_EQ(deposit.ny, 3u);
    // 125 fluid particles in the 5 x 5 plan cells of 0.02 m: the first 0.1 m x 0.1 m hold them.
    double volume_m3 = 0.0;
    for (double v : deposit.values) volume_m3 += v * 0.04 * 0.04;
    EXPECT_NEAR(volume_m3, 125 * 0.02 * 0.02 * 0.02, 1e-12);
    EXPECT_TRUE(std::filesystem::exists(dir.path() / rundir::occupancy_file(k)));
  }
  EXPECT_EQ(rundir::snapshot_file(3), "snapshots/snapshot_00003.vtu");
}

// The floor (group 1) is written once to boundary.vtu; every snapshot holds the fluid and the
// pier block (group 2); the index lists the boundary beside each snapshot as part 1; the sizes
// are those the layouts give; a resumed writer writes the boundary again only when it is gone.
TEST(SnapshotWriter, WritesTheFixedBoundaryOnceAndTheFluidAndPiersPerSnapshot) {
  ScratchDir dir;
  const SmallCase c = small_case();
  sph::Solver solver(c.settings, c.particles);
  const std::size_t floor = 2 * 10 * 14, pier = 5 * 5 * 2, fluid = 125;
  const probe::PlanRegion region = probe::PlanRegion::covering({0.0, 0.0}, {0.2, 0.1}, 0.04, -0.02);
  std::optional<probe::SnapshotWriter> writer;
  writer.emplace(dir.path(), 2e-3, region, solver, std::vector<std::uint16_t>{2});
  EXPECT_EQ(writer->snapshot_particles(), fluid + pier);
  EXPECT_EQ(writer->boundary_particles(), floor);
  const std::filesystem::path boundary = dir.path() / rundir::boundary_file();
  ASSERT_TRUE(std::filesystem::exists(boundary));
  EXPECT_EQ(rundir::boundary_file(), "snapshots/boundary.vtu");
  writer->write(solver);
  while (!writer->due(solver.time())) solver.step();
  writer->write(solver);

  const report::VtuSnapshot walls = report::read_vtu_file(boundary, {"kind", "group", "id"});
  ASSERT_EQ(walls.points, floor);
  EXPECT_FALSE(walls.time_s);  // the same at every time
  for (std::size_t i = 0; i < walls.points; ++i) {
    EXPECT_EQ(walls.point_data.at("kind").values[i], 1.0);
    EXPECT_EQ(walls.point_data.at("group").values[i], 1.0);
    EXPECT_LT(walls.z_m[i], 0.0);
  }
  EXPECT_EQ(std::filesystem::file_size(boundary),
            report::vtu_file_bytes(probe::SnapshotWriter::boundary_layout(floor)));
  for (std::size_t k = 0; k < 2; ++k) {
    const std::filesystem::path file = dir.path() / rundir::snapshot_file(k);
    const report::VtuSnapshot snap = report::read_vtu_file(file, {"kind", "group", "pressure_Pa"});
    ASSERT_EQ(snap.points, fluid + pier);
    std::size_t fluid_seen = 0, pier_seen = 0;
    for (std::size_t i = 0; i < snap.points; ++i) {
      const double kind = snap.point_data.at("kind").values[i];
      fluid_seen += kind == 0.0;
      pier_seen += kind == 1.0 && snap.point_data.at("group").values[i] == 2.0;
    }
    EXPECT_EQ(fluid_seen, fluid);
    EXPECT_EQ(pier_seen, pier);
    EXPECT_EQ(std::filesystem::file_size(file),
              report::vtu_file_bytes(probe::SnapshotWriter::snapshot_layout(fluid + pier)));
  }
  const std::vector<report::PvdFileEntry> index = report::read_pvd_file(dir / "snapshots.pvd");
  ASSERT_EQ(index.size(), 4u);
  for (std::size_t k = 0; k < 2; ++k) {
    EXPECT_EQ(index[2 * k].part, 0);
    EXPECT_EQ(index[2 * k].file, dir.path() / rundir::snapshot_file(k));
    EXPECT_EQ(index[2 * k + 1].part, 1);
    EXPECT_EQ(index[2 * k + 1].time_s, index[2 * k].time_s);
    EXPECT_EQ(index[2 * k + 1].file, boundary);
  }

  // Resumed: a missing boundary file is written again, byte for byte; one that is there is kept.
  const std::string written = report::read_file(boundary);
  const probe::SnapshotWriter::State state = writer->state();
  writer.reset();
  std::filesystem::remove(boundary);
  writer.emplace(dir.path(), 2e-3, region, solver, std::vector<std::uint16_t>{2}, state);
  EXPECT_EQ(report::read_file(boundary), written);
  report::write_file_atomic(boundary, "kept");
  writer.emplace(dir.path(), 2e-3, region, solver, std::vector<std::uint16_t>{2}, state);
  EXPECT_EQ(report::read_file(boundary), "kept");
  EXPECT_EQ(writer->count(), 2u);
  EXPECT_EQ(report::read_pvd_file(dir / "snapshots.pvd").size(), 4u);
}
