// Initial particle sets: exact counts, and relaxed (glass) sets much more uniform than their
// random start, judged by the summation density the solver computes on them.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "modules/sph/initial_conditions.hpp"
#include "modules/sph/solver.hpp"

namespace rb::sph {
namespace {

// Relative spread (standard deviation / mean) of the summation density of a periodic box.
double density_spread(const ic::Points& pts, double lx, double ly) {
  GasStore s;
  const double m = pts.area_per_point_m2;  // rho = 1 target
  for (std::size_t k = 0; k < pts.x.size(); ++k)
    add_particle(s, pts.x[k], pts.y[k], 0, 0, m, 1.2 * std::sqrt(m), 1.0, 0);
  Boundaries b;
  b.x = {BoundaryKind::periodic, 0.0, lx};
  b.y = {BoundaryKind::periodic, 0.0, ly};
  GasDynamics g(s, {IdealGas{1.4}}, SchemeParams{}, b);
  g.initialise();
  double sum = 0, sum2 = 0;
  for (std::size_t i = 0; i < s.count; ++i) {
    sum += s.rho[i];
    sum2 += s.rho[i] * s.rho[i];
  }
  const double mean = sum / s.count;
  return std::sqrt(std::max(0.0, sum2 / s.count - mean * mean)) / mean;
}

TEST(SphInitialConditions, RelaxedGlassIsNearlyUniform) {
  const double spread_random = density_spread(ic::relaxed_box(0, 1, 0, 1, 900, 5u, 0), 1, 1);
  const double spread_glass = density_spread(ic::relaxed_box(0, 1, 0, 1, 900, 5u, 200), 1, 1);
  std::printf("density spread: random %.4f, relaxed glass %.4f\n", spread_random, spread_glass);
  EXPECT_GT(spread_random, 0.1);
  EXPECT_LT(spread_glass, 0.02);
}

TEST(SphInitialConditions, DiscSetsHoldExactlyTheRequestedCount) {
  const ic::Points rings = ic::disc_rings(0, 0, 0.825e-3, 2430);
  EXPECT_EQ(rings.x.size(), 2430u);
  const ic::Points glass = ic::relaxed_disc(0, 0, 0.825e-3, 2430, 3u, 60);
  EXPECT_EQ(glass.x.size(), 2430u);
  for (const ic::Points* p : {&rings, &glass}) {
    double rmax = 0;
    for (std::size_t k = 0; k < p->x.size(); ++k) rmax = std::max(rmax, std::hypot(p->x[k], p->y[k]));
    // The outermost points sit about half a spacing inside the radius.
    const double dx = std::sqrt(std::numbers::pi * 0.825e-3 * 0.825e-3 / 2430);
    EXPECT_LT(rmax, 0.825e-3);
    EXPECT_GT(rmax, 0.825e-3 - dx);
  }
}

}  // namespace
}  // namespace rb::sph
