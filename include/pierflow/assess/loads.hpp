#pragma once
// Peak load, static load and dynamic amplification from a streamwise force series, on the
// impact face or on the whole pier (docs/assessment.md §1). Pure functions of the series:
// nothing here reads files.
#include <cstddef>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "pierflow/assess/signal.hpp"

namespace pierflow::assess {

// How "settled" is decided. The static window is the final part of the record,
// clamp(window_fraction x record length, min_window_s, max_window_s) long. The deposit counts
// as at rest when, over that window,
//  * the filtered force stays within +-band_fraction of its window mean, and
//  * the mean impact velocity around the pier is at most rest_velocity_fraction of the
//    approach velocity (or no fluid is left near the pier at all).
// A window whose mean and median |force| are both below zero_fraction_of_peak x peak counts as
// settled whatever the spread and the velocity (practically no debris rests against the pier;
// debris still passing may strike it, which the peak covers): the static load is then that small
// mean and no amplification is given.
// The settle margin is the factor by which the record passes the test: the larger of the resting
// route's (the smaller of the allowed band over the force's largest departure from its mean and
// the rest velocity over the window's) and the zero route's (the bound over the larger of |mean|
// and median |force|). Above 1 it settled, below 1 it did not. A verdict within a factor marginal_factor of the threshold either way is
// marginal: a run perturbed by rounding may give the other one.
struct SettleCriteria {
  double window_fraction = 0.2;
  double min_window_s = 0.1;
  double max_window_s = 1.0;
  double band_fraction = 0.10;
  double rest_velocity_fraction = 0.02;
  double zero_fraction_of_peak = 0.02;
  double marginal_factor = 2.0;
};

inline constexpr double kSettleMarginCap = 1000.0;

struct LoadFigures {
  bool contact = false;  // some sample's force is not zero (fluid within the kernel support)
  // The flow reached the pier: contact, and the filtered force rose to the reach threshold
  // (reach.hpp; 0 = any contact). Without it only the peak figures are given.
  bool reached = false;
  double reach_threshold_N = 0.0;
  double arrival_time_s = 0.0;  // first sample with a non-zero force
  std::size_t arrival_index = 0;
  // Peak: maximum of the filtered streamwise force, and of the raw one.
  double peak_N = 0.0;
  double peak_time_s = 0.0;
  std::size_t peak_index = 0;  // the sample of the filtered peak
  double peak_raw_N = 0.0;
  double peak_raw_time_s = 0.0;
  // Approach velocity: maximum of the filtered impact velocity from the arrival to the peak.
  double approach_velocity_m_s = 0.0;
  double approach_velocity_time_s = 0.0;
  // Static load.
  double window_start_s = 0.0, window_end_s = 0.0;
  double window_mean_N = 0.0, window_min_N = 0.0, window_max_N = 0.0;
  double window_median_abs_N = 0.0;  // median of |filtered force| over the window
  double window_velocity_m_s = 0.0;  // mean impact velocity in the window; nan = no fluid
  bool settled = false;
  std::optional<double> static_N;        // only when settled
  bool static_is_zero = false;           // settled as practically zero (the zero_fraction rule)
  std::size_t window_begin = 0;          // first sample of the static window
  std::optional<double> settled_from_s;  // from when the filtered force stays in the band
  std::vector<std::string> not_settled_reasons;
  // The settle margin (above), unless the record is too short to judge; at most
  // kSettleMarginCap (a force constant over the window with no fluid moving near the pier).
  std::optional<double> settle_margin;
  bool settle_marginal = false;  // settle_margin within marginal_factor of 1 either way
  std::optional<double> amplification;  // peak / static, unless static is practically zero
  std::string amplification_note;       // why there is none, if none
  std::vector<double> filtered_N;       // the filtered force, one value per sample
  std::vector<double> filtered_velocity_m_s;
};

// `t_s`, `fx_N` and `v_m_s` hold one value per sample (v may be nan where no fluid is near).
// The flow counts as having reached the pier once the filtered force rises to `reach_N` (and
// some sample is not zero); below it the figures stop at the peak and `reached` is false.
// Throws std::invalid_argument for mismatched or empty series.
LoadFigures assess_loads(std::span<const double> t_s, std::span<const double> fx_N,
                         std::span<const double> v_m_s, double rate_Hz, const LowPassFilter& filter,
                         const SettleCriteria& criteria, double reach_N = 0.0);

}  // namespace pierflow::assess
