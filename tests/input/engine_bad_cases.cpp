// Malformed cases: each must exit with code 2 and a message naming the key and the fix.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "support/bad_input.hpp"

using namespace rb::test;

namespace {

const std::string kCase = "configs/blast-pulse-small.json";

class BadInput : public ::testing::TestWithParam<BadCase> {};

}  // namespace

TEST_P(BadInput, ExitsWithCode2AndNamesTheKey) { expect_refused(GetParam()); }

INSTANTIATE_TEST_SUITE_P(
    Cases, BadInput,
    ::testing::Values(
        BadCase{"unknown_key", kCase, {"modules.dem.contact.kn=1"}, "modules.dem.contact.kn: unknown key"},
        BadCase{"wrong_unit", kCase,
                {"modules.dem.specimen.diameter_mm=144"},
                "did you mean \"diameter_m\""},
        BadCase{"missing_key", kCase, {"modules.dem.contact={\"kn_pa\":6.2e10}"},
                "modules.dem.contact.ks_pa: missing required key"},
        BadCase{"negative_strength", kCase,
                {"modules.dem.contact.normal_bond_n_per_m=-10500"},
                "modules.dem.contact.normal_bond_n_per_m: must be > 0, got -10500"},
        BadCase{"wrong_type", kCase, {"modules.dem.density_kg_per_m3=\"heavy\""},
                "modules.dem.density_kg_per_m3: must be a number"},
        BadCase{"borehole_too_big", kCase,
                {"modules.dem.specimen.borehole_diameter_m=0.2"},
                "modules.dem.specimen.borehole_diameter_m: must be smaller than diameter_m"},
        BadCase{"radii_swapped", kCase,
                {"modules.dem.specimen.radius_max_m=0.0001"},
                "modules.dem.specimen.radius_max_m: must be >= radius_min_m"},
        BadCase{"unstable_step", kCase, {"time.dt_s=1e-6"}, "time.dt_s: 1e-06 s exceeds the critical step"},
        BadCase{"bad_dt_word", kCase, {"time.dt_s=\"fast\""}, "time.dt_s: must be \"auto\""},
        BadCase{"unknown_module", kCase, {"modules.gas={}"}, "modules.gas: unknown module"},
        BadCase{"overlapping_disks", kCase,
                {"modules.dem.specimen={\"shape\":\"list\",\"disks\":[[0,0,0.001],[0.0015,0,0.001]]}",
                 "modules.dem.loading={}"},
                "modules.dem.specimen.disks: disks 0 and 1 overlap"},
        BadCase{"empty_region", kCase,
                {"modules.dem.loading={\"initial_velocity\":[{\"region\":{\"shape\":\"annulus\","
                 "\"center_m\":[1,1],\"outer_radius_m\":0.001},\"velocity_m_per_s\":[1,0]}]}"},
                "modules.dem.loading.initial_velocity[0].region: selects no disk"},
        BadCase{"missing_time", kCase, {"time={}"}, "time.end_s: missing required key"},
        BadCase{"bad_override", kCase, {"novalue"}, "expected key.path=value"}),
    [](const auto& info) { return info.param.name; });

TEST(BadInputFiles, MissingFileAndBrokenJson) {
  auto r = run_cli("check /nonexistent/case.json");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("cannot open the case file"), std::string::npos) << r.output;
  const auto dir = scratch("bad-json");
  write_file(dir / "broken.json", "{\"modules\": {");
  r = run_cli("check " + (dir / "broken.json").string());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("not valid JSON"), std::string::npos) << r.output;
}

TEST(BadInputFiles, ForcedUnstableStepIsAcceptedOnlyWhenAskedFor) {
  const auto r = run_cli("check " + source_path(kCase) + " --set time.dt_s=1e-7 --set time.force_dt=true");
  EXPECT_EQ(r.exit_code, 0) << r.output;
}
