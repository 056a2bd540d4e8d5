// The gas cases give a bit-identical final state (summary.json state_hash) on 1 and 2 threads
// and on rerun, through the command line; and the hash sees a change of the physics.
#include <gtest/gtest.h>

#include "support/cli.hpp"

using namespace rb::test;

namespace {


std::string hash(const nlohmann::json& s) {
  EXPECT_EQ(s["status"], "completed");
  return s["state_hash"].get<std::string>();
}

}  // namespace

TEST(SphCliDeterminism, SodSameHashOnOneAndTwoThreadsAndRerun) {
  const std::string c = "configs/sph-sod-small.json", shorter = "--set time.end_s=0.05";
  const auto h1 = hash(run_case(c, 1, "sph-det-1", shorter));
  const auto h2 = hash(run_case(c, 2, "sph-det-2", shorter));
  const auto h2b = hash(run_case(c, 2, "sph-det-2b", shorter));
  EXPECT_EQ(h1, h2);
  EXPECT_EQ(h2, h2b);
  const auto other = hash(run_case(c, 2, "sph-det-other",
                                   shorter + " --set modules.sph.materials.air.gamma=1.41"));
  EXPECT_NE(h2, other);
}

// The Riemann shock capturing ("dissipation": "riemann") is as thread-independent, and differs
// from the viscosity scheme.
TEST(SphCliDeterminism, RiemannSodSameHashOnOneAndTwoThreads) {
  const std::string c = "configs/sph-sod-small.json",
                    set = "--set time.end_s=0.05 --set modules.sph.scheme.dissipation=riemann";
  const auto h1 = hash(run_case(c, 1, "sph-det-r1", set));
  const auto h2 = hash(run_case(c, 2, "sph-det-r2", set));
  EXPECT_EQ(h1, h2);
  EXPECT_NE(h2, hash(run_case(c, 2, "sph-det-rv", "--set time.end_s=0.05")));
}

TEST(SphCliDeterminism, PetnSameHashOnOneAndTwoThreads) {
  const std::string c = "configs/sph-petn-vacuum.json", shorter = "--set time.end_s=0.05e-6";
  const auto s1 = run_case(c, 1, "sph-petn-1", shorter);
  const auto s2 = run_case(c, 2, "sph-petn-2", shorter);
  EXPECT_EQ(hash(s1), hash(s2));
  // Mass exactly, energy to the integrator's error.
  EXPECT_EQ(s2["modules"]["sph"]["mass_error"].get<double>(), 0.0);
  EXPECT_LT(std::abs(s2["modules"]["sph"]["energy_error"].get<double>()), 1e-3);
}
