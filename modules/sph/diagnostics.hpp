#pragma once
// Error norms against exact solutions. L1 is the window average of |rho - rho_exact|: the
// volume-weighted sum over particles in the window, sum V_i |rho_i - rho_e(x_i)| / sum V_i with
// V_i = m_i / rho_i (the discrete form of (1/|W|) int_W |rho - rho_e| dA); the plain mean over
// particles is reported alongside.
#include <cstddef>
#include <cstdint>

#include "modules/sph/exact/riemann.hpp"
#include "modules/sph/exact/sedov.hpp"
#include "modules/sph/gas_store.hpp"

namespace rb::sph::diag {

struct TubeErrors {
  double l1_rho = 0.0;           ///< volume-weighted window average
  double l1_rho_particle = 0.0;  ///< particle mean in the window
  double l1_u = 0.0, l1_p = 0.0; ///< volume-weighted, velocity and pressure
  std::size_t n_window = 0;
  /// Largest relative excess over the exact post-shock value of rho, v_x, p among particles
  /// between the contact (plus 4 h) and the shock (plus 4 h); 0 if no shock.
  double overshoot_rho = 0.0, overshoot_u = 0.0, overshoot_p = 0.0;
  double min_rho = 0.0, min_u_internal = 0.0;  ///< over all particles
};
TubeErrors tube_errors(const GasStore& s, const exact::RiemannSolution& ex, double t, double x0,
                       double window_lo, double window_hi);

struct SedovErrors {
  double l1_rho = 0.0;           ///< area-weighted over r <= 1.25 R
  double l1_rho_particle = 0.0;  ///< particle mean over r <= 1.25 R
  double l1_rho_radial = 0.0;    ///< (1/1.25R) int_0^1.25R |<rho>_bin - rho_e| dr, bins of dx
  double peak_rho = 0.0;         ///< maximum of the binned profile
  double r_peak = 0.0;           ///< radius of that maximum
  double r_shock = 0.0;          ///< outer radius where the binned profile falls to
                                 ///< (peak + rho0) / 2 (biased outward by ~h: the summation
                                 ///< density spreads the shell ahead of the particles)
  double r_shock_velocity = 0.0; ///< outer radius where the binned radial velocity falls to
                                 ///< half the exact post-shock value (particle velocities carry
                                 ///< no kernel smearing)
  double r_exact = 0.0;
};
SedovErrors sedov_errors(const GasStore& s, const exact::SedovSolution& ex, double t,
                         double energy, double rho0, double bin_m);

/// FNV-1a (64 bit) over the bytes of the state fields of the gas particles [0, count): equal
/// hashes mean bit-identical states.
std::uint64_t state_hash(const GasStore& s);

}  // namespace rb::sph::diag
