// Elastic wave speed: a velocity step travels along a copper strip in uniaxial strain at the
// dilatational speed c = sqrt((lambda + 2 mu) / rho) = 4521.3 m/s (E = 119 GPa, nu = 0.34,
// rho = 8960). Measured from the arrival of half the step at two stations (verification.cpp).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "modules/fem/verification.hpp"

namespace rb::fem {
namespace {

TEST(FemWave, DilatationalSpeedWithinOnePercent) {
  for (int along : {100, 400}) {
    const auto w = verification::bar_wave(along);
    std::printf("wave, %d elements: measured %.2f m/s, exact %.2f m/s, error %+.4f %%\n", along,
                w.measured_m_per_s, w.exact_m_per_s, 100 * w.relative_error());
    EXPECT_LT(std::fabs(w.relative_error()), 0.01) << along << " elements";
  }
}

}  // namespace
}  // namespace rb::fem
