#pragma once
// The compiled steps of each kernel, one per effect combination (step.hpp).
#include "pierflow/sph/settings.hpp"
#include "solver_state.hpp"

namespace pierflow::sph {

StepFn pick_cubic_spline_step(const EffectSet& e);
StepFn pick_wendland_c2_step(const EffectSet& e);

}  // namespace pierflow::sph
