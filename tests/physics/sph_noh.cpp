// Noh's cylindrical implosion (exact/noh.hpp): cold gas (rho0 = 1, gamma = 5/3) streaming onto
// its axis at v0 = 1, to t = 0.6, when the infinitely strong shock stands at R_s = 0.2 with the
// gas behind it at rest at 16 rho0. A hard case for shock capturing: infinite Mach number, a
// thirty-fold jump in pressure over the shock within a few h, and gas heated at the axis by the
// start ("wall heating"). Bounds are the measured values with the margins stated; the table
// at 2,500, 10,000 and 40,000 particles is in bench/NOTES.md (`bench_sph --table --only noh`).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "modules/sph/cases.hpp"
#include "modules/sph/diagnostics.hpp"

namespace rb::sph {
namespace {

struct NohRun {
  diag::NohErrors err;
  Totals t0, t1;
  std::string health;
};

NohRun run_noh(int n, const SchemeParams& p) {
  cases::NohSpec s;
  s.n = n;
  cases::Problem pb = cases::noh(s, p);
  auto g = cases::make_solver(pb);
  NohRun r;
  r.t0 = g->totals();
  r.health = cases::run_to(*g, 0.6).error;
  r.t1 = g->totals();
  r.err = diag::noh_errors(pb.store, exact::NohSolution{s.gamma, s.rho0, s.v0}, g->time_s());
  std::printf(
      "Noh %d particles (%s): L1(rho) %.3f, plateau %.2f and core %.2f (exact 16), R_s %.4f "
      "(%+.2f %%), min u %.1e, dE/E %+.1e\n",
      n, p.dissipation == Dissipation::riemann ? "riemann" : "viscosity", r.err.l1_rho,
      r.err.plateau_rho, r.err.core_rho, r.err.r_shock, 100 * (r.err.r_shock / r.err.r_exact - 1),
      r.err.min_u, r.t1.energy_j() / r.t0.energy_j() - 1);
  return r;
}

// The default scheme at 2,500 and 10,000 particles. Measured: L1(rho) 2.970 and 1.422 (0.718 at
// 40,000); plateau 13.05 and 14.90 (15.51), core 8.4 and 11.7 (14.1); R_s +8.4 % and +3.7 %
// (+1.4 %), first order in h: the shocked-mass estimate also counts the gas the viscosity heats
// ahead of the shock. Energy 2.3e-4 and 2.5e-4 (the integrator's: 2.9e-5 at half the Courant
// number), momentum 1e-16. Bounds: L1, the plateau's and the radius's errors all falling with
// resolution; at 10,000 L1 below 1.7, the plateau within 10 % of 16, R_s within 5 %; energy
// 1e-3, momentum 1e-12 (kg m/s, against a sum of |m v| of pi); every particle's energy
// positive.
TEST(SphNoh, ImplosionConvergesToTheExactShock) {
  const SchemeParams p;
  const NohRun coarse = run_noh(2500, p), fine = run_noh(10000, p);
  for (const NohRun* r : {&coarse, &fine}) {
    ASSERT_TRUE(r->health.empty()) << r->health;
    EXPECT_GT(r->err.min_u, 0.0);
    EXPECT_LT(std::abs(r->t1.energy_j() / r->t0.energy_j() - 1.0), 1e-3);
    EXPECT_LT(std::hypot(r->t1.momentum_x, r->t1.momentum_y), 1e-12);
  }
  EXPECT_LT(fine.err.l1_rho, coarse.err.l1_rho);
  EXPECT_LT(std::abs(fine.err.plateau_rho - 16.0), std::abs(coarse.err.plateau_rho - 16.0));
  EXPECT_LT(std::abs(fine.err.r_shock / fine.err.r_exact - 1),
            std::abs(coarse.err.r_shock / coarse.err.r_exact - 1));
  EXPECT_LT(fine.err.l1_rho, 1.7);
  EXPECT_NEAR(fine.err.plateau_rho, 16.0, 1.6);
  EXPECT_NEAR(fine.err.r_shock, fine.err.r_exact, 0.05 * fine.err.r_exact);
}

// The Riemann shock capturing at 10,000 particles. Measured: L1 1.065, plateau 15.15, core 13.5
// (less wall heating than the viscosity scheme's 11.7), R_s +2.4 %. Its energy error, 4.5e-3, is
// the integrator's at the longer step of the fan speeds (302 steps against 429): 5.9e-4 and
// 7.4e-5 at half and a quarter of the Courant number. Bounds: L1 1.3, the plateau within 10 %, R_s
// within 4 %, energy 1e-2, positive energies.
TEST(SphNoh, RiemannImplosionStaysPositiveAndNearTheExactShock) {
  SchemeParams p;
  p.dissipation = Dissipation::riemann;
  const NohRun r = run_noh(10000, p);
  ASSERT_TRUE(r.health.empty()) << r.health;
  EXPECT_GT(r.err.min_u, 0.0);
  EXPECT_LT(r.err.l1_rho, 1.3);
  EXPECT_NEAR(r.err.plateau_rho, 16.0, 1.6);
  EXPECT_NEAR(r.err.r_shock, r.err.r_exact, 0.04 * r.err.r_exact);
  EXPECT_LT(std::abs(r.t1.energy_j() / r.t0.energy_j() - 1.0), 1e-2);
  EXPECT_LT(std::hypot(r.t1.momentum_x, r.t1.momentum_y), 1e-12);
}

}  // namespace
}  // namespace rb::sph
