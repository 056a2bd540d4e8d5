// Two bonded disks driven through the whole engine (neighbour list, law, gather, integration):
// the bond must fail at the separation nb/kn and in shear at sb/ks, and the forces on the two
// disks must be equal and opposite.
#include <gtest/gtest.h>

#include <cmath>

#include "support/sim.hpp"

using namespace rb;
using rb::test::Stepper;

namespace {

constexpr double kR = 0.5e-3;

nlohmann::json two_disks(nlohmann::json velocity) {
  nlohmann::json dem = {
      {"specimen", {{"shape", "list"}, {"disks", {{0.0, 0.0, kR}, {2 * kR, 0.0, kR}}}}},
      {"density_kg_per_m3", 2661},
      {"contact", rb::test::rock_contact()},
      {"loading",
       {{"prescribed_velocity",
         {{{"region", {{"shape", "annulus"}, {"center_m", {0, 0}}, {"outer_radius_m", 0.1 * kR}}},
           {"velocity_m_per_s", {0, 0}}},
          {{"region",
            {{"shape", "annulus"}, {"center_m", {2 * kR, 0}}, {"outer_radius_m", 0.1 * kR}}},
           {"velocity_m_per_s", velocity}}}}}}};
  return rb::test::dem_case(dem, 1e-3);
}

}  // namespace

TEST(DemTwoDisks, TensionFailureAtTheNormalBondSeparation) {
  const double v = 0.01;  // m/s apart
  Stepper s(two_disks({v, 0.0}));
  auto& dem = s.dem();
  ASSERT_EQ(dem.bonded_contacts(), 1u);
  const double u_fail = 10.5e3 / 6.2e10;
  const double t_fail = u_fail / v;  // 16.9 us
  while (dem.tensile_cracks() == 0 && s.t() < 2 * t_fail) {
    s.step();
    auto& d = s.sim().scene().disks;
    // Newton's third law through the gather.
    ASSERT_EQ(d.fx[0], -d.fx[1]);
    ASSERT_EQ(d.fy[0], -d.fy[1]);
  }
  ASSERT_EQ(dem.tensile_cracks(), 1u);
  EXPECT_EQ(dem.shear_cracks(), 0u);
  // The separation grows by v*dt per step: failure within one step of u_fail/v.
  EXPECT_NEAR(s.t(), t_fail, 1.01 * s.dt());
  EXPECT_EQ(dem.bonded_contacts(), 0u);
}

TEST(DemTwoDisks, ShearFailureAtTheShearBondDisplacement) {
  const double v = 0.01;  // m/s tangential; neither disk rotates (both are prescribed)
  Stepper s(two_disks({0.0, v}));
  auto& dem = s.dem();
  // Shear displacement v*t; the centre line turns by v*t/(2R) ~ 3e-3 rad and the normal opens
  // by (v*t)^2/(4R) ~ 9 nm (Fn ~ -550 N/m, far below nb): the shear bond fails first, at
  // us = sb/ks = 2.97 um.
  const double t_fail = 105e3 / 3.54e10 / v;
  double max_fs = 0;
  while (dem.tensile_cracks() + dem.shear_cracks() == 0 && s.t() < 2 * t_fail) {
    s.step();
    max_fs = std::max(max_fs, std::abs(s.sim().scene().contacts.fs[0]));
  }
  ASSERT_EQ(dem.shear_cracks(), 1u);
  EXPECT_EQ(dem.tensile_cracks(), 0u);
  EXPECT_NEAR(s.t(), t_fail, 1.01 * s.dt() + 1e-3 * t_fail);
  EXPECT_LE(max_fs, 105e3 * (1 + 1e-12));
  // Afterwards the contact is frictional: |Fs| <= mu*Fn, and no tension.
  s.step(10);
  const auto& c = s.sim().scene().contacts;
  EXPECT_GE(c.fn[0], 0.0);
  EXPECT_LE(std::abs(c.fs[0]), 0.5 * c.fn[0] + 1e-9);
}
