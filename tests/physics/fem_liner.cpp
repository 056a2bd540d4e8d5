// The copper liner ring (inner diameter 5.25 mm, outer 6.45 mm, 4 x 96 elements) under a
// sudden internal pressure of the order the gas gives, with the paper's granite standing in as
// a spring-dashpot support on the outer boundary (or free): elastic rings must stay stable to
// 500 us, plastic rings must either stay stable or stop with the clean distortion message. The
// energy balance is checked on the way. Setup in modules/fem/verification.cpp.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "modules/fem/verification.hpp"

namespace rb::fem {
namespace {

using verification::LinerRun;
using verification::LinerSpec;

LinerRun run_and_print(const LinerSpec& s) {
  const LinerRun r = verification::liner_ring(s);
  const auto& en = r.energies;
  std::printf(
      "liner E %.3g GPa, sigma_y %.3g MPa, p0 %.3g GPa, tau %.3g us, %s: reached %.4g us "
      "in %lld steps%s; W_in %.4g J/m, W_out %.4g J/m, balance %+.3f %% of W_in\n",
      s.youngs_modulus_pa / 1e9, s.yield_stress_pa / 1e6, s.pressure_pa / 1e9, s.decay_s * 1e6,
      s.rock_support ? "granite support" : "free", r.end_s * 1e6, static_cast<long long>(r.steps),
      r.stopped ? " (stopped)" : "", r.inner_work_j, r.outer_work_j,
      100 * en.balance_error() / r.inner_work_j);
  if (r.stopped) std::printf("  %s\n", r.stop_message.c_str());
  return r;
}

// Elastic rings, pressure pulse p0 exp(-t / 1 us), in the rock: stable to 500 us and back to
// rest, the ring having passed on what it received (W_out ~ -W_in).
TEST(FemLiner, ElasticRingInRockStableTo500us) {
  for (double e_pa : {119e9, 11.9e9})
    for (double p0 : {1e9, 15e9}) {
      LinerSpec s;
      s.youngs_modulus_pa = e_pa;
      s.pressure_pa = p0;
      s.decay_s = 1e-6;
      s.end_s = 500e-6;
      const LinerRun r = run_and_print(s);
      EXPECT_FALSE(r.stopped) << r.stop_message;
      EXPECT_EQ(r.end_s, 500e-6);
      EXPECT_TRUE(std::isfinite(r.energies.kinetic) && std::isfinite(r.energies.elastic));
      EXPECT_GT(r.inner_work_j, 0.0);
      EXPECT_LT(r.outer_work_j, 0.0);
      EXPECT_LT(r.max_radius_m, 1.01 * 6.45e-3 / 2);  // no lasting expansion
    }
}

// A free elastic ring (nothing outside) under a 1 GPa pulse rings for 500 us without trouble.
TEST(FemLiner, FreeElasticRingStableTo500us) {
  LinerSpec s;
  s.youngs_modulus_pa = 119e9;
  s.pressure_pa = 1e9;
  s.decay_s = 1e-6;
  s.end_s = 500e-6;
  s.rock_support = false;
  const LinerRun r = run_and_print(s);
  EXPECT_FALSE(r.stopped) << r.stop_message;
  EXPECT_EQ(r.end_s, 500e-6);
}

// Plastic rings under sustained pressure: either stable to the end or a clean stop naming the
// distorted element (never a non-finite node).
TEST(FemLiner, PlasticRingStableOrCleanStop) {
  struct Case {
    double yield_pa, p0, decay_s;
    bool support;
  };
  int stops = 0;
  for (const Case& c : {Case{440e6, 15e9, 0.0, false}, Case{220e6, 1e9, 0.0, false},
                        Case{880e6, 15e9, 1e-6, true}, Case{440e6, 15e9, 0.0, true}}) {
    LinerSpec s;
    s.yield_stress_pa = c.yield_pa;
    s.pressure_pa = c.p0;
    s.decay_s = c.decay_s;
    s.rock_support = c.support;
    s.end_s = c.support ? 200e-6 : 500e-6;
    const LinerRun r = run_and_print(s);
    if (r.stopped) {
      ++stops;
      EXPECT_NE(r.stop_message.find("is too distorted at t = "), std::string::npos)
          << r.stop_message;
      EXPECT_EQ(r.stop_message.find("non-finite"), std::string::npos) << r.stop_message;
    } else {
      EXPECT_EQ(r.end_s, s.end_s);
    }
  }
  // A free plastic ring under sustained pressure expands without bound: it must be stopped.
  EXPECT_GE(stops, 2);
}

// Energy balance: work done on the ring = kinetic + elastic + plastic + hourglass + bulk
// viscosity (+ the energy passed to the support, which is part of the work through the outer
// boundary), within 0.5 % of the work put in, for elastic and plastic rings.
TEST(FemLiner, EnergyBalanceWithinHalfPercent) {
  for (double yield : {0.0, 440e6}) {
    LinerSpec s;
    s.yield_stress_pa = yield;
    s.pressure_pa = 1e9;
    s.decay_s = 1e-6;
    s.end_s = 100e-6;
    const LinerRun r = run_and_print(s);
    ASSERT_FALSE(r.stopped) << r.stop_message;
    const auto& en = r.energies;
    EXPECT_LT(std::fabs(en.balance_error()), 0.005 * r.inner_work_j);
    // The node-side bookkeeping closes exactly: work of all forces = kinetic energy.
    EXPECT_NEAR(en.external_work - en.internal_work - en.damping, en.kinetic,
                1e-9 * r.inner_work_j);
    if (yield > 0) {
      EXPECT_GT(en.plastic, 0.0);
    }
  }
}

}  // namespace
}  // namespace rb::fem
