// The gas-rock blast is bit-identical on 1 and 2 threads and on a rerun: the coupling's pair
// list comes from the canonical grid order, each gas particle and each disk sums its own pairs
// in pair order, and the impulses reach the rock through a per-disk slot (no shared sums).
#include <gtest/gtest.h>

#include "support/cli.hpp"

using namespace rb::test;

TEST(CouplingThreads, BlastSmallIsIdenticalOnOneAndTwoThreadsAndOnARerun) {
  const auto one = run_case("configs/blast-small.json", 1, "cpl-1");
  const auto two = run_case("configs/blast-small.json", 2, "cpl-2");
  const auto again = run_case("configs/blast-small.json", 2, "cpl-2b");
  ASSERT_EQ(one["status"], "completed") << one.dump();
  ASSERT_EQ(two["status"], "completed") << two.dump();
  EXPECT_EQ(one["state_hash"], two["state_hash"]);
  EXPECT_EQ(two["state_hash"], again["state_hash"]);
  for (const char* m : {"dem", "sph", "coupling"})
    EXPECT_EQ(one["modules"][m]["state_hash"], two["modules"][m]["state_hash"]) << m;
  // The gas did meet the rock and crack it.
  EXPECT_GT(two["modules"]["coupling"]["max_gas_disk_contacts"].get<int>(), 0);
  EXPECT_GT(two["modules"]["dem"]["tensile_cracks"].get<int>(), 0);
}
