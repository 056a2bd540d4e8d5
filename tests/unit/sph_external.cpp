// External forces on the gas (the store's fx_ext / fy_ext, N/m), the hook through which a
// coupling module pushes on the gas. A uniform force per unit mass g on a uniform gas at rest
// in a periodic box moves it as one body, with no pressure gradient: v = g t and
// x = x0 + g t^2 / 2 exactly, which the kick-drift-kick leapfrog reproduces to round-off for
// a constant acceleration if every half kick carries the force, the first one included.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <vector>

#include "modules/sph/cases.hpp"

namespace rb::sph {
namespace {

struct Drift {
  double v_err = 0, x_err = 0, rho_err = 0, u_err = 0;  // relative to g t, g t^2 / 2, rho, u
  double t = 0;
};

/// Pushes a uniform gas with f = m g for `steps` steps. The force is set before the solver is
/// initialised when `initial_force` holds, else only from the first step on (as a coupling that
/// misses t = 0 would).
Drift push_uniform_gas(double gx, double gy, int steps, bool initial_force) {
  cases::SedovSpec s;
  s.n_side = 24;
  s.energy_j = 0.0;
  s.p_background = 1.0;
  cases::Problem pb = cases::sedov(s, SchemeParams{});
  GasStore& st = pb.store;
  const std::vector<double> x0(st.x.begin(), st.x.begin() + st.count);
  const std::vector<double> y0(st.y.begin(), st.y.begin() + st.count);
  auto apply = [&] {
    for (std::size_t i = 0; i < st.count; ++i) {
      st.fx_ext[i] = st.m[i] * gx;
      st.fy_ext[i] = st.m[i] * gy;
    }
  };
  if (initial_force) apply();
  auto g = cases::make_solver(pb);
  const double rho0 = st.rho[0], u0 = st.u[0];
  for (int k = 0; k < steps; ++k) {
    g->predict(g->critical_dt_s());  // zeroes the external forces of the last step
    apply();
    g->update_neighbours();
    g->compute_forces();
    g->integrate();
    if (auto e = g->check_health()) ADD_FAILURE() << *e;
  }
  Drift d;
  d.t = g->time_s();
  const double gn = std::hypot(gx, gy), t = d.t;
  for (std::size_t i = 0; i < st.count; ++i) {
    d.v_err = std::max(d.v_err, std::hypot(st.vx[i] - gx * t, st.vy[i] - gy * t) / (gn * t));
    // Rebuilds wrap positions into the periodic box (side 2 half_width_m = 1 m).
    const double ex = std::remainder(st.x[i] - x0[i] - 0.5 * gx * t * t, 2.0 * s.half_width_m);
    const double ey = std::remainder(st.y[i] - y0[i] - 0.5 * gy * t * t, 2.0 * s.half_width_m);
    d.x_err = std::max(d.x_err, std::hypot(ex, ey) / (0.5 * gn * t * t));
    d.rho_err = std::max(d.rho_err, std::abs(st.rho[i] / rho0 - 1.0));
    d.u_err = std::max(d.u_err, std::abs(st.u[i] / u0 - 1.0));
  }
  return d;
}

TEST(SphExternalForce, UniformForceMovesTheGasAsOneBody) {
  // g chosen so the gas crosses a few particle spacings and a periodic edge or two in 60 steps.
  const Drift d = push_uniform_gas(3.0e4, -2.0e4, 60, true);
  std::printf(
      "t = %.4g s: |v - g t| / (g t) = %.2e, |x - x0 - g t^2/2| / (g t^2/2) = %.2e, "
      "rho %.2e, u %.2e\n",
      d.t, d.v_err, d.x_err, d.rho_err, d.u_err);
  EXPECT_LT(d.v_err, 1e-9);
  EXPECT_LT(d.x_err, 1e-9);
  // The lattice keeps its shape, so density and internal energy stay put.
  EXPECT_LT(d.rho_err, 1e-9);
  EXPECT_LT(d.u_err, 1e-9);
}

TEST(SphExternalForce, AForceMissingAtTheStartShowsAsAVelocityLag) {
  // Negative control: without the force in the initial acceleration the first half kick lacks
  // it, and the first step is sized without the force criterion (measured: 20 % of g t behind
  // after 60 steps, against round-off above).
  const Drift d = push_uniform_gas(3.0e4, -2.0e4, 60, false);
  EXPECT_GT(d.v_err, 1e-3);
}

}  // namespace
}  // namespace rb::sph
