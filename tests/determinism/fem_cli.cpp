// The liner cases give a bit-identical final state (summary.json state_hash) on 1 and 2 threads
// and on rerun, through the command line.
#include <gtest/gtest.h>

#include "support/cli.hpp"

using namespace rb::test;

namespace {

std::string hash_of(const std::string& case_file, int threads, const std::string& name,
                    const std::string& extra = "") {
  const auto s = run_case(case_file, threads, name, extra);
  EXPECT_EQ(s["status"], "completed");
  return s["state_hash"].get<std::string>();
}

}  // namespace

TEST(FemCliDeterminism, PlasticLinerSameHashOnOneAndTwoThreadsAndRerun) {
  const std::string c = "configs/fem-liner-plastic-Y440-pulse.json";
  // 20 us: the ring has yielded (plastic work > 0) and the pulse is still on.
  const std::string shorter = "--set time.end_s=20e-6";
  const auto h1 = hash_of(c, 1, "fem-det-1", shorter);
  const auto h2 = hash_of(c, 2, "fem-det-2", shorter);
  const auto h2b = hash_of(c, 2, "fem-det-2b", shorter);
  EXPECT_EQ(h1, h2);
  EXPECT_EQ(h2, h2b);
  // The hash must see a change of the physics.
  const auto other =
      hash_of(c, 2, "fem-det-other",
              shorter + " --set modules.fem.materials.copper.yield_stress_pa=4.41e8");
  EXPECT_NE(h2, other);
}
