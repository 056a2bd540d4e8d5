// Energy conservation of the rock integrator: with unbreakable bonds and no damping, kinetic +
// strain (+ the little friction of never-bonded contacts) must stay constant. Velocity Verlet is
// symplectic for the elastic springs, so the total only oscillates at O(dt^2); the issue asks
// for a drift < 0.5 % over 20,000 steps.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "support/sim.hpp"

using namespace rb;
using rb::test::Stepper;

TEST(DemEnergy, ConservedOver20000StepsWithUnbreakableBonds) {
  nlohmann::json dem = {
      {"specimen", rb::test::disc_specimen(0.03, 0.0, 3)},
      {"density_kg_per_m3", 2661},
      {"contact", rb::test::rock_contact(1e6)},
      {"loading", rb::test::centre_kick(0.004, 2.0)}};
  Stepper s(rb::test::dem_case(dem, 1.0));
  auto& m = s.dem();
  const double e0 = m.kinetic_energy() + m.strain_energy();
  ASSERT_GT(e0, 0.0);
  double worst = 0.0;
  std::vector<double> e;
  for (int block = 0; block < 40; ++block) {
    s.step(500);
    e.push_back(m.kinetic_energy() + m.strain_energy() + m.dissipated_energy());
    worst = std::max(worst, std::abs(e.back() - e0) / e0);
  }
  // Secular drift: mean of the last ten samples against the mean of the first ten. The rest of
  // the error is the bounded O(dt^2) offset of a symplectic integrator (it drops 4x when dt is
  // halved: 3.9e-3 -> 1.0e-3, measured).
  double first = 0, last = 0;
  for (int k = 0; k < 10; ++k) {
    first += e[k] / 10;
    last += e[e.size() - 1 - k] / 10;
  }
  const double drift = std::abs(last - first) / e0;
  RecordProperty("max_relative_energy_error", std::to_string(worst));
  std::printf("energy over 20000 steps (dt = %.3e s): max |E - E0|/E0 = %.3e, drift = %.3e\n",
              s.dt(), worst, drift);
  EXPECT_LT(worst, 0.005);
  EXPECT_LT(drift, 0.001);
  EXPECT_EQ(m.tensile_cracks() + m.shear_cracks(), 0u);
  // The energy really moved between kinetic and strain: the test is not of a frozen system.
  EXPECT_GT(m.strain_energy(), 0.05 * e0);
}

TEST(DemEnergy, PaperSpecimenAtRestKeepsEveryBondFor20us) {
  // The 144 mm disc of the paper, unloaded: with the bonded state stress-free and no overlaps
  // the specimen must stay at rest and keep all its bonds (kn = 6.2e10 Pa makes an overlap of
  // 0.17 um enough to break a bond, so any locked-in force would show here).
  nlohmann::json dem = {{"specimen", rb::test::disc_specimen(0.144, 0.00525)},
                        {"density_kg_per_m3", 2661},
                        {"contact", rb::test::rock_contact()}};
  Stepper s(rb::test::dem_case(dem, 20e-6));
  auto& m = s.dem();
  const auto bonds0 = m.bonded_contacts();
  EXPECT_GT(bonds0, 40000u);
  const auto steps = static_cast<std::int64_t>(std::ceil(20e-6 / s.dt()));
  s.step(steps);
  EXPECT_EQ(m.bonded_contacts(), bonds0);
  EXPECT_EQ(m.tensile_cracks() + m.shear_cracks(), 0u);
  EXPECT_LT(m.kinetic_energy(), 1e-12);
  EXPECT_LT(std::abs(m.mean_contact_stress_pa()), 1.0);
}

TEST(DemEnergy, LocalDampingWorkIsBookedAsDissipation) {
  // With local damping the energy leaves the system; what leaves must show up as dissipated.
  nlohmann::json dem = {
      {"specimen", rb::test::disc_specimen(0.03, 0.0, 3)},
      {"density_kg_per_m3", 2661},
      {"contact", rb::test::rock_contact(1e6)},
      {"local_damping", 0.2},
      {"loading", rb::test::centre_kick(0.004, 2.0)}};
  Stepper s(rb::test::dem_case(dem, 1.0));
  auto& m = s.dem();
  const double e0 = m.kinetic_energy() + m.strain_energy();
  s.step(5000);
  const double mech = m.kinetic_energy() + m.strain_energy();
  EXPECT_LT(mech, 0.5 * e0) << "damping must remove energy";
  const double err = std::abs(mech + m.dissipated_energy() - e0) / e0;
  std::printf("damping: mechanical energy %.3f of E0, balance error %.2e\n", mech / e0, err);
  EXPECT_LT(err, 0.01);
}
