#pragma once
// The assessment of one run directory (ASSESSMENT.md): reads what the run wrote (summary.json,
// parameters.json, site.yaml, series.csv, the deposit grids and the snapshots; never anything of
// the solver) and turns it into the figures an engineer signs off on.
//
//   load_run()      run directory -> RunRecord (the files, parsed)
//   assess_run()    RunRecord -> Assessment (loads, cross-checks, vacuum zone, deposit, regime,
//                   risk, recommendations), per pier; the governing pier is the one with the
//                   largest filtered peak load
//   assessment_json()  the summary.json keys of docs/output-format.md
//   update_summary()   rewrites summary.json atomically with those keys
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "pierflow/assess/footprint.hpp"
#include "pierflow/assess/loads.hpp"
#include "pierflow/assess/rules.hpp"
#include "pierflow/assess/signal.hpp"
#include "pierflow/assess/vacuum_zone.hpp"
#include "pierflow/report/grid.hpp"

namespace pierflow::assess {

// A run directory that cannot be assessed (missing or malformed file, or settings its series
// cannot carry, such as a filter cut-off at or above half its sample rate); the message names it.
class RunDirError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct TimedGrid {
  double t_s = 0.0;
  std::filesystem::path file;
  report::PlanGrid grid;  // deposit thickness; empty for a snapshot entry
};

struct RunRecord {
  std::filesystem::path dir;
  std::string site_name, scene_type, resolution;
  bool complete = false;
  std::string stopped;  // how an incomplete run ended
  std::string debris_class;
  double density_kg_m3 = 0.0, viscosity_Pa_s = 0.0, unit_weight_kN_m3 = 0.0;
  bool extrapolated = false;
  std::string extrapolation_reason;
  bool turbulence_closure = false;  // the run carried the Smagorinsky closure (summary effects)
  double dx_m = 0.0, cell_m = 0.0;  // particle spacing and deposit-grid cell, m
  std::size_t particles_fluid = 0, particles_boundary = 0;
  std::vector<PierFootprint> piers;
  // Bridge data of the site file (site.yaml of the run directory).
  std::optional<double> deck_clearance_m, opening_width_m, foundation_depth_m, boulder_m;
  // The pier series (empty when the scene has no pier).
  std::filesystem::path series_file;
  std::vector<std::string> columns;
  std::vector<std::vector<double>> series;  // by column
  double rate_Hz = 1000.0;
  std::vector<TimedGrid> deposits;   // deposit/deposit_<k>.csv with their times
  std::vector<TimedGrid> snapshots;  // from snapshots.pvd
  std::vector<std::string> warnings;
};

RunRecord load_run(const std::filesystem::path& dir);

struct Settings {
  LowPassFilter filter;
  SettleCriteria settle;
  // Wet threshold of the vacuum zone and the wetted area, in particles per cell: 1 = a column
  // holding at least one fluid particle, i.e. thickness >= dx^3 / cell^2.
  double wet_particles_per_cell = 1.0;
  // Fluid counts as touching the impact face within this many spacings of the outline.
  double face_band_over_dx = 2.0;
  double static_k = 1.0;     // earth-pressure coefficient of the static cross-check
  double boulder_k_c = 0.1;  // load-reduction factor of the Hertz boulder estimate
};

// Inputs of the empirical formulas taken from the simulation near the pier.
struct FlowAtPier {
  double v_m_s = 0.0;      // approach velocity (LoadFigures)
  double h_m = 0.0;        // approach flow depth
  double rho_kg_m3 = 0.0;  // fluid density near the impact face
  double grid_time_s = 0.0;
  std::string h_how, rho_how, v_how;
};

struct CrossCheck {
  std::string name, formula, source, coefficient;
  std::string compared_with;  // peak | static | none
  nlohmann::json inputs;
  double estimate_N = 0.0;
  std::optional<double> simulated_N, ratio;  // ratio = simulated / estimate
  std::string note;
};

struct Regime {
  double reynolds = 0.0, froude = 0.0, eta_Pa_s = 0.0;
  std::string verdict;  // laminar | transitional | turbulent
  std::string note;     // plain words when the laminar Bingham model is out of range
};

struct DepositFigures {
  double final_time_s = 0.0;
  double depth_at_pier_m = 0.0;
  double max_thickness_m = 0.0, min_thickness_m = 0.0;
  double wetted_area_m2 = 0.0;
  report::PlanGrid final_grid;
  // Run-up at the impact face, per snapshot.
  std::vector<double> runup_t_s, runup_height_m;
  double runup_height_max_m = 0.0, runup_time_s = 0.0;
  double runup_m = 0.0;            // rise above the approach flow depth
  double runup_empirical_m = 0.0;  // 1.6 v^2 / (2 g)
};

struct PierAssessment {
  PierFootprint pier;
  double width_normal_m = 0.0;  // D
  std::vector<double> t_s, fx_N, v_m_s;
  LoadFigures loads;
  FlowAtPier flow;
  std::vector<CrossCheck> cross_checks;
  VacuumZone vacuum;
  DepositFigures deposit;
  Regime regime;
  double scour_depth_m = 0.0;
  std::optional<double> boulder_force_N;
  RuleInputs rule_inputs;
  RiskAssessment risk;
};

struct Assessment {
  Settings settings;
  double wet_threshold_m = 0.0;
  RunRecord run;
  std::vector<PierAssessment> piers;
  std::size_t governing = 0;
  std::vector<std::string> warnings;

  const PierAssessment& main() const { return piers.at(governing); }
};

// Throws RunDirError when the run has no pier (nothing to assess) or a file is unusable.
Assessment assess_run(RunRecord run, const Settings& settings = {});

// The new summary.json keys: loads, cross_checks, vacuum_zone, deposit, regime, risk,
// recommendations, and `assessment` (what was assessed and how).
nlohmann::json assessment_json(const Assessment& a);

// Adds the keys to the run's summary.json (keeping every other key) and rewrites it atomically.
void update_summary(const Assessment& a);

}  // namespace pierflow::assess
