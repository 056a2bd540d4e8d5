// Gas streaming into a reflecting wall: the planar piston problem. Gas at rho = 1 moving at 1 m/s
// towards a wall at x = 0 (gamma = 1.4) stops behind a reflected shock. By symmetry this is the
// Riemann problem between (rho, v, p) and its mirror (rho, -v, p), which Toro's exact solver
// gives: at inflow Mach 5 the gas behind the shock is at rest at 5.302 kg/m^3 and 1.261 Pa (a
// pressure ratio of 44), and the shock runs out at 0.2325 m/s; at Mach 50, 5.992 kg/m^3 (the
// strong-shock limit is 6) and a pressure ratio of 4,200. This checks the walls' mirror images
// against an exact solution. Measured at t = 0.5: the density L1 over the 0.4 m before the wall;
// the mean density and pressure of the post-shock plateau away from the shock and the wall (a
// quarter to three quarters of the shocked length); the shocked length itself, from the mass
// moving at less than half the inflow speed (no bins); and the smallest density next to the wall,
// where SPH, like most schemes, leaves the excess entropy of the start ("wall heating", as in
// Noh's implosion). The tube is the shock-tube strip (cases::shock_tube with vacuum on the
// right and its wall at the gas's edge, as configs/sph-wall-shock.json); the left wall, which the
// gas leaves, sends a rarefaction that does not reach the window by t = 0.5.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "modules/sph/cases.hpp"
#include "modules/sph/diagnostics.hpp"
#include "support/sph_energy.hpp"

namespace rb::sph {
namespace {

struct WallRun {
  double l1 = 0.0;
  double plateau_rho = 0.0, plateau_p = 0.0;  ///< relative to the exact post-shock state, - 1
  double length = 0.0;                        ///< shocked length / exact - 1
  double wall_rho = 0.0;                      ///< smallest density near the wall / exact
  double x_max = 0.0;                         ///< the rightmost particle (the wall is at 0)
  double dE = 0.0;
  std::string health;
};

WallRun run_wall(int n_along, double mach, const SchemeParams& p) {
  constexpr double kGamma = 1.4, kEnd = 0.5;
  const double c = 1.0 / mach, pressure = c * c / kGamma;
  cases::TubeSpec s;
  s.left = {1.0, 1.0, pressure};
  s.right = {0.0, 0.0, 0.0};
  s.gamma = kGamma;
  s.n_along = n_along;
  s.x_lo = -1.0;
  s.x0 = 0.0;
  s.x_hi_vacuum = 0.0;
  cases::Problem pb = cases::shock_tube(s, p);
  auto g = cases::make_solver(pb);
  const Totals t0 = g->totals();
  WallRun r;
  r.health = cases::run_to(*g, kEnd).error;
  const exact::RiemannSolution ex(s.left, {1.0, -1.0, pressure}, kGamma);
  const exact::Primitive post = ex.sample(-1e-12);
  const double shocked = kEnd / (post.rho - 1.0);  // mass balance: rho D = rho* D - rho v
  const GasStore& st = pb.store;
  r.l1 = diag::tube_errors(st, ex, g->time_s(), 0.0, -0.4, 0.0).l1_rho;
  double sr = 0.0, sp = 0.0, moving_mass = 0.0, wall_rho = post.rho;
  std::size_t n = 0;
  r.x_max = -1.0;
  for (std::size_t i = 0; i < st.count; ++i) {
    const double x = st.x[i];
    r.x_max = std::max(r.x_max, x);
    if (x > -0.75 * shocked && x < -0.25 * shocked) {
      sr += st.rho[i];
      sp += st.p[i];
      ++n;
    }
    if (x > -0.25 * shocked) wall_rho = std::min(wall_rho, st.rho[i]);
    if (st.vx[i] < 0.5) moving_mass += st.m[i];
  }
  const double width = pb.bounds.y.hi_m - pb.bounds.y.lo_m;
  r.plateau_rho = sr / static_cast<double>(n) / post.rho - 1.0;
  r.plateau_p = sp / static_cast<double>(n) / post.p - 1.0;
  r.length = moving_mass / (width * post.rho) / shocked - 1.0;
  r.wall_rho = wall_rho / post.rho;
  r.dE = g->totals().energy_j() / t0.energy_j() - 1.0;
  std::printf(
      "wall, Mach %.0f, %d along the tube (%s): L1 %.4f, plateau rho %+.2f %% p %+.2f %%, shocked "
      "length %+.2f %%, smallest rho at the wall %.3f of the exact, dE/E %+.1e\n",
      mach, n_along, p.dissipation == Dissipation::riemann ? "riemann" : "viscosity", r.l1,
      100.0 * r.plateau_rho, 100.0 * r.plateau_p, 100.0 * r.length, r.wall_rho, r.dE);
  return r;
}

// Measured at Mach 5: L1 0.0975 and 0.0525 at 180 and 360 along the tube (0.0266 at 720, order
// 0.9-1.0); at 360 the plateau density -0.38 % and pressure -0.03 % off, the shocked length
// +0.38 %, the smallest density at the wall 0.857 of the exact (0.843 at 180, 0.868 at 720: the
// wall heating stays in a few particles and does not vanish with resolution), energy 1.1e-4 (the
// integrator's error). Mach 50 at 360: plateau -0.36 % and -0.10 %, length +0.29 %, 0.829 at the
// wall. Bounds: L1 falling, the plateau within 1.5 % (density) and 0.5 % (pressure), the length
// within 1 %, the wall dip above 0.75, energy 3e-4, and no particle past the wall.
TEST(SphWall, ReflectedShockMatchesTheExactSolution) {
  const SchemeParams p;
  const WallRun coarse = run_wall(180, 5.0, p), fine = run_wall(360, 5.0, p);
  const WallRun strong = run_wall(360, 50.0, p);
  for (const WallRun* r : {&coarse, &fine, &strong}) {
    ASSERT_TRUE(r->health.empty()) << r->health;
    EXPECT_LE(r->x_max, 0.0);
    EXPECT_GT(r->wall_rho, 0.75);
    EXPECT_LT(std::abs(r->dE), 3e-4);
  }
  EXPECT_LT(fine.l1, coarse.l1);
  for (const WallRun* r : {&fine, &strong}) {
    EXPECT_LT(std::abs(r->plateau_rho), 0.015);
    EXPECT_LT(std::abs(r->plateau_p), 0.005);
    EXPECT_LT(std::abs(r->length), 0.01);
  }
}

// The Riemann shock capturing at 180 along the tube: Mach 5 plateau +2.61 % and -0.25 %, length
// +0.16 %, wall 0.889; Mach 50 +5.20 % and +0.33 %, +0.06 %, 0.857; energy 2.2e-3 and 2.4e-3 (its
// longer steps, as in Noh's implosion). Bounds: the plateau density within 7 % and pressure 1 %
// at this resolution, the length 1 %, the wall dip above 0.75, energy 5e-3.
TEST(SphWall, RiemannReflectedShockMatchesTheExactSolution) {
  SchemeParams p;
  p.dissipation = Dissipation::riemann;
  for (const double mach : {5.0, 50.0}) {
    const WallRun r = run_wall(180, mach, p);
    ASSERT_TRUE(r.health.empty()) << r.health;
    EXPECT_LE(r.x_max, 0.0);
    EXPECT_LT(std::abs(r.plateau_rho), 0.07);
    EXPECT_LT(std::abs(r.plateau_p), 0.01);
    EXPECT_LT(std::abs(r.length), 0.01);
    EXPECT_GT(r.wall_rho, 0.75);
    EXPECT_LT(std::abs(r.dE), 5e-3);
  }
}

// The paper's charge in a square box of reflecting walls 5.25 mm across (the borehole's
// diameter): the gas crosses the vacuum at up to c0 = 5.9 km/s, strikes the walls at about
// 0.35 us and rings in the box. Walls at rest do no work, so the total energy must stay put
// (here to the time integrator's error). The step's wall term (compute_critical_dt) is what
// keeps it: without it the first step that carries the front into its mirror images adds
// 16 % to the energy (measured: largest |dE/E| 0.157 to 1 us, against 7e-4 with it), because
// no pair in the front particles' supports foresees the images. Mass stays exact, every particle
// stays inside and positive.
TEST(SphWall, ChargeInABoxOfWallsKeepsItsEnergy) {
  const double half = 2.625e-3;
  cases::Problem pb = cases::charge_in_vacuum(cases::ChargeSpec{}, SchemeParams{});
  pb.bounds.x = {BoundaryKind::walls, -half, half};
  pb.bounds.y = {BoundaryKind::walls, -half, half};
  auto g = cases::make_solver(pb);
  const Totals t0 = g->totals();
  const test::EnergyWatch w = test::run_watching_energy(*g, 1.0e-6, 10);
  ASSERT_TRUE(w.health.empty()) << w.health;
  const double worst = w.worst;
  const GasStore& s = g->store();
  double reach = 0.0;
  for (std::size_t i = 0; i < s.count; ++i)
    reach = std::max({reach, std::abs(s.x[i]), std::abs(s.y[i])});
  std::printf(
      "charge in a box: %lld steps to 1 us, largest |dE/E| %.2e, wall reflections %lld, "
      "outermost |x| %.4f mm of %.4f\n",
      static_cast<long long>(g->stats().steps), worst,
      static_cast<long long>(g->stats().wall_reflections), reach * 1e3, half * 1e3);
  EXPECT_LT(worst, 2e-3);
  EXPECT_EQ(g->totals().mass_kg, t0.mass_kg);
  EXPECT_LE(reach, half);
}

// The same box for 10 us: the gas strikes the walls, rings and settles, 4,900 steps at the
// Courant number 0.15 that bench/NOTES.md ("Random trials") suggests for long confined runs.
// Measured: largest |dE/E| at the legs' ends 1.4e-4, +6.1e-5 at 10 us (at the default 0.3,
// +2.4e-3 at 10 us in 2,446 steps; at 0.2, +4.1e-4).
TEST(SphWall, ChargeRingingInABoxForTenMicrosecondsKeepsItsEnergyAtCourant015) {
  const double half = 2.625e-3;
  SchemeParams p;
  p.courant = 0.15;
  cases::Problem pb = cases::charge_in_vacuum(cases::ChargeSpec{}, p);
  pb.bounds.x = {BoundaryKind::walls, -half, half};
  pb.bounds.y = {BoundaryKind::walls, -half, half};
  auto g = cases::make_solver(pb);
  const test::EnergyWatch w = test::run_watching_energy(*g, 10.0e-6, 10);
  ASSERT_TRUE(w.health.empty()) << w.health;
  std::printf("charge in a box at Courant 0.15: %lld steps to 10 us, largest |dE/E| %.2e\n",
              static_cast<long long>(g->stats().steps), w.worst);
  EXPECT_LT(w.worst, 3e-4);
}

// Found by random trials (charges thrown at each other in boxes, 100 per set): two charges of
// 2,861 particles thrown at each other at +-1.5 km/s (and 1.6 km/s across) in a box of walls
// 16.2 mm wide, the Riemann scheme. Gas thinned to 1/1000 of its first density, hot (u up to 40
// times the first) and with its h at the cap, reached the walls; with the IAD matrix of its few
// neighbours one such particle, 7 um from a wall, was flung off its own mirror image at 31 km/s
// in one step (+1.3 % energy), and by 1.3 us a particle had u < 0. A particle near the h cap
// now takes the kernel gradient, as at a free surface. Measured: 2.5e-3 with the smooth cap
// (3.8e-3 with the hard cap; 0.22 before, then u < 0).
TEST(SphWall, HotRarefiedGasAtTheWallsKeepsItsEnergyWithTheRiemannScheme) {
  SchemeParams p;
  p.dissipation = Dissipation::riemann;
  cases::Problem pb = test::thrown_charges(2861, 1.109e-3, 1492.0, -1602.0, 0.344e-3, 8.102e-3,
                                           BoundaryKind::walls, p);
  auto g = cases::make_solver(pb);
  const test::EnergyWatch w = test::run_watching_energy(*g, 3.0e-6, 10);
  ASSERT_TRUE(w.health.empty()) << w.health;
  std::printf(
      "hot rarefied gas at the walls (Riemann): %lld steps to 3 us, largest |dE/E| %.2e, "
      "capped particle-steps %lld\n",
      static_cast<long long>(g->stats().steps), w.worst,
      static_cast<long long>(g->stats().h_capped));
  EXPECT_LT(w.worst, 1e-2);
  EXPECT_GT(g->stats().h_capped, 0);
}

// Found by random trials run to 12 us (bench_sph --trials --kind boxes --seed 1 --t-end-factor 1,
// trial 33): two charges of 1,983 particles thrown at each other at 2.2 km/s in a box of walls
// 24 mm wide, the Riemann scheme. Gas that the walls shock again and again thins out to the h
// cap, and with a hard cap (h = min(h(rho), h_max), Omega = 1 there) particles near it
// switched between Omega ~ 0.3 and 1 from one step to the next: their neighbours'
// accelerations changed 3-fold each step, and kick-drift-kick turned that into a steady gain of
// energy, 1.25e-2 by 12 us, nearly independent of the Courant number. The cap is now smooth
// (soft_cap in solver.cpp). Measured: 4.6e-3.
TEST(SphWall, ChargesThrownIntoABoxOfWallsKeepTheirEnergyForTwelveMicroseconds) {
  SchemeParams p;
  p.dissipation = Dissipation::riemann;
  cases::Problem pb = test::thrown_charges(1983, 3.982e-3, 2179.0, -88.0, -0.382e-3, 11.985e-3,
                                           BoundaryKind::walls, p);
  auto g = cases::make_solver(pb);
  const test::EnergyWatch w = test::run_watching_energy(*g, 12.0e-6, 12);
  ASSERT_TRUE(w.health.empty()) << w.health;
  std::printf(
      "charges thrown into a box of walls (Riemann): %lld steps to 12 us, largest |dE/E| %.2e, "
      "particle-steps near the h cap %lld\n",
      static_cast<long long>(g->stats().steps), w.worst,
      static_cast<long long>(g->stats().h_capped));
  EXPECT_LT(w.worst, 8e-3);
  EXPECT_GT(g->stats().h_capped, 0);
}

}  // namespace
}  // namespace rb::sph
