// Disks, gas and elements stepped in one graph: the scene is bit-identical on 1 and 2 threads,
// and, with no coupling declared, each module ends in exactly the state it reaches alone with
// the same step. The coupled blasting cases stand on this: whatever changes a module's state in
// a coupled run is the coupling, not its neighbours in the graph.
#include <gtest/gtest.h>

#include <string>

#include "support/cli.hpp"

using namespace rb::test;

namespace {

nlohmann::json modules_of(const std::string& config) {
  return read_json(source_path(config))["modules"];
}

/// A case of the given modules (taken from the shipped cases) on a fixed step of 30 ns for
/// 40 steps: below every module's critical step (the disks' 31 ns is the smallest).
nlohmann::json scene(const nlohmann::json& modules) {
  return {{"modules", modules},
          {"time", {{"end_s", 1.2e-6}, {"dt_s", 3e-8}}},
          {"output", {{"series_interval_s", 3e-7}, {"frame_interval_s", 6e-7}}}};
}

nlohmann::json run_scene(const nlohmann::json& c, int threads, const std::string& name) {
  const auto dir = scratch(name);
  const auto r = run_case_json(c, dir, threads);
  EXPECT_EQ(r.exit_code, 0) << r.output;
  if (r.exit_code != 0) return {};
  const auto s = read_json(dir / "out" / "summary.json");
  EXPECT_EQ(s["status"], "completed");
  EXPECT_EQ(s["steps"], 40);
  return s;
}

}  // namespace

TEST(EngineScene, ThreeModulesInOneGraphMatchEachModuleAlone) {
  nlohmann::json all;
  all["dem"] = modules_of("configs/blast-pulse-small.json")["dem"];
  all["sph"] = modules_of("configs/sph-sod-small.json")["sph"];
  all["fem"] = modules_of("configs/fem-liner-elastic-pulse.json")["fem"];

  const auto s1 = run_scene(scene(all), 1, "scene-1");
  const auto s2 = run_scene(scene(all), 2, "scene-2");
  ASSERT_FALSE(s1.is_null());
  ASSERT_FALSE(s2.is_null());
  EXPECT_EQ(s1["state_hash"], s2["state_hash"]);

  for (const std::string m : {"dem", "sph", "fem"}) {
    SCOPED_TRACE(m);
    const std::string in_scene = s2["modules"][m]["state_hash"];
    EXPECT_EQ(s1["modules"][m]["state_hash"], in_scene);
    const auto alone = run_scene(scene({{m, all[m]}}), 2, "scene-alone-" + m);
    ASSERT_FALSE(alone.is_null());
    EXPECT_EQ(alone["modules"][m]["state_hash"], in_scene);
    // Alone, the module's share is the whole hash; in the scene the others are in it too.
    EXPECT_EQ(alone["state_hash"], alone["modules"][m]["state_hash"]);
    EXPECT_NE(s2["state_hash"], in_scene);
  }
  // The per-module hash sees a change of that module's physics.
  nlohmann::json other = all;
  other["sph"]["materials"]["air"]["gamma"] = 1.41;
  const auto s3 = run_scene(scene(other), 2, "scene-other");
  ASSERT_FALSE(s3.is_null());
  EXPECT_NE(s3["modules"]["sph"]["state_hash"], s2["modules"]["sph"]["state_hash"]);
  EXPECT_EQ(s3["modules"]["dem"]["state_hash"], s2["modules"]["dem"]["state_hash"]);
  EXPECT_EQ(s3["modules"]["fem"]["state_hash"], s2["modules"]["fem"]["state_hash"]);
}
