#include "pierflow/assess/loads.hpp"
#include "pierflow/report/quantity.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <vector>

#include <fmt/format.h>

namespace pierflow::assess {

LoadFigures assess_loads(std::span<const double> t_s, std::span<const double> fx_N,
                         std::span<const double> v_m_s, double rate_Hz, const LowPassFilter& filter,
                         const SettleCriteria& c, double reach_N) {
  const std::size_t n = t_s.size();
  if (n == 0 || fx_N.size() != n || v_m_s.size() != n) {
    throw std::invalid_argument(
        "assess_loads: time, force and velocity series must be non-empty "
        "and of equal length");
  }
  LoadFigures L;
  L.filtered_N = low_pass(fx_N, rate_Hz, filter);
  L.filtered_velocity_m_s = low_pass(v_m_s, rate_Hz, filter);
  std::size_t arrival = n;
  for (std::size_t i = 0; i < n; ++i) {
    if (fx_N[i] != 0.0) {
      arrival = i;
      break;
    }
  }
  L.window_end_s = t_s[n - 1];
  L.reach_threshold_N = reach_N;
  if (arrival == n) {
    L.amplification_note = "the flow never reached the pier";
    L.not_settled_reasons.push_back("the flow never reached the pier: there is no load");
    return L;
  }
  L.contact = true;
  L.arrival_time_s = t_s[arrival];
  L.arrival_index = arrival;
  std::size_t ipeak = arrival, iraw = arrival;
  for (std::size_t i = arrival; i < n; ++i) {
    if (L.filtered_N[i] > L.filtered_N[ipeak]) ipeak = i;
    if (fx_N[i] > fx_N[iraw]) iraw = i;
  }
  L.peak_N = L.filtered_N[ipeak];
  L.peak_time_s = t_s[ipeak];
  L.peak_index = ipeak;
  L.peak_raw_N = fx_N[iraw];
  L.peak_raw_time_s = t_s[iraw];
  if (!(L.peak_N >= reach_N)) {
    L.amplification_note = "the flow did not reach the pier";
    L.not_settled_reasons.push_back(
        fmt::format("the flow did not reach the pier: the filtered force rose to {} only, "
                    "below the {} that counts as reaching it",
                    report::format_force(L.peak_N), report::format_force(reach_N)));
    return L;
  }
  L.reached = true;
  for (std::size_t i = arrival; i <= ipeak; ++i) {
    const double v = L.filtered_velocity_m_s[i];
    if (std::isfinite(v) && v > L.approach_velocity_m_s) {
      L.approach_velocity_m_s = v;
      L.approach_velocity_time_s = t_s[i];
    }
  }

  // The static window at the end of the record.
  const double record = t_s[n - 1] - t_s[0];
  const double window = std::clamp(c.window_fraction * record, c.min_window_s, c.max_window_s);
  L.window_start_s = t_s[n - 1] - window;
  std::size_t w0 = n - 1;
  while (w0 > 0 && t_s[w0 - 1] >= L.window_start_s) --w0;
  L.window_begin = w0;
  double sum = 0.0, vsum = 0.0;
  std::size_t vcount = 0;
  L.window_min_N = std::numeric_limits<double>::infinity();
  L.window_max_N = -std::numeric_limits<double>::infinity();
  for (std::size_t i = w0; i < n; ++i) {
    sum += L.filtered_N[i];
    L.window_min_N = std::min(L.window_min_N, L.filtered_N[i]);
    L.window_max_N = std::max(L.window_max_N, L.filtered_N[i]);
    if (std::isfinite(v_m_s[i])) {
      vsum += v_m_s[i];
      ++vcount;
    }
  }
  L.window_mean_N = sum / static_cast<double>(n - w0);
  L.window_velocity_m_s =
      vcount ? vsum / static_cast<double>(vcount) : std::numeric_limits<double>::quiet_NaN();
  const bool long_enough = record >= 2.0 * window;
  if (!long_enough) {
    L.not_settled_reasons.push_back(
        fmt::format("the record ({:.3g} s) is shorter than twice the static window ({:.3g} s)",
                    record, window));
  }
  // The load the pier carries most of the window: the median of |filtered force|.
  std::vector<double> magnitude(n - w0);
  for (std::size_t i = w0; i < n; ++i) magnitude[i - w0] = std::abs(L.filtered_N[i]);
  std::nth_element(magnitude.begin(), magnitude.begin() + magnitude.size() / 2, magnitude.end());
  L.window_median_abs_N = magnitude[magnitude.size() / 2];
  const double zero_bound = c.zero_fraction_of_peak * std::max(L.peak_N, 0.0);
  const bool zero_load =
      std::abs(L.window_mean_N) <= zero_bound && L.window_median_abs_N <= zero_bound;
  const double band = c.band_fraction * std::abs(L.window_mean_N);
  if (!zero_load &&
      (L.window_max_N > L.window_mean_N + band || L.window_min_N < L.window_mean_N - band)) {
    L.not_settled_reasons.push_back(fmt::format(
        "the filtered force still varies over the final {:.3g} s: {} about a mean of {} "
        "(allowed +-{:g} %)",
        window, report::format_force_range(L.window_min_N, L.window_max_N, 4),
        report::format_force(L.window_mean_N, 4), 100.0 * c.band_fraction));
  }
  const double rest_velocity = c.rest_velocity_fraction * L.approach_velocity_m_s;
  if (!zero_load && vcount && L.window_velocity_m_s > rest_velocity) {
    L.not_settled_reasons.push_back(fmt::format(
        "the debris around the pier still moves: mean impact velocity {:.3g} m/s over the final "
        "{:.3g} s, above {:g} % of the approach velocity ({:.3g} m/s)",
        L.window_velocity_m_s, window, 100.0 * c.rest_velocity_fraction, rest_velocity));
  }
  L.settled = L.not_settled_reasons.empty();
  if (long_enough) {
    const auto ratio = [](double allowed, double seen) {
      return seen > 0.0 ? allowed / seen : kSettleMarginCap;
    };
    const double departure =
        std::max(L.window_max_N - L.window_mean_N, L.window_mean_N - L.window_min_N);
    const double zero_margin =
        ratio(zero_bound, std::max(std::abs(L.window_mean_N), L.window_median_abs_N));
    double resting_margin = ratio(band, departure);
    if (vcount) resting_margin = std::min(resting_margin, ratio(rest_velocity, L.window_velocity_m_s));
    const double margin = std::max(resting_margin, zero_margin);
    L.settle_margin = std::min(margin, kSettleMarginCap);
    L.settle_marginal = margin < c.marginal_factor && margin * c.marginal_factor > 1.0;
  }
  if (L.settled) {
    L.static_N = L.window_mean_N;
    L.static_is_zero = zero_load;
    const double lo = zero_load ? -zero_bound : L.window_mean_N - band;
    const double hi = zero_load ? zero_bound : L.window_mean_N + band;
    std::size_t from = n;
    while (from > arrival && L.filtered_N[from - 1] >= lo && L.filtered_N[from - 1] <= hi) --from;
    L.settled_from_s = t_s[std::min(from, n - 1)];
  }
  if (!L.static_N) {
    L.amplification_note = "no static load: the deposit did not settle within the run";
  } else if (zero_load) {
    L.amplification_note = fmt::format(
        "the static load is below {:g} % of the peak: practically no debris rests against the "
        "pier, so an amplification factor means nothing",
        100.0 * c.zero_fraction_of_peak);
    if (L.window_max_N > zero_bound) {
      L.amplification_note += fmt::format(
          "; debris still passing strikes it in the final {:.3g} s (up to {} filtered)",
          window, report::format_force(L.window_max_N, 4));
    }
  } else {
    L.amplification = L.peak_N / *L.static_N;
  }
  return L;
}

}  // namespace pierflow::assess
