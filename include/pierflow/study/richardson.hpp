#pragma once
// Richardson extrapolation of a figure over a refinement ladder (docs/accuracy.md) with the
// observed order of convergence, for refinement ratios that need not be equal: the procedure of
// Celik et al. (2008, J. Fluids Eng. 130(7) 078001, eqs. 1-4) with the order solved exactly.
//
// From the three finest spacings h1 < h2 < h3 with values f1, f2, f3 and the model
// f(h) = f0 + C h^p:  e21 = f2 - f1, e32 = f3 - f2, r21 = h2 / h1, r32 = h3 / h2,
//   e32 / e21 = r21^p (r32^p - 1) / (r21^p - 1)                         (order p)
//   f0 = f1 + (f1 - f2) / (r21^p - 1)                                   (extrapolated value)
// The right-hand side of the first equation rises strictly with p from ln r32 / ln r21 (p -> 0)
// to infinity, so a positive order exists, and is unique, when e32 / e21 exceeds that bound.
#include <optional>
#include <span>
#include <string_view>

namespace pierflow::study {

struct LadderPoint {
  double dx_m = 0.0;
  double value = 0.0;
};

enum class ConvergenceStatus {
  monotone,        // e32 / e21 > 0 and a positive order: order and extrapolated value given
  not_monotone,    // the changes alternate in sign (e32 / e21 < 0)
  diverging,       // monotone, but the changes do not shrink with h: no positive order
  converged,       // the three finest values are equal: f0 = f1, no order
  too_few_points,  // fewer than three finite values at distinct spacings
  degenerate,      // one change is zero and the other not, or equal spacings
  mixed_piers,     // the rungs' figures are of different piers (the governing one changed)
};

std::string_view to_string(ConvergenceStatus status);

struct Extrapolation {
  ConvergenceStatus status = ConvergenceStatus::too_few_points;
  std::optional<double> order;         // observed order p
  std::optional<double> extrapolated;  // f0
};

// From the three finest points of `ladder` (any order; non-finite values are left out).
Extrapolation richardson(std::span<const LadderPoint> ladder);

// (value - reference) / |reference|; nothing when the reference is 0 or either is not finite.
std::optional<double> relative_change(double value, double reference);

}  // namespace pierflow::study
