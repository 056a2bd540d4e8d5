#pragma once
// Error norms against exact solutions. L1 is the window average of |rho - rho_exact|: the
// volume-weighted sum over particles in the window, sum V_i |rho_i - rho_e(x_i)| / sum V_i with
// V_i = m_i / rho_i (the discrete form of (1/|W|) int_W |rho - rho_e| dA); the plain mean over
// particles is reported alongside.
#include <cstddef>
#include <cstdint>
#include <functional>
#include <span>

#include "modules/sph/exact/gresho.hpp"
#include "modules/sph/exact/noh.hpp"
#include "modules/sph/exact/riemann.hpp"
#include "modules/sph/exact/sedov.hpp"
#include "modules/sph/exact/square.hpp"
#include "modules/sph/gas_store.hpp"

namespace rb::sph::diag {

/// Errors along x against a 1D reference, exact or computed (a tube is a 1D problem): the
/// reference state at x.
using Profile1d = std::function<exact::Primitive(double)>;
struct ProfileErrors {
  double l1_rho = 0.0;            ///< volume-weighted window average
  double l1_rho_particle = 0.0;   ///< particle mean in the window
  double l1_u = 0.0, l1_p = 0.0;  ///< volume-weighted, velocity and pressure
  std::size_t n_window = 0;
  /// The densest slab: the largest mean density over the particles in a slab [x_lo + k bin,
  /// x_lo + (k + 1) bin) across the strip, and its centre (0 if bin_m is 0).
  double peak_rho = 0.0, x_peak = 0.0;
  double min_rho = 0.0, min_u_internal = 0.0;  ///< over all particles
};
ProfileErrors profile_errors(const GasStore& s, const Profile1d& ref, double window_lo,
                             double window_hi, double bin_m = 0.0);

/// The window's L1 errors and minima (ProfileErrors, without the densest slab) and:
struct TubeErrors : ProfileErrors {
  /// Post-shock oscillation: the largest relative excess over the exact post-shock value of
  /// rho, v_x, p of the cross-section mean profile between the contact (plus 4 h) and the
  /// shock (plus 4 h); 0 if no shock. The cross-section mean at particle i is the mean over the
  /// particles with |x_j - x_i| <= h_i / 2 (a slab one smoothing length wide across the strip,
  /// about 9 particles at 6 rows): the tube is a 1D problem, and an oscillation of its profile
  /// is what the 1D exact solution can be compared with.
  double overshoot_rho = 0.0, overshoot_u = 0.0, overshoot_p = 0.0;
  /// The same excess for single particles (the slab means' spread: lattice noise, largest in
  /// the gas shocked early, just ahead of the contact).
  double particle_excess_rho = 0.0, particle_excess_u = 0.0, particle_excess_p = 0.0;
};
TubeErrors tube_errors(const GasStore& s, const exact::RiemannSolution& ex, double t, double x0,
                       double window_lo, double window_hi);

struct SedovErrors {
  double l1_rho = 0.0;           ///< area-weighted over r <= 1.25 R
  double l1_rho_particle = 0.0;  ///< particle mean over r <= 1.25 R
  double l1_rho_radial = 0.0;    ///< (1/1.25R) int_0^1.25R |<rho>_bin - rho_e| dr, bins of dx
  double peak_rho = 0.0;         ///< maximum of the binned profile
  double r_peak = 0.0;           ///< radius of that maximum
  /// Front estimate: outer radius where the binned profile falls to (peak + rho0) / 2. Biased
  /// outward at a finite h even for exact particle positions: the summation density spreads the
  /// thin shell over ~2h and lowers its peak, and so the half level (measured on the exact
  /// Lagrangian particle map at t = 0.1, hex lattice, spacings 1/50, 1/71, 1/93: gamma = 1.4
  /// +1.6 %, +2.3 %, +1.6 %; gamma = 3 +1.0 % at 1/50 and +0.45 % at 1/93).
  double r_shock = 0.0;
  /// Outer radius where the binned radial velocity falls to half the exact post-shock value
  /// (bins are particle-count means, which lean to the dense side of the shock: +0.5 %, +1.6 %,
  /// +1.3 % on the exact particle map, gamma = 1.4, spacings as above).
  double r_shock_velocity = 0.0;
  /// Blast radius from the second moment of the displaced mass (0 if the initial radii were not
  /// given): R_m such that sum_i m_i (r_i^2 - r0_i^2) = 2 pi rho0 R_m^4 m2, with m2 the
  /// similarity solution's moment (exact::SedovSolution::displaced_mass_moment). The sum is
  /// the discrete int (rho - rho0) r^2 dA, which no smoothing of the mass by a kernel or a
  /// bin changes (a radially symmetric smoothing adds <s^2> times the displaced mass, which is
  /// zero), so R_m carries no estimator bias from the shock's width: on the exact Lagrangian
  /// particle map it is within 0.02 % of R at every spacing above, for both gammas. It measures
  /// where the swept-up mass is, which in the similarity solution fixes R. In 2D its rate obeys the
  /// virial identity d^2/dt^2 int rho r^2 dA = 4 E_kin + 4 (gamma - 1) E_int.
  double r_moment = 0.0;
  double r_exact = 0.0;
  /// Share of the artificial viscosity in d^2/dt^2 sum m r^2 = 2 sum m v^2 + 2 sum m x.a: the
  /// pressure force's part of sum m x.a is exactly 2 sum m P / rho (the discrete virial identity,
  /// tests/unit/sph_conservation.cpp), so the viscous part is sum m x.a - 2 sum m P / rho,
  /// reported against 2 sum m v^2 + 4 sum m P / rho (the similarity solution's d^2 I/dt^2, which
  /// has none). Needs the accelerations of the current state without external forces; >= 0,
  /// since every viscous pair force pushes its pair apart. It is what moves R_m ahead of R.
  double viscous_virial_share = 0.0;
  /// Angular isotropy of the shell: the rms over kShellSectors equal sectors of the shell radius,
  /// sum w r / sum w with w = m max(rho - rho0, 0) over 0.5 R < r < 1.25 R, relative to R (a
  /// lattice imprints its symmetry on the blast; 0 for a round shell).
  double shell_radius_spread = 0.0;
};
inline constexpr int kShellSectors = 48;
/// initial_r2_by_id: squared initial distance of each particle from the blast centre, indexed
/// by particle id (cases::Problem::initial_r2_m2); may be empty (then r_moment = 0). Particles
/// are assumed not to have crossed a periodic boundary (the blast must stay inside the box).
SedovErrors sedov_errors(const GasStore& s, const exact::SedovSolution& ex, double t, double energy,
                         double rho0, double bin_m, std::span<const double> initial_r2_by_id = {});

/// The Gresho-Chan vortex (exact/gresho.hpp, centred at the origin) against its steady exact
/// state, over the particles within r < 1/2 (the box's inscribed circle).
struct VortexErrors {
  /// Volume-weighted mean of |v_phi,i - v_phi,exact(r_i)|, each particle against the exact
  /// velocity at its own radius (no binning).
  double l1_v_phi = 0.0;
  /// Maximum of the binned mean v_phi (bins of bin_m; exact 1 at r = 0.2, less the bin's average
  /// over the peak, 5 bin / 4 for a bin centred on it).
  double peak_v_phi = 0.0;
  double v_r_rms = 0.0;  ///< rms radial velocity (exact 0)
  /// Artificial-viscosity coefficient over the vortex (r < 0.4): its mean and largest value.
  double alpha_mean = 0.0, alpha_max = 0.0;
  double angular_momentum = 0.0;  ///< sum m (x v_y - y v_x) over all particles, kg m^2/s
  std::size_t n = 0;              ///< particles within r < 1/2
};
VortexErrors vortex_errors(const GasStore& s, double bin_m);

/// Outer radius of the L1 window of Noh's implosion, in shock radii. The cold gas ahead of the
/// shock must fill the window, with a few h to spare for the density deficit at the disc's free
/// edge: for a disc of radius R streaming in at v0 that holds while kNohWindow R_s(t) + v0 t
/// stays a few h below R (t = 0.6 in a unit disc at gamma = 5/3: window 0.3, edge 0.4).
inline constexpr double kNohWindow = 1.5;

/// A disc of gas (centred at the origin, radius r0 at t = 0, sound speed c0, gamma) expanding
/// into vacuum, at time t: its outermost particle against the exact front r0 + 2 c0 t /
/// (gamma - 1), which the leading edge of a rarefaction into vacuum keeps also in cylindrical
/// symmetry (c = 0 at the edge removes the characteristic's geometric source term).
struct ChargeFront {
  double r_edge = 0.0;        ///< the outermost particle's radius, m
  double v_edge = 0.0;        ///< its radial speed, m/s
  double r_exact = 0.0;       ///< the exact front, m
  double travel_ratio = 0.0;  ///< (r_edge - r0) / (r_exact - r0)
  double min_u = 0.0;         ///< the smallest specific energy, J/kg
};
ChargeFront charge_front(const GasStore& s, double r0_m, double c0_m_per_s, double gamma,
                         double t_s);

/// Noh's implosion (exact/noh.hpp, centred at the origin) at time t, with R_s the exact shock
/// radius.
struct NohErrors {
  double l1_rho = 0.0;  ///< volume-weighted mean |rho - rho_exact| over r < kNohWindow R_s
  /// Volume-weighted mean density over 0.25 R_s <= r <= 0.75 R_s: the post-shock plateau, away
  /// from the axis and the shock (exact ((gamma + 1) / (gamma - 1))^2 rho0).
  double plateau_rho = 0.0;
  /// The same over r < 0.25 R_s: below the plateau by the wall heating at the axis.
  double core_rho = 0.0;
  /// Shock radius from the shocked mass M_s = sum m_i min(u_i / e_s, 1), e_s = v0^2 / 2 the
  /// post-shock specific energy (a particle inside the shock's width counts in part, so that
  /// M_s does not jump ring by ring): the cold gas ahead streams in ballistically, so M_s
  /// started within r0 = (M_s / (pi rho0))^(1/2) and the shock stands at r0 - v0 t (exact:
  /// R_s). No bins, and no dependence on how well the plateau's density is reached.
  double r_shock = 0.0;
  double r_exact = 0.0;
  double min_u = 0.0;  ///< smallest specific internal energy of any particle
};
NohErrors noh_errors(const GasStore& s, const exact::NohSolution& ex, double t);

/// The pressure-equilibrium square (exact/square.hpp) at time t, over every particle; the dense
/// gas is the particles with ids below dense_count (cases::Problem::dense_count).
struct SquareErrors {
  double l1_rho = 0.0;  ///< volume-weighted mean |rho - rho_exact| against the carried square
  double l1_p = 0.0;    ///< volume-weighted mean |P - p0| / p0
  double max_p = 0.0;   ///< largest |P - p0| / p0 of any particle
  /// rms of |v - v0| over the particles, in units of the outer gas's sound speed: the motion the
  /// pressure errors drive (exact 0).
  double v_noise_mach = 0.0;
  /// Squareness of the dense gas about the carried centre, exact::squareness of its mass-weighted
  /// moment Q: 1 for a square, 0 for a disc (the particle lattice starts a little below 1).
  double squareness = 0.0;
  /// Distance of the dense gas's centre of mass from the carried centre, m.
  double centre_offset_m = 0.0;
  std::size_t n_dense = 0;
};
SquareErrors square_errors(const GasStore& s, const exact::PressureSquare& ex, double t,
                           std::size_t dense_count);
/// SquareErrors::squareness alone (positions and masses only).
double dense_squareness(const GasStore& s, const exact::PressureSquare& ex, double t,
                        std::size_t dense_count);

/// Kelvin-Helmholtz (cases::kelvin_helmholtz): the size of the v_y mode of wavenumber k at each
/// shear layer, |sum V v_y exp(-i k x)| / sum V over the particles of that half of the box (y < 0
/// for the layer at -1/4, y >= 0 for the one at +1/4), V = m / rho, and their mean, m/s. A
/// linear eigenmode grows as exp(k c_i t) in each.
struct ShearModeAmplitude {
  double lower = 0.0, upper = 0.0, mean = 0.0;
};
ShearModeAmplitude shear_mode_amplitude(const GasStore& s, double k);
/// Least-squares slope of ln(a) against t over the samples with t_from <= t <= t_to: the growth
/// rate of an exponential, 1/s (NaN with fewer than two samples in the window or an a <= 0).
double growth_rate_fit(std::span<const double> t, std::span<const double> a, double t_from,
                       double t_to);

/// FNV-1a (64 bit) over the bytes of the state fields of the gas particles [0, count): equal
/// hashes mean bit-identical states.
std::uint64_t state_hash(const GasStore& s);

}  // namespace rb::sph::diag
