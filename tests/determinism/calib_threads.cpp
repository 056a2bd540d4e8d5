// The laboratory tests (platens, seating, block-averaged curves, the stop past the peak) give a
// bit-identical final state on 1 and 2 threads and on a rerun.
#include <gtest/gtest.h>

#include "support/cli.hpp"

using namespace rb::test;

namespace {

nlohmann::json run_small(const std::string& case_file, int threads, const std::string& name) {
  const auto dir = scratch(name);
  const auto r = run_cli("run " + source_path(case_file) + " --out " + dir.string() +
                         " --threads " + std::to_string(threads) + " --log warn");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  return read_json(dir / "summary.json");
}

}  // namespace

TEST(CalibDeterminism, UniaxialAndBrazilianSameHashOnOneAndTwoThreads) {
  for (const std::string c : {"configs/calib-ucs-small.json", "configs/calib-brazil-small.json"}) {
    const auto a = run_small(c, 1, "calib-det-1");
    const auto b = run_small(c, 2, "calib-det-2");
    const auto b2 = run_small(c, 2, "calib-det-2b");
    ASSERT_TRUE(a.contains("stop_reason")) << c << " must stop past its peak";
    EXPECT_EQ(a["steps"], b["steps"]) << c;
    EXPECT_EQ(a["state_hash"], b["state_hash"]) << c;
    EXPECT_EQ(b["state_hash"], b2["state_hash"]) << c;
    EXPECT_EQ(a["modules"]["dem"]["lab_test"], b["modules"]["dem"]["lab_test"]) << c;
  }
}
