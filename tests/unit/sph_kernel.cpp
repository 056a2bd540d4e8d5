// Kernel laws: normalisation, derivatives, and the lattice sums SPH relies on.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "modules/sph/initial_conditions.hpp"
#include "modules/sph/kernel.hpp"

namespace rb::sph {
namespace {

template <class K>
double radial_integral(double h) {
  // int_0^2h W(r) 2 pi r dr by composite Simpson on 20000 intervals (exact to ~1e-14 for the
  // piecewise polynomials here).
  const int n = 20000;
  const double b = kSupport * h, dr = b / n;
  double s = 0.0;
  for (int k = 0; k <= n; ++k) {
    const double r = k * dr, wgt = (k == 0 || k == n) ? 1.0 : (k % 2 ? 4.0 : 2.0);
    s += wgt * kernel_w<K>(r, h) * 2.0 * std::numbers::pi * r;
  }
  return s * dr / 3.0;
}

TEST(SphKernel, NormalisedToOneInTwoDimensions) {
  for (double h : {0.3, 1.0, 2.5}) {
    EXPECT_NEAR(radial_integral<CubicSpline>(h), 1.0, 1e-12) << "h=" << h;
    EXPECT_NEAR(radial_integral<WendlandC2>(h), 1.0, 1e-12) << "h=" << h;
  }
}

// The branch-free cubic spline equals the textbook piecewise form (Monaghan & Lattanzio 1985).
TEST(SphKernel, CubicSplineMatchesPiecewiseForm) {
  for (int k = 0; k <= 2200; ++k) {
    const double q = k * 1e-3;
    double w = 0.0, dw = 0.0;
    if (q < 1.0) {
      w = 1.0 - 1.5 * q * q + 0.75 * q * q * q;
      dw = -3.0 * q + 2.25 * q * q;
    } else if (q < 2.0) {
      w = 0.25 * (2.0 - q) * (2.0 - q) * (2.0 - q);
      dw = -0.75 * (2.0 - q) * (2.0 - q);
    }
    EXPECT_NEAR(CubicSpline::w(q), w, 1e-14) << "q=" << q;
    EXPECT_NEAR(CubicSpline::dw(q), dw, 1e-14) << "q=" << q;
  }
}

template <class K>
void check_derivatives() {
  const double h = 0.7, eps = 1e-6;
  for (int k = 1; k < 40; ++k) {
    const double r = k * 0.035;
    const double fd_r = (kernel_w<K>(r + eps, h) - kernel_w<K>(r - eps, h)) / (2 * eps);
    const double fd_h = (kernel_w<K>(r, h + eps) - kernel_w<K>(r, h - eps)) / (2 * eps);
    EXPECT_NEAR(kernel_f<K>(r, h), fd_r, 1e-7) << "r=" << r;
    EXPECT_NEAR(kernel_dwdh<K>(r, h), fd_h, 1e-7) << "r=" << r;
  }
}

TEST(SphKernel, DerivativesMatchFiniteDifferences) {
  check_derivatives<CubicSpline>();
  check_derivatives<WendlandC2>();
}

// Sum W = 1 on lattices (the summation density of a uniform lattice). The residual is the
// kernel's lattice error, which depends on h/dx; the bounds are the measured worst cases over
// the listed h/dx with a margin (cubic spline, hex lattice: |S - 1| < 1e-3 at h = 1.2 dx).
// Wendland C2 over-estimates at low neighbour numbers (Dehnen & Aly 2012, Sec. 3.2), so it is
// used with h >= 1.5 dx.
TEST(SphKernel, LatticeSumIsOne) {
  for (const bool hex : {false, true}) {
    const double dx = 1.0, dy = hex ? std::sqrt(3.0) / 2.0 : 1.0;
    const double a = std::sqrt(dx * dy);
    for (double eta : {1.2, 1.5, 2.0}) {
      const double s_m4 = ic::lattice_density_factor(KernelKind::cubic_spline, dx, dy, hex, eta * a);
      EXPECT_NEAR(s_m4, 1.0, 5e-3) << "M4 hex=" << hex << " eta=" << eta;
      if (eta >= 1.5) {
        const double s_w = ic::lattice_density_factor(KernelKind::wendland_c2, dx, dy, hex, eta * a);
        EXPECT_NEAR(s_w, 1.0, 1e-2) << "WC2 hex=" << hex << " eta=" << eta;
      }
    }
    const double s12 = ic::lattice_density_factor(KernelKind::cubic_spline, dx, dy, hex, 1.2 * a);
    if (hex) {
      EXPECT_NEAR(s12, 1.0, 1e-3);
    }
  }
}

// Sum grad W = 0 on a lattice (symmetry, to round-off) and sum V_j (x_j - x_i) (x) grad_i W =
// I up to the kernel's lattice (E0) error: for the cubic spline at h = 1.2 dx on a hex lattice
// the first moment is 1.026 I, i.e. the kernel-gradient pressure force is 2.6 % too strong
// there (and the error changes as the lattice is strained). This is why the solver's default
// pressure gradient is IAD (see SphIad.LinearPressureGradientIsExact).
TEST(SphKernel, LatticeGradientSums) {
  const double dx = 1.0, dy = std::sqrt(3.0) / 2.0, h = 1.2 * std::sqrt(dx * dy);
  double gx = 0, gy = 0, mxx = 0, mxy = 0, myy = 0, scale = 0;
  for (int j = -6; j <= 6; ++j)
    for (int i = -6; i <= 6; ++i) {
      const double x = (i + (j % 2 != 0 ? 0.5 : 0.0)) * dx, y = j * dy;
      const double r = std::hypot(x, y);
      if (r == 0.0) continue;
      // grad_i W_ij with x_i = 0, x_j = (x, y): (x_i - x_j)/r F = -(x, y)/r F.
      const double f = kernel_f<CubicSpline>(r, h);
      const double ax = -x / r * f, ay = -y / r * f;
      gx += ax;
      gy += ay;
      scale += std::abs(ax) + std::abs(ay);
      mxx += dx * dy * x * ax;
      mxy += dx * dy * x * ay;
      myy += dx * dy * y * ay;
    }
  EXPECT_LT(std::abs(gx), 1e-14 * scale);
  EXPECT_LT(std::abs(gy), 1e-14 * scale);
  EXPECT_NEAR(mxx, 1.026, 1e-3);
  EXPECT_NEAR(myy, 1.026, 1e-3);
  EXPECT_NEAR(mxy, 0.0, 1e-12);
}

}  // namespace
}  // namespace rb::sph
