// The Kelvin-Helmholtz instability of two smooth shear layers (cases::kelvin_helmholtz): a stripe
// of gas at 2 kg/m^3 moving at +0.5 m/s inside gas at 1 kg/m^3 moving at -0.5 m/s, tanh layers of
// width a = 0.025 m, 10 Pa, gamma = 5/3, in the periodic unit box, each layer seeded with its
// linear eigenmode of wavenumber 4 pi (exact/shear_layer.hpp: k c_i = 3.471 /s, 0.586 of the
// vortex sheet's; the compressible vortex sheet grows 1.5 % more slowly than the incompressible
// one at this pressure). The measured growth rate is the least-squares slope of the log of the
// v_y mode's size over t = 0.1-0.6 s (1.7 e-foldings, while the mode stays below a tenth of the
// shear), sampled every 0.05 s. It checks that shear flow keeps growing at the rate linear theory
// gives as the resolution rises, which it cannot if the viscosity switch leaves the viscosity on in
// shear or the scheme smooths the layer. Bounds are the measured values with the margins stated;
// the table at 64, 128 and 256 particles per unit length is in bench/NOTES.md (`bench_sph
// --table --only kh`).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "modules/sph/cases.hpp"
#include "modules/sph/diagnostics.hpp"

namespace rb::sph {
namespace {

struct ShearRun {
  double growth = 0.0;  ///< fitted growth rate over the linear theory's
  cases::ShearGrowth g;
  double dE = 0.0, momentum = 0.0;
};

ShearRun run_shear(int n_side, const SchemeParams& p) {
  cases::ShearSpec s;
  s.n_side = n_side;
  cases::Problem pb = cases::kelvin_helmholtz(s, p);
  auto g = cases::make_solver(pb);
  const Totals t0 = g->totals();
  ShearRun r;
  r.g = cases::run_shear_growth(*g, pb, s);
  r.growth = r.g.rate_per_s / r.g.linear_per_s;
  const Totals t1 = g->totals();
  r.dE = t1.energy_j() / t0.energy_j() - 1.0;
  r.momentum = std::hypot(t1.momentum_x - t0.momentum_x, t1.momentum_y - t0.momentum_y);
  std::printf(
      "shear layers 1/%d (%s): growth %.3f of linear theory, v_y mode at t = 0.6 %.3e / %.3e "
      "(lower / upper layer), dE/E %+.1e\n",
      n_side, p.viscosity_switch ? "switch" : "no switch", r.growth, r.g.lower_end, r.g.upper_end,
      r.dE);
  return r;
}

// Measured: 0.668 and 0.864 of the linear growth rate at 64 and 128 particles per unit length
// (the same runs sampled at slightly different times, 0.6 j / 12 for 0.05 j, gave 0.639 and
// 0.848: the lattice noise is chaotic; 0.914 at 256); the two layers' modes agree to 0.3 % and
// 0.8 % at t = 0.6. Bounds: 128 above 0.76 and below 1.02 (the compressible rate is 0.985 of the
// incompressible one), rising with resolution; the layers within 5 %. Energy measured 1e-5, bound
// 1e-4; momentum at round-off.
TEST(SphShearLayer, KelvinHelmholtzGrowsAtTheLinearRate) {
  const SchemeParams p;
  const ShearRun coarse = run_shear(64, p), fine = run_shear(128, p);
  for (const ShearRun* r : {&coarse, &fine}) {
    ASSERT_TRUE(r->g.run.error.empty()) << r->g.run.error;
    EXPECT_NEAR(r->g.lower_end / r->g.upper_end, 1.0, 0.05);
    EXPECT_LT(std::abs(r->dE), 1e-4);
    EXPECT_LT(r->momentum, 1e-12);
  }
  EXPECT_GT(fine.growth, 0.76);
  EXPECT_LT(fine.growth, 1.02);
  EXPECT_GT(fine.growth, coarse.growth);
}

// With the viscosity switch off (alpha = 1 everywhere) the viscosity acts in the shear and the
// layers barely grow: measured 0.121 of the linear rate at 64 (0.07 in a run sampled at other
// times; 0.415 at 128), against 0.668 with the switch. Bound: below a third of the switched
// run's.
TEST(SphShearLayer, ViscosityWithoutTheSwitchDampsTheInstability) {
  SchemeParams off;
  off.viscosity_switch = false;
  const ShearRun on = run_shear(64, SchemeParams{}), viscous = run_shear(64, off);
  ASSERT_TRUE(viscous.g.run.error.empty()) << viscous.g.run.error;
  EXPECT_LT(viscous.growth, on.growth / 3.0);
}

}  // namespace
}  // namespace rb::sph
