// Lamé thick cylinder under internal pressure, plane strain, elastic: quasi-static solution by
// dynamic relaxation against the exact solution at three mesh resolutions (setup and exact
// solution in modules/fem/verification.cpp).
//
// Quasi-static: the pressure ramps over 1 ms (about 5 periods of the breathing mode, ~0.2 ms) and
// is then held for 2 ms with mass-proportional damping alpha = 3e4 1/s (damping ratio ~0.5 for
// the breathing mode; the amplitude decays by exp(-alpha t / 2) = e^-30 over the hold). Damping
// forces -alpha m v vanish at rest, so they leave the static equilibrium unchanged; the residual
// speed at the end confirms the state is static.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "modules/fem/verification.hpp"

namespace rb::fem {
namespace {

TEST(FemLame, ThickCylinderConvergesToExactSolution) {
  const int meshes[3] = {4, 8, 16};
  verification::LameResult e[3];
  for (int k = 0; k < 3; ++k) {
    e[k] = verification::lame_cylinder(meshes[k]);
    std::printf(
        "Lame %2d x %2d elements: u_r error %.4f %%, hoop stress error %.4f %%, "
        "residual speed %.2e m/s\n",
        meshes[k], 2 * meshes[k], 100 * e[k].displacement_error, 100 * e[k].hoop_error,
        e[k].max_speed_m_per_s);
  }
  const double order_u = std::log2(e[1].displacement_error / e[2].displacement_error);
  const double order_s = std::log2(e[1].hoop_error / e[2].hoop_error);
  std::printf("Lame observed order (8 -> 16): u_r %.2f, hoop stress %.2f\n", order_u, order_s);
  // Speed scale of the solution: u_r(a) / ramp time ~ 1.6e-7 m / 1e-3 s; at rest means far below.
  EXPECT_LT(e[2].max_speed_m_per_s, 1e-9);
  // Required: within 1 % on the finest mesh (measured 0.0026 % and 0.022 %).
  EXPECT_LT(e[2].displacement_error, 0.01);
  EXPECT_LT(e[2].hoop_error, 0.01);
  // Convergence: errors fall with refinement at close to second order (measured 2.09 and 1.61
  // from 8 to 16; 2.4 and 1.75 from 16 to 32 in bench_fem).
  EXPECT_LT(e[1].displacement_error, e[0].displacement_error);
  EXPECT_LT(e[1].hoop_error, e[0].hoop_error);
  EXPECT_GT(order_u, 1.7);
  EXPECT_GT(order_s, 1.3);
}

}  // namespace
}  // namespace rb::fem
