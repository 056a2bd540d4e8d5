#pragma once
// The Gresho-Chan vortex (Gresho & Chan 1990, Int. J. Numer. Meth. Fluids 11:621; the form of
// Liska & Wendroff 2003, SIAM J. Sci. Comput. 25:995): a steady, pressure-balanced rotation of
// a uniform gas (rho = 1). The azimuthal velocity rises linearly to 1 at r = 0.2 and falls
// linearly to 0 at r = 0.4; the pressure holds the rotation, dP/dr = rho v^2 / r. Any state
// change is the scheme's error: it probes dissipation away from shocks (a viscosity switch that
// fires in shear flow decays the vortex) and the noise of the pressure-force estimate.
#include <cmath>

namespace rb::sph::exact {

/// Azimuthal velocity (m/s, counter-clockwise) at radius r (m).
inline double gresho_v_phi(double r) {
  if (r < 0.2) return 5.0 * r;
  if (r < 0.4) return 2.0 - 5.0 * r;
  return 0.0;
}

/// Pressure (Pa) at radius r for rho = 1: 5 + 12.5 r^2 inside 0.2, 9 + 12.5 r^2 - 20 r + 4 ln 5r
/// up to 0.4, 3 + 4 ln 2 beyond (continuous, and dP/dr = v_phi^2 / r).
inline double gresho_pressure(double r) {
  if (r < 0.2) return 5.0 + 12.5 * r * r;
  if (r < 0.4) return 9.0 + 12.5 * r * r - 20.0 * r + 4.0 * std::log(5.0 * r);
  return 3.0 + 4.0 * std::log(2.0);
}

}  // namespace rb::sph::exact
