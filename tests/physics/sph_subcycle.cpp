// The gas inside an engine step longer than its own stable step: it sub-cycles with its own
// adaptive step and lands on the engine's step boundaries (SphModule::predict_stage), which is
// how it will run beside the rock, whose step is ~25x longer. The Sod tube through the command
// line with the engine step forced to about 11x the gas's initial stable step must give the
// same profile as the run whose engine step is the gas's own, and stay conservative.
#include <gtest/gtest.h>

#include <cmath>

#include "support/cli.hpp"

using namespace rb::test;

TEST(SphSubcycle, SodInsideLongEngineStepsMatchesItsOwnStep) {
  const std::string c = "configs/sph-sod-small.json";
  const auto own = run_case(c, 2, "sph-sub-own");
  const auto sub = run_case(c, 2, "sph-sub-long", "--set time.dt_s=0.01 --set time.force_dt=true");
  const auto sub1 =
      run_case(c, 1, "sph-sub-long-1", "--set time.dt_s=0.01 --set time.force_dt=true");
  ASSERT_EQ(own["status"], "completed");
  ASSERT_EQ(sub["status"], "completed");
  const auto& g_own = own["modules"]["sph"];
  const auto& g_sub = sub["modules"]["sph"];
  // The case's engine step is the gas's initial stable step (0.92 ms); 10 ms steps make the
  // gas take many substeps per engine step (16 at most here, measured).
  EXPECT_EQ(sub["steps"], 20);
  EXPECT_GE(g_sub["max_substeps_per_step"].get<int>(), 8);
  EXPECT_LE(g_own["max_substeps_per_step"].get<int>(), 2);
  // Same physics: the window L1 against the exact Riemann solution agrees to 3 % (0.00625
  // and 0.00618 measured: only where the steps land differs), and energy is conserved to the
  // integrator's error either way.
  const double l_own = g_own["l1_density_window_kg_per_m3"].get<double>();
  const double l_sub = g_sub["l1_density_window_kg_per_m3"].get<double>();
  EXPECT_NEAR(l_sub, l_own, 0.03 * l_own);
  EXPECT_LT(std::abs(g_sub["energy_error"].get<double>()), 1e-5);
  EXPECT_EQ(g_sub["mass_error"].get<double>(), 0.0);
  // Sub-cycling keeps the result independent of the thread count.
  EXPECT_EQ(sub1["state_hash"], sub["state_hash"]);
}
