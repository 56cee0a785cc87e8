#include "pierflow/study/richardson.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

namespace pierflow::study {

std::string_view to_string(ConvergenceStatus status) {
  switch (status) {
    case ConvergenceStatus::monotone:
      return "monotone";
    case ConvergenceStatus::not_monotone:
      return "not monotone";
    case ConvergenceStatus::diverging:
      return "monotone, no positive order";
    case ConvergenceStatus::converged:
      return "no change";
    case ConvergenceStatus::too_few_points:
      return "fewer than 3 points";
    case ConvergenceStatus::degenerate:
      return "degenerate";
    case ConvergenceStatus::mixed_piers:
      return "governing pier differs between the runs";
  }
  return "?";
}

namespace {

// r21^p (r32^p - 1) / (r21^p - 1), with expm1 for accuracy at small p.
double change_ratio(double p, double r21, double r32) {
  return std::exp(p * std::log(r21)) * std::expm1(p * std::log(r32)) /
         std::expm1(p * std::log(r21));
}

}  // namespace

Extrapolation richardson(std::span<const LadderPoint> ladder) {
  std::vector<LadderPoint> points;
  for (const LadderPoint& p : ladder) {
    if (std::isfinite(p.dx_m) && p.dx_m > 0.0 && std::isfinite(p.value)) points.push_back(p);
  }
  std::sort(points.begin(), points.end(),
            [](const LadderPoint& a, const LadderPoint& b) { return a.dx_m < b.dx_m; });
  Extrapolation out;
  if (points.size() < 3) return out;
  const double h1 = points[0].dx_m, h2 = points[1].dx_m, h3 = points[2].dx_m;
  const double f1 = points[0].value, f2 = points[1].value, f3 = points[2].value;
  if (!(h1 < h2 && h2 < h3)) {
    out.status = ConvergenceStatus::degenerate;
    return out;
  }
  const double e21 = f2 - f1, e32 = f3 - f2;
  if (e21 == 0.0 && e32 == 0.0) {
    out.status = ConvergenceStatus::converged;
    out.extrapolated = f1;
    return out;
  }
  if (e21 == 0.0 || e32 == 0.0) {
    out.status = ConvergenceStatus::degenerate;
    return out;
  }
  const double ratio = e32 / e21;
  if (ratio < 0.0) {
    out.status = ConvergenceStatus::not_monotone;
    return out;
  }
  const double r21 = h2 / h1, r32 = h3 / h2;
  // Bracket the order: the ratio at p -> 0 is ln r32 / ln r21, and it grows without bound.
  double lo = 0.0, hi = 1.0;
  if (!(ratio > std::log(r32) / std::log(r21))) {
    out.status = ConvergenceStatus::diverging;
    return out;
  }
  while (change_ratio(hi, r21, r32) < ratio) {
    hi *= 2.0;
    if (hi > 1024.0) {
      out.status = ConvergenceStatus::degenerate;
      return out;
    }
  }
  for (int k = 0; k < 200 && hi - lo > 1e-14 * hi; ++k) {
    const double mid = 0.5 * (lo + hi);
    (change_ratio(mid, r21, r32) < ratio ? lo : hi) = mid;
  }
  const double p = 0.5 * (lo + hi);
  out.status = ConvergenceStatus::monotone;
  out.order = p;
  out.extrapolated = f1 + (f1 - f2) / std::expm1(p * std::log(r21));
  return out;
}

std::optional<double> relative_change(double value, double reference) {
  if (!std::isfinite(value) || !std::isfinite(reference) || reference == 0.0) return std::nullopt;
  return (value - reference) / std::abs(reference);
}

}  // namespace pierflow::study
