// The step instantiations for the cubic spline kernel (one translation unit per kernel, so that
// the effect combinations compile in parallel).
#include "step.hpp"
#include "step_pick.hpp"

namespace pierflow::sph {

StepFn pick_cubic_spline_step(const EffectSet& e) {
  return pick_step<CubicSpline>(e);
}

}  // namespace pierflow::sph
