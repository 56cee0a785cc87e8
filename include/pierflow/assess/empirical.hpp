#pragma once
// Empirical debris-flow load formulas used as cross-checks beside the simulated loads
// (docs/assessment.md §2, §4, §5). Each is a small stateless law in SI units with its source;
// where the coefficient could not be checked against the primary source, docs/assessment.md says
// so. None of them is simulated: they are printed beside the simulation, labelled empirical.
#include <cmath>

namespace pierflow::assess::empirical {

inline constexpr double kGravity_m_s2 = 9.81;

// Hydrodynamic impact force F = alpha rho v^2 h D, N (alpha: 2.0 Watanabe & Ikeya 1981;
// 2.5 GEO Report 270, Kwan 2012; 3-5 Zhang 1993, Jiangjia Ravine field measurements).
inline double hydrodynamic_force_N(double alpha, double rho_kg_m3, double v_m_s, double h_m,
                                   double width_m) {
  return alpha * rho_kg_m3 * v_m_s * v_m_s * h_m * width_m;
}

// Chinese code DZ/T 0239-2004 slurry impact pressure sigma = lambda (gamma / g) v^2 sin(beta), Pa,
// with gamma / g = rho; lambda the shape factor of the struck face (circular 1.0, rectangular
// 1.33, square 1.47) and beta the angle between the flow and the face (90 deg head-on).
inline double dzt0239_pressure_Pa(double lambda, double rho_kg_m3, double v_m_s, double beta_rad) {
  return lambda * rho_kg_m3 * v_m_s * v_m_s * std::sin(beta_rad);
}

// Hübl & Holzinger (2003) impact pressure p = 5 rho v^0.8 (g h)^0.6, Pa (SI units, from
// miniaturised flume tests; the exponents make it dimensional).
inline double hubl_holzinger_pressure_Pa(double rho_kg_m3, double v_m_s, double h_m) {
  return 5.0 * rho_kg_m3 * std::pow(v_m_s, 0.8) * std::pow(kGravity_m_s2 * h_m, 0.6);
}

// Cui et al. (2015) Froude-dependent coefficient alpha = 5.3 Fr^-1.5 of F = alpha rho v^2 h D.
inline double cui_alpha(double froude) {
  return 5.3 * std::pow(froude, -1.5);
}

// Froude number Fr = v / sqrt(g h cos(theta)) (theta the bed slope).
inline double froude(double v_m_s, double h_m, double slope_rad = 0.0) {
  return v_m_s / std::sqrt(kGravity_m_s2 * h_m * std::cos(slope_rad));
}

// Static (hydrostatic) force of a deposit of depth h on a pier of width D,
// F = 0.5 k rho g h^2 D, N; k = 1 for fluid-like debris at rest (GEO Report 270 static load).
inline double static_force_N(double k, double rho_kg_m3, double h_m, double width_m) {
  return 0.5 * k * rho_kg_m3 * kGravity_m_s2 * h_m * h_m * width_m;
}

// Boulder impact by the Hertz contact equation in the form of GEO Report 270 (Kwan 2012, eq.
// for rigid barriers): F = K_c 4000 v^1.2 r^2 kN with v in m/s and r the boulder radius in m,
// K_c = 0.1 the load-reduction factor for a rigid reinforced-concrete structure. Returns N.
inline double boulder_hertz_force_N(double k_c, double v_m_s, double radius_m) {
  return 1000.0 * k_c * 4000.0 * std::pow(v_m_s, 1.2) * radius_m * radius_m;
}

// Empirical run-up (climbing height) of debris against an obstacle, dh = 1.6 v^2 / (2 g)
// sin(beta), m (Chinese practice; beta the angle of the struck face to the flow).
inline double runup_empirical_m(double v_m_s, double beta_rad) {
  return 1.6 * v_m_s * v_m_s / (2.0 * kGravity_m_s2) * std::sin(beta_rad);
}

// Local pier scour by the CSU equation of HEC-18 (Arneson et al. 2012; as given in the HEC-RAS
// Hydraulic Reference Manual, "Computing pier scour with the CSU equation"):
// y_s = 2.0 K1 K2 K3 a^0.65 y1^0.35 Fr1^0.43, m; K1 nose shape (square 1.1, round or
// cylinder 1.0, sharp 0.9), K2 = (cos(theta) + L/a sin(theta))^0.65 angle of attack, K3 bed
// condition (1.1 clear-water and plane bed). For round-nosed piers aligned with the flow
// y_s <= 2.4 a when Fr1 <= 0.8 and <= 3.0 a above. K1 is that of the nose only up to 5 deg of
// attack; beyond, K2 dominates and K1 = 1.0 (HEC-18 Table 7.1, note 1).
inline constexpr double kHec18NoseAttack_deg = 5.0;
inline double hec18_k1(bool square_nose, double attack_deg) {
  return square_nose && std::abs(attack_deg) <= kHec18NoseAttack_deg ? 1.1 : 1.0;
}
inline double hec18_k2(double length_m, double width_m, double attack_rad) {
  return std::pow(std::abs(std::cos(attack_rad)) +
                      std::min(length_m / width_m, 12.0) * std::abs(std::sin(attack_rad)),
                  0.65);
}
inline double hec18_scour_m(double k1, double k2, double k3, double width_m, double depth_m,
                            double froude) {
  return 2.0 * k1 * k2 * k3 * std::pow(width_m, 0.65) * std::pow(depth_m, 0.35) *
         std::pow(froude, 0.43);
}

// Reynolds number of the flow, Re = v rho L / eta (docs/theory.md eq. 24; L the flow depth).
inline double reynolds(double v_m_s, double rho_kg_m3, double length_m, double eta_Pa_s) {
  return v_m_s * rho_kg_m3 * length_m / eta_Pa_s;
}

}  // namespace pierflow::assess::empirical
