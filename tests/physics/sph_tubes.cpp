// Shock tubes in a 2D strip against Toro's exact Riemann solver (exact/riemann.hpp). The
// resolutions are coarse so that the suite stays fast; the resolution study at 720 and 1440
// particles along the tube is in `bench_sph --table` (bench/NOTES.md, SPH section).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "modules/sph/cases.hpp"
#include "modules/sph/diagnostics.hpp"
#include "support/sph_tube.hpp"

namespace rb::sph {
namespace {

using test::run_tube;
using test::TubeRun;

// Sod (gamma = 1.4; rho, p = 1, 1 | 0.125, 0.1; t = 0.2), L1 of density over -0.4 <= x <= 0.4
// at 90, 180, 360 particles along the tube. Bounds: the measured values (0.0104, 0.0062, 0.0034
// here; 0.0019 at 720 and 0.0013 at 1440 in the bench) with a 15 % margin, a convergence
// order of at least 0.6 between each two, and the 5 % bound on post-shock oscillation
// of density and velocity, measured on the cross-section mean profile (diag::TubeErrors: slabs
// one h wide across the strip). Single particles scatter more about those means (lattice
// noise, in vx and vy alike, largest in the gas shocked early next to the contact: 5.7 % in vx
// at 720 particles along the tube, where the slab means stay within 1.0 %); that scatter is
// printed, not bounded here.
TEST(SphTubes, SodConvergesInL1) {
  const int res[] = {90, 180, 360};
  const double bound[] = {0.0120, 0.0072, 0.0040};
  double prev = 0.0;
  for (int k = 0; k < 3; ++k) {
    cases::TubeSpec s;
    s.n_along = res[k];
    const TubeRun r = run_tube(s, 0.2);
    ASSERT_TRUE(r.health.empty()) << r.health;
    std::printf("Sod N=%d (%zu particles): L1(rho) = %.5f, overshoot rho %.4f u %.4f p %.4f, "
                "single particles rho %.4f u %.4f p %.4f\n",
                res[k], r.particles, r.err.l1_rho, r.err.overshoot_rho, r.err.overshoot_u,
                r.err.overshoot_p, r.err.particle_excess_rho, r.err.particle_excess_u,
                r.err.particle_excess_p);
    EXPECT_LT(r.err.l1_rho, bound[k]);
    EXPECT_LT(r.err.overshoot_rho, 0.05);
    EXPECT_LT(r.err.overshoot_u, 0.05);
    if (k > 0) {
      const double order = std::log2(prev / r.err.l1_rho);
      std::printf("  order %.2f\n", order);
      EXPECT_GT(order, 0.6);
    }
    prev = r.err.l1_rho;
    // Mass exactly; energy to the integrator's O(dt^2) error (no wave reaches the walls).
    EXPECT_EQ(r.t1.mass_kg, r.t0.mass_kg);
    EXPECT_LT(std::abs(r.t1.energy_j() / r.t0.energy_j() - 1.0), 2e-5);
  }
}

// Toro's test 3 (rho = 1 | 1, p = 1000 | 0.01, t = 0.012): pressure ratio 1e5, a Mach ~ 200
// shock. Must stay positive and finite; the L1 error is reported and bounded by the measured
// value with a margin.
TEST(SphTubes, StrongShockStaysPositive) {
  cases::TubeSpec s;
  s.left = {1.0, 0.0, 1000.0};
  s.right = {1.0, 0.0, 0.01};
  s.n_along = 240;
  const TubeRun r = run_tube(s, 0.012, 0.4);
  ASSERT_TRUE(r.health.empty()) << r.health;
  std::printf("strong shock N=240: L1(rho) = %.4f (density range of the exact solution 1..6), "
              "min rho %.4g, min u %.4g\n", r.err.l1_rho, r.err.min_rho, r.err.min_u_internal);
  EXPECT_GT(r.err.min_rho, 0.0);
  EXPECT_GT(r.err.min_u_internal, 0.0);
  EXPECT_LT(r.err.l1_rho, 0.25);
  EXPECT_LT(std::abs(r.t1.energy_j() / r.t0.energy_j() - 1.0), 1e-3);
}

// Toro's test 2 (rho = 1, p = 0.4, u = -2 | +2, t = 0.15): two rarefactions leaving a near
// vacuum (p* = 0.00189). Density and energy must stay positive; the L1 error is reported.
TEST(SphTubes, DoubleRarefactionNearVacuumStaysPositive) {
  cases::TubeSpec s;
  s.left = {1.0, -2.0, 0.4};
  s.right = {1.0, 2.0, 0.4};
  s.n_along = 240;
  const TubeRun r = run_tube(s, 0.15, 0.3);
  ASSERT_TRUE(r.health.empty()) << r.health;
  std::printf("double rarefaction N=240: L1(rho) = %.4f, min rho %.4g, min u %.4g\n",
              r.err.l1_rho, r.err.min_rho, r.err.min_u_internal);
  EXPECT_GT(r.err.min_rho, 0.0);
  EXPECT_GT(r.err.min_u_internal, 0.0);
  EXPECT_LT(r.err.l1_rho, 0.08);
}

// Planar expansion into vacuum (rho = 1, p = 1, gamma = 1.4 | vacuum, t = 0.15) with the
// default scheme (IAD, blended into the kernel gradient where the IAD matrix is near singular,
// modules/sph/README.md). Without the blend the detached leading row, whose neighbours all sit
// at its own x (IAD matrix eigenvalue ratio 1e-6 .. 1e-9), was kicked by round-off to 3.6x the
// front speed by t = 0.065. The exact rarefaction ends at the front x = 2 c0 t / (gamma - 1),
// where the density vanishes as (x_front - x)^5, so the leading particles carry almost no mass
// and SPH cannot place them there. Checked are the positions where the density falls to 30 %,
// 20 % and 1 % of rho0 (within 5 %, 5 % and 20 % of the distance from the rarefaction head;
// measured +1.8 %, +1.8 %, -13 % here, -0.5 %, +1.5 %, -9.7 % at 480 along the tube; the
// grad-h kernel gradient gives -1.1 %, -0.9 %, -14 %), and that no particle outruns the front
// speed (fastest 2.64 of 5.92). The 10 % level is not checked: in this thin periodic strip a
// row left alone keeps the density its own periodic images give it, 0.093 rho0, only 7 % below
// that level, so its crossing jumps by whole rows (-9 % and -14 % at 240 and 480; +34 % at 480
// with the kernel gradient).
TEST(SphTubes, VacuumExpansionAgainstExactFan) {
  cases::TubeSpec s;
  s.left = {1.0, 0.0, 1.0};
  s.right = {0.0, 0.0, 0.0};
  s.n_along = 240;
  const SchemeParams p;
  ASSERT_EQ(p.gradient, GradientKind::iad);
  cases::Problem pb = cases::shock_tube(s, p);
  auto g = cases::make_solver(pb);
  const double t = 0.15;
  const cases::RunResult rr = cases::run_to(*g, t);
  ASSERT_TRUE(rr.error.empty()) << rr.error;
  // The free edge is where the blend acts: it must have been used (1575 particle-steps).
  EXPECT_GT(g->stats().iad_blended, 0);
  const exact::RiemannSolution ex(s.left, s.right, 1.4);
  double vmax = 0.0;
  for (std::size_t i = 0; i < pb.store.count; ++i) vmax = std::max(vmax, pb.store.vx[i]);
  const double escape = 2.0 * std::sqrt(1.4) / 0.4;
  // Outermost position where the density is still above a level (SPH particles) and where the
  // exact density equals it.
  for (const double level : {0.3, 0.2, 0.01}) {
    double x_sph = -1e9;
    for (std::size_t i = 0; i < pb.store.count; ++i)
      if (pb.store.rho[i] >= level) x_sph = std::max(x_sph, pb.store.x[i]);
    double lo = 0.0, hi = escape * t;
    for (int it = 0; it < 100; ++it) {
      const double mid = 0.5 * (lo + hi);
      (ex.sample(mid / t).rho > level ? lo : hi) = mid;
    }
    const double x_ex = 0.5 * (lo + hi), head = std::sqrt(1.4) * t;
    std::printf("vacuum fan: rho = %.2f rho0 at x = %.4f (exact %.4f, relative to the distance "
                "from the rarefaction head %+.2f %%)\n", level, x_sph, x_ex,
                100 * (x_sph - x_ex) / (x_ex + head));
    EXPECT_NEAR(x_sph, x_ex, (level > 0.05 ? 0.05 : 0.20) * (x_ex + head)) << "level " << level;
  }
  std::printf("vacuum fan: fastest particle %.3f, front speed %.3f\n", vmax, escape);
  EXPECT_LT(vmax, 1.02 * escape);
}

// Planar Noh problem (Noh 1987, the planar case): two cold streams (gamma = 5/3, rho = 1, p =
// 1e-6) meeting at +-1 m/s, to t = 0.2. The exact Riemann solution: two infinitely strong shocks
// running out at 1/3 m/s and gas at rest behind them at density 4. The gas at the collision
// point keeps the start-up's excess entropy (wall heating: its density stays below 4). Measured
// (default scheme): L1(rho) over |x| <= 0.4 0.067 / 0.029 at 200 / 400 along the tube (0.090 at
// 100), bounds 15 % above; the post-shock density over 0.02 < |x| < 0.05 4.05 at 400 (3.83 at
// 200), bound 5 % of 4; the core |x| < 0.01 3.7; energy to 9e-5, bound 2e-4.
TEST(SphTubes, CollidingStreamsMatchThePlanarNohSolution) {
  const int res[] = {200, 400};
  const double bound[] = {0.077, 0.034};
  for (int k = 0; k < 2; ++k) {
    cases::TubeSpec s;
    s.gamma = 5.0 / 3.0;
    s.left = {1.0, 1.0, 1e-6};
    s.right = {1.0, -1.0, 1e-6};
    s.n_along = res[k];
    s.pressure_step_spacings = 0.0;  // no pressure step: the streams meet
    const TubeRun r = run_tube(s, 0.2);
    ASSERT_TRUE(r.health.empty()) << r.health;
    EXPECT_GT(r.err.min_u_internal, 0.0);
    EXPECT_LT(std::abs(r.t1.energy_j() / r.t0.energy_j() - 1.0), 2e-4);
    EXPECT_LT(r.err.l1_rho, bound[k]);
    double vol = 0.0, mass = 0.0;  // the plateau's mean density, m / V
    for (std::size_t i = 0; i < r.final_state.count; ++i) {
      const double x = std::abs(r.final_state.x[i]);
      if (x > 0.02 && x < 0.05) {
        vol += r.final_state.m[i] / r.final_state.rho[i];
        mass += r.final_state.m[i];
      }
    }
    std::printf(
        "planar Noh, %d along the tube: L1(rho) = %.4f, plateau density %.3f (exact 4), "
        "dE/E %.1e\n",
        res[k], r.err.l1_rho, mass / vol, r.t1.energy_j() / r.t0.energy_j() - 1.0);
    if (k == 1) {
      EXPECT_NEAR(mass / vol, 4.0, 0.2);
    }
  }
}

}  // namespace
}  // namespace rb::sph
