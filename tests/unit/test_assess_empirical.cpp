// The empirical laws against values worked by hand, and HEC-18's K2 against its table.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "pierflow/assess/empirical.hpp"

using namespace pierflow::assess::empirical;

TEST(Empirical, ImpactFormulas) {
  EXPECT_DOUBLE_EQ(hydrodynamic_force_N(2.0, 1000.0, 2.0, 1.0, 1.5), 12000.0);
  EXPECT_DOUBLE_EQ(dzt0239_pressure_Pa(1.33, 2000.0, 3.0, 0.5 * std::numbers::pi), 1.33 * 18000.0);
  EXPECT_NEAR(dzt0239_pressure_Pa(1.0, 2000.0, 3.0, std::numbers::pi / 6.0), 9000.0, 1e-9);
  EXPECT_NEAR(hubl_holzinger_pressure_Pa(1000.0, 2.0, 1.0),
              5.0 * 1000.0 * std::pow(2.0, 0.8) * std::pow(9.81, 0.6), 1e-9);
  EXPECT_DOUBLE_EQ(cui_alpha(1.0), 5.3);
  EXPECT_NEAR(cui_alpha(4.0), 5.3 / 8.0, 1e-12);
  EXPECT_NEAR(froude(3.0, 0.9174311926605505), 1.0, 1e-12);  // v^2 = g h
  EXPECT_NEAR(static_force_N(1.0, 2000.0, 2.0, 1.5), 0.5 * 2000.0 * 9.81 * 4.0 * 1.5, 1e-9);
  // 0.1 x 4000 x 1^1.2 x 0.5^2 = 100 kN.
  EXPECT_NEAR(boulder_hertz_force_N(0.1, 1.0, 0.5), 1e5, 1e-6);
  EXPECT_NEAR(runup_empirical_m(4.0, 0.5 * std::numbers::pi), 1.6 * 16.0 / 19.62, 1e-12);
  EXPECT_NEAR(reynolds(2.0, 1500.0, 0.5, 1.0), 1500.0, 1e-12);
}

TEST(Empirical, Hec18ScourAndItsK2Table) {
  // K1 (Table 7.1): 1.1 for a square nose up to 5 deg of attack, 1.0 beyond (note 1) and for
  // round noses
  EXPECT_DOUBLE_EQ(hec18_k1(true, 0.0), 1.1);
  EXPECT_DOUBLE_EQ(hec18_k1(true, -5.0), 1.1);
  EXPECT_DOUBLE_EQ(hec18_k1(true, 5.5), 1.0);
  EXPECT_DOUBLE_EQ(hec18_k1(true, 30.0), 1.0);
  EXPECT_DOUBLE_EQ(hec18_k1(false, 0.0), 1.0);
  EXPECT_DOUBLE_EQ(hec18_k2(4.0, 1.0, 0.0), 1.0);
  // HEC-18 K2 table, L/a = 4: 1.5 at 15 deg, 2.0 at 30 deg, 2.3 at 45 deg, 2.5 at 90 deg.
  const double deg = std::numbers::pi / 180.0;
  EXPECT_NEAR(hec18_k2(4.0, 1.0, 15 * deg), 1.5, 0.08);
  EXPECT_NEAR(hec18_k2(4.0, 1.0, 30 * deg), 2.0, 0.1);
  EXPECT_NEAR(hec18_k2(4.0, 1.0, 45 * deg), 2.3, 0.1);
  EXPECT_NEAR(hec18_k2(4.0, 1.0, 90 * deg), 2.5, 0.1);
  // y_s = 2 x 1 x 1 x 1.1 x 2^0.65 x 3^0.35 x 0.5^0.43.
  EXPECT_NEAR(hec18_scour_m(1.0, 1.0, 1.1, 2.0, 3.0, 0.5),
              2.2 * std::pow(2.0, 0.65) * std::pow(3.0, 0.35) * std::pow(0.5, 0.43), 1e-12);
}
