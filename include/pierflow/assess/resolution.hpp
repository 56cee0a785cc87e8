#pragma once
// Whether the quantities the empirical figures and the verdict rest on are resolved by the run
// (docs/assessment.md, "Resolution of the inputs"): the approach flow depth at the pier in
// particle spacings, the pier's width normal to the flow in spacings, and the number of fluid
// particles behind the sampled approach velocity and density. A figure resting on an unresolved
// quantity is marked, and the verdict checks and rules built on it are withheld. Pure functions.
#include <cstddef>
#include <initializer_list>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace pierflow::assess {

// Thresholds (pierflow choices, docs/assessment.md): a depth of two spacings holds two particle
// layers, the least from which a depth-averaged figure such as Fr means more than the position
// of one layer; a pier five spacings wide has its face described by more than the kernel
// support of a few particles; ten particles make a mean whose single-particle scatter is a third
// of one particle's.
inline constexpr double kMinFlowDepth_dx = 2.0;
inline constexpr double kMinPierWidth_dx = 5.0;
inline constexpr std::size_t kMinSampleParticles = 10;
// What to do about an unresolved quantity.
inline constexpr std::string_view kRefineAdvice = "refine with pierflow study or a finer preset";

enum class Quantity { flow_depth, velocity, density, pier_width };

struct QuantityResolution {
  Quantity quantity = Quantity::flow_depth;
  std::string key;   // "flow_depth": the summary.json name
  std::string name;  // "the flow depth at the pier"
  std::string unit;  // "dx" | "particles"
  // The quantity in spacings or particles; none when it was not measured or counted (no flow
  // depth upstream of the pier, no snapshot), which the assessment reports on its own.
  std::optional<double> value;
  double needed = 0.0;
  bool resolved = true;               // value >= needed, or nothing to judge
  std::string how;                    // how the value was taken
  std::vector<std::string> rests_on;  // the figures that rest on it
};

struct Resolution {
  std::vector<QuantityResolution> quantities;  // empty: nothing judged, all taken as resolved

  // The quantity if it is judged and unresolved; nullptr otherwise.
  const QuantityResolution* unresolved(Quantity q) const;
  bool resolved(Quantity q) const { return unresolved(q) == nullptr; }
  bool all_resolved() const;
};

// What the resolution is judged from.
struct ResolutionInputs {
  double dx_m = 0.0;
  std::optional<double> flow_depth_m;  // none: not measured upstream of the pier
  double pier_width_m = 0.0;           // normal to the flow
  std::optional<std::size_t> velocity_particles, density_particles;  // none: not counted
  std::string velocity_how, density_how;
};

Resolution judge_resolution(const ResolutionInputs& in);

// "the flow depth at the pier, 1.3 dx, below the 2 dx needed"
std::string unresolved_text(const QuantityResolution& q);

// The note a figure resting on `quantities` carries: "" when each is resolved, else
// "unresolved: rests on the flow depth at the pier, 1.3 dx, below the 2 dx needed; refine with
// pierflow study or a finer preset".
std::string resolution_note(const Resolution& r, std::initializer_list<Quantity> quantities);
// The same without the "unresolved: " head: "rests on ...; refine with ..." ("" when resolved).
std::string rests_on_text(const Resolution& r, const std::vector<Quantity>& quantities);
std::string resolution_note(const Resolution& r, const std::vector<Quantity>& quantities);

// What the simulated loads rest on. The static load: the pier's width (the face its pressure acts
// on). The peak load also on the flow depth at the pier: a surge one or two particle layers deep
// strikes as single particles, and its filtered peak moves with any perturbation of the run
// (docs/accuracy.md, "The regularisation cap" and "The static load under refinement").
inline const std::vector<Quantity> kStaticLoadRestsOn = {Quantity::pier_width};
inline const std::vector<Quantity> kPeakLoadRestsOn = {Quantity::flow_depth, Quantity::pier_width};

}  // namespace pierflow::assess
