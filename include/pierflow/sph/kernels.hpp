#pragma once
// SPH smoothing kernels in 3-D (docs/theory.md §2). Each kernel is a stateless policy type with the
// dimensionless shape f(q), q = r / h, so that W(r, h) = sigma / h^3 * f(q) with compact support
// r < 2h. The neighbour loops take the kernel as a template parameter: no per-pair dispatch.
#include <algorithm>
#include <cmath>
#include <numbers>
#include <string_view>

namespace pierflow::sph {

enum class KernelKind { cubic_spline, wendland_c2 };

std::string_view to_string(KernelKind kind);

// Cubic B-spline, Monaghan & Lattanzio (1985), 3-D normalisation sigma = 1 / pi:
//   f(q) = 1 - 3/2 q^2 + 3/4 q^3 (q < 1),  (2 - q)^3 / 4 (1 <= q < 2),  0 beyond.
// The inner polynomial lies below the outer one for q < 1 (by (1 - q)^3) and above it beyond
// (by (q - 1)^3, and above 0 past q = 2), so the piecewise function is the smaller of the two,
// each evaluated exactly as in the piecewise form; likewise for f'(q) / q. The pair loops thus
// evaluate the kernel without a branch.
struct CubicSpline {
  static constexpr double support_over_h = 2.0;
  static constexpr double sigma = 1.0 / std::numbers::pi;

  static constexpr double f(double q) {
    const double a = std::max(2.0 - q, 0.0);
    return std::min(1.0 - 1.5 * q * q + 0.75 * q * q * q, 0.25 * a * a * a);
  }
  // f'(q) / q: -3 + 9/4 q (q < 1), -3/4 (2 - q)^2 / q (1 <= q < 2), 0 beyond; finite at q = 0,
  // so that grad W = x_ij * sigma / h^5 * (f'(q) / q). The inner line lies below the outer
  // branch, taken with max(q, 1) in the denominator, for q < 1 (by 3/4 q (1 - q)) and above it
  // beyond (by 3 (q - 1)^2 / q).
  static constexpr double df_over_q(double q) {
    const double a = std::max(2.0 - q, 0.0);
    return std::min(-3.0 + 2.25 * q, -0.75 * a * a / std::max(q, 1.0));
  }
};

// Wendland C2, Wendland (1995); 3-D normalisation sigma = 21 / (16 pi) for support 2h
// (Dehnen & Aly 2012, table 1).
// Zero beyond q = 2 by the clamp of 1 - q / 2 at 0.
struct WendlandC2 {
  static constexpr double support_over_h = 2.0;
  static constexpr double sigma = 21.0 / (16.0 * std::numbers::pi);

  static constexpr double f(double q) {
    const double a = std::max(1.0 - 0.5 * q, 0.0);
    const double a2 = a * a;
    return a2 * a2 * (2.0 * q + 1.0);
  }
  static constexpr double df_over_q(double q) {
    const double a = std::max(1.0 - 0.5 * q, 0.0);
    return -5.0 * a * a * a;
  }
};

// Support radius over h of the kernel `kind`, for code that chooses the kernel at run time.
constexpr double support_over_h(KernelKind kind) {
  return kind == KernelKind::cubic_spline ? CubicSpline::support_over_h
                                          : WendlandC2::support_over_h;
}

// A kernel bound to a smoothing length h (m). Evaluations are inline and do not branch.
template <class Shape>
struct Kernel {
  explicit Kernel(double h_m)
      : h(h_m),
        inv_h(1.0 / h_m),
        support(Shape::support_over_h * h_m),
        support2(support * support),
        w_scale(Shape::sigma / (h_m * h_m * h_m)),
        grad_scale(Shape::sigma / (h_m * h_m * h_m * h_m * h_m)) {}

  // W(r, h) in 1/m^3.
  double w(double r) const { return w_scale * Shape::f(r * inv_h); }
  // (dW/dr) / r in 1/m^5, so that grad_i W_ij = (x_i - x_j) * grad_factor(r_ij)  (eq. 11).
  double grad_factor(double r) const { return grad_scale * Shape::df_over_q(r * inv_h); }

  double h;           // smoothing length, m
  double inv_h;       // 1/m
  double support;     // support radius 2h, m
  double support2;    // m^2
  double w_scale;     // sigma / h^3, 1/m^3
  double grad_scale;  // sigma / h^5, 1/m^5
};

}  // namespace pierflow::sph
