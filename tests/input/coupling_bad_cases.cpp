// Malformed gas-disk coupling blocks: exit code 2 and a message naming the key and the fix.
#include "support/bad_input.hpp"

using namespace rb::test;

namespace {
class CouplingBadInput : public ::testing::TestWithParam<BadCase> {};
}  // namespace

TEST_P(CouplingBadInput, ExitsWithCode2AndNamesTheKey) { expect_refused(GetParam()); }

INSTANTIATE_TEST_SUITE_P(
    Cases, CouplingBadInput,
    ::testing::Values(
        BadCase{"unknown_law",
                "configs/blast-small.json",
                {"modules.coupling.gas_disk.law=\"sticky\""},
                "modules.coupling.gas_disk.law"},
        BadCase{"no_coupling_named",
                "configs/blast-small.json",
                {"modules.coupling={}"},
                "modules.coupling.gas_disk"},
        BadCase{"unknown_key",
                "configs/blast-small.json",
                {"modules.coupling.gas_disk.stiffness=1"},
                "modules.coupling.gas_disk.stiffness: unknown key"},
        BadCase{"no_rock",
                "configs/sph-petn-vacuum.json",
                {"modules.coupling={\"gas_disk\": {}}"},
                "add modules.dem"},
        BadCase{"no_gas",
                "configs/blast-pulse-small.json",
                {"modules.coupling={\"gas_disk\": {}}"},
                "add modules.sph"},
        BadCase{"spring_for_the_elastic_law",
                "configs/blast-small.json",
                {"modules.coupling.gas_disk.kn_pa=6.2e10"},
                "modules.coupling.gas_disk.kn_pa: the elastic law has no spring"},
        BadCase{"negative_stiffness",
                "configs/blast-small.json",
                {"modules.coupling.gas_disk={\"law\": \"penalty\", \"kn_pa\": -1}"},
                "modules.coupling.gas_disk.kn_pa: must be > 0"},
        BadCase{"restitution_out_of_range",
                "configs/blast-small.json",
                {"modules.coupling.gas_disk.restitution=1.5"},
                "modules.coupling.gas_disk.restitution"},
        BadCase{"charge_outside_the_borehole",
                "configs/blast-small.json",
                {"modules.sph.setup.center_m=[0.01, 0.0]"},
                "the charge must lie inside the borehole"},
        BadCase{"rock_damping_with_gas",
                "configs/blast-small.json",
                {"modules.dem.local_damping=0.1"},
                "set modules.dem.local_damping to 0"},
        BadCase{"both_contact_radii",
                "configs/blast-small.json",
                {"modules.coupling.gas_disk.contact_radius_m=1e-5",
                 "modules.coupling.gas_disk.contact_radius_factor=0.5"},
                "give contact_radius_m or contact_radius_factor, not both"}),
    [](const auto& info) { return info.param.name; });
