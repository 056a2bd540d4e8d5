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
        BadCase{"unknown_key",
                "configs/sph-sod-small.json",
                {"modules.sph.setup.particles=100"},
                "modules.sph.setup.particles: unknown key"},
        BadCase{"gamma_not_above_one",
                "configs/sph-sod-small.json",
                {"modules.sph.materials.air.gamma=1.0"},
                "modules.sph.materials.air.gamma"},
        BadCase{"odd_rows",
                "configs/sph-sod-small.json",
                {"modules.sph.setup.rows=5"},
                "modules.sph.setup.rows: must be even"},
        BadCase{"vacuum_left",
                "configs/sph-sod-small.json",
                {"modules.sph.setup.left.density_kg_per_m3=0"},
                "modules.sph.setup.left"},
        BadCase{"unknown_kernel",
                "configs/sph-petn-vacuum.json",
                {"modules.sph.scheme={\"kernel\": \"gaussian\"}"},
                "modules.sph.scheme.kernel"},
        BadCase{"unknown_dissipation",
                "configs/sph-petn-vacuum.json",
                {"modules.sph.scheme={\"dissipation\": \"godunov\"}"},
                "modules.sph.scheme.dissipation"},
        // The Riemann pair pressure replaces the viscosity and the conductivity: values given
        // for them would have no effect, so they are refused rather than ignored.
        BadCase{"viscosity_with_riemann",
                "configs/sph-petn-vacuum.json",
                {"modules.sph.scheme={\"dissipation\": \"riemann\", \"viscosity\": {\"beta\": 1}}"},
                "modules.sph.scheme.viscosity"},
        BadCase{"conductivity_with_riemann",
                "configs/sph-petn-vacuum.json",
                {"modules.sph.scheme={\"dissipation\": \"riemann\", \"conductivity\": 0.5}"},
                "modules.sph.scheme.conductivity"},
        BadCase{"cooling_cap_without_riemann",
                "configs/sph-petn-vacuum.json",
                {"modules.sph.scheme={\"riemann_cooling_cap\": 0.3}"},
                "modules.sph.scheme.riemann_cooling_cap"},
        BadCase{"zero_cooling_cap",
                "configs/sph-petn-vacuum.json",
                {"modules.sph.scheme={\"dissipation\": \"riemann\", \"riemann_cooling_cap\": 0}"},
                "modules.sph.scheme.riemann_cooling_cap"},
        // The h cap acts smoothly from 0.8 h_max (solver.cpp, soft_cap): a cap below 1.25 times
        // the set-up's own h would change the scheme inside the gas (the small Sod tube's
        // largest h is 0.0119 m).
        BadCase{"h_cap_below_the_gas",
                "configs/sph-sod-small.json",
                {"modules.sph.scheme={\"h_max_m\": 0.003}"},
                "modules.sph.scheme.h_max_m: is 0.003 m, below 1.25 times"},
        BadCase{"h_cap_factor_too_small",
                "configs/sph-petn-vacuum.json",
                {"modules.sph.setup.h_max_factor=1.1"},
                "modules.sph.setup.h_max_factor"},
        // The disc caps h by its own factor: a scheme cap would be overridden, so it is refused.
        BadCase{"h_cap_with_disc",
                "configs/sph-petn-vacuum.json",
                {"modules.sph.scheme={\"h_max_m\": 0.01}"},
                "modules.sph.scheme.h_max_m: the disc set-up caps h"},
        BadCase{"negative_radius",
                "configs/sph-petn-vacuum.json",
                {"modules.sph.setup.radius_m=-1"},
                "modules.sph.setup.radius_m"},
        // The charge is 1.65 mm across: walls or a periodic box narrower than that would mirror
        // or wrap part of it onto the rest.
        BadCase{"walls_cut_the_charge",
                "configs/sph-petn-vacuum.json",
                {"modules.sph.boundaries={\"x\": {\"kind\": \"walls\", \"range_m\": [-0.5e-3, "
                 "0.5e-3]}}"},
                "modules.sph.boundaries.x.range_m: "},
        BadCase{"periodic_box_smaller_than_the_charge",
                "configs/sph-petn-vacuum.json",
                {"modules.sph.boundaries={\"y\": {\"kind\": \"periodic\", \"range_m\": [-0.4e-3, "
                 "0.4e-3]}}"},
                "particles lie outside [-0.0004, 0.0004]"},
        BadCase{"profile_not_increasing",
                "configs/sph-petn-vacuum.json",
                {"modules.sph.setup.profile={\"along\": \"r\", \"at_m\": [0, 2e-4, 1e-4], "
                 "\"pressure_pa\": [1, 2, 3]}"},
                "modules.sph.setup.profile.at_m: must increase strictly: element 2"},
        BadCase{
            "profile_length_mismatch",
            "configs/sph-petn-vacuum.json",
            {"modules.sph.setup.profile={\"along\": \"r\", \"at_m\": [0, 2e-4], \"pressure_pa\": "
             "[1, 2, 3]}"},
            "modules.sph.setup.profile.pressure_pa: needs one value per point of at_m (2), got 3"},
        BadCase{"profile_without_quantity",
                "configs/sph-petn-vacuum.json",
                {"modules.sph.setup.profile={\"along\": \"r\", \"at_m\": [0, 2e-4]}"},
                "the profile gives no quantity"},
        BadCase{"profile_negative_radius",
                "configs/sph-petn-vacuum.json",
                {"modules.sph.setup.profile={\"along\": \"r\", \"at_m\": [-1e-4, 2e-4], "
                 "\"pressure_pa\": [1, 2]}"},
                "modules.sph.setup.profile.at_m: element 0 must be"},
        BadCase{"profile_negative_density",
                "configs/sph-petn-vacuum.json",
                {"modules.sph.setup.profile={\"along\": \"r\", \"at_m\": [0, 2e-4], "
                 "\"density_kg_per_m3\": [1320, -1]}"},
                "modules.sph.setup.profile.density_kg_per_m3: element 1 must be"},
        BadCase{"profile_on_a_shock_tube",
                "configs/sph-sod-small.json",
                {"modules.sph.setup.profile={\"along\": \"x\", \"at_m\": [0, 1], \"pressure_pa\": "
                 "[1, 2]}"},
                "modules.sph.setup.profile: unknown key"},
        BadCase{"blast_interfaces_outside_the_walls",
                "configs/sph-blast-waves.json",
                {"modules.sph.setup.interfaces_m=[0.1, 1.2]"},
                "modules.sph.setup.interfaces_m: needs two increasing positions strictly "
                "between the walls"},
        BadCase{"blast_two_pressures",
                "configs/sph-blast-waves.json",
                {"modules.sph.setup.pressures_pa=[1000, 100]"},
                "modules.sph.setup.pressures_pa"},
        BadCase{"blast_zero_pressure",
                "configs/sph-blast-waves.json",
                {"modules.sph.setup.pressures_pa=[1000, 0, 100]"},
                "modules.sph.setup.pressures_pa: element 1 must be"},
        BadCase{"blast_lattice_does_not_fit",
                "configs/sph-blast-waves.json",
                {"modules.sph.setup.particles_per_m=402", "modules.sph.setup.walls_m=[0, 0.99]"},
                "modules.sph.setup.particles_per_m: must put a whole number"},
        BadCase{"blast_with_boundaries",
                "configs/sph-blast-waves.json",
                {"modules.sph.boundaries={\"x\": {\"kind\": \"open\", \"range_m\": [0, 1]}}"},
                "set-up defines its own boundaries"},
        BadCase{"vortex_with_boundaries",
                "configs/sph-gresho.json",
                {"modules.sph.boundaries={\"x\": {\"kind\": \"walls\", \"range_m\": [-1, 1]}}"},
                "set-up defines its own boundaries"},
        BadCase{"vortex_too_coarse",
                "configs/sph-gresho.json",
                {"modules.sph.setup.particles_per_side=4"},
                "modules.sph.setup.particles_per_side"},
        BadCase{"square_negative_density",
                "configs/sph-square.json",
                {"modules.sph.setup.inner_density_kg_per_m3=-4"},
                "modules.sph.setup.inner_density_kg_per_m3"},
        BadCase{"square_pressure_not_a_number",
                "configs/sph-square.json",
                {"modules.sph.setup.pressure_pa=null"},
                "modules.sph.setup.pressure_pa"},
        BadCase{"square_velocity_one_component",
                "configs/sph-square.json",
                {"modules.sph.setup.velocity_m_per_s=[1]"},
                "modules.sph.setup.velocity_m_per_s"},
        BadCase{"square_with_boundaries",
                "configs/sph-square.json",
                {"modules.sph.boundaries={\"y\": {\"kind\": \"periodic\", \"range_m\": [-1, 1]}}"},
                "set-up defines its own boundaries"},
        BadCase{"shear_layer_stable",
                "configs/sph-kelvin-helmholtz.json",
                {"modules.sph.setup.modes=10"},
                "modules.sph.setup.modes: k a = 2 pi modes layer_width_m"},
        BadCase{"shear_without_shear",
                "configs/sph-kelvin-helmholtz.json",
                {"modules.sph.setup.inner_velocity_m_per_s=-0.5"},
                "modules.sph.setup.inner_velocity_m_per_s: must differ"},
        BadCase{"shear_layer_too_wide",
                "configs/sph-kelvin-helmholtz.json",
                {"modules.sph.setup.layer_width_m=0.1"},
                "modules.sph.setup.layer_width_m"},
        BadCase{"shear_seed_too_large",
                "configs/sph-kelvin-helmholtz.json",
                {"modules.sph.setup.seed_amplitude=0.5"},
                "modules.sph.setup.seed_amplitude"},
        BadCase{"wall_before_the_gas_edge",
                "configs/sph-wall-shock.json",
                {"modules.sph.setup.walls_m=[-1, -0.5]"},
                "modules.sph.setup.walls_m: with vacuum on the right the diaphragm"},
        BadCase{"noh_without_inflow",
                "configs/sph-noh.json",
                {"modules.sph.setup.inflow_speed_m_per_s=-1"},
                "modules.sph.setup.inflow_speed_m_per_s"}),
    [](const auto& info) { return info.param.name; });
