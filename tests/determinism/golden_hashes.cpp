// The shipped small cases give the state hashes recorded in golden_hashes.json, on whatever
// build runs this: every vector width (ROCKBLAST_SIMD = AVX512, AVX2, OFF) and compiler (GCC,
// Clang) computes the same bits, because every loop fixes its order of operations and the
// build forbids contracted multiply-adds (ARCHITECTURE.md, Determinism). test.sh runs this
// test from a GCC and a Clang build. A change that alters the physics or the order of a sum
// changes these hashes on purpose: the failure prints the new value to record.
#include <gtest/gtest.h>

#include "support/cli.hpp"

using namespace rb::test;

namespace {

const nlohmann::json& golden() {
  static const nlohmann::json g = read_json(source_path("tests/determinism/golden_hashes.json"));
  return g;
}

std::vector<std::string> golden_cases() {
  std::vector<std::string> names;
  for (const auto& [name, hash] : golden()["state_hash"].items()) names.push_back(name);
  return names;
}

class GoldenHash : public ::testing::TestWithParam<std::string> {};

TEST_P(GoldenHash, ShippedCaseGivesTheRecordedHash) {
  const std::string& name = GetParam();
  const nlohmann::json s = run_case("configs/" + name + ".json", 2, "golden-" + name);
  ASSERT_EQ(s["status"], "completed") << s.dump();
  const std::string expected = golden()["state_hash"][name];
  EXPECT_EQ(s["state_hash"].get<std::string>(), expected)
      << name << ": this build computes other bits than the recorded ones. If a change of the "
      << "physics or of a summation order is intended, record the new hash in "
      << "tests/determinism/golden_hashes.json (and check it on both compilers: test.sh).";
}

INSTANTIATE_TEST_SUITE_P(ShippedCases, GoldenHash, ::testing::ValuesIn(golden_cases()),
                         [](const auto& info) { return case_test_name(info.param); });

}  // namespace
