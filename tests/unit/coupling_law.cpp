// The gas-disk contact laws (modules/coupling/gas_disk_law.hpp) on one pair, against hand
// derivations from Lanari & Fakhimi (2015), Eqs. 7-9.
#include <gtest/gtest.h>

#include "modules/coupling/gas_disk_law.hpp"

using namespace rb::coupling;

namespace {
// A gas particle (1.16e-6 kg/m, the PETN charge's) closing at 3 km/s on a disk of the paper's
// mean radius (1.51e-3 kg/m), 2 um deep, in a 2 ns step.
constexpr double kGas = 1.16e-6, kDisk = 1.51e-3, kDt = 2e-9;
PairState pair(double delta, double approach) {
  PairState p;
  p.delta_m = delta;
  p.approach_m_per_s = approach;
  p.inv_mass_sum = 1.0 / kGas + 1.0 / kDisk;
  p.dt_s = kDt;
  return p;
}
}  // namespace

TEST(GasDiskLaw, PaperTakesTheLargerOfTheStopAndTheSpring) {
  const PaperLaw law{6.2e10};
  // Eq. 7: fn1 = dvn / (dt (1/mD + 1/mSP)); Eq. 8: fn2 = Kn delta; Eq. 9: the larger.
  const PairState fast = pair(2e-6, 3000.0);
  const double fn1 = 3000.0 / (kDt * (1.0 / kGas + 1.0 / kDisk));
  EXPECT_DOUBLE_EQ(law.normal_force(fast), std::max(fn1, 6.2e10 * 2e-6));
  EXPECT_GT(fn1, 6.2e10 * 2e-6);  // at 3 km/s the stop dominates
  // At rest, or moving out, the spring: Kn delta (the static penetration under a load F is F / Kn).
  EXPECT_DOUBLE_EQ(law.normal_force(pair(2e-6, 0.0)), 6.2e10 * 2e-6);
  EXPECT_DOUBLE_EQ(law.normal_force(pair(2e-6, -50.0)), 6.2e10 * 2e-6);
  EXPECT_EQ(law.normal_force(pair(-1e-9, 3000.0)), 0.0);  // apart: nothing
  EXPECT_EQ(law.energy(2e-6), 0.0);  // the particle is put back on the surface
  EXPECT_DOUBLE_EQ(law.separation(2e-6), 2e-6);
}

TEST(GasDiskLaw, PaperStopsTheApproachInOneStep) {
  // The impulse fn1 dt shared by the two bodies removes the relative normal speed exactly.
  const PaperLaw law{6.2e10};
  const PairState p = pair(1e-7, 3000.0);
  const double j = law.normal_force(p) * kDt;
  const double vg = -3000.0 + j / kGas, vd = 0.0 - j / kDisk;  // normal components, out of the disk > 0
  EXPECT_NEAR(vg - vd, 0.0, 1e-12 * 3000.0);
}

TEST(GasDiskLaw, ElasticReversesTheApproachAndKeepsTheEnergy) {
  const RestitutionLaw law{1.0};
  const PairState p = pair(1e-7, 3000.0);
  const double j = law.normal_force(p) * kDt;
  const double vg = -3000.0 + j / kGas, vd = j * 0.0 - j / kDisk;
  EXPECT_NEAR(vg - vd, 3000.0, 1e-12 * 3000.0);  // reversed
  const double ke0 = 0.5 * kGas * 3000.0 * 3000.0;
  const double ke1 = 0.5 * kGas * vg * vg + 0.5 * kDisk * vd * vd;
  EXPECT_NEAR(ke1, ke0, 1e-12 * ke0);
  EXPECT_NEAR(kGas * vg + kDisk * vd, -kGas * 3000.0, 1e-15);
  // Nothing when moving out or apart; restitution 0 is Eq. 7 (half the force).
  EXPECT_EQ(law.normal_force(pair(1e-7, -10.0)), 0.0);
  EXPECT_EQ(law.normal_force(pair(0.0, 3000.0)), 0.0);
  EXPECT_DOUBLE_EQ(RestitutionLaw{0.0}.normal_force(p), 0.5 * law.normal_force(p));
  EXPECT_DOUBLE_EQ(law.separation(1e-6), 2e-6);
  EXPECT_EQ(law.stiffness_bound(), 0.0);
}

TEST(GasDiskLaw, PenaltyIsASpring) {
  const PenaltyLaw law{6.2e10};
  EXPECT_DOUBLE_EQ(law.normal_force(pair(3e-6, 3000.0)), 6.2e10 * 3e-6);
  EXPECT_DOUBLE_EQ(law.normal_force(pair(3e-6, -3000.0)), 6.2e10 * 3e-6);
  EXPECT_EQ(law.normal_force(pair(-3e-6, 0.0)), 0.0);
  EXPECT_FALSE(law_is_impulsive(GasDiskLaw{law}));
  EXPECT_TRUE(law_is_impulsive(GasDiskLaw{RestitutionLaw{}}));
  EXPECT_EQ(law_name(GasDiskLaw{PaperLaw{}}), "paper");
}
