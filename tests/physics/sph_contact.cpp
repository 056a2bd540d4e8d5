// The pressure-equilibrium square (exact/square.hpp; Saitoh & Makino 2013): gas at 4 kg/m^3 in
// a square inside gas at 1 kg/m^3, both at 2.5 Pa, gamma = 5/3, in the periodic unit box, to
// t = 2 (four sound crossings). The exact state never changes. The internal energy jumps 4:1 at
// the contact while the summation density is smooth across it, so the pressure starts with an
// error of up to 2x there, whose force acts like a surface tension and rounds the square. This
// checks the claim that the artificial conductivity helps at contacts: it must remove most of
// that pressure error and keep the square squarer than the same scheme without it. Bounds are
// the measured values with the margins stated; the table at 32, 64 and 128 particles per unit
// length is in bench/NOTES.md (`bench_sph --table --only square`).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>

#include "modules/sph/cases.hpp"
#include "modules/sph/diagnostics.hpp"

namespace rb::sph {
namespace {

struct SquareRun {
  diag::SquareErrors err;
  double dE = 0.0;        ///< relative change of the total energy
  double momentum = 0.0;  ///< |sum m v - M v0|, kg m/s
  std::string health;
};

SquareRun run_square(int n_side, const SchemeParams& p, double vx = 0.0, double vy = 0.0) {
  cases::SquareSpec s;
  s.n_side = n_side;
  s.vx = vx;
  s.vy = vy;
  cases::Problem pb = cases::pressure_square(s, p);
  auto g = cases::make_solver(pb);
  const Totals t0 = g->totals();
  SquareRun r;
  constexpr double kEnd = 2.0;
  r.health = cases::run_to(*g, kEnd).error;
  const Totals t1 = g->totals();
  r.err = diag::square_errors(pb.store, cases::square_exact(s), kEnd, pb.dense_count);
  r.dE = t1.energy_j() / t0.energy_j() - 1.0;
  r.momentum = std::hypot(t1.momentum_x - t1.mass_kg * vx, t1.momentum_y - t1.mass_kg * vy);
  std::printf(
      "square 1/%d (%s, conductivity %.1f, v0 %.1f %.1f): L1(rho) %.4f, L1(P)/p0 %.4f, max "
      "|P - p0|/p0 %.3f, rms |v - v0| %.4f Mach, squareness %.3f, centre offset %.1e m, dE/E "
      "%+.1e\n",
      n_side, p.dissipation == Dissipation::riemann ? "riemann" : "viscosity", p.alpha_u, vx, vy,
      r.err.l1_rho, r.err.l1_p, r.err.max_p, r.err.v_noise_mach, r.err.squareness,
      r.err.centre_offset_m, r.dE);
  return r;
}

// The default scheme at 32 and 64 particles per unit length outside (twice that inside), and
// at 64 without conductivity. Measured at t = 2, 64: the largest pressure error 0.078 of p0
// (0.646 without conductivity), L1(P) 0.0166 (0.0382), squareness 0.686 (0.593), rms velocity
// 0.0127 Mach (0.0185); at 32 the squareness is 0.22, at 128 0.93 (0.86 without). The price is
// a wider contact: the conductivity smooths u, and the density with it, over the kernel, so the
// density L1 against the sharp square is larger (0.163 against 0.108 at 64; 0.252 at 32, 0.099
// at 128). Bounds: the pressure errors below a quarter (largest) and 60 % (L1) of the figures
// without conductivity and 25-30 % above the measured values; the squareness 0.05 above the
// unconducted run's and above 0.62, rising with resolution; the density L1 falling with
// resolution and 16 % above the measured value. Energy: measured 6e-5 and 8e-5, bound 2e-4;
// momentum stays at round-off (the pair forces are antisymmetric).
TEST(SphContact, ConductivityRemovesThePressureErrorAndKeepsTheSquare) {
  const SchemeParams p;
  const SquareRun coarse = run_square(32, p), fine = run_square(64, p);
  SchemeParams off = p;
  off.alpha_u = 0.0;
  const SquareRun bare = run_square(64, off);
  for (const SquareRun* r : {&coarse, &fine, &bare}) {
    ASSERT_TRUE(r->health.empty()) << r->health;
    EXPECT_LT(std::abs(r->dE), 2e-4);
    EXPECT_LT(r->momentum, 1e-12);
  }
  EXPECT_LT(fine.err.max_p, 0.1);
  EXPECT_LT(fine.err.max_p, 0.25 * bare.err.max_p);
  EXPECT_LT(fine.err.l1_p, 0.021);
  EXPECT_LT(fine.err.l1_p, 0.6 * bare.err.l1_p);
  EXPECT_LT(fine.err.v_noise_mach, bare.err.v_noise_mach);
  EXPECT_GT(fine.err.squareness, 0.62);
  EXPECT_GT(fine.err.squareness, bare.err.squareness + 0.05);
  EXPECT_GT(fine.err.squareness, coarse.err.squareness);
  EXPECT_LT(fine.err.l1_rho, coarse.err.l1_rho);
  EXPECT_LT(fine.err.l1_rho, 0.19);
}

// SPH's pair terms depend on positions and velocity differences only, so carrying the whole
// problem at v0 = (1, 0.5) m/s (Mach 0.55 in the outer gas; the square crosses the periodic box
// twice along x) must give the errors of the square at rest, and the dense gas must stay centred
// on the carried square. Measured at 32: squareness 0.219 against 0.221, L1(P) 0.0200 against
// 0.0200, density L1 0.2517 against 0.2516, centre offset 5e-15 m (the lattice noise is chaotic,
// so the runs part at round-off and only the errors' sizes are compared). Bounds: squareness
// within 0.03, the other errors within 5 %, the centre within 1e-9 m.
TEST(SphContact, CarriedSquareMatchesTheSquareAtRest) {
  const SchemeParams p;
  const SquareRun rest = run_square(32, p), carried = run_square(32, p, 1.0, 0.5);
  ASSERT_TRUE(carried.health.empty()) << carried.health;
  EXPECT_NEAR(carried.err.squareness, rest.err.squareness, 0.03);
  EXPECT_NEAR(carried.err.l1_p, rest.err.l1_p, 0.05 * rest.err.l1_p);
  EXPECT_NEAR(carried.err.l1_rho, rest.err.l1_rho, 0.05 * rest.err.l1_rho);
  EXPECT_LT(carried.err.centre_offset_m, 1e-9);
  EXPECT_LT(carried.momentum, 1e-12);
}

// The Riemann pair pressure at 64: the face pressure from the Riemann problem between the two
// reconstructed states is continuous across the contact, and the square stays square. Measured:
// squareness 1.03 (slightly sharper corners than the lattice's 1.00 at the start), largest
// pressure error 0.063, L1(P) 0.0142, density L1 0.140, dE/E -1e-5. Bounds: squareness above
// 0.95, pressure errors 30-40 % above the measured values, energy 1e-4.
TEST(SphContact, RiemannKeepsTheSquare) {
  SchemeParams p;
  p.dissipation = Dissipation::riemann;
  p.alpha_u = 0.0;
  const SquareRun r = run_square(64, p);
  ASSERT_TRUE(r.health.empty()) << r.health;
  EXPECT_GT(r.err.squareness, 0.95);
  EXPECT_LT(r.err.max_p, 0.09);
  EXPECT_LT(r.err.l1_p, 0.019);
  EXPECT_LT(std::abs(r.dE), 1e-4);
  EXPECT_LT(r.momentum, 1e-12);
}

}  // namespace
}  // namespace rb::sph
