// Filter and load metrics against synthetic series with known answers.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>
#include <vector>

#include "pierflow/assess/loads.hpp"
#include "pierflow/assess/signal.hpp"

using namespace pierflow::assess;

namespace {

constexpr double kRate = 1000.0;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

struct Series {
  std::vector<double> t, f, v;
};

// Zero until `arrival`, a smooth head of height `peak` centred at `t_peak` (a Gaussian of 0.1 s,
// whose spectrum is below 1e-4 beyond 10 Hz), then a tail
// relaxing to `rest` with time constant 0.3 s; velocity 2 m/s decaying to `v_end`.
Series impact(double duration, double arrival, double t_peak, double peak, double rest,
              double v_end) {
  Series s;
  for (int i = 0; i <= static_cast<int>(duration * kRate); ++i) {
    const double t = i / kRate;
    s.t.push_back(t);
    if (t < arrival) {
      s.f.push_back(0.0);
      s.v.push_back(kNaN);
      continue;
    }
    const double head = peak * std::exp(-std::pow((t - t_peak) / 0.1, 2));
    const double tail = rest + (0.3 * peak - rest) * std::exp(-(t - arrival) / 0.3);
    s.f.push_back(head + tail * (t > arrival ? 1.0 : 0.0));
    s.v.push_back(v_end + (2.0 - v_end) * std::exp(-(t - arrival) / 0.3));
  }
  return s;
}

LoadFigures run(const Series& s, const SettleCriteria& c = {}) {
  return assess_loads(s.t, s.f, s.v, kRate, LowPassFilter{}, c);
}

}  // namespace

TEST(LowPass, ConstantPassesUnchanged) {
  const std::vector<double> x(500, 3.25);
  for (double y : low_pass(x, kRate, LowPassFilter{10.0})) EXPECT_NEAR(y, 3.25, 1e-12);
}

TEST(LowPass, AttenuatesAboveAndKeepsBelowTheCutoff) {
  std::vector<double> slow, fast;
  for (int i = 0; i < 4000; ++i) {
    slow.push_back(std::sin(2 * std::numbers::pi * 1.0 * i / kRate));
    fast.push_back(std::sin(2 * std::numbers::pi * 100.0 * i / kRate));
  }
  const auto ys = low_pass(slow, kRate, LowPassFilter{10.0});
  const auto yf = low_pass(fast, kRate, LowPassFilter{10.0});
  double max_slow = 0, max_fast = 0;
  for (int i = 1000; i < 3000; ++i) {
    max_slow = std::max(max_slow, std::abs(ys[i]));
    max_fast = std::max(max_fast, std::abs(yf[i]));
  }
  EXPECT_NEAR(max_slow, 1.0, 0.01);  // 1 Hz: |H|^2 of a 10 Hz Butterworth is 1 - 1e-8
  EXPECT_LT(max_fast, 1e-3);         // 100 Hz: (1/(1+10^4))^... about 1e-4
}

TEST(LowPass, NoLagAndNanSplitsTheRecord) {
  std::vector<double> x(1000, 0.0);
  for (int i = 0; i < 1000; ++i) x[i] = std::exp(-std::pow((i - 500) / 60.0, 2));
  const auto y = low_pass(x, kRate, LowPassFilter{10.0});
  const auto peak = std::max_element(y.begin(), y.end()) - y.begin();
  EXPECT_EQ(peak, 500);  // zero phase: the peak stays where it is
  x[200] = kNaN;
  const auto z = low_pass(x, kRate, LowPassFilter{10.0});
  EXPECT_TRUE(std::isnan(z[200]));
  EXPECT_TRUE(std::isfinite(z[199]) && std::isfinite(z[201]));
  EXPECT_THROW(low_pass(x, kRate, LowPassFilter{600.0}), std::invalid_argument);
}

TEST(Loads, PeakStaticAndAmplificationOfASettlingRecord) {
  const Series s = impact(10.0, 1.0, 1.5, 100.0, 20.0, 0.0);
  const LoadFigures L = run(s);
  ASSERT_TRUE(L.reached);
  EXPECT_NEAR(L.arrival_time_s, 1.0, 1e-9);
  // The filtered peak of the smooth head on the tail: the exact sum, within 1 %.
  const double exact = 100.0 + 20.0 + (30.0 - 20.0) * std::exp(-0.5 / 0.3);
  EXPECT_NEAR(L.peak_N, exact, 0.01 * exact);
  EXPECT_NEAR(L.peak_time_s, 1.5, 0.01);
  EXPECT_NEAR(L.peak_raw_N, exact, 0.01 * exact);
  ASSERT_TRUE(L.settled) << (L.not_settled_reasons.empty() ? "" : L.not_settled_reasons[0]);
  ASSERT_TRUE(L.static_N);
  EXPECT_NEAR(*L.static_N, 20.0, 0.01);
  ASSERT_TRUE(L.amplification);
  EXPECT_NEAR(*L.amplification, L.peak_N / 20.0, 1e-9);
  ASSERT_TRUE(L.settled_from_s);
  // The last time the unfiltered record is outside 20 N +- 10 %.
  double last_out = 0.0;
  for (std::size_t i = 0; i < s.t.size(); ++i) {
    if (std::abs(s.f[i] - 20.0) > 2.0) last_out = s.t[i];
  }
  EXPECT_NEAR(*L.settled_from_s, last_out, 0.02);
  EXPECT_NEAR(L.window_start_s, 9.0, 1e-9);
}

TEST(Loads, ANeverSettlingRecordHasNoStaticLoad) {
  Series s = impact(10.0, 1.0, 1.2, 100.0, 20.0, 0.0);
  for (std::size_t i = 0; i < s.t.size(); ++i) {
    if (s.t[i] > 1.0) s.f[i] += 8.0 * std::sin(2 * std::numbers::pi * 0.7 * s.t[i]);
  }
  const LoadFigures L = run(s);
  EXPECT_FALSE(L.settled);
  EXPECT_FALSE(L.static_N);
  EXPECT_FALSE(L.amplification);
  ASSERT_FALSE(L.not_settled_reasons.empty());
  EXPECT_NE(L.not_settled_reasons[0].find("still varies"), std::string::npos);
}

// A field pier's loads are read in kN: the reason names them so, never as 3.637e+04 N.
TEST(Loads, AFieldScaleRecordIsDescribedInKilonewtons) {
  Series s = impact(10.0, 1.0, 1.2, 4.0e5, 6.0e4, 0.0);
  for (std::size_t i = 0; i < s.t.size(); ++i) {
    if (s.t[i] > 1.0) s.f[i] += 2.4e4 * std::sin(2 * std::numbers::pi * 0.7 * s.t[i]);
  }
  const LoadFigures L = run(s);
  ASSERT_FALSE(L.not_settled_reasons.empty());
  const std::string& why = L.not_settled_reasons[0];
  EXPECT_NE(why.find(" kN about a mean of "), std::string::npos) << why;
  EXPECT_EQ(why.find("e+0"), std::string::npos) << why;
}

TEST(Loads, ADepositStillMovingIsNotSettled) {
  // The force is steady but the debris at the pier still moves at 10 % of the approach speed.
  const Series s = impact(10.0, 1.0, 1.2, 100.0, 20.0, 0.2);
  const LoadFigures L = run(s);
  EXPECT_FALSE(L.settled);
  EXPECT_FALSE(L.static_N);
  ASSERT_EQ(L.not_settled_reasons.size(), 1u);
  EXPECT_NE(L.not_settled_reasons[0].find("still moves"), std::string::npos);
  // Its neighbour: 1 % of the approach speed is at rest.
  EXPECT_TRUE(run(impact(10.0, 1.0, 1.2, 100.0, 20.0, 0.02)).settled);
}

TEST(Loads, PracticallyZeroStaticLoadGivesNoAmplification) {
  const Series s = impact(10.0, 1.0, 1.2, 100.0, 0.5, 0.0);
  const LoadFigures L = run(s);
  ASSERT_TRUE(L.settled);
  EXPECT_NEAR(*L.static_N, 0.5, 0.01);
  EXPECT_FALSE(L.amplification);
  EXPECT_FALSE(L.amplification_note.empty());
}

TEST(Loads, AFlowThatNeverArrives) {
  Series s;
  for (int i = 0; i < 3000; ++i) {
    s.t.push_back(i / kRate);
    s.f.push_back(0.0);
    s.v.push_back(kNaN);
  }
  const LoadFigures L = run(s);
  EXPECT_FALSE(L.reached);
  EXPECT_FALSE(L.static_N);
  EXPECT_EQ(L.peak_N, 0.0);
}

TEST(Loads, ShortRecordIsNotSettled) {
  // 0.15 s after the arrival cannot show a static tail: shorter than twice the window.
  const Series s = impact(0.15, 0.05, 0.1, 100.0, 20.0, 0.0);
  const LoadFigures L = run(s);
  EXPECT_FALSE(L.settled);
}

// The settle margin is the factor by which the tightest criterion passes: a steady deposit with
// a small ripple passes the +-10 % band by the ratio of the band to the ripple; a ripple just
// inside or just outside the band is marginal either way; a record too short to judge has none.
TEST(Loads, SettleMarginMeasuresHowFirmlyTheTestPasses) {
  auto rippled = [](double amplitude) {
    Series s = impact(10.0, 1.0, 1.2, 100.0, 20.0, 0.0);
    for (std::size_t i = 0; i < s.t.size(); ++i) {
      if (s.t[i] > 1.0) s.f[i] += amplitude * std::sin(2 * std::numbers::pi * 2.0 * s.t[i]);
    }
    return run(s);
  };
  const LoadFigures firm = rippled(0.2);  // +-1 % of 20 N: ten times inside the band
  ASSERT_TRUE(firm.settled);
  ASSERT_TRUE(firm.settle_margin);
  EXPECT_NEAR(*firm.settle_margin, 10.0, 0.5);
  EXPECT_FALSE(firm.settle_marginal);
  const LoadFigures inside = rippled(1.6);  // +-8 %: passes by 1.25
  ASSERT_TRUE(inside.settled);
  EXPECT_NEAR(*inside.settle_margin, 1.25, 0.05);
  EXPECT_TRUE(inside.settle_marginal);
  const LoadFigures outside = rippled(2.5);  // +-12.5 %: fails by 0.8
  EXPECT_FALSE(outside.settled);
  ASSERT_TRUE(outside.settle_margin);
  EXPECT_NEAR(*outside.settle_margin, 0.8, 0.03);
  EXPECT_TRUE(outside.settle_marginal);
  const LoadFigures far = rippled(8.0);  // +-40 %: fails clearly
  EXPECT_NEAR(*far.settle_margin, 0.25, 0.01);
  EXPECT_FALSE(far.settle_marginal);
  // The moving deposit: 10 % of the approach speed against the 2 % allowed.
  const LoadFigures moving = run(impact(10.0, 1.0, 1.2, 100.0, 20.0, 0.2));
  EXPECT_NEAR(*moving.settle_margin, 0.2, 0.01);
  EXPECT_FALSE(run(impact(0.15, 0.05, 0.1, 100.0, 20.0, 0.0)).settle_margin);
}

// Practically nothing rests against the pier, but debris still passing strikes it for 0.3 s of
// the final second and moves near it: the static load is a settled zero (mean and median below
// 2 % of the peak), the note names the strike; a tail resting at 20 N with the same strike is not
// settled.
TEST(Loads, PassingDebrisOverAnEmptyPierIsASettledZero) {
  auto struck = [](double rest) {
    Series s = impact(10.0, 1.0, 1.2, 100.0, rest, 0.0);
    for (std::size_t i = 0; i < s.t.size(); ++i) {
      if (s.t[i] > 9.3 && s.t[i] < 9.6) {
        s.f[i] += 8.0 * std::sin(std::numbers::pi * (s.t[i] - 9.3) / 0.3);
        s.v[i] = 0.3;  // 15 % of the approach speed
      }
    }
    return run(s);
  };
  const LoadFigures empty = struck(0.2);
  ASSERT_TRUE(empty.settled) << (empty.not_settled_reasons.empty() ? ""
                                                                   : empty.not_settled_reasons[0]);
  EXPECT_TRUE(empty.static_is_zero);
  EXPECT_GT(empty.window_max_N, 5.0);
  EXPECT_LT(empty.window_median_abs_N, 0.5);
  EXPECT_NE(empty.amplification_note.find("still passing"), std::string::npos)
      << empty.amplification_note;
  ASSERT_TRUE(empty.settle_margin);
  EXPECT_GT(*empty.settle_margin, 1.0);
  EXPECT_FALSE(struck(20.0).settled);
}

// A few particles brushing the pier give a force that is not zero but stays below the reach
// threshold: contact, not reached, and nothing but the peak is given; above it the record is
// assessed as before.
TEST(Loads, ABrushBelowTheReachThresholdIsNotReached) {
  const Series s = impact(3.0, 1.0, 1.5, 0.4, 0.05, 0.0);
  const LoadFigures below = assess_loads(s.t, s.f, s.v, kRate, LowPassFilter{}, {}, 1.0);
  EXPECT_TRUE(below.contact);
  EXPECT_FALSE(below.reached);
  EXPECT_EQ(below.reach_threshold_N, 1.0);
  EXPECT_GT(below.peak_N, 0.0);
  EXPECT_LT(below.peak_N, 1.0);
  EXPECT_FALSE(below.static_N);
  EXPECT_EQ(below.approach_velocity_m_s, 0.0);
  ASSERT_FALSE(below.not_settled_reasons.empty());
  EXPECT_NE(below.not_settled_reasons.front().find("did not reach the pier"), std::string::npos);
  const LoadFigures above = assess_loads(s.t, s.f, s.v, kRate, LowPassFilter{}, {}, 0.1);
  EXPECT_TRUE(above.reached);
  EXPECT_GT(above.approach_velocity_m_s, 0.0);
  // without a threshold any contact counts, as before
  EXPECT_TRUE(run(s).reached);
}
