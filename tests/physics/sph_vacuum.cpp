// Gas meeting gas across vacuum, and the step's look beyond each particle's support that keeps
// it stable (GasDynamics::compute_critical_dt, contact terms). The Courant step counts the pairs
// inside a support; two gases flying at each other through vacuum have none until they touch,
// and a step chosen before that carried them several h into each other: two of the paper's
// charges 8 mm apart stopped with a negative internal energy at 0.85 us (measured without the
// terms, with the h cap of 4 h0), and the charge in a periodic box gained 19 % energy in the one
// step that carried its front into its periodic images. Here both run through the meeting with
// their energy kept.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "modules/sph/cases.hpp"
#include "support/sph_energy.hpp"

namespace rb::sph {
namespace {

// The fronts fly at about 4.9 km/s each and meet at about 0.8 us; by 2 us the two gases have
// collided and rebound. Measured without the contact terms: largest |dE/E| 7.4e-2 (3.8e-3 with
// the h cap of 4 h0, and a negative u at 0.85 us in legs of 0.1 us).
TEST(SphVacuum, TwoChargesMeetAcrossVacuum) {
  cases::Problem pb = cases::two_charges_in_vacuum(cases::ChargeSpec{}, 8e-3, SchemeParams{});
  ASSERT_EQ(pb.store.count, 4860u);
  auto g = cases::make_solver(pb);
  const Totals t0 = g->totals();
  const test::EnergyWatch w = test::run_watching_energy(*g, 2.0e-6, 8);
  ASSERT_TRUE(w.health.empty()) << w.health;
  const double worst = w.worst;
  const GasStore& s = g->store();
  // The two gases meet: particles of each have crossed x = 0 against the other's flow.
  int left_beyond = 0, right_beyond = 0;
  for (std::size_t i = 0; i < s.count; ++i) {
    if (s.id[i] < 2430 && s.x[i] > 0.0) ++left_beyond;
    if (s.id[i] >= 2430 && s.x[i] < 0.0) ++right_beyond;
  }
  const SolverStats& st = g->stats();
  std::printf(
      "two charges 8 mm apart: %lld steps to 2 us, largest |dE/E| %.2e, steps set by the contact "
      "terms %lld, rebuilds for them %lld, particles past the mid-plane %d / %d\n",
      static_cast<long long>(st.steps), worst, static_cast<long long>(st.contact_limited_steps),
      static_cast<long long>(st.contact_rebuilds), left_beyond, right_beyond);
  EXPECT_LT(worst, 2e-3);
  EXPECT_GT(st.contact_limited_steps, 0);  // the terms did act
  EXPECT_EQ(g->totals().mass_kg, t0.mass_kg);
  EXPECT_LT(std::hypot(g->totals().momentum_x, g->totals().momentum_y), 1e-9);
  // The gases stop each other: by 2 us the fronts, unimpeded, would have crossed the mid-plane
  // by about 5 mm; only a few per cent of either charge may have passed it.
  EXPECT_LT(left_beyond, 2430 / 20);
  EXPECT_LT(right_beyond, 2430 / 20);
}

// The charge in a periodic box the borehole's width across: its front meets the front of its
// periodic images across the faces. With the h cap of 4 h0 (the charge's default before the
// cap of 20), the front's h cannot grow to see the images coming: 0.157 energy gained without
// the contact terms (measured); with the cap of 20 it sees them, and gains 1.2e-3 in one step.
TEST(SphVacuum, ChargeInAPeriodicBoxMeetsItsImages) {
  const double half = 2.625e-3;
  cases::ChargeSpec c;
  c.h_max_factor = 4.0;
  cases::Problem pb = cases::charge_in_vacuum(c, SchemeParams{});
  pb.bounds.x = {BoundaryKind::periodic, -half, half};
  pb.bounds.y = {BoundaryKind::periodic, -half, half};
  auto g = cases::make_solver(pb);
  const Totals t0 = g->totals();
  const test::EnergyWatch w = test::run_watching_energy(*g, 1.0e-6, 10);
  ASSERT_TRUE(w.health.empty()) << w.health;
  const double worst = w.worst;
  std::printf("charge in a periodic box: %lld steps to 1 us, largest |dE/E| %.2e\n",
              static_cast<long long>(g->stats().steps), worst);
  EXPECT_LT(worst, 2e-3);
  EXPECT_EQ(g->totals().mass_kg, t0.mass_kg);
}

// Which particles look beyond their support: the charge's outermost ring (the support half
// empty) and none inside it; a uniform periodic gas has none, so its steps are the Courant
// steps alone.
TEST(SphVacuum, OnlyParticlesWithAPartlyEmptySupportAreExposed) {
  cases::ChargeSpec c;
  cases::Problem pb = cases::charge_in_vacuum(c, SchemeParams{});
  auto g = cases::make_solver(pb);
  const GasStore& s = g->store();
  int edge = 0, edge_exposed = 0, inner_exposed = 0;
  for (std::size_t i = 0; i < s.count; ++i) {
    const double r = std::hypot(s.x[i], s.y[i]);
    if (r > 0.97 * c.radius_m) {
      ++edge;
      edge_exposed += g->exposed(i);
    } else if (r < 0.8 * c.radius_m) {
      inner_exposed += g->exposed(i);
    }
  }
  std::printf("charge: %d edge particles, %d of them exposed; %d exposed inside 0.8 R\n", edge,
              edge_exposed, inner_exposed);
  EXPECT_GT(edge, 100);
  EXPECT_EQ(edge_exposed, edge);
  EXPECT_EQ(inner_exposed, 0);

  cases::GreshoSpec gs;
  gs.n_side = 32;
  cases::Problem pv = cases::gresho(gs, SchemeParams{});
  auto gv = cases::make_solver(pv);
  const cases::RunResult r = cases::run_to(*gv, 0.05);
  ASSERT_TRUE(r.error.empty()) << r.error;
  EXPECT_EQ(gv->stats().exposed_particle_steps, 0);
  EXPECT_EQ(gv->stats().contact_limited_steps, 0);
}

// Found by random trials (charges thrown at each other in boxes, 100 per set): two charges of
// 1,820 particles thrown at each other at +-2.3 km/s (and 0.8 km/s across) in a periodic box
// 25.4 mm wide. Their fronts, cooled to a sound speed of 200 m/s and flying at 7.1 km/s, met at
// 14 km/s; the Courant step within each front had grown to 34 ns, and one step carried them deep
// into each other: +16 % energy, +26 % by 3 us. The kernel-weighted centre of the fronts'
// neighbours' mass lay 0.09 h off, below the exposure threshold of 0.1 h then, so the step's
// contact terms never looked at them; at 0.05 h they do. Measured: 1.8e-3 (0.26 before).
TEST(SphVacuum, CloudsMeetingAtHypersonicSpeedKeepTheirEnergy) {
  cases::Problem pb = test::thrown_charges(1820, 6.6e-3, 2300.0, -800.0, 0.4e-3, 12.7e-3,
                                           BoundaryKind::periodic, SchemeParams{});
  auto g = cases::make_solver(pb);
  const test::EnergyWatch w = test::run_watching_energy(*g, 3.0e-6, 10);
  ASSERT_TRUE(w.health.empty()) << w.health;
  std::printf(
      "clouds meeting at 14 km/s: %lld steps to 3 us, largest |dE/E| %.2e, steps set by "
      "the contact terms %lld\n",
      static_cast<long long>(g->stats().steps), w.worst,
      static_cast<long long>(g->stats().contact_limited_steps));
  EXPECT_LT(w.worst, 5e-3);
  EXPECT_GT(g->stats().contact_limited_steps, 0);
}

}  // namespace
}  // namespace rb::sph
