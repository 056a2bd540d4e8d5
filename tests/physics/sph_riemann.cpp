// The Riemann shock capturing ("dissipation": "riemann", SchemeParams::dissipation) on the
// verification problems of the default scheme: Sod and the hard tubes against Toro's exact
// solver, the cylindrical Sedov blast against the similarity solution (at the 10,000
// particles, where its goal is L1(rho) <= 0.15) and the PETN charge expanding into vacuum.
// Bounds are the measured values with the margins stated; bench/NOTES.md has the comparison
// with the viscosity scheme.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "modules/sph/cases.hpp"
#include "modules/sph/diagnostics.hpp"
#include "modules/sph/exact/sedov.hpp"
#include "support/sph_energy.hpp"
#include "support/sph_tube.hpp"

namespace rb::sph {
namespace {

SchemeParams riemann() {
  SchemeParams p;
  p.dissipation = Dissipation::riemann;
  return p;
}

using test::run_tube;
using test::TubeRun;

// Sod at 180 and 360 along the tube. Measured L1 (riemann / viscosity): 0.00579 / 0.00619
// at 180, 0.00316 / 0.00343 at 360 (0.00177 / 0.00193 at 720, bench_sph --table). Checked: the
// L1 below the viscosity scheme's at each resolution, an order of at least 0.6, the 5 % bound on
// the post-shock oscillation of the cross-section means, and the single-particle velocity
// scatter, which the Riemann pressure keeps small (measured 1.2 % and 1.3 %; the viscosity
// scheme 1.0 % and 2.0 % here, 5.7-10.8 % at 720), below 5 %.
TEST(SphRiemann, SodIsMoreAccurateThanTheViscositySchemeAndConverges) {
  double prev = 0.0;
  for (const int n : {180, 360}) {
    cases::TubeSpec s;
    s.n_along = n;
    const TubeRun r = run_tube(s, 0.2, 0.4, riemann());
    const TubeRun v = run_tube(s, 0.2, 0.4, SchemeParams{});
    ASSERT_TRUE(r.health.empty()) << r.health;
    std::printf(
        "Sod N=%d: L1 riemann %.5f viscosity %.5f; overshoot rho %.4f u %.4f; single "
        "particles u %.4f (viscosity %.4f); dE/E %.2e\n",
        n, r.err.l1_rho, v.err.l1_rho, r.err.overshoot_rho, r.err.overshoot_u,
        r.err.particle_excess_u, v.err.particle_excess_u, r.t1.energy_j() / r.t0.energy_j() - 1.0);
    EXPECT_LT(r.err.l1_rho, v.err.l1_rho);
    EXPECT_LT(r.err.overshoot_rho, 0.05);
    EXPECT_LT(r.err.overshoot_u, 0.05);
    EXPECT_LT(r.err.particle_excess_u, 0.05);
    if (prev > 0.0) {
      EXPECT_GT(std::log2(prev / r.err.l1_rho), 0.6);
    }
    prev = r.err.l1_rho;
    EXPECT_EQ(r.t1.mass_kg, r.t0.mass_kg);
    EXPECT_LT(std::abs(r.t1.energy_j() / r.t0.energy_j() - 1.0), 1e-4);
  }
}

// Toro's tests 3 (pressure ratio 1e5) and 2 (double rarefaction to p* = 0.00189), as for the
// viscosity scheme (sph_tubes.cpp): positive density and energy, L1 reported and bounded.
TEST(SphRiemann, StrongShockAndDoubleRarefactionStayPositive) {
  cases::TubeSpec strong;
  strong.left = {1.0, 0.0, 1000.0};
  strong.right = {1.0, 0.0, 0.01};
  strong.n_along = 240;
  const TubeRun a = run_tube(strong, 0.012, 0.4, riemann());
  ASSERT_TRUE(a.health.empty()) << a.health;
  cases::TubeSpec dr;
  dr.left = {1.0, -2.0, 0.4};
  dr.right = {1.0, 2.0, 0.4};
  dr.n_along = 240;
  const TubeRun b = run_tube(dr, 0.15, 0.3, riemann());
  ASSERT_TRUE(b.health.empty()) << b.health;
  std::printf(
      "strong shock: L1 %.4f min rho %.3g min u %.3g dE/E %.2e; double rarefaction: L1 "
      "%.4f min rho %.3g min u %.3g\n",
      a.err.l1_rho, a.err.min_rho, a.err.min_u_internal, a.t1.energy_j() / a.t0.energy_j() - 1.0,
      b.err.l1_rho, b.err.min_rho, b.err.min_u_internal);
  for (const TubeRun* r : {&a, &b}) {
    EXPECT_GT(r->err.min_rho, 0.0);
    EXPECT_GT(r->err.min_u_internal, 0.0);
  }
  EXPECT_LT(a.err.l1_rho, 0.25);
  EXPECT_LT(b.err.l1_rho, 0.08);
  EXPECT_LT(std::abs(a.t1.energy_j() / a.t0.energy_j() - 1.0), 1e-3);
}

// The Sedov problem (gamma = 1.4, E = 1, rho0 = 1, t = 0.1) on the 93 x 108 hexagonal
// lattice (10,044 particles, the shipped configs/sph-sedov.json): the goal L1(rho) <= 0.15
// (measured 0.1456; the viscosity scheme 0.192), the blast radius within 2 % (R_m measured -0.95 %;
// the shell lags by an amount that falls with h: -2.3 % and -1.4 % at spacings 1/50 and 1/71),
// energy to the integrator's error, momentum to round-off.
TEST(SphRiemann, SedovAtTenThousandParticlesMeetsTheL1Goal) {
  cases::SedovSpec s;
  s.n_side = 93;
  cases::Problem pb = cases::sedov(s, riemann());
  ASSERT_EQ(pb.store.count, 10044u);
  auto g = cases::make_solver(pb);
  const Totals t0 = g->totals();
  const cases::RunResult rr = cases::run_to(*g, 0.1);
  ASSERT_TRUE(rr.error.empty()) << rr.error;
  const Totals t1 = g->totals();
  const exact::SedovSolution ex(s.gamma, 2);
  const diag::SedovErrors e = diag::sedov_errors(pb.store, ex, g->time_s(), s.energy_j, s.rho0,
                                                 2.0 * s.half_width_m / s.n_side, pb.initial_r2_m2);
  const double em = e.r_moment / e.r_exact - 1.0;
  std::printf(
      "Sedov 10,044 riemann: L1 %.4f (radial %.4f), peak %.3f, R_m %+.2f %%, front "
      "%+.2f %%, %lld steps, dE/E %.2e, |p| %.2e\n",
      e.l1_rho, e.l1_rho_radial, e.peak_rho, 100 * em, 100 * (e.r_shock / e.r_exact - 1.0),
      static_cast<long long>(rr.steps), t1.energy_j() / t0.energy_j() - 1.0,
      std::hypot(t1.momentum_x, t1.momentum_y));
  EXPECT_LE(e.l1_rho, 0.15);
  EXPECT_LT(std::abs(em), 0.02);
  EXPECT_LT(std::abs(t1.energy_j() / t0.energy_j() - 1.0), 2e-3);
  EXPECT_LT(std::hypot(t1.momentum_x, t1.momentum_y), 1e-12);
}

// The paper's charge in vacuum (as SphBlast.PetnChargeExpandsIntoVacuum): the run completes
// (without the cooling cap a particle of the expanding gas is drained to u = 0 and the step
// collapses), mass exactly, energy within 1.5e-3 (measured -1.0e-3), positive u (measured min
// 1.2e4 J/kg), the outermost particle (measured 80 % of the way) behind the exact front
// 2 c0 / (gamma - 1) t and at least 70 % of the way there.
TEST(SphRiemann, PetnChargeExpandsIntoVacuum) {
  cases::ChargeSpec c;
  cases::Problem pb = cases::charge_in_vacuum(c, riemann());
  auto g = cases::make_solver(pb);
  const Totals t0 = g->totals();
  const double c0 = std::sqrt(3.0 * 2.0 * c.u_j_per_kg);
  const double t_end = 1.5 * c.radius_m / c0;
  const cases::RunResult rr = cases::run_to(*g, t_end);
  ASSERT_TRUE(rr.error.empty()) << rr.error;
  const Totals t1 = g->totals();
  double rmax = 0.0, umin = 1e300;
  for (std::size_t i = 0; i < pb.store.count; ++i) {
    rmax = std::max(rmax, std::hypot(pb.store.x[i], pb.store.y[i]));
    umin = std::min(umin, pb.store.u[i]);
  }
  const double front = c.radius_m + c0 * t_end;
  std::printf(
      "PETN riemann: %lld steps, outermost %.4f mm (front %.4f, ratio %.3f), min u "
      "%.3g J/kg, dE/E %.2e\n",
      static_cast<long long>(rr.steps), rmax * 1e3, front * 1e3,
      (rmax - c.radius_m) / (front - c.radius_m), umin, t1.energy_j() / t0.energy_j() - 1.0);
  EXPECT_LT(rmax, front * 1.02);
  EXPECT_GT((rmax - c.radius_m) / (front - c.radius_m), 0.7);
  EXPECT_GT(umin, 0.0);
  EXPECT_EQ(t1.mass_kg, t0.mass_kg);
  EXPECT_LT(std::abs(t1.energy_j() / t0.energy_j() - 1.0), 1.5e-3);
  EXPECT_LT(std::hypot(t1.momentum_x, t1.momentum_y), 1e-9);
}

// Found by random trials (charges thrown at each other in boxes, 100 per set): two charges of
// 1,954 particles thrown at each other at +-0.31 km/s (and 1.4 km/s across) in a periodic box
// 16.8 mm wide. Four hot, isolated particles (u 10-24 times the charge's), two from each
// charge, collided head-on at 23 km/s inside each other's supports; the step from the Riemann
// fan's wave speeds alone let a pair at r = 0.47 h close 58 % of r in one step, and three
// such steps gained 1.2 % of the energy. The pair's closing speed now enters the step's signal
// velocity (riemann_force_pass in modules/sph/solver.cpp).
TEST(SphRiemann, HotParticlesCollidingHeadOnKeepTheirEnergy) {
  SchemeParams p;
  p.dissipation = Dissipation::riemann;
  cases::Problem pb = test::thrown_charges(1954, 1.3715e-3, 312.47, -1414.38, -0.45818e-3,
                                           8.4196e-3, BoundaryKind::periodic, p);
  auto g = cases::make_solver(pb);
  const test::EnergyWatch w = test::run_watching_energy(*g, 3.0e-6, 10);
  ASSERT_TRUE(w.health.empty()) << w.health;
  std::printf(
      "hot particles colliding head-on (Riemann): %lld steps to 3 us, largest |dE/E| %.2e\n",
      static_cast<long long>(g->stats().steps), w.worst);
  // The trials' bound. Measured 8.3e-3 (6.5e-3 with the hard h cap; 1.19e-2 with the fan's
  // speeds alone): the rest is gained as the four, packed to 0.2 h, fly apart at 14 km/s.
  EXPECT_LT(w.worst, 1e-2);
}

}  // namespace
}  // namespace rb::sph
