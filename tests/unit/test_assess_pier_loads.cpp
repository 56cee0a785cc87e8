// The assessment of the loads a pier is designed for from a hand-made series (format 2): a
// deposit that comes to rest against the impact face while the back takes almost the same load,
// so that the face settles at 30 N with its resultant at 0.1 m while the net load settles at a
// practical zero; and the same record as format 1 would have held it, assessed on the net load.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "pierflow/assess/assessment.hpp"
#include "series_columns.hpp"

using namespace pierflow;

namespace {

constexpr double kRate_Hz = 1000.0;

// A bump of unit height at t = 1 s, 0.1 s wide: slow against the 10 Hz filter.
double bump(double t) {
  return std::exp(-0.5 * std::pow((t - 1.0) / 0.1, 2));
}

assess::RunRecord record(int format) {
  assess::RunRecord r;
  r.dir = "synthetic";
  r.site_name = "synthetic";
  r.scene_type = "tank";
  r.complete = true;
  r.debris_class = material::DebrisClass::low_viscous;
  r.density_kg_m3 = 1500.0;
  r.viscosity_Pa_s = 0.1;
  r.unit_weight_kN_m3 = 14.7;
  r.dx_m = 0.025;
  r.cell_m = 0.05;
  assess::PierFootprint pier;
  pier.label = "pier1";
  pier.shape = site::PierShape::cylinder;
  pier.width_m = pier.length_m = 0.2;
  pier.height_m = 0.2;
  pier.x_m = 1.0;
  r.piers = {pier};
  r.series_format = format;
  if (format >= 2) {
    assess::SeriesPierLayout L;
    L.label = "pier1";
    L.base_point_m = {1.0, 0.0, 0.0};
    L.face_width_m = 0.2;
    L.band_edges_z_m = {0.0, 0.1, 0.2};
    r.series_piers = {L};
  }
  r.columns = test::one_pier_series_columns();
  if (format < 2) r.columns.resize(test::kFormat1Columns);
  r.series.assign(r.columns.size(), {});
  for (int i = 0; i < 4000; ++i) {
    const double t = i / kRate_Hz;
    const bool wet = t >= 0.5;
    const double g = wet ? bump(t) : 0.0;
    // face: 30 N at rest (1000 Pa below 0.1 m, 500 Pa above, over 0.2 m), 40 N more in the
    // surge; the whole pier: 0.2 N at rest, the surge's 40 N with its moment
    const double face = wet ? 30.0 + 40.0 * g : 0.0, face_M = wet ? 3.0 + 6.0 * g : 0.0;
    const double net = wet ? 0.2 + 40.0 * g : 0.0, net_M = wet ? 0.05 + 6.0 * g : 0.0;
    const double v = !wet ? NAN : t < 1.5 ? 2.0 : 0.0;
    std::vector<double> row{t, net, 0.0, -1.0, v, 0.0, 0.0, v};
    if (format >= 2) {
      const double scale = face / 30.0;
      for (double x : {face, 0.0, 0.0, face, face_M, wet ? face_M / face : NAN, net, net, net_M,
                       wet ? net_M / net : NAN, 1000.0 * scale, 500.0 * scale}) {
        row.push_back(x);
      }
    }
    for (std::size_t c = 0; c < row.size(); ++c) r.series[c].push_back(row[c]);
  }
  // A deposit 0.06 m deep around the pier at the end.
  assess::TimedGrid g;
  g.t_s = 3.999;
  g.grid.quantity = "deposit_thickness_m";
  g.grid.x0_m = 0.5;
  g.grid.y0_m = -0.5;
  g.grid.cell_m = 0.05;
  g.grid.nx = g.grid.ny = 20;
  g.grid.values.assign(400, 0.06);
  for (std::size_t j = 0; j < 20; ++j)
    for (std::size_t i = 0; i < 20; ++i) {
      if (std::hypot(g.grid.cell_centre_x_m(i) - 1.0, g.grid.cell_centre_y_m(j)) < 0.1)
        g.grid.at(i, j) = NAN;
    }
  r.deposits = {g};
  return r;
}

}  // namespace

TEST(AssessPierLoads, FaceSettlesWhileTheNetLoadBalancesOut) {
  const assess::Assessment a = assess::assess_run(record(2));
  const assess::PierAssessment& p = a.main();
  EXPECT_EQ(p.load_component, pierflow::assess::LoadComponent::impact_face);
  // The face: peak of the surge, static 30 N, amplification about 70 / 30.
  EXPECT_NEAR(p.loads.peak_N, 70.0, 0.5);
  EXPECT_NEAR(p.loads.peak_time_s, 1.0, 0.01);
  ASSERT_TRUE(p.loads.static_N);
  EXPECT_NEAR(*p.loads.static_N, 30.0, 1e-9);
  EXPECT_FALSE(p.loads.static_is_zero);
  ASSERT_TRUE(p.loads.amplification);
  EXPECT_NEAR(*p.loads.amplification, 70.0 / 30.0, 0.02);
  // The whole pier: the same surge, then a practically zero static load.
  EXPECT_NEAR(p.net_loads.peak_N, 40.2, 0.5);
  ASSERT_TRUE(p.net_loads.static_N);
  EXPECT_NEAR(*p.net_loads.static_N, 0.2, 1e-9);
  EXPECT_TRUE(p.net_loads.static_is_zero);
  EXPECT_FALSE(p.net_loads.amplification);

  const assess::PierLoadFigures& f = p.pier_loads;
  ASSERT_TRUE(f.available);
  // Resultant heights: 3 N m / 30 N at rest; (3 + 6) / (30 + 40) at the face peak.
  ASSERT_TRUE(f.face_static_height_m);
  EXPECT_NEAR(*f.face_static_height_m, 0.1, 1e-9);
  ASSERT_TRUE(f.face_peak_height_m);
  EXPECT_NEAR(*f.face_peak_height_m, 9.0 / 70.0, 2e-3);
  ASSERT_TRUE(f.face_static_height_hydrostatic_m);  // h_d / 3 on the 0.06 m deposit
  EXPECT_NEAR(*f.face_static_height_hydrostatic_m, 0.02, 1e-12);
  // Base shear and moment: the surge's peak, 0.2 N and 0.05 N m at rest, and no static
  // resultant height of a practically zero net load.
  EXPECT_NEAR(f.shear_peak_N, 40.2, 0.5);
  EXPECT_NEAR(f.moment_peak_N_m, 6.05, 0.1);
  EXPECT_NEAR(f.moment_peak_time_s, 1.0, 0.01);
  ASSERT_TRUE(f.peak_height_m);
  EXPECT_NEAR(*f.peak_height_m, 6.05 / 40.2, 2e-3);
  ASSERT_TRUE(f.shear_static_N && f.moment_static_N_m);
  EXPECT_NEAR(*f.shear_static_N, 0.2, 1e-9);
  EXPECT_NEAR(*f.moment_static_N_m, 0.05, 1e-9);
  EXPECT_FALSE(f.static_height_m);
  ASSERT_EQ(f.notes.size(), 1u);
  EXPECT_NE(f.notes[0].find("static net load is practically zero"), std::string::npos);
  // The profile: the bands at rest exactly, at the peak scaled by the surge.
  ASSERT_EQ(f.profile_static_Pa.size(), 2u);
  EXPECT_NEAR(f.profile_static_Pa[0], 1000.0, 1e-6);
  EXPECT_NEAR(f.profile_static_Pa[1], 500.0, 1e-6);
  ASSERT_EQ(f.profile_peak_Pa.size(), 2u);
  EXPECT_NEAR((f.profile_peak_Pa[0] + f.profile_peak_Pa[1]) * 0.1 * 0.2, p.loads.peak_N, 1e-9);
  // The cross-checks take the face's load and its projected width.
  EXPECT_DOUBLE_EQ(p.width_normal_m, 0.2);
  bool hydrostatic = false;
  for (const assess::CrossCheck& c : p.cross_checks) {
    if (c.compared_with == "peak") {
      EXPECT_EQ(c.simulated_N, p.loads.peak_N) << c.name;
    }
    if (c.compared_with != "static") continue;
    hydrostatic = true;
    EXPECT_EQ(c.simulated_N, p.loads.static_N);
  }
  EXPECT_TRUE(hydrostatic);
  const nlohmann::json j = assess::assessment_json(a);
  EXPECT_NEAR(j["pier_loads"]["face_resultant_height"]["static_m"].get<double>(), 0.1, 1e-9);
  EXPECT_TRUE(j["pier_loads"]["resultant_height"]["static_m"].is_null());
  EXPECT_EQ(j["assessment"]["series_format"], 2);
}

TEST(AssessPierLoads, FormatOneIsAssessedOnTheNetLoad) {
  const assess::Assessment a = assess::assess_run(record(1));
  const assess::PierAssessment& p = a.main();
  EXPECT_EQ(p.load_component, pierflow::assess::LoadComponent::whole_pier);
  EXPECT_NEAR(p.loads.peak_N, 40.2, 0.5);
  EXPECT_EQ(p.loads.peak_N, p.net_loads.peak_N);
  EXPECT_FALSE(p.pier_loads.available);
  EXPECT_NE(p.pier_loads.unavailable_reason.find("format 1"), std::string::npos);
  ASSERT_FALSE(a.warnings.empty());
  EXPECT_EQ(a.warnings.front().rfind("series format 1: ", 0), 0u);
  const nlohmann::json j = assess::assessment_json(a);
  EXPECT_FALSE(j["pier_loads"]["available"].get<bool>());
  EXPECT_NE(j["loads"]["component"].get<std::string>().find("Fx_N"), std::string::npos);
  EXPECT_TRUE(j["assessment"]["piers"][0]["moment_peak_N_m"].is_null());
}
