#pragma once
// Pier probes at a fixed sampling rate (docs/theory.md §8): the force of the debris on each pier
// (eq. 22), split by pier particle into the loads a pier is designed for (pier_loads.hpp), and
// the Shepard-weighted impact velocity around it (eq. 23), streamed to a CSV series
// (docs/output-format.md, `series.csv`).
//
// Sampling: sample k is due at k / rate_Hz (k = 0, 1, ...). The first step that starts at or
// after a due time is asked to probe (Solver::request_probe()), and the row records the exact
// start time of that step (Solver::probe_time()). A step longer than the sampling period
// therefore skips the due times it jumps over; rows are never interpolated.
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <span>
#include <string>
#include <vector>

#include "pierflow/probe/pier_loads.hpp"
#include "pierflow/report/csv.hpp"
#include "pierflow/scene/scene.hpp"
#include "pierflow/sph/solver.hpp"

namespace pierflow::probe {

// The study's sampling rate, Hz (docs/theory.md §8).
inline constexpr double kSampleRate_Hz = 1000.0;

// Version of the series' columns (docs/output-format.md): 1 had, per pier, the net force and the
// impact velocity only (the first seven columns below); 2 adds the impact face, the base shear,
// the overturning moment and the face-pressure profile.
inline constexpr int kSeriesFormat = 2;

// Columns of the series for piers with these layouts: `t_s`, then per pier
// `Fx_N, Fy_N, Fz_N, vx_m_s, vy_m_s, vz_m_s, v_impact_m_s` (format 1), then
// `face_Fx_N, face_Fy_N, face_Fz_N, face_F_N, face_M_N_m, face_zR_m, F_N, shear_N, M_N_m, zR_m`
// and `face_p1_Pa` ... `face_p<n>_Pa`, one per height band from the base up. With one pier the
// names are bare; with several each is prefixed `pier<k>_` (k = 1, 2, ... in site order).
std::vector<std::string> series_columns(std::span<const PierLoadLayout> piers);

// One row of the series from the probes of one step: `t_s`, then per pier the force (N), the
// Shepard velocity (m/s) and its magnitude v_impact (m/s), then its loads: the face force (N),
// its streamwise component (N), moment (N m) and resultant height (m), the net streamwise force,
// base shear (N), moment (N m) and resultant height (m), and the band pressures (Pa). Velocities
// are NaN for a pier with no fluid within the kernel support (nothing to average); the forces are
// then 0 and the resultant heights NaN, as they are whenever their streamwise force is 0.
std::vector<double> series_row(double t_s, std::span<const sph::BoundaryProbe> probes,
                               std::span<const PierLoads> loads);

// The layouts of the scene's piers, in site order, for its approach-flow direction and spacing.
std::vector<PierLoadLayout> pier_load_layouts(const scene::Scene& scene);

// One pier as the sampler probes it.
struct ProbedPier {
  std::uint16_t group = 0;  // its boundary group
  site::Pier pier;          // its footprint
  PierLoadLayout layout;
};
// The scene's piers with pier_load_layouts(scene), in site order.
std::vector<ProbedPier> probed_piers(const scene::Scene& scene);

class PierSampler {
 public:
  // Probes the piers `piers` (in site order; each its boundary group, geometry and load layout)
  // of `solver` and streams the rows to `series_path` (through `<series_path>.partial` until
  // commit()). `comments` become `# ` lines before the header. The solver must outlive the
  // sampler. Throws std::invalid_argument for no pier, a pier with no boundary particle or a bad
  // rate.
  PierSampler(sph::Solver& solver, std::vector<ProbedPier> piers, std::filesystem::path series_path,
              std::span<const std::string> comments = {}, double rate_Hz = kSampleRate_Hz);

  // Where the sampler stands between two steps: what a checkpoint keeps of it.
  struct State {
    long next_index = 0;                         // index k of the next due sample
    report::CsvSeriesWriter::Position position;  // of the series file
  };
  // Continues the sampling of a run restored from a checkpoint at `state` (the solver already
  // holds the checkpoint's state); the series file is continued at state.position.
  PierSampler(sph::Solver& solver, std::vector<ProbedPier> piers, std::filesystem::path series_path,
              State state, double rate_Hz = kSampleRate_Hz);
  State state() const { return {next_index_, writer_.position()}; }

  // Call just before every Solver::step(): asks that step to probe when a sample is due.
  void before_step();
  // Call just after every Solver::step(): appends the row of the probe the step took, if any.
  // Returns true when a row was appended.
  bool after_step();

  // Makes the rows so far visible in the `.partial` file.
  void flush() { writer_.flush(); }
  // Also fsyncs them.
  void sync() { writer_.sync(); }
  // fsyncs and renames the series to its final name; no sampling afterwards.
  void commit() { writer_.commit(); }

  std::size_t samples() const { return writer_.rows(); }
  double rate_Hz() const { return rate_Hz_; }
  const std::vector<std::string>& columns() const { return writer_.columns(); }
  const std::filesystem::path& path() const { return writer_.path(); }
  // One reducer per pier, in site order: its layout and particle counts.
  const std::vector<PierLoadReducer>& reducers() const { return reducers_; }

 private:
  double due_time_s() const { return static_cast<double>(next_index_) / rate_Hz_; }
  void start(std::vector<ProbedPier> piers);

  sph::Solver& solver_;
  std::vector<PierLoadReducer> reducers_;
  double rate_Hz_;
  long next_index_ = 0;  // index k of the next due sample time k / rate_Hz
  bool armed_ = false;   // the coming (or just finished) step was asked to probe
  report::CsvSeriesWriter writer_;
};

}  // namespace pierflow::probe
