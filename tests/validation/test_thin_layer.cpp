// A frictional layer on an incline steeper than its friction, one to ten particles thick
// (docs/validation.md, "Validation"): every thickness slides, at the velocity of the analytic
// film of thin_layer.hpp. It fails today for one to three particles.
#include <gtest/gtest.h>

#include <cstdio>

#include "../verification/thin_layer.hpp"

using namespace pierflow::verification::thin_layer;

TEST(ThinLayer, AFrictionalLayerAboveItsYieldAngleSlidesAtAnyThickness) {
  // Within 20 % of the film's mean velocity after 1 s, for a layer resolved by one to ten
  // particles (one particle spans the film's whole viscous profile).
  constexpr double t_end = 1.0, tolerance = 0.20;
  for (int layers : {1, 2, 3, 10}) {
    const double u = layer_mean_velocity(layers, t_end);
    const double exact = film_mean_velocity(layers * kDx, t_end);
    std::printf(
        "layer of %2d particles (%.2f m): mean velocity %.4f m/s at %.1f s, film %.4f "
        "m/s (%+.1f %%)\n",
        layers, layers * kDx, u, t_end, exact, 100.0 * (u / exact - 1.0));
    EXPECT_NEAR(u, exact, tolerance * exact) << layers << " particles";
  }
}
