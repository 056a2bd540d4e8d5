// The Gresho-Chan vortex (exact/gresho.hpp): a steady, pressure-balanced rotation at Mach 0.33,
// run to t = 1 (0.8 of a turn at its peak). Nothing in it is a shock, so it checks the claim
// that the viscosity switch keeps the artificial viscosity off away from shocks: the CD10
// switch must leave alpha at its floor throughout the vortex and keep the vortex markedly
// better than a viscosity that is always on. The Riemann shock capturing, which has no switch,
// is run beside it. Bounds are the measured values with the margins stated; the table at 32,
// 64 and 128 particles per unit length is in bench/NOTES.md (`bench_sph --table --only
// gresho`).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "modules/sph/cases.hpp"
#include "modules/sph/diagnostics.hpp"

namespace rb::sph {
namespace {

struct VortexRun {
  diag::VortexErrors err;
  double dL = 0.0, dE = 0.0;  ///< relative changes of angular momentum and total energy
  std::string health;
};

VortexRun run_vortex(int n_side, const SchemeParams& p) {
  cases::GreshoSpec s;
  s.n_side = n_side;
  cases::Problem pb = cases::gresho(s, p);
  auto g = cases::make_solver(pb);
  const double l0 = diag::vortex_errors(pb.store, 1.0 / n_side).angular_momentum;
  const Totals t0 = g->totals();
  VortexRun r;
  r.health = cases::run_to(*g, 1.0).error;
  r.err = diag::vortex_errors(pb.store, 1.0 / n_side);
  r.dL = r.err.angular_momentum / l0 - 1.0;
  r.dE = g->totals().energy_j() / t0.energy_j() - 1.0;
  std::printf(
      "Gresho 1/%d (%s%s): L1(v_phi) %.4f, peak v_phi %.3f (exact 1), rms v_r %.3f, alpha "
      "mean %.3f max %.3f over r < 0.4, dL/L %+.1e, dE/E %+.1e\n",
      n_side, p.dissipation == Dissipation::riemann ? "riemann" : "viscosity",
      p.dissipation == Dissipation::viscosity && !p.viscosity_switch ? ", no switch" : "",
      r.err.l1_v_phi, r.err.peak_v_phi, r.err.v_r_rms, r.err.alpha_mean, r.err.alpha_max, r.dL,
      r.dE);
  return r;
}

// The default scheme at 32 and 64 particles per unit length, and at 64 with the switch off
// (alpha = alpha_max = 1 everywhere). Measured: L1(v_phi) 0.0676 and 0.0459 (0.0298 at 128, an
// order of about 0.6), alpha 0.100 over the vortex (its floor alpha_min; the largest value seen
// at t = 0.25-1 was 0.153, at 32); without the switch L1 0.1028, 2.2 times the switched figure,
// the peak down to 0.62 against 0.86. Bounds: L1 falling with resolution and 20 % above the 64
// figure (lattice noise makes it chaotic: runs that stop on the way give 0.0435); mean alpha
// within 10 % of the floor, the largest below 0.3; the always-on viscosity at least 1.8 times
// worse. Angular momentum is not a pair invariant here (the IAD pressure force is not along the
// pair line, and the periodic box is not round): measured |dL/L| 8e-3 and 3e-3, bound 2e-2;
// energy 2e-4 and 1e-4, bound 1e-3.
TEST(SphVortex, SwitchKeepsTheViscosityOffAndTheVortexConverges) {
  const SchemeParams p;
  const VortexRun coarse = run_vortex(32, p), fine = run_vortex(64, p);
  for (const VortexRun* r : {&coarse, &fine}) {
    ASSERT_TRUE(r->health.empty()) << r->health;
    EXPECT_LT(r->err.alpha_mean, 1.1 * p.alpha_min);
    EXPECT_LT(r->err.alpha_max, 0.3);
    EXPECT_LT(std::abs(r->dL), 2e-2);
    EXPECT_LT(std::abs(r->dE), 1e-3);
  }
  EXPECT_LT(fine.err.l1_v_phi, coarse.err.l1_v_phi);
  EXPECT_LT(fine.err.l1_v_phi, 0.055);
  SchemeParams always_on = p;
  always_on.viscosity_switch = false;
  const VortexRun viscous = run_vortex(64, always_on);
  ASSERT_TRUE(viscous.health.empty()) << viscous.health;
  EXPECT_GT(viscous.err.l1_v_phi, 1.8 * fine.err.l1_v_phi);
  EXPECT_LT(viscous.err.peak_v_phi, fine.err.peak_v_phi);
}

// The Riemann shock capturing at 64: measured L1(v_phi) 0.0499 (0.0315 at 128), peak 0.77, rms
// v_r 0.021 (the viscosity scheme's 0.054: less noise, more decay of the peak), dL/L 5e-3, dE/E
// 1e-6. Bounds: L1 25 % above the measured value, angular momentum 2e-2, energy 1e-4.
TEST(SphVortex, RiemannKeepsTheVortex) {
  SchemeParams p;
  p.dissipation = Dissipation::riemann;
  const VortexRun r = run_vortex(64, p);
  ASSERT_TRUE(r.health.empty()) << r.health;
  EXPECT_LT(r.err.l1_v_phi, 0.062);
  EXPECT_LT(std::abs(r.dL), 2e-2);
  EXPECT_LT(std::abs(r.dE), 1e-4);
}

}  // namespace
}  // namespace rb::sph
