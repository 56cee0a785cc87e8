#include "pierflow/assess/resolution.hpp"

#include <algorithm>

#include <fmt/format.h>
#include <fmt/ranges.h>

namespace pierflow::assess {

const QuantityResolution* Resolution::unresolved(Quantity q) const {
  for (const QuantityResolution& r : quantities) {
    if (r.quantity == q && !r.resolved) return &r;
  }
  return nullptr;
}

bool Resolution::all_resolved() const {
  return std::all_of(quantities.begin(), quantities.end(),
                     [](const QuantityResolution& q) { return q.resolved; });
}

Resolution judge_resolution(const ResolutionInputs& in) {
  Resolution r;
  auto add = [&](Quantity q, std::string key, std::string name, std::string unit,
                 std::optional<double> value, double needed, std::string how,
                 std::vector<std::string> rests_on) {
    QuantityResolution x;
    x.quantity = q;
    x.key = std::move(key);
    x.name = std::move(name);
    x.unit = std::move(unit);
    x.value = value;
    x.needed = needed;
    // a little slack, so that a depth written as 2 dx counts as 2 dx whatever its rounding
    x.resolved = !value || *value >= needed * (1.0 - 1e-9);
    x.how = std::move(how);
    x.rests_on = std::move(rests_on);
    r.quantities.push_back(std::move(x));
  };
  const double dx = in.dx_m > 0.0 ? in.dx_m : 1.0;
  add(Quantity::flow_depth, "flow_depth", "the flow depth at the pier", "dx",
      in.flow_depth_m ? std::optional<double>(*in.flow_depth_m / dx) : std::nullopt,
      kMinFlowDepth_dx, "approach flow depth h over the particle spacing",
      {"the simulated peak load", "Fr", "Re and the regime", "the empirical peak-load cross-checks",
       "the empirical run-up", "the HEC-18 local scour",
       "the Froude-number, deposit and foundation-depth checks"});
  add(Quantity::velocity, "velocity_sample", "the approach-velocity sample", "particles",
      in.velocity_particles ? std::optional<double>(static_cast<double>(*in.velocity_particles))
                            : std::nullopt,
      static_cast<double>(kMinSampleParticles), in.velocity_how,
      {"Fr", "Re and the regime", "the empirical peak-load cross-checks", "the empirical run-up",
       "the HEC-18 local scour", "the boulder impact",
       "the Froude-number and foundation-depth checks"});
  add(Quantity::density, "density_sample", "the density sample", "particles",
      in.density_particles ? std::optional<double>(static_cast<double>(*in.density_particles))
                           : std::nullopt,
      static_cast<double>(kMinSampleParticles), in.density_how,
      {"Re and the regime", "the empirical peak-load cross-checks"});
  add(Quantity::pier_width, "pier_width", "the pier width normal to the flow", "dx",
      in.pier_width_m / dx, kMinPierWidth_dx,
      "impact face's projected width D over the particle spacing",
      {"the simulated loads on the pier", "the design loads", "the HEC-18 local scour",
       "the foundation-depth check"});
  return r;
}

std::string unresolved_text(const QuantityResolution& q) {
  const double v = q.value.value_or(0.0);
  const std::string value = q.unit == "dx" ? fmt::format("{:.2g} dx", v)
                                           : fmt::format("{:g} particle{}", v, v == 1.0 ? "" : "s");
  const std::string needed =
      q.unit == "dx" ? fmt::format("{:g} dx", q.needed) : fmt::format("{:g} particles", q.needed);
  return fmt::format("{}, {}, below the {} needed", q.name, value, needed);
}

std::string rests_on_text(const Resolution& r, const std::vector<Quantity>& quantities) {
  std::vector<std::string> parts;
  for (Quantity q : quantities) {
    if (const QuantityResolution* u = r.unresolved(q)) parts.push_back(unresolved_text(*u));
  }
  if (parts.empty()) return "";
  return fmt::format("rests on {}; {}", fmt::join(parts, " and on "), kRefineAdvice);
}

std::string resolution_note(const Resolution& r, const std::vector<Quantity>& quantities) {
  const std::string text = rests_on_text(r, quantities);
  return text.empty() ? text : "unresolved: " + text;
}

std::string resolution_note(const Resolution& r, std::initializer_list<Quantity> quantities) {
  return resolution_note(r, std::vector<Quantity>(quantities));
}

}  // namespace pierflow::assess
