// The assessment along each pier's approach direction d: the same synthetic run (a surge that
// loads a cylinder, a deposit with a dry wake behind it, snapshots of the fluid at the impact
// face and of the front) laid along +x, and turned about the pier by 90 and 30 deg with d turned
// with it, gives the same approach depth, wake, run-up, front and reach; a pier the flow does not
// reach is described by its front's distance along d.
//
// Tolerances. What comes from the snapshots (front, run-up, reach) rests on particle positions
// that are turned exactly up to rounding (float64 positions): 1e-9. What comes from the deposit
// grids rests on a plan grid along x and y that the turned scene is drawn on, each cell taking
// the value at its centre: an edge of the wake moves by at most half a cell diagonal (0.71 cell)
// there, and as much again where the wake is read back on the lattice along d; lengths and widths
// are counted in whole cells. The length (from the rear face, which is exact) is then within
// 1.41 + 1 cells of the unturned one and the width (two edges) within 2.83 cells: kGridTolerance
// is 3 cells (the 30 deg case here: 0.36 cell in length, 1 cell in width). The approach depth is
// the mean over the cells whose centre lies in a box 1 D long and D wide upstream of the face;
// the centroid of those centres lies within half a cell of the box's centre along d, so on a
// thickness that rises by kSlope per metre along d the depth is within kSlope x cell of the
// unturned one. Ignoring d at 90 deg samples the ramp 0.3 m further downstream: 0.3 kSlope, six
// times that.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>
#include <span>
#include <string>
#include <vector>

#include "pierflow/assess/assessment.hpp"
#include "pierflow/report/vtu.hpp"
#include "report_scratch_dir.hpp"
#include "series_columns.hpp"

using namespace pierflow;
using namespace pierflow::assess;

namespace {

constexpr double kRate_Hz = 1000.0;
constexpr double kCell = 0.05;                  // deposit-grid cell, m
constexpr double kDx = 0.025;                   // particle spacing, m
constexpr double kRadius = 0.1;                 // the cylinder, m
constexpr double kPierX = 2.0, kPierY = 2.0;    // its centre
constexpr double kWakeLength = 0.6;             // the dry wake behind it, m
constexpr double kWakeHalfWidth = 0.15;         // m
constexpr double kDepth = 0.1, kSlope = 0.02;   // thickness kDepth + kSlope s at s along d, m
constexpr double kRelativeExact = 1e-9;         // what rests on particle positions
constexpr double kGridTolerance = 3.0 * kCell;  // lengths and widths on the grid
const double kNaN = std::numeric_limits<double>::quiet_NaN();

std::array<double, 2> direction(double deg) {
  if (deg == 0.0) return {1.0, 0.0};
  const double a = deg * std::numbers::pi / 180.0;
  return {std::cos(a), std::sin(a)};
}

// The plan position of the point at `s` along d and `n` across it from the pier's centre.
void place(const std::array<double, 2>& d, double s, double n, double& x, double& y) {
  x = kPierX + s * d[0] - n * d[1];
  y = kPierY + s * d[1] + n * d[0];
}

// A plan grid over 0..4 m x 0..4 m of the flow along d: kDepth + kSlope s deep, the pier inside
// (no value), and, when `wake`, a dry wake kWakeLength long and 2 kWakeHalfWidth wide behind it.
report::PlanGrid deposit(const std::array<double, 2>& d, bool wake) {
  report::PlanGrid g;
  g.quantity = "deposit_thickness_m";
  g.x0_m = g.y0_m = 0.0;
  g.cell_m = kCell;
  g.nx = g.ny = 80;
  g.values.assign(g.nx * g.ny, 0.0);
  for (std::size_t j = 0; j < g.ny; ++j) {
    for (std::size_t i = 0; i < g.nx; ++i) {
      const double x = g.cell_centre_x_m(i) - kPierX, y = g.cell_centre_y_m(j) - kPierY;
      const double s = x * d[0] + y * d[1], n = -x * d[1] + y * d[0];
      double& v = g.at(i, j);
      v = kDepth + kSlope * s;
      if (std::hypot(s, n) < kRadius) v = kNaN;
      if (wake && s > kRadius && s < kRadius + kWakeLength && std::abs(n) < kWakeHalfWidth) {
        v = 0.0;
      }
    }
  }
  return g;
}

// A fluid particle at (s, n, z) from the pier's centre, or a boundary particle (kind 1).
struct Particle {
  double s, n, z;
  std::uint8_t kind = 0;
};

void write_snapshot(const std::filesystem::path& file, const std::array<double, 2>& d,
                    const std::vector<Particle>& particles) {
  std::vector<double> x, y, z, rho;
  std::vector<std::uint8_t> kind;
  for (const Particle& p : particles) {
    double px, py;
    place(d, p.s, p.n, px, py);
    x.push_back(px);
    y.push_back(py);
    z.push_back(p.z);
    rho.push_back(1600.0);
    kind.push_back(p.kind);
  }
  report::VtuPoints points;
  points.x_m = x;
  points.y_m = y;
  points.z_m = z;
  points.scalars.push_back({"density_kg_m3", rho, report::FloatPrecision::float64});
  points.integers.push_back({"kind", std::span<const std::uint8_t>(kind)});
  report::write_vtu_file(file, points);
}

// The fluid of a snapshot: a sheet whose front stands at front_s along d, passing beside the
// pier (0.3 m and more across d from its axis, clear of the face band), and, where face_top > 0,
// fluid at the impact face up to face_top and higher fluid in the lee (which is not run-up); a
// boundary particle far ahead of the front.
std::vector<Particle> fluid(double front_s, double face_top) {
  std::vector<Particle> p;
  for (double s = front_s; s > front_s - 0.5; s -= kDx) {
    for (const double n : {-0.45, -0.3, 0.3, 0.45}) p.push_back({s, n, 0.0125});
  }
  if (face_top > 0.0) {
    for (double z = 0.0125; z < face_top; z += kDx) {
      p.push_back({-kRadius - 0.01, 0.0, z});
      p.push_back({-0.1, -0.05, z});
    }
    p.push_back({kRadius + 0.01, 0.01, face_top + 0.2});  // behind the pier
  }
  p.push_back({3.0, 0.0, 0.0, 1});
  return p;
}

// The surge of test_assess_trust.cpp: 70 N on the impact face of a 0.2 m cylinder from 0.5 s,
// 30 N at rest, 2 m/s; the loads as the probes take them along d, so the same for every d. With
// `reached` false no load at all (the flow stays away). Deposits every 0.5 s with a wake from
// 1.5 s; snapshots every 0.5 s of `fronts`.
RunRecord record(double deg, const report::test::ScratchDir& dir, bool reached,
                 const std::vector<double>& fronts) {
  const std::array<double, 2> d = direction(deg);
  RunRecord r;
  r.dir = dir.path();
  r.site_name = "synthetic";
  r.scene_type = "terrain";
  r.complete = true;
  r.debris_class = material::DebrisClass::low_viscous;
  r.density_kg_m3 = 1500.0;
  r.viscosity_Pa_s = 0.1;
  r.unit_weight_kN_m3 = 14.7;
  r.dx_m = kDx;
  r.cell_m = kCell;
  PierFootprint pier;
  pier.label = "pier1";
  pier.shape = site::PierShape::cylinder;
  pier.width_m = pier.length_m = 2.0 * kRadius;
  pier.height_m = 1.0;
  pier.x_m = kPierX;
  pier.y_m = kPierY;
  pier.approach_direction = d;
  r.piers = {pier};
  r.series_format = 2;
  SeriesPierLayout L;
  L.label = "pier1";
  L.approach_direction = d;
  L.base_point_m = {kPierX, kPierY, 0.0};
  L.face_width_m = 2.0 * kRadius;
  L.band_edges_z_m = {0.0, 0.1, 0.2};
  r.series_piers = {L};
  r.columns = test::one_pier_series_columns();
  r.series.assign(r.columns.size(), {});
  for (int i = 0; i < 4000; ++i) {
    const double t = i / kRate_Hz;
    const bool wet = reached && t >= 0.5;
    const double g = wet ? std::exp(-0.5 * std::pow((t - 1.0) / 0.1, 2)) : 0.0;
    const double face = wet ? 30.0 + 40.0 * g : 0.0, face_M = wet ? 3.0 + 6.0 * g : 0.0;
    const double v = !wet ? NAN : t < 1.5 ? 2.0 : 0.0;
    const double zR = wet ? face_M / face : NAN;
    const std::vector<double> row{t,
                                  face * d[0],
                                  face * d[1],
                                  -1.0,
                                  v * d[0],
                                  v * d[1],
                                  0.0,
                                  v,
                                  face * d[0],
                                  face * d[1],
                                  0.0,
                                  face,
                                  face_M,
                                  zR,
                                  face,
                                  face,
                                  face_M,
                                  zR,
                                  1000.0 * face / 30.0,
                                  500.0 * face / 30.0};
    for (std::size_t c = 0; c < row.size(); ++c) r.series[c].push_back(row[c]);
  }
  for (int k = 1; k <= 8; ++k) {
    TimedGrid g;
    g.t_s = k == 8 ? 3.999 : 0.5 * k;
    g.grid = deposit(d, reached && k >= 3);
    r.deposits.push_back(std::move(g));
  }
  for (std::size_t k = 0; k < fronts.size(); ++k) {
    const double t = 0.5 * static_cast<double>(k + 1);
    const double top = reached && t >= 0.5 ? 0.1 + 0.05 * std::min(t, 1.5) : 0.0;
    TimedGrid snap;
    snap.t_s = t;
    snap.file = dir / ("snapshot_" + std::to_string(k) + ".vtu");
    write_snapshot(snap.file, d, fluid(fronts[k], top));
    r.snapshots.push_back(std::move(snap));
  }
  return r;
}

// The front passes the pier at 1 m/s: at -0.6 m from its centre at 0.5 s.
const std::vector<double> kPassingFront = {-0.6, -0.1, 0.4, 0.9, 1.4, 1.4, 1.4};
// A front still advancing at 0.8 m/s, 1.2 m short of the pier's centre at 2.5 s.
const std::vector<double> kAdvancingFront = {-2.8, -2.4, -2.0, -1.6, -1.2};

double front_s_from_pier(const Reach& r, double deg) {
  const std::array<double, 2> d = direction(deg);
  return *r.front_s_m - (kPierX * d[0] + kPierY * d[1]);
}

}  // namespace

TEST(ApproachDirection, ForPlusXTheFrameIsThePlanAndTheFootprintsExtentIsItsBox) {
  PierFootprint p;
  p.shape = site::PierShape::rectangle;
  p.width_m = 0.2;
  p.length_m = 0.6;
  p.x_m = 1.3;
  p.y_m = -0.7;
  p.orientation_deg = 20.0;
  const StreamFrame f = stream_frame(p);
  EXPECT_EQ(f.s(1.234, -5.6), 1.234);
  EXPECT_EQ(f.n(1.234, -5.6), -5.6);
  std::vector<double> x, y;
  outline(p, x, y);
  const StreamBox b = stream_box(p);
  EXPECT_EQ(b.s_lo_m, *std::min_element(x.begin(), x.end()));
  EXPECT_EQ(b.s_hi_m, *std::max_element(x.begin(), x.end()));
  EXPECT_EQ(b.n_lo_m, *std::min_element(y.begin(), y.end()));
  EXPECT_EQ(b.n_hi_m, *std::max_element(y.begin(), y.end()));
  EXPECT_EQ(attack_angle_deg(p), 20.0);
}

// A round-ended pier with its long axis along d: aligned with the flow whatever d is, its width
// across the flow its own width.
TEST(ApproachDirection, APierAlignedWithTheFlowHasNoAngleOfAttack) {
  for (const double deg : {0.0, 90.0, 30.0, -135.0}) {
    PierFootprint p;
    p.shape = site::PierShape::round_ended;
    p.width_m = 0.2;
    p.length_m = 0.8;
    p.orientation_deg = deg;
    p.approach_direction = direction(deg);
    EXPECT_NEAR(std::remainder(attack_angle_deg(p), 180.0), 0.0, 1e-12) << deg;
    EXPECT_NEAR(projected_width_m(p), 0.2, 1e-9) << deg;
    const StreamBox b = stream_box(p);
    EXPECT_NEAR(b.s_hi_m - b.s_lo_m, 0.8, 1e-9) << deg;
  }
}

TEST(ApproachDirection, TheWakeIsMeasuredAlongAndAcrossTheApproachDirection) {
  PierFootprint plus_x;
  plus_x.shape = site::PierShape::cylinder;
  plus_x.width_m = plus_x.length_m = 2.0 * kRadius;
  plus_x.x_m = kPierX;
  plus_x.y_m = kPierY;
  const WakeExtent along_x = measure_wake(deposit(direction(0.0), true), plus_x, 0.01, 1.0);
  // Dry cells with centres 0.125 .. 0.675 m behind the centre: the wake ends 0.7 m behind it.
  EXPECT_NEAR(along_x.length_m, 0.7 - kRadius, 1e-9);
  EXPECT_NEAR(along_x.width_m, 0.3, 1e-9);
  for (const double deg : {90.0, 30.0}) {
    PierFootprint turned = plus_x;
    turned.approach_direction = direction(deg);
    const WakeExtent e = measure_wake(deposit(direction(deg), true), turned, 0.01, 1.0);
    EXPECT_NEAR(e.length_m, along_x.length_m, kGridTolerance) << deg;
    EXPECT_NEAR(e.width_m, along_x.width_m, kGridTolerance) << deg;
    // Taken along x instead, the turned wake is not found, or not as long.
    const WakeExtent ignored = measure_wake(deposit(direction(deg), true), plus_x, 0.01, 1.0);
    EXPECT_GT(std::abs(ignored.length_m - along_x.length_m), kGridTolerance) << deg;
  }
}

TEST(ApproachDirection, ATurnedRunIsAssessedAsTheRunAlongX) {
  const report::test::ScratchDir dir0, dir90, dir30;
  const Assessment a0 = assess_run(record(0.0, dir0, true, kPassingFront));
  const PierAssessment& p0 = a0.main();
  ASSERT_TRUE(p0.reach.reached);
  EXPECT_GT(p0.flow.h_m, 0.0);
  EXPECT_GT(p0.vacuum.max_length_m, 0.0);
  EXPECT_EQ(p0.vacuum.opens_at_s, 1.5);
  EXPECT_GT(p0.deposit.runup_height_max_m, 0.0);
  // the fluid at the impact face (below 0.175 m from 1.5 s on), not that in the lee
  EXPECT_NEAR(p0.deposit.runup_height_max_m, 0.1 + 0.05 * 1.5, 0.5 * kDx);
  for (const double deg : {90.0, 30.0}) {
    const Assessment a = assess_run(record(deg, deg == 90.0 ? dir90 : dir30, true, kPassingFront));
    const PierAssessment& p = a.main();
    ASSERT_TRUE(p.reach.reached) << deg;
    EXPECT_NEAR(p.flow.h_m, p0.flow.h_m, kSlope * kCell) << deg;
    EXPECT_NEAR(p.flow.v_m_s, p0.flow.v_m_s, 1e-12) << deg;
    EXPECT_EQ(p.flow.v_particles, p0.flow.v_particles) << deg;
    EXPECT_NEAR(p.width_normal_m, p0.width_normal_m, 1e-12) << deg;
    EXPECT_NEAR(p.vacuum.max_length_m, p0.vacuum.max_length_m, kGridTolerance) << deg;
    EXPECT_NEAR(p.vacuum.max_width_m, p0.vacuum.max_width_m, kGridTolerance) << deg;
    EXPECT_EQ(p.vacuum.opens_at_s, p0.vacuum.opens_at_s) << deg;
    EXPECT_NEAR(p.deposit.runup_height_max_m, p0.deposit.runup_height_max_m,
                kRelativeExact * p0.deposit.runup_height_max_m)
        << deg;
    EXPECT_EQ(p.deposit.runup_time_s, p0.deposit.runup_time_s) << deg;
    EXPECT_NEAR(p.deposit.runup_m, p0.deposit.runup_m, kSlope * kCell) << deg;
    ASSERT_EQ(p.front.size(), p0.front.size());
    for (std::size_t k = 0; k < p.front.size(); ++k) {
      const std::array<double, 2> d = direction(deg);
      EXPECT_NEAR(*p.front[k].s_m - (kPierX * d[0] + kPierY * d[1]), *p0.front[k].s_m - kPierX,
                  1e-9)
          << deg << " snapshot " << k;
    }
  }
}

TEST(ApproachDirection, AFrontShortOfATurnedPierIsJudgedAlongItsDirection) {
  const report::test::ScratchDir dir0, dir90, dir30;
  const Assessment a0 = assess_run(record(0.0, dir0, false, kAdvancingFront));
  const Reach& r0 = a0.main().reach;
  ASSERT_FALSE(r0.reached);
  ASSERT_TRUE(r0.gap_m && r0.front_speed_m_s && r0.estimated_arrival_s);
  EXPECT_NEAR(*r0.gap_m, 1.2 - kRadius, 1e-9);
  EXPECT_NEAR(*r0.front_speed_m_s, 0.8, 1e-9);
  EXPECT_NE(r0.why.find("it stood at x = 0.8 m, 1.1 m short of the impact face"), std::string::npos)
      << r0.why;
  for (const double deg : {90.0, 30.0}) {
    const Assessment a =
        assess_run(record(deg, deg == 90.0 ? dir90 : dir30, false, kAdvancingFront));
    const Reach& r = a.main().reach;
    ASSERT_FALSE(r.reached) << deg;
    ASSERT_TRUE(r.gap_m && r.front_speed_m_s && r.estimated_arrival_s) << deg;
    EXPECT_NEAR(*r.gap_m, *r0.gap_m, 1e-9) << deg;
    EXPECT_NEAR(*r.front_speed_m_s, *r0.front_speed_m_s, 1e-9) << deg;
    EXPECT_NEAR(*r.estimated_arrival_s, *r0.estimated_arrival_s, 1e-9) << deg;
    EXPECT_NEAR(front_s_from_pier(r, deg), front_s_from_pier(r0, 0.0), 1e-9) << deg;
    EXPECT_FALSE(r.front_stopped || r.front_passed) << deg;
    EXPECT_EQ(r.why.find("x = "), std::string::npos) << r.why;
    const std::string at = std::string(
                               "it stood 1.2 m upstream of the pier's centre along the "
                               "approach direction (") +
                           (deg == 90.0 ? "90" : "30") +
                           " deg from +x), 1.1 m short of the impact face";
    EXPECT_NE(r.why.find(at), std::string::npos) << r.why;
  }
}
