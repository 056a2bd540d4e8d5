// Woodward & Colella's interacting blast waves (J. Comput. Phys. 54, 115, 1984): two blasts of
// pressure ratio 1e5 and 1e4 between reflecting walls, reflected and colliding. There is no exact
// solution, so the reference is a fine-grid second-order Godunov run (exact::Euler1d), itself
// checked here against the exact Riemann solution and for its convergence on the grid.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "modules/sph/cases.hpp"
#include "modules/sph/diagnostics.hpp"

namespace rb::sph {
namespace {

// Relative change of a total between two values (the totals here are all positive).
double rel(double a, double b) {
  return std::abs(b - a) / std::abs(a);
}

// Sod's tube on the reference's grid against Toro's exact solution, L1 of the density over
// |x| <= 0.4 at t = 0.2. Measured: 0.00318 / 0.00175 at 200 / 400 cells (order 0.86), bounds
// 15 % above; mass and energy between the walls to round-off.
TEST(Euler1dReference, SodMatchesTheExactRiemannSolution) {
  const exact::Primitive left{1.0, 0.0, 1.0}, right{0.125, 0.0, 0.1};
  const exact::RiemannSolution ex(left, right, 1.4);
  double l1[2];
  const int cells[] = {200, 400};
  for (int k = 0; k < 2; ++k) {
    exact::Euler1d s(cells[k], -0.5, 0.5, 1.4, [&](double x) { return x < 0.0 ? left : right; });
    double m0, p0, e0, m1, p1, e1;
    s.totals(m0, p0, e0);
    s.advance_to(0.2);
    s.totals(m1, p1, e1);
    EXPECT_LT(rel(m0, m1), 1e-13);
    EXPECT_LT(rel(e0, e1), 1e-13);
    double sum = 0.0;
    int n = 0;
    for (int i = 0; i < s.cells(); ++i)
      if (std::abs(s.centre_m(i)) <= 0.4) {
        sum += std::abs(s.state(i).rho - ex.sample(s.centre_m(i) / 0.2).rho);
        ++n;
      }
    l1[k] = sum / n;
    std::printf("Sod on %d cells: L1(rho) = %.5f\n", cells[k], l1[k]);
  }
  EXPECT_LT(l1[0], 0.0037);
  EXPECT_LT(l1[1], 0.0020);
  EXPECT_GT(std::log2(l1[0] / l1[1]), 0.7);
}

// The blast waves on 1,000 and 2,000 cells against 4,000 at t = 0.038: the reference converges,
// so its own error at 4,000 cells is about the step between those (measured against 8,000
// cells: 0.046 / 0.022 / 0.0087 at 1,000 / 2,000 / 4,000), several times below the SPH errors
// bounded below. Here: 0.038 and 0.014 against 4,000 cells, bounds 15 % above. The walls keep
// mass and energy to round-off over the 12,784 steps (1.5e-13 measured; with the wall's ghost
// face values taken from the ghost cell instead of mirrored from the wall cell's own, 6e-5 of
// the mass and 3.3e-4 of the energy leaked through the walls).
TEST(Euler1dReference, BlastWavesConvergeOnTheGrid) {
  const cases::BlastWavesSpec b;
  exact::Euler1d fine = cases::blast_waves_reference(b, 4000);
  double m0, p0, e0, m1, p1, e1;
  fine.totals(m0, p0, e0);
  fine.advance_to(b.t_end_s);
  fine.totals(m1, p1, e1);
  EXPECT_LT(rel(m0, m1), 1e-11);
  EXPECT_LT(rel(e0, e1), 1e-11);
  double l1[2];
  const int cells[] = {1000, 2000};
  for (int k = 0; k < 2; ++k) {
    exact::Euler1d s = cases::blast_waves_reference(b, cells[k]);
    s.advance_to(b.t_end_s);
    double sum = 0.0;
    for (int i = 0; i < s.cells(); ++i)
      sum += std::abs(s.state(i).rho - fine.sample(s.centre_m(i)).rho) * s.dx_m();
    l1[k] = sum / (b.x_hi - b.x_lo);
    std::printf("blast waves on %d cells against 4000: L1(rho) = %.5f\n", cells[k], l1[k]);
  }
  EXPECT_LT(l1[0], 0.044);
  EXPECT_LT(l1[1], 0.0165);
  EXPECT_GT(l1[0] / l1[1], 2.0);
}

struct BlastRun {
  diag::ProfileErrors err;
  double energy_change = 0.0, mass_change = 0.0;
  double ref_peak_rho = 0.0, ref_x_peak = 0.0;
  std::string health;
};

// The gas run to t = 0.038 at n_along particles per unit length and its errors over the whole
// tube against the reference on 4,000 cells (densest slabs of two spacings).
BlastRun run_blasts(int n_along, const SchemeParams& p, const exact::Euler1d& ref) {
  cases::BlastWavesSpec b;
  b.n_along = n_along;
  cases::Problem pb = cases::blast_waves(b, p);
  auto g = cases::make_solver(pb);
  const Totals t0 = g->totals();
  BlastRun r;
  r.health = cases::run_to(*g, b.t_end_s).error;
  const Totals t1 = g->totals();
  r.energy_change = rel(t0.energy_j(), t1.energy_j());
  r.mass_change = rel(t0.mass_kg, t1.mass_kg);
  const cases::BlastWavesErrors be = cases::blast_waves_errors(pb.store, b, ref);
  r.err = be.gas;
  r.ref_peak_rho = be.reference.rho;
  r.ref_x_peak = be.reference.x_m;
  std::printf(
      "blast waves, %d along the tube: L1(rho) = %.4f (u %.4f, p %.3f), densest slab "
      "%.3f at x = %.4f (reference %.3f at %.4f), min rho %.4f, min u %.3e, |dE/E| = "
      "%.2e\n",
      n_along, r.err.l1_rho, r.err.l1_u, r.err.l1_p, r.err.peak_rho, r.err.x_peak, r.ref_peak_rho,
      r.ref_x_peak, r.err.min_rho, r.err.min_u_internal, r.energy_change);
  return r;
}

// Both shock capturings at 200 and 400 particles along the tube, L1 of the density over the
// tube. Measured (default / Riemann): 0.120 / 0.107 at 200, 0.068 / 0.062 at 400 (about 0.04 /
// 0.03 at 800, beyond this test), so first order, as a discontinuous profile allows. The figures
// move with the lattice noise: when the rows were rebuilt a step or two earlier (the step's
// contact terms before their grid wrapped the periodic strip) they were 0.139 / 0.113 at 200 and
// 0.069 / 0.068 at 400. Bounds: 0.16
// / 0.13 at 200, 15 % above the larger at 400, and an order of at least 0.6. The walls keep mass
// exactly; the energy error is the integrator's at the Courant number 0.3 (1.1e-4 / 2.0e-3 at every
// resolution; 8e-6 at Courant 0.15 with the default scheme), bounds about 1.5 times that. The
// densest slab, 6.5 times the first density in the reference near x = 0.77, within 15 % and 0.02 m
// at 400 (measured 6.81 / 6.86 at 0.778).
void check_blasts(const SchemeParams& p, const double (&bound)[2], double min_order,
                  double energy_bound) {
  const cases::BlastWavesSpec b;
  exact::Euler1d ref = cases::blast_waves_reference(b, 4000);
  ref.advance_to(b.t_end_s);
  const BlastRun coarse = run_blasts(200, p, ref), fine = run_blasts(400, p, ref);
  for (const BlastRun* r : {&coarse, &fine}) {
    ASSERT_TRUE(r->health.empty()) << r->health;
    EXPECT_GT(r->err.min_rho, 0.0);
    EXPECT_GT(r->err.min_u_internal, 0.0);
    EXPECT_LT(r->mass_change, 1e-14);
    EXPECT_LT(r->energy_change, energy_bound);
  }
  EXPECT_LT(coarse.err.l1_rho, bound[0]);
  EXPECT_LT(fine.err.l1_rho, bound[1]);
  EXPECT_GT(std::log2(coarse.err.l1_rho / fine.err.l1_rho), min_order);
  EXPECT_NEAR(fine.err.peak_rho / fine.ref_peak_rho, 1.0, 0.15);
  EXPECT_NEAR(fine.err.x_peak, fine.ref_x_peak, 0.02);
}

TEST(SphBlastWaves, InteractingBlastsConvergeToTheReference) {
  check_blasts(SchemeParams{}, {0.160, 0.080}, 0.6, 2.5e-4);
}

TEST(SphBlastWaves, InteractingBlastsConvergeToTheReferenceWithRiemannDissipation) {
  SchemeParams p;
  p.dissipation = Dissipation::riemann;
  check_blasts(p, {0.130, 0.079}, 0.6, 3e-3);
}

}  // namespace
}  // namespace rb::sph
