// Plastic collapse of a thick cylinder, plane strain, elastic-perfectly-plastic von Mises:
// limit pressure p = (2 / sqrt 3) sigma_y ln(b / a) (Hill, The Mathematical Theory of
// Plasticity, 1950, ch. V; the fully plastic solution with sigma_theta - sigma_r = 2 sigma_y /
// sqrt 3). The inner boundary is driven outwards slowly and the pressure is read from the
// constraint reactions (setup in modules/fem/verification.cpp). The formula is evaluated on the
// current radii: by 3 % inner expansion the wall has thinned enough to lower ln(b / a) by 3.5 %,
// as much as the whole tolerance.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "modules/fem/verification.hpp"

namespace rb::fem {
namespace {

TEST(FemCollapse, LimitPressureWithinThreePercent) {
  const auto samples = verification::thick_cylinder_collapse(8);
  int on_plateau = 0;
  double worst = 0.0;
  for (const auto& s : samples) {
    // Below ~0.5 % expansion the cylinder is still partly elastic: pressure below the limit.
    if (s.inner_strain < 0.002) {
      EXPECT_LT(s.pressure_pa, 0.9 * s.limit_pa);
    }
    if (s.inner_strain < 0.008) continue;
    ++on_plateau;
    worst = std::fmax(worst, std::fabs(s.pressure_pa / s.limit_pa - 1.0));
  }
  std::printf(
      "collapse 8 x 16: %d samples at 0.8-3.5 %% expansion, largest deviation from the "
      "limit pressure %.3f %%\n",
      on_plateau, 100 * worst);
  EXPECT_GE(on_plateau, 25);
  EXPECT_LT(worst, 0.03);  // measured 0.68 %
}

}  // namespace
}  // namespace rb::fem
