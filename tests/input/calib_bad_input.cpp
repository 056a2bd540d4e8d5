// Malformed laboratory cases, walls, includes and calibration targets: exit code 2 and a
// message naming the key and the fix.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "support/bad_input.hpp"

using namespace rb::test;

namespace {

class CalibBadInput : public ::testing::TestWithParam<BadCase> {};

}  // namespace

TEST_P(CalibBadInput, ExitsWithCode2AndNamesTheKey) { expect_refused(GetParam()); }

INSTANTIATE_TEST_SUITE_P(
    Cases, CalibBadInput,
    ::testing::Values(
        BadCase{"uniaxial_on_a_disc",
               "configs/calib-brazil-small.json",
               {"modules.dem.lab_test.kind=uniaxial"},
               "modules.dem.lab_test.kind: a uniaxial test needs a rectangular specimen"},
        BadCase{"brazilian_on_a_rectangle",
               "configs/calib-ucs-small.json",
               {"modules.dem.lab_test.kind=brazilian"},
               "modules.dem.lab_test.kind: a Brazilian test needs a disc specimen"},
        BadCase{"negative_rate",
               "configs/calib-ucs-small.json",
               {"modules.dem.lab_test.strain_rate_per_s=-1"},
               "modules.dem.lab_test.strain_rate_per_s: must be > 0, got -1"},
        BadCase{"stop_fraction",
               "configs/calib-ucs-small.json",
               {"modules.dem.lab_test.stop_below_fraction_of_peak=1.5"},
               "modules.dem.lab_test.stop_below_fraction_of_peak: must be in (0, 1)"},
        BadCase{"unknown_lab_key",
               "configs/calib-ucs-small.json",
               {"modules.dem.lab_test.platen_speed_m_per_s=0.1"},
               "modules.dem.lab_test.platen_speed_m_per_s: unknown key"},
        BadCase{"wall_inside",
               "configs/calib-ucs-small.json",
               {"modules.dem.walls=[{\"from_m\":[-0.05,0],\"to_m\":[0.05,0]}]"},
               "modules.dem.walls[0]: wall \"wall0\" overlaps disk"},
        BadCase{"wall_zero_length",
               "configs/calib-ucs-small.json",
               {"modules.dem.walls=[{\"from_m\":[0,0.05],\"to_m\":[0,0.05]}]"},
               "modules.dem.walls[0].to_m: must differ from from_m"},
        BadCase{"missing_include",
               "configs/calib-ucs-small.json",
               {"modules.dem.contact={\"include\":\"no-such-material.json\"}"},
               "modules.dem.contact.include: cannot open"}),
    [](const auto& info) { return info.param.name; });

TEST(CalibBadTargets, MissingTargetNamesTheKey) {
  const auto dir = scratch("calib-bad-targets");
  write_file(dir / "targets.json",
             "{\"targets\": {\"youngs_modulus_pa\": 4e10, \"tensile_strength_pa\": 7e6},"
             " \"uniaxial_case\": \"" +
                 source_path("configs/calib-ucs-small.json") +
                 "\","
                 " \"brazilian_case\": \"" +
                 source_path("configs/calib-brazil-small.json") + "\"}");
  const auto r =
      run_cli("calibrate " + (dir / "targets.json").string() + " --out " + (dir / "out").string());
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("targets.poissons_ratio: missing required key"), std::string::npos)
      << r.output;
}

TEST(CalibBadTargets, WrongKindOfCaseNamesTheKey) {
  const auto dir = scratch("calib-bad-kind");
  write_file(dir / "targets.json",
             "{\"targets\": {\"youngs_modulus_pa\": 4e10, \"poissons_ratio\": 0.2, "
             "\"tensile_strength_pa\": 7e6},"
             " \"uniaxial_case\": \"" +
                 source_path("configs/calib-brazil-small.json") +
                 "\","
                 " \"brazilian_case\": \"" +
                 source_path("configs/calib-brazil-small.json") + "\"}");
  const auto r =
      run_cli("calibrate " + (dir / "targets.json").string() + " --out " + (dir / "out").string());
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("uniaxial_case:"), std::string::npos) << r.output;
}
