// Malformed gas blocks: exit code 2 and a message naming the key, the value and the fix.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "support/cli.hpp"

using namespace rb::test;

namespace {

struct BadCase {
  std::string name;
  std::string config;
  std::vector<std::string> sets;
  std::string expect;
};

void PrintTo(const BadCase& c, std::ostream* os) { *os << c.name; }

class SphBadInput : public ::testing::TestWithParam<BadCase> {};

}  // namespace

TEST_P(SphBadInput, ExitsWithCode2AndNamesTheKey) {
  const auto& bc = GetParam();
  std::string args = "check " + source_path(bc.config);
  for (const auto& s : bc.sets) args += " --set '" + s + "'";
  const auto r = run_cli(args);
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find(bc.expect), std::string::npos) << "message was: " << r.output;
}

INSTANTIATE_TEST_SUITE_P(
    Cases, SphBadInput,
    ::testing::Values(
        BadCase{"unknown_key", "configs/sph-sod-small.json",
                {"modules.sph.setup.particles=100"}, "modules.sph.setup.particles: unknown key"},
        BadCase{"gamma_not_above_one", "configs/sph-sod-small.json",
                {"modules.sph.materials.air.gamma=1.0"}, "modules.sph.materials.air.gamma"},
        BadCase{"odd_rows", "configs/sph-sod-small.json", {"modules.sph.setup.rows=5"},
                "modules.sph.setup.rows: must be even"},
        BadCase{"vacuum_left", "configs/sph-sod-small.json",
                {"modules.sph.setup.left.density_kg_per_m3=0"}, "modules.sph.setup.left"},
        BadCase{"unknown_kernel", "configs/sph-petn-vacuum.json",
                {"modules.sph.scheme={\"kernel\": \"gaussian\"}"}, "modules.sph.scheme.kernel"},
        BadCase{"negative_radius", "configs/sph-petn-vacuum.json",
                {"modules.sph.setup.radius_m=-1"}, "modules.sph.setup.radius_m"}),
    [](const auto& info) { return info.param.name; });
