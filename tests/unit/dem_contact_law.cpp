// Two-disk checks of the contact bond law (contact_law.hpp) against hand-derived answers.
#include <gtest/gtest.h>

#include <cmath>

#include "modules/dem/contact_law.hpp"

using namespace rb;
using namespace rb::dem;

namespace {

const ContactMaterial kRock{6.2e10, 3.54e10, 10.5e3, 105e3, 0.5};  // paper's 1x values

ContactState bonded(double un_ref = 0.0) { return {0.0, 0.0, un_ref, kBonded | kWasBonded}; }

}  // namespace

TEST(ContactLaw, NormalForceIsKnTimesOverlapFromTheBondedReference) {
  ContactState s = bonded(1e-9);
  update_contact(kRock, {1, 0, 1e-9 + 1e-7, 0.0}, s);
  EXPECT_NEAR(s.fn_n, 6.2e10 * 1e-7, 1e-9 * 6.2e3);
  EXPECT_TRUE(s.flags & kBonded);
}

TEST(ContactLaw, TensionBondFailsExactlyAtTheNormalBond) {
  const double u_fail = kRock.nb_n_per_m / kRock.kn_pa;  // 0.169 um
  ContactState s = bonded();
  // Just below: holds, carrying tension.
  auto ev = update_contact(kRock, {1, 0, -u_fail * (1 - 1e-9), 0.0}, s);
  EXPECT_EQ(ev.broke, 0);
  EXPECT_NEAR(s.fn_n, -kRock.nb_n_per_m, 1e-4);
  EXPECT_TRUE(s.flags & kBonded);
  // At the strength: fails in tension, releases its stored energy, carries nothing.
  ev = update_contact(kRock, {1, 0, -u_fail * (1 + 1e-9), 0.0}, s);
  EXPECT_EQ(ev.broke, kBrokeTensile);
  EXPECT_FALSE(s.flags & kBonded);
  EXPECT_EQ(s.fn_n, 0.0);
  EXPECT_NEAR(ev.dissipated_j, 0.5 * kRock.nb_n_per_m * kRock.nb_n_per_m / kRock.kn_pa, 1e-6);
  // No tension afterwards.
  ev = update_contact(kRock, {1, 0, -0.5 * u_fail, 0.0}, s);
  EXPECT_EQ(s.fn_n, 0.0);
  EXPECT_EQ(ev.broke, 0);
}

TEST(ContactLaw, ShearBondFailsExactlyAtTheShearBondThenFrictionLimits) {
  const double un = 1e-7;  // compression: Fn = 6200 N/m
  const double fn = kRock.kn_pa * un;
  const double step = 1e-9;  // tangential increment per call, Fs grows by ks*step = 35.4 N/m
  ContactState s = bonded();
  int calls = 0;
  ContactEvent ev{};
  while (calls < 100000) {
    ev = update_contact(kRock, {1, 0, un, step}, s);
    ++calls;
    if (ev.broke) break;
  }
  ASSERT_EQ(ev.broke, kBrokeShear);
  // The bond fails at the first increment that takes |Fs| to sb.
  EXPECT_EQ(calls, static_cast<int>(std::ceil(kRock.sb_n_per_m / (kRock.ks_pa * step))));
  // What is left is Coulomb friction at mu*Fn, opposing the motion (Fs < 0 for dus > 0).
  EXPECT_NEAR(s.fs_n, -kRock.friction * fn, 1e-6);
  EXPECT_NEAR(s.fn_n, fn, 1e-6);
  // Further sliding stays at the limit and dissipates mu*Fn*slip.
  ev = update_contact(kRock, {1, 0, un, step}, s);
  EXPECT_NEAR(s.fs_n, -kRock.friction * fn, 1e-6);
  EXPECT_NEAR(ev.dissipated_j, kRock.friction * fn * step, 1e-12);
  // Reversing a little unloads elastically (no slip, no dissipation).
  ev = update_contact(kRock, {1, 0, un, -step}, s);
  EXPECT_NEAR(s.fs_n, -kRock.friction * fn + kRock.ks_pa * step, 1e-6);
  EXPECT_EQ(ev.dissipated_j, 0.0);
}

TEST(ContactLaw, UnbondedContactCarriesNoTensionAndStartsWithoutShear) {
  ContactState s{0.0, 0.0, 0.0, 0};
  update_contact(kRock, {1, 0, -1e-8, 1e-9}, s);
  EXPECT_EQ(s.fn_n, 0.0);
  EXPECT_EQ(s.fs_n, 0.0);
  EXPECT_FALSE(s.flags & kTouching);
  update_contact(kRock, {1, 0, 2e-8, 1e-10}, s);
  EXPECT_NEAR(s.fn_n, kRock.kn_pa * 2e-8, 1e-9);
  EXPECT_NEAR(s.fs_n, -kRock.ks_pa * 1e-10, 1e-9);
  EXPECT_TRUE(s.flags & kTouching);
}

TEST(ContactLaw, BrokenBondForgetsItsReferenceOnlyOnceApart) {
  // Bonded with a small overlap of 1e-8 m; after failing, the pair must not feel the
  // geometric overlap as a sudden push.
  ContactState s = bonded(1e-8);
  update_contact(kRock, {1, 0, 1e-8 - 2e-7, 0.0}, s);  // tension beyond nb: fails
  EXPECT_FALSE(s.flags & kBonded);
  update_contact(kRock, {1, 0, 0.5e-8, 0.0}, s);  // overlap below the reference: no force
  EXPECT_EQ(s.fn_n, 0.0);
  EXPECT_EQ(s.un_ref_m, 1e-8);
  update_contact(kRock, {1, 0, -1e-9, 0.0}, s);  // geometrically apart: reference gone
  EXPECT_EQ(s.un_ref_m, 0.0);
  update_contact(kRock, {1, 0, 1e-9, 0.0}, s);
  EXPECT_NEAR(s.fn_n, kRock.kn_pa * 1e-9, 1e-9);
}
