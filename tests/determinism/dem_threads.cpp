// The same case gives a bit-identical final state (summary.json state_hash) on 1 and 2 threads
// and on a rerun, through the command line as a user runs it.
#include <gtest/gtest.h>

#include "support/cli.hpp"

using namespace rb::test;

namespace {

std::string hash_of(const std::string& case_file, int threads, const std::string& name,
                    const std::string& extra = "") {
  const auto s = run_case(case_file, threads, name, extra);
  EXPECT_EQ(s["status"], "completed");
  EXPECT_GT(s["modules"]["dem"]["tensile_cracks"].get<int>(), 0) << "the case must crack";
  return s["state_hash"].get<std::string>();
}

}  // namespace

TEST(DemDeterminism, SmallBlastSameHashOnOneAndTwoThreadsAndRerun) {
  const std::string c = "configs/blast-pulse-small.json";
  const auto h1 = hash_of(c, 1, "det-1");
  const auto h2 = hash_of(c, 2, "det-2");
  const auto h2b = hash_of(c, 2, "det-2b");
  EXPECT_EQ(h1, h2);
  EXPECT_EQ(h2, h2b);
}

TEST(DemDeterminism, HashSeesADifferentState) {
  // The hash must change when the physics does, or the test above proves nothing.
  const std::string c = "configs/blast-pulse-small.json";
  const auto a = hash_of(c, 2, "det-a");
  const auto b = hash_of(c, 2, "det-b", "--set modules.dem.loading.borehole_pressure.peak_pa=2.1e8");
  EXPECT_NE(a, b);
}
