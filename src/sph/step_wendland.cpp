// The step instantiations for the Wendland C2 kernel (see step_cubic.cpp).
#include "step.hpp"
#include "step_pick.hpp"

namespace pierflow::sph {

StepFn pick_wendland_c2_step(const EffectSet& e) {
  return pick_step<WendlandC2>(e);
}

}  // namespace pierflow::sph
