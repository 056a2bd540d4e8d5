#pragma once
// Noh's implosion (Noh 1987, J. Comput. Phys. 72:78) in cylindrical symmetry: a cold ideal gas
// (density rho0, no pressure) flowing radially inward at speed v0 everywhere stagnates at the
// axis, and an infinitely strong shock runs outward at D = (gamma - 1) v0 / 2. Inside it the gas
// is at rest at rho0 ((gamma + 1) / (gamma - 1))^2 (16 rho0 for gamma = 5/3) with specific
// energy v0^2 / 2; outside, the cold gas still streams in ballistically and converges, rho =
// rho0 (1 + v0 t / r). A hard case for shock capturing: the shock's Mach number is infinite, and
// the start from a point leaves the excess entropy ("wall heating") at the axis that numerical
// schemes show as a density dip there.
#include <cmath>

namespace rb::sph::exact {

struct NohSolution {
  double gamma = 5.0 / 3.0;
  double rho0 = 1.0;
  double v0 = 1.0;  ///< inflow speed, m/s

  double shock_radius(double t) const { return 0.5 * (gamma - 1.0) * v0 * t; }
  double post_shock_density() const {
    const double c = (gamma + 1.0) / (gamma - 1.0);
    return rho0 * c * c;
  }
  struct State {
    double rho, u, p;  ///< density, radial velocity, pressure
  };
  State state(double r, double t) const {
    if (r < shock_radius(t)) {
      const double rho = post_shock_density();
      return {rho, 0.0, (gamma - 1.0) * rho * 0.5 * v0 * v0};
    }
    return {rho0 * (1.0 + v0 * t / r), -v0, 0.0};
  }
};

}  // namespace rb::sph::exact
