// Pairwise conservation of the discrete equations: with viscosity, conductivity and grad-h
// terms on, total momentum and total energy have zero time derivative up to round-off for any
// particle configuration (Price 2012 Sec. 2.6 for the inviscid part; the viscous and conductive
// terms are antisymmetric per pair by construction).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>
#include <utility>

#include "modules/sph/eos.hpp"
#include "modules/sph/initial_conditions.hpp"
#include "modules/sph/solver.hpp"

namespace rb::sph {
namespace {

GasStore random_cloud(int n, std::uint64_t seed) {
  GasStore s;
  std::uint64_t st = seed;
  for (int k = 0; k < n; ++k) {
    const double x = ic::uniform01(st), y = ic::uniform01(st);
    const double vx = ic::uniform01(st) - 0.5, vy = ic::uniform01(st) - 0.5;
    const double m = (0.5 + ic::uniform01(st)) / n;  // masses differ by up to 3x
    const double u = 0.5 + 2.0 * ic::uniform01(st);
    add_particle(s, x, y, vx, vy, m, 1.2 / std::sqrt(static_cast<double>(n)), u, k % 2);
  }
  return s;
}

struct Rates {
  double dpx, dpy, dE, scale_p, scale_e;
};

Rates rates(const GasStore& s) {
  Rates r{0, 0, 0, 0, 0};
  for (std::size_t i = 0; i < s.count; ++i) {
    r.dpx += s.m[i] * s.ax[i];
    r.dpy += s.m[i] * s.ay[i];
    r.dE += s.m[i] * (s.vx[i] * s.ax[i] + s.vy[i] * s.ay[i] + s.du[i]);
    r.scale_p += s.m[i] * std::hypot(s.ax[i], s.ay[i]);
    r.scale_e += s.m[i] * (std::abs(s.vx[i] * s.ax[i] + s.vy[i] * s.ay[i]) + std::abs(s.du[i]));
  }
  return r;
}

TEST(SphConservation, MomentumAndEnergyRatesVanishPairwise) {
  for (const KernelKind k : {KernelKind::cubic_spline, KernelKind::wendland_c2}) {
    GasStore s = random_cloud(400, 42);
    SchemeParams p;
    p.kernel = k;
    p.eta = k == KernelKind::cubic_spline ? 1.2 : 1.6;
    p.alpha_initial = 0.7;  // viscosity on from the start
    p.alpha_u = 1.0;
    GasDynamics g(s, {IdealGas{1.4}, IdealGas{5.0 / 3.0}}, p, Boundaries{});
    g.initialise();
    const Rates r = rates(s);
    EXPECT_LT(std::abs(r.dpx), 1e-14 * r.scale_p);
    EXPECT_LT(std::abs(r.dpy), 1e-14 * r.scale_p);
    EXPECT_LT(std::abs(r.dE), 1e-14 * r.scale_e);
    EXPECT_GT(r.scale_e, 0.0);
  }
}

// The Riemann shock capturing (SchemeParams::dissipation): its pair terms are antisymmetric in
// exact arithmetic (not bit for bit, as the viscosity scheme's are), so the rates vanish to
// round-off; checked at the initial state and inside a step, where the cooling cap is active
// (a step's stages up to the forces, so that the velocities are those the forces used).
TEST(SphConservation, RiemannRatesVanishToRoundOff) {
  for (const KernelKind k : {KernelKind::cubic_spline, KernelKind::wendland_c2})
    for (const GradientKind gk : {GradientKind::iad, GradientKind::kernel}) {
      GasStore s = random_cloud(400, 42);
      SchemeParams p;
      p.kernel = k;
      p.eta = k == KernelKind::cubic_spline ? 1.2 : 1.6;
      p.gradient = gk;
      p.dissipation = Dissipation::riemann;
      GasDynamics g(s, {IdealGas{1.4}, IdealGas{5.0 / 3.0}}, p, Boundaries{});
      g.initialise();
      for (int stage = 0; stage < 2; ++stage) {
        if (stage == 1) {
          g.predict(g.critical_dt_s());
          g.update_neighbours();
          g.compute_forces();
        }
        const Rates r = rates(s);
        EXPECT_LT(std::abs(r.dpx), 1e-13 * r.scale_p) << stage;
        EXPECT_LT(std::abs(r.dpy), 1e-13 * r.scale_p) << stage;
        EXPECT_LT(std::abs(r.dE), 1e-13 * r.scale_e) << stage;
        EXPECT_GT(r.scale_e, 0.0);
      }
    }
}

// With periodic images the pair terms across the boundary are computed from shifted
// coordinates, so the cancellation is to round-off of the shifted differences only.
TEST(SphConservation, PeriodicBoxConservesToRoundOff) {
  GasStore s = random_cloud(400, 7);
  SchemeParams p;
  p.alpha_initial = 0.5;
  Boundaries b;
  b.x = {BoundaryKind::periodic, 0.0, 1.0};
  b.y = {BoundaryKind::periodic, 0.0, 1.0};
  GasDynamics g(s, {IdealGas{1.4}, IdealGas{1.4}}, p, b);
  g.initialise();
  const Rates r = rates(s);
  EXPECT_LT(std::abs(r.dpx), 1e-12 * r.scale_p);
  EXPECT_LT(std::abs(r.dpy), 1e-12 * r.scale_p);
  EXPECT_LT(std::abs(r.dE), 1e-12 * r.scale_e);
}

// The viscosity only heats: in a cold converging flow (P ~ 0) every du/dt is >= 0, and the
// kinetic energy lost equals the heat gained.
TEST(SphConservation, ViscosityOnlyHeats) {
  GasStore s;
  const ic::Points pts = ic::hex_lattice(-1, 1, -1, 1, 20, 24);
  for (std::size_t k = 0; k < pts.x.size(); ++k)
    add_particle(s, pts.x[k], pts.y[k], -pts.x[k], -pts.y[k], 1.0 / 480, 0.1, 1e-12, 0);
  SchemeParams p;
  p.alpha_initial = 1.0;
  p.alpha_u = 0.0;
  GasDynamics g(s, {IdealGas{1.4}}, p, Boundaries{});
  g.initialise();
  double heat = 0, work = 0;
  for (std::size_t i = 0; i < s.count; ++i) {
    EXPECT_GE(s.du[i], -1e-12) << "particle " << i;
    heat += s.m[i] * s.du[i];
    work += s.m[i] * (s.vx[i] * s.ax[i] + s.vy[i] * s.ay[i]);
  }
  EXPECT_GT(heat, 0.0);
  EXPECT_NEAR(work, -heat, 1e-13 * heat);
}

// Discrete virial identity of the pressure force. With the grad-h kernel gradient,
// sum_b m_b (x_a - x_b).grad_a W_ab(h_a) = -2 rho_a Omega_a; with the IAD gradient,
// sum_b (m_b / rho_a) d.C_a d W_ab = 2 by the definition of C; either way, and for any blend
// of the two, sum_a m_a x_a.a_a = 2 sum_a m_a P_a / rho_a = 2 (gamma - 1) E_int exactly, as
// int x.grad P dA = -2 int P dA in the continuum. The artificial viscosity only adds to it (each
// viscous pair force pushes its pair apart): that excess is what moves the Sedov blast's moment
// radius ahead of the similarity solution (diag::SedovErrors::viscous_virial_share).
TEST(SphConservation, PressureForceSatisfiesTheVirialIdentity) {
  for (const GradientKind grad : {GradientKind::kernel, GradientKind::iad}) {
    double visc_excess = 0.0;
    for (const bool viscous : {false, true}) {
      // A jittered lattice patch centred on the origin (round-off in x.a stays small against
      // the sums), with random velocities, masses and energies and two materials: its edges are
      // a free surface, but not so ragged that Omega meets its floor, which the identity
      // excludes (the floor is a safeguard that changes the force of the particle it acts on).
      GasStore s;
      const ic::Points pts = ic::hex_lattice(-0.5, 0.5, -0.5, 0.5, 20, 24);
      std::uint64_t st = 11;
      for (std::size_t k = 0; k < pts.x.size(); ++k) {
        const double jx = 0.02 * (ic::uniform01(st) - 0.5), jy = 0.02 * (ic::uniform01(st) - 0.5);
        const double vx = ic::uniform01(st) - 0.5, vy = ic::uniform01(st) - 0.5;
        const double m = (0.7 + 0.6 * ic::uniform01(st)) / 480, u = 0.5 + 2.0 * ic::uniform01(st);
        add_particle(s, pts.x[k] + jx, pts.y[k] + jy, vx, vy, m, 0.06, u, k % 2);
      }
      SchemeParams p;
      p.gradient = grad;
      p.viscosity_switch = false;  // alpha = alpha_max everywhere
      p.alpha_max = viscous ? 1.0 : 0.0;
      p.beta = viscous ? 2.0 : 0.0;
      GasDynamics g(s, {IdealGas{1.4}, IdealGas{5.0 / 3.0}}, p, Boundaries{});
      g.initialise();
      double xa = 0.0, pv = 0.0, scale = 0.0;
      for (std::size_t i = 0; i < s.count; ++i) {
        const double t = s.m[i] * (s.x[i] * s.ax[i] + s.y[i] * s.ay[i]);
        xa += t;
        scale += std::abs(t);
        pv += s.m[i] * s.p[i] / s.rho[i];
      }
      ASSERT_EQ(g.stats().omega_floored, 0);
      ASSERT_EQ(g.stats().h_capped, 0);
      if (!viscous) {
        EXPECT_NEAR(xa, 2.0 * pv, 1e-12 * scale) << "gradient " << static_cast<int>(grad);
      } else {
        visc_excess = xa - 2.0 * pv;
        EXPECT_GT(visc_excess, 1e-3 * scale) << "gradient " << static_cast<int>(grad);
      }
    }
  }
}

// After the h solve every particle satisfies h = eta (m / rho)^(1/2) to the Newton tolerance,
// and Omega matches the definition 1 + h/(2 rho) d rho / dh by a finite difference.
TEST(SphConservation, SmoothingLengthConsistentWithDensity) {
  GasStore s = random_cloud(300, 3);
  SchemeParams p;
  GasDynamics g(s, {IdealGas{1.4}, IdealGas{1.4}}, p, Boundaries{});
  g.initialise();
  for (std::size_t i = 0; i < s.count; ++i)
    EXPECT_NEAR(s.h[i], p.eta * std::sqrt(s.m[i] / s.rho[i]), 2e-4 * s.h[i]) << "i=" << i;
  // Omega of one particle against a finite difference of its summation density in h.
  const std::size_t i = 150;
  auto rho_at = [&](double h) {
    double r = 0.0;
    for (std::size_t j = 0; j < s.count; ++j)
      r += s.m[j] * kernel_w<CubicSpline>(std::hypot(s.x[i] - s.x[j], s.y[i] - s.y[j]), h);
    return r;
  };
  const double h = s.h[i], eps = 1e-7 * h;
  const double omega = 1.0 + h / (2.0 * s.rho[i]) * (rho_at(h + eps) - rho_at(h - eps)) / (2 * eps);
  EXPECT_NEAR(s.omega[i], omega, 1e-6);
}

// The h cap is smooth (soft_cap in solver.cpp): a particle with six neighbours on a ring that
// is widened step by step, from inside its support into vacuum, keeps h below h_max, and its
// h and Omega change continuously. (With a hard cap, h = min(h(rho), h_max) and Omega = 1 at the
// cap, Omega jumped from 0.75 to 1 in one step of 1 % of the ring's radius; near the cap,
// particles chattered between the two from one time step to the next.)
TEST(SphSmoothingLength, CapIsSmooth) {
  SchemeParams p;
  const double m = 1.0, h0 = 1.0, h_max = 3.0;
  p.h_max_m = h_max;
  double h_last = 0.0, omega_last = 0.0, worst_jump = 0.0;
  int below_start = 0;
  for (int k = 0; k <= 300; ++k) {
    const double ring = 0.8 * std::pow(1.01, k);  // 0.8 ... 15.8 h0
    GasStore s;
    add_particle(s, 0, 0, 0, 0, m, h_last > 0.0 ? h_last : h0, 1.0, 0);
    for (int j = 0; j < 6; ++j) {
      const double a = j * std::numbers::pi / 3.0;
      add_particle(s, ring * std::cos(a), ring * std::sin(a), 0, 0, m, h0, 1.0, 0);
    }
    GasDynamics g(s, {IdealGas{1.4}}, p, Boundaries{});
    g.initialise();
    const double h = s.h[0], omega = s.omega[0];
    ASSERT_LT(h, h_max) << "ring " << ring;
    ASSERT_TRUE(std::isfinite(omega) && omega > 0.0) << "ring " << ring;
    if (h < 0.8 * h_max) {
      ++below_start;  // the usual law below the cap's start
      EXPECT_NEAR(h, p.eta * std::sqrt(m / s.rho[0]), 2e-4 * h) << "ring " << ring;
    }
    if (k > 0) {
      EXPECT_GE(h, h_last * (1.0 - 1e-6)) << "ring " << ring;
      worst_jump = std::max(worst_jump, std::abs(omega - omega_last));
    }
    h_last = h;
    omega_last = omega;
  }
  std::printf(
      "ring widened into vacuum: largest change of Omega per 1 %% of radius %.3f, "
      "Omega alone %.3f, h alone %.4f h_max\n",
      worst_jump, omega_last, h_last / h_max);
  EXPECT_GT(below_start, 50);
  EXPECT_LT(worst_jump, 0.05);
  // Alone (the ring beyond 2 h_max), rho = m W(0) = m sigma / h^2 and phi = sigma / eta^2 =
  // 0.316 with the cubic spline: t = 0.759, h = 0.952 h_max, where the grad-h term keeps a
  // share s = 0.064 of its -1: Omega = 0.936.
  EXPECT_NEAR(h_last / h_max, 0.952, 0.001);
  EXPECT_NEAR(omega_last, 0.936, 0.001);
}

// A linear pressure field P = P0 + g x on a hex lattice at rest, strained along x by a factor
// `stretch` (as the gas in a planar rarefaction): the IAD pressure force gives a_x = -g / rho
// exactly (to round-off) away from the patch edges. The grad-h kernel gradient is exact on the
// unstrained lattice (there Omega equals the isotropic first moment of grad W), but not once
// the lattice is strained: Omega is a scalar and the moments along and across differ.
double linear_pressure_acceleration_error(GradientKind grad, double stretch) {
  GasStore s;
  const int nx = 30, ny = 56;
  const double d = 1.0 / 40, dx = stretch * d, dy = d * std::sqrt(3.0) / 2.0;
  const ic::Points pts = ic::hex_lattice(0, nx * dx, 0, ny * dy, nx, ny);
  SchemeParams p;
  p.gradient = grad;
  p.alpha_u = 0.0;
  double m, h;
  ic::lattice_consistent_mass(p.kernel, dx, dy, true, 1.0, p.eta, m, h);
  for (std::size_t k = 0; k < pts.x.size(); ++k)
    add_particle(s, pts.x[k], pts.y[k], 0, 0, m, h, 1.0, 0);
  GasDynamics g(s, {IdealGas{1.4}}, p, Boundaries{});
  g.initialise();
  const double p0 = 10.0, grad_p = 2.0;
  for (std::size_t i = 0; i < s.count; ++i) s.u[i] = (p0 + grad_p * s.x[i]) / (0.4 * s.rho[i]);
  g.initialise();
  double worst = 0.0;
  const double edge = 3.0 * kSupport * h;
  for (std::size_t i = 0; i < s.count; ++i) {
    if (s.x[i] < edge || s.x[i] > nx * dx - edge || s.y[i] < edge || s.y[i] > ny * dy - edge)
      continue;
    worst = std::max(worst, std::abs(s.ax[i] * s.rho[i] / -grad_p - 1.0));
    EXPECT_LT(std::abs(s.ay[i]), 1e-9);
  }
  return worst;
}

TEST(SphIad, LinearPressureGradientIsExact) {
  for (double stretch : {1.0, 2.5}) {
    EXPECT_LT(linear_pressure_acceleration_error(GradientKind::iad, stretch), 1e-9) << stretch;
  }
  EXPECT_LT(linear_pressure_acceleration_error(GradientKind::kernel, 1.0), 1e-9);
  const double e_strained = linear_pressure_acceleration_error(GradientKind::kernel, 2.5);
  std::printf("grad-h kernel gradient on a 2.5:1 strained hex lattice: error %.4f\n", e_strained);
  EXPECT_GT(e_strained, 1e-3);  // measured 0.0046: five orders above the IAD residual
}

TEST(SphEos, PetnChargeStartsAtFifteenGigapascal) {
  // Lanari & Fakhimi 2015 Sec. 2.2: rho = 1320 kg/m^3, e = 5.73 MJ/kg, gamma = 3 -> 15.1 GPa,
  // sound speed about 5.86 km/s.
  const EosState st = evaluate(Eos{IdealGas{3.0}}, 1320.0, 5.73e6);
  EXPECT_NEAR(st.pressure_pa, 15.1e9, 0.05e9);
  EXPECT_NEAR(st.sound_speed_m_per_s, 5.86e3, 0.01e3);
  EXPECT_DOUBLE_EQ(internal_energy(Eos{IdealGas{3.0}}, 1320.0, st.pressure_pa), 5.73e6);
}

TEST(SphEos, DerivativesAndGamma1AgreeWithTheLaw) {
  // The Riemann reconstruction takes grad P = (dP/drho)_u grad rho + (dP/du)_rho grad u and the
  // face sound speed sqrt(Gamma_1 P / rho) from the EOS: check the three against central
  // differences of P(rho, u) and against rho c^2 / P, over states from the Sedov background
  // to the PETN charge.
  for (const double gamma : {1.4, 3.0})
    for (const auto& [rho, u] :
         {std::pair{1.0, 1e-5}, std::pair{0.125, 2.0}, std::pair{1320.0, 5.73e6}}) {
      const Eos eos{IdealGas{gamma}};
      const EosState st = evaluate(eos, rho, u);
      const double dr = 1e-6 * rho, du = 1e-6 * u;
      const double p_r =
          (evaluate(eos, rho + dr, u).pressure_pa - evaluate(eos, rho - dr, u).pressure_pa) /
          (2.0 * dr);
      const double p_u =
          (evaluate(eos, rho, u + du).pressure_pa - evaluate(eos, rho, u - du).pressure_pa) /
          (2.0 * du);
      EXPECT_NEAR(st.dp_drho_m2_per_s2, p_r, 1e-8 * std::abs(p_r)) << gamma << " " << rho;
      EXPECT_NEAR(st.dp_du_kg_per_m3, p_u, 1e-8 * std::abs(p_u)) << gamma << " " << rho;
      const double g1 = rho * st.sound_speed_m_per_s * st.sound_speed_m_per_s / st.pressure_pa;
      EXPECT_NEAR(st.gamma1, g1, 1e-12 * g1) << gamma << " " << rho;
    }
}

}  // namespace
}  // namespace rb::sph
