// Malformed FEM blocks: exit code 2 and a message naming the key, the value and the fix.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "support/bad_input.hpp"

using namespace rb::test;

namespace {

const std::string kCase = "configs/fem-liner-elastic-pulse.json";

class FemBadInput : public ::testing::TestWithParam<BadCase> {};

}  // namespace

TEST_P(FemBadInput, ExitsWithCode2AndNamesTheKey) { expect_refused(GetParam()); }

INSTANTIATE_TEST_SUITE_P(
    Cases, FemBadInput,
    ::testing::Values(
        BadCase{
            "unknown_key", kCase, {"modules.fem.mesh.radius=1"}, "modules.fem.mesh.radius: unknown key"},
        BadCase{"radii_swapped", kCase,
                {"modules.fem.mesh.outer_radius_m=0.002"},
                "modules.fem.mesh.outer_radius_m: must be larger than inner_radius_m"},
        BadCase{"poisson_half", kCase,
                {"modules.fem.materials.copper.poisson_ratio=0.5"},
                "modules.fem.materials.copper.poisson_ratio"},
        BadCase{"unknown_material", kCase,
                {"modules.fem.mesh.material=\"steel\""},
                "modules.fem.mesh.material"},
        BadCase{"unknown_edge_set", kCase,
                {"modules.fem.pressure.0.edge_set=\"left\""},
                "modules.fem.pressure"},
        BadCase{"bad_history_kind", kCase, {"modules.fem.pressure.0.history.kind=\"wave\""}, "kind"},
        BadCase{"negative_decay", kCase,
                {"modules.fem.pressure.0.history.decay_time_s=-1e-6"},
                "decay_time_s: must be > 0, got -1e-06"},
        BadCase{"plastic_without_yield", kCase,
                {"modules.fem.materials.copper.model=\"j2_plastic\""},
                "modules.fem.materials.copper.yield_stress_pa: missing required key"},
        BadCase{"unknown_work_set", kCase,
                {"modules.fem.work_sets=[\"inner\",\"middle\"]"},
                "modules.fem.work_sets: unknown node set \"middle\""},
        BadCase{"too_few_around", kCase,
                {"modules.fem.mesh.elements_around=2"},
                "modules.fem.mesh.elements_around: a full ring needs at least 3"},
        BadCase{"sliver_mesh", kCase,
                {"modules.fem.mesh.elements_through=100"},
                "outside the quality limits"}),
    [](const ::testing::TestParamInfo<BadCase>& i) { return i.param.name; });
