// The cylindrical Sedov-Taylor blast against the similarity solution (exact/sedov.hpp, its
// constant computed from the similarity ODEs), and the paper's PETN charge expanding into
// vacuum. Coarse resolutions; the 10,000-particle figures are in bench/NOTES.md.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>

#include "modules/sph/cases.hpp"
#include "modules/sph/diagnostics.hpp"
#include "modules/sph/exact/sedov.hpp"

namespace rb::sph {
namespace {

struct BlastRun {
  diag::SedovErrors err;
  Totals t0, t1;
  std::string health;
};

// Both to t = 0.1. gamma = 3 has the larger blast (R(0.1) = 0.513 against 0.318): in the unit box
// it would meet its periodic images along the axes, so it runs in a box of half-width 0.7 at the
// same particle spacing (n_side scaled by 1.4).
double sedov_half_width(double gamma) {
  return gamma < 2.0 ? 0.5 : 0.7;
}

BlastRun run_sedov(double gamma, int n_side) {
  SchemeParams p;
  cases::SedovSpec s;
  s.gamma = gamma;
  s.half_width_m = sedov_half_width(gamma);
  s.n_side = static_cast<int>(std::lround(n_side * 2.0 * s.half_width_m));
  cases::Problem pb = cases::sedov(s, p);
  auto g = cases::make_solver(pb);
  BlastRun r;
  r.t0 = g->totals();
  r.health = cases::run_to(*g, 0.1).error;
  r.t1 = g->totals();
  const exact::SedovSolution ex(gamma, 2);
  r.err = diag::sedov_errors(pb.store, ex, g->time_s(), s.energy_j, s.rho0,
                             2.0 * s.half_width_m / s.n_side, pb.initial_r2_m2);
  return r;
}

// E = 1, rho0 = 1, t = 0.1, particle spacing 1/50 and 1/70. The blast radius checked against the
// similarity solution is the moment estimate R_m (diag::SedovErrors::r_moment: the radius of the
// similarity solution whose displaced mass has the same second radial moment), which no kernel or
// bin smoothing biases (within 0.02 % of R on the exact Lagrangian particle map). Measured R_m / R
// - 1: gamma = 1.4 +1.1 % at 50^2 and 70^2, +1.0 % at 10,044 particles (spacing 1/93, bench); gamma
// = 3 +1.8 %, +1.4 % and +1.1 % at spacings 1/50, 1/70, 1/93. The excess is the scheme's: the IAD
// pressure force satisfies the discrete virial identity exactly (sum_b V_b d.C_a d W = 2), so the
// extra d^2/dt^2 sum m r^2 comes from the artificial viscosity's pair forces (beta = 1 or alpha_max
// = 0.5 lower it to +0.8 % / +0.9 % at 10,044 particles), and it builds up while the blast is a few
// h across (R_m error -5 % at R = 2 h, 0 at 6 h, +1 % from 12 h on). That viscous share of the
// virial is measured directly (diag::SedovErrors::viscous_virial_share) and checked to fall with
// h; R_m / R - 1 does not fall with it over these spacings, so something else that scales with
// h pulls the other way (our reading, not measured: the energy deposit, h wide, which starts the
// blast behind). The front estimates (binned density at half its peak, binned velocity at half
// the post-shock value) are printed beside it: they read further out (gamma = 1.4: +4.9 %, +3.3 %,
// +2.6 % for the density front) because the summation density spreads the thin shell over ~2 h,
// which moves them out even for exact particle positions (+1.6 % on the exact map at 2,900 and
// 10,044 particles); their bias falls with h, checked here as the velocity front error falling with
// resolution and its first-order extrapolation R(h -> 0) within 2 %. Also: the density L1 falls
// with resolution, energy is conserved to the integrator's error (measured 1e-3 for gamma = 1.4,
// 3e-3 for gamma = 3: the first steps, with a few very hot particles, dominate), momentum to
// round-off.
TEST(SphBlast, SedovShockRadiusConvergesToSimilaritySolution) {
  for (const double gamma : {1.4, 3.0}) {
    double prev_l1 = 1e9, prev_share = 0.0, err[2] = {0, 0};
    const int ns[2] = {50, 70};
    for (int k = 0; k < 2; ++k) {
      const int n = ns[k];
      const BlastRun r = run_sedov(gamma, n);
      ASSERT_TRUE(r.health.empty()) << r.health;
      const double em = r.err.r_moment / r.err.r_exact - 1.0;
      err[k] = r.err.r_shock_velocity / r.err.r_exact - 1.0;
      std::printf(
          "Sedov gamma=%.1f spacing 1/%d: R_m = %.4f vs %.4f (%+.2f %%), fronts: R_v %+.2f %%, "
          "R_rho %+.2f %%; L1(rho) area %.4f radial %.4f, peak %.3f (exact %.3f), dE/E %.2e\n",
          gamma, n, r.err.r_moment, r.err.r_exact, 100 * em, 100 * err[k],
          100 * (r.err.r_shock / r.err.r_exact - 1), r.err.l1_rho, r.err.l1_rho_radial,
          r.err.peak_rho, (gamma + 1) / (gamma - 1), r.t1.energy_j() / r.t0.energy_j() - 1);
      EXPECT_LT(std::abs(em), 0.02) << "gamma=" << gamma << " n=" << n;
      EXPECT_LT(r.err.l1_rho, prev_l1);
      prev_l1 = r.err.l1_rho;
      EXPECT_LT(std::abs(r.t1.energy_j() / r.t0.energy_j() - 1.0), 5e-3);
      EXPECT_LT(std::hypot(r.t1.momentum_x, r.t1.momentum_y), 1e-12);
      // The viscous share of d^2/dt^2 sum m r^2 (the similarity solution has none) sits in the
      // shock, whose width is a few h: it must be positive and fall with h (measured gamma = 1.4:
      // 5.7 %, 4.1 %, 3.3 % at spacings 1/50, 1/71, 1/93).
      std::printf("  viscous share of d2I/dt2 %.4f, shell radius spread %.4f R\n",
                  r.err.viscous_virial_share, r.err.shell_radius_spread);
      EXPECT_GT(r.err.viscous_virial_share, 0.0);
      if (k == 1) {
        EXPECT_LT(r.err.viscous_virial_share, prev_share) << "gamma=" << gamma;
      }
      prev_share = r.err.viscous_virial_share;
    }
    EXPECT_LT(std::abs(err[1]), std::abs(err[0])) << "gamma=" << gamma;
    // err = a + c h with h proportional to 1/n.
    const double c = (err[0] - err[1]) / (1.0 / ns[0] - 1.0 / ns[1]);
    const double a = err[0] - c / ns[0];
    std::printf("  gamma=%.1f: extrapolated velocity-front error %+.2f %%\n", gamma, 100 * a);
    EXPECT_LT(std::abs(a), 0.02);
  }
}

// The paper's charge (Lanari & Fakhimi 2015 Sec. 2.2): 2430 particles, 1.65 mm diameter,
// rho = 1320 kg/m^3, u = 5.73 MJ/kg, gamma = 3, in vacuum. Checks the starting state
// (15.1 GPa, 16.2 kJ/m), the expansion front against 2 c0 / (gamma - 1) = c0 (the leading edge
// of a rarefaction into vacuum keeps this speed also in cylindrical symmetry, where c = 0 at
// the edge removes the geometric source term of the characteristic equation), and
// conservation of mass, momentum and energy.
TEST(SphBlast, PetnChargeExpandsIntoVacuum) {
  SchemeParams p;
  cases::ChargeSpec c;
  cases::Problem pb = cases::charge_in_vacuum(c, p);
  ASSERT_EQ(pb.store.count, 2430u);
  auto g = cases::make_solver(pb);
  const Totals t0 = g->totals();
  EXPECT_NEAR(t0.internal_j, 16.2e3, 0.05e3);
  EXPECT_NEAR(t0.mass_kg, 1320.0 * std::numbers::pi * c.radius_m * c.radius_m, 1e-12);
  // Interior pressure (particles well inside the edge) from the summation density.
  double pmean = 0.0;
  int np = 0;
  for (std::size_t i = 0; i < pb.store.count; ++i)
    if (std::hypot(pb.store.x[i], pb.store.y[i]) < 0.5 * c.radius_m) {
      pmean += pb.store.p[i];
      ++np;
    }
  pmean /= np;
  const double c0 = std::sqrt(3.0 * 2.0 * c.u_j_per_kg);
  std::printf("PETN: interior pressure %.3f GPa, c0 = %.0f m/s\n", pmean / 1e9, c0);
  EXPECT_NEAR(pmean, 15.1e9, 0.15e9);
  // Run until the exact front has moved 1.5 radii.
  const double t_end = 1.5 * c.radius_m / c0;
  const cases::RunResult rr = cases::run_to(*g, t_end);
  ASSERT_TRUE(rr.error.empty()) << rr.error;
  const Totals t1 = g->totals();
  const diag::ChargeFront f = diag::charge_front(pb.store, c.radius_m, c0, c.gamma, t_end);
  const double rmax = f.r_edge, vmax = f.v_edge, front = f.r_exact;
  std::printf(
      "PETN after %.3g s (%lld steps): outermost particle at %.4f mm (exact front %.4f mm,"
      " ratio of distances travelled %.3f), its radial speed %.0f m/s (%.3f c0); dE/E %.2e, "
      "|p| %.2e kg m/s\n",
      t_end, static_cast<long long>(rr.steps), rmax * 1e3, front * 1e3,
      (rmax - c.radius_m) / (front - c.radius_m), vmax, vmax / c0,
      t1.energy_j() / t0.energy_j() - 1, std::hypot(t1.momentum_x, t1.momentum_y));
  EXPECT_LT(rmax, front * 1.02);
  EXPECT_GT((rmax - c.radius_m) / (front - c.radius_m), 0.7);  // measured 0.77
  EXPECT_EQ(t1.mass_kg, t0.mass_kg);
  EXPECT_LT(std::abs(t1.energy_j() / t0.energy_j() - 1.0), 1e-3);
  // Momentum: zero initially; the bound is round-off of sums of m v ~ 1e-2 kg m/s per particle.
  EXPECT_LT(std::hypot(t1.momentum_x, t1.momentum_y), 1e-9);
}

}  // namespace
}  // namespace rb::sph
