#pragma once
// Set-ups of the verification problems, shared by the tests, the benchmarks and the module's
// case reader: shock tubes in a periodic 2D strip between reflecting end walls, the cylindrical
// Sedov-Taylor blast, and the paper's PETN charge expanding into vacuum.
#include <functional>
#include <memory>
#include <numbers>
#include <string>
#include <vector>

#include "modules/sph/diagnostics.hpp"
#include "modules/sph/exact/euler1d.hpp"
#include "modules/sph/exact/riemann.hpp"
#include "modules/sph/exact/shear_layer.hpp"
#include "modules/sph/exact/square.hpp"
#include "modules/sph/gas_store.hpp"
#include "modules/sph/solver.hpp"

namespace rb::sph::cases {

struct Problem {
  GasStore store;
  std::vector<Eos> eos;
  SchemeParams params;
  Boundaries bounds;
  /// If set, the initial pressure field: after the first density pass u_i is reset so that
  /// P(rho_i, u_i) = initial_pressure(x_i, y_i) with the SPH density rho_i.
  std::function<double(double, double)> initial_pressure;
  /// Sedov: squared initial distance of each particle from the blast centre, by particle id
  /// (for the moment estimate of the blast radius, diag::sedov_errors). Empty otherwise.
  std::vector<double> initial_r2_m2;
  /// Pressure square: the dense gas is the particles with ids [0, dense_count).
  std::size_t dense_count = 0;
  /// Kelvin-Helmholtz: linear theory's growth rate of the seeded mode, 1/s.
  double shear_growth_per_s = 0.0;
};

/// Solver for the problem, initialised (densities, forces, first critical step).
std::unique_ptr<GasDynamics> make_solver(Problem& pb);

struct RunResult {
  std::int64_t steps = 0;
  double wall_s = 0.0;  ///< steady clock, stepping only
  std::string error;    ///< health failure message, empty if the run completed
};
/// Steps to t_end with the solver's own critical step (the last step shortened to land on
/// t_end), checking health every step.
RunResult run_to(GasDynamics& g, double t_end_s, std::int64_t max_steps = 10000000);

/// Riemann problem along x, diaphragm at x0, y periodic, reflecting walls at x_lo, x_hi.
/// Equal-mass particles on hexagonal lattices (rows along x; a hex lattice stretched or
/// squeezed along x keeps its summation density within 0.1 % of the true one for the cubic
/// spline at eta = 1.2, a square lattice does not): spacings scale as rho^(-1/2) and the side
/// with the lower density has `rows_low` rows across the strip. The resolution is n_along, the
/// number of particles in one row across the unit tube [x0 - 1/2, x0 + 1/2] (as for a 1D tube
/// with the same particle masses: 720 = 532 + 188 for Sod); the lattice continues at the same
/// spacings to the walls, which sit far enough out that no wave from them reaches the
/// measurement window.
struct TubeSpec {
  exact::Primitive left{1.0, 0.0, 1.0};
  exact::Primitive right{0.125, 0.0, 0.1};
  double gamma = 1.4;
  int n_along = 720;
  int rows_low = 6;  ///< even
  double x_lo = -0.75, x_hi = 0.75, x0 = 0.0;
  /// If right.rho == 0 (vacuum), particles only fill [x_lo, x0] and the right wall is at
  /// x_hi_vacuum, beyond the reach of the expanding gas.
  double x_hi_vacuum = 3.0;
  /// Width of the initial pressure step in left particle spacings: P(x) = P_R + (P_L - P_R) /
  /// (1 + exp((x - x0) / w)). A step sharper than the kernel launches a start-up oscillation
  /// at the rarefaction head that nothing damps in an expansion. 0 = sharp.
  double pressure_step_spacings = 1.0;
};
Problem shock_tube(const TubeSpec& spec, const SchemeParams& params);

/// Woodward & Colella's interacting blast waves (J. Comput. Phys. 54, 115, 1984, Sec. IVa): gas
/// at rest at one density between reflecting walls at x_lo and x_hi, at p_left on [x_lo,
/// x_left), p_mid on [x_left, x_right) and p_right on [x_right, x_hi] (sharp steps). Two blasts
/// of pressure ratio 1e5 and 1e4 run into the cold gas, reflect from the walls and collide at
/// about t = 0.028; at t_end = 0.038 the densest gas, about 6.5 times the initial density, sits
/// near x = 0.77. No exact solution exists: exact::Euler1d on a fine grid is the reference
/// (blast_waves_reference). The lattice is the shock tube's (TubeSpec): n_along particles per
/// unit length in each row, `rows` rows across a periodic strip.
struct BlastWavesSpec {
  double gamma = 1.4;
  double rho = 1.0;
  double p_left = 1000.0, p_mid = 0.01, p_right = 100.0;
  double x_lo = 0.0, x_left = 0.1, x_right = 0.9, x_hi = 1.0;
  double t_end_s = 0.038;
  int n_along = 400;  ///< even
  int rows = 6;       ///< even
  /// Pressure at x (the three bands).
  double pressure(double x) const { return x < x_left ? p_left : (x < x_right ? p_mid : p_right); }
};
/// Throws std::invalid_argument unless x_lo < x_left < x_right < x_hi, the density and
/// pressures are > 0, and n_along and rows are even and >= 2.
Problem blast_waves(const BlastWavesSpec& spec, const SchemeParams& params);
/// The reference of the same problem: exact::Euler1d with `cells` cells over [x_lo, x_hi], at
/// t = 0 (advance it to the time wanted). Measured on its own grid at t = 0.038 (L1 of the
/// density against 8,000 cells): 0.046 / 0.022 / 0.0087 at 1,000 / 2,000 / 4,000 cells.
exact::Euler1d blast_waves_reference(const BlastWavesSpec& spec, int cells);
/// The measurement of the blast waves that the tests, the bench and the case reader share: the
/// gas's errors over the whole tube against `ref` (the reference advanced to the gas's time), the
/// densest slab over slabs of two spacings across the strip, and the reference's own peak.
struct BlastWavesErrors {
  diag::ProfileErrors gas;
  exact::Euler1d::Peak reference;
};
BlastWavesErrors blast_waves_errors(const GasStore& s, const BlastWavesSpec& spec,
                                    const exact::Euler1d& ref);

enum class Layout { square, hex, glass };

/// Cylindrical blast: energy E (J per metre) released at the origin of a uniform gas of density
/// rho0 at pressure p_background in the periodic box [-half, half]^2, n_side^2 particles
/// (hex: n_side per row and the nearest even row count), energy spread over the particles
/// within 2 h_dep of the origin with weights W(r, h_dep), h_dep = deposit_h_factor * h (a point
/// release as far as the lattice allows: a wider hot region, at rest, starts the blast behind
/// the similarity solution. Measured with the moment radius at 10,044 particles, gamma = 1.4,
/// t = 0.1: factor 1 +1.0 %, 3 +0.4 %; with 3 it reads -6.5 % at R = 2h and is still
/// climbing at t = 0.1, so a wide deposit only offsets the scheme's lead with a start-up lag).
struct SedovSpec {
  double gamma = 1.4;
  double energy_j = 1.0;
  double rho0 = 1.0;
  double p_background = 1.0e-6;
  double half_width_m = 0.5;
  int n_side = 100;
  Layout layout = Layout::hex;
  double deposit_h_factor = 1.0;
};
Problem sedov(const SedovSpec& spec, const SchemeParams& params);

/// The Gresho-Chan vortex (exact/gresho.hpp): rho = 1 in the periodic box [-1/2, 1/2]^2, the
/// vortex's v_phi and P(r) at the origin, n_side particles per unit length (hex: n_side per row
/// and the nearest even row count), lattice-consistent masses; u is set from P(r) with the SPH
/// density (Problem::initial_pressure). Steady: the exact solution at any t is the start.
struct GreshoSpec {
  double gamma = 5.0 / 3.0;
  int n_side = 64;
  Layout layout = Layout::hex;
};
Problem gresho(const GreshoSpec& spec, const SchemeParams& params);

/// The pressure-equilibrium square (exact/square.hpp) in the periodic box [-1/2, 1/2]^2: gas of
/// density rho_in in |x|, |y| < 1/4 (the first Problem::dense_count particles) and rho_out
/// around it, both at pressure p0 and velocity (vx, vy), one ideal gas. Each side is its own
/// lattice (hex: n_side per row outside, round(n_side sqrt(rho_in / rho_out)) inside, so that the
/// masses nearly match; each lattice-consistent for its density) cut at the square's edge, and each
/// side takes the exact u = p0 / ((gamma - 1) rho): the contact is sharp in u and as sharp as the
/// lattices allow in the particles, and the SPH density smooths it over the kernel.
struct SquareSpec {
  double gamma = 5.0 / 3.0;
  int n_side = 64;
  double rho_in = 4.0, rho_out = 1.0, p0 = 2.5;
  double vx = 0.0, vy = 0.0;
  Layout layout = Layout::hex;
};
exact::PressureSquare square_exact(const SquareSpec& spec);
Problem pressure_square(const SquareSpec& spec, const SchemeParams& params);

/// Kelvin-Helmholtz instability of two smooth shear layers in the periodic box [-1/2, 1/2]^2: a
/// stripe |y| < 1/4 of gas at rho_in moving at u_in inside gas at rho_out moving at u_out, the
/// profiles S(y) = (tanh((y + 1/4) / a) - tanh((y - 1/4) / a)) / 2 across both layers (each the
/// exact/shear_layer.hpp layer, the upper one mirrored), at one pressure p0. One hex lattice
/// (n_side per row) with masses rho(y) A / S (lattice-consistent for the profile's density, h
/// the same for all); u from p0 with the SPH density. Each layer carries its own linear
/// eigenmode of wavenumber k = 2 pi modes, the velocity of its stream function with peak
/// |v'| = amplitude |u_in - u_out| (the density is left unperturbed: the mode's density part is
/// of the same order and builds up within a fraction of an e-folding). p0 sets the Mach number:
/// at 10 Pa the flow is within Mach 0.2 of the layers' phase speed, and the compressible vortex
/// sheet grows 1.5 % more slowly than the incompressible one (2.5 Pa: 6 %).
struct ShearSpec {
  double gamma = 5.0 / 3.0;
  int n_side = 128;
  double rho_in = 2.0, rho_out = 1.0;
  double u_in = 0.5, u_out = -0.5;
  double p0 = 10.0;
  double width_m = 0.025;
  int modes = 2;
  double amplitude = 0.01;
  /// k = 2 pi modes, 1/m: the seeded mode's wavenumber in the unit box.
  double wavenumber() const { return 2.0 * std::numbers::pi * modes; }
};
/// The lower layer (y = -1/4) as exact/shear_layer.hpp describes it (centred at 0).
exact::ShearLayer shear_layer(const ShearSpec& spec);
/// Throws std::runtime_error if the layer has no unstable mode at the spec's wavenumber
/// (exact::shear_layer_mode).
Problem kelvin_helmholtz(const ShearSpec& spec, const SchemeParams& params);

/// The measurement of the shear layers' growth that the tests and the bench share: steps the
/// solver of pb = kelvin_helmholtz(spec) to t = 0.6 s in legs of 0.05 s, takes the v_y mode's size
/// (diag::shear_mode_amplitude, the mean of the two layers) after each, and fits its growth
/// rate over t = 0.1-0.6 s (diag::growth_rate_fit); the first 0.1 s is the start-up of the
/// mode's density part, which the set-up does not seed.
struct ShearGrowth {
  RunResult run;            ///< steps and wall time summed over the legs; the first error
  double rate_per_s = 0.0;  ///< fitted (NaN if the run stopped before t = 0.6)
  double linear_per_s = 0.0;
  double lower_end = 0.0, upper_end = 0.0;  ///< each layer's mode at the end, m/s
};
ShearGrowth run_shear_growth(GasDynamics& g, const Problem& pb, const ShearSpec& spec);

/// Noh's cylindrical implosion (exact/noh.hpp): a disc of cold gas (rho0, pressure p0 standing
/// in for zero) of radius radius_m, its particles placed as for the charge (concentric rings or a
/// glass disc, equal masses rho0 pi R^2 / n), every one moving towards the centre at v0, in
/// vacuum. The cold gas needs no boundary: it streams in ballistically, and its outer edge stays
/// ahead of the shock until t = 2 radius_m / ((gamma + 1) v0).
struct NohSpec {
  int n = 10000;
  double radius_m = 1.0;
  double gamma = 5.0 / 3.0;
  double rho0 = 1.0;
  double v0 = 1.0;
  double p0 = 1.0e-6;
  Layout layout = Layout::hex;  ///< hex = concentric rings, glass
};
Problem noh(const NohSpec& spec, const SchemeParams& params);

/// PETN charge of the paper (Lanari & Fakhimi 2015, Sec. 2.2): n particles in a disc of diameter
/// 1.65 mm, rho = 1320 kg/m^3, u = 5.73 MJ/kg, gamma = 3, in vacuum (no boundaries). Uniform
/// particle mass = rho pi R^2 / n so the charge carries exactly rho pi R^2 kg/m and
/// 16.2 kJ/m. h_max = h_max_factor * initial h: 20, as for every other gas (a cap of 4 let the
/// gas that filled a box 20 mm across at 0.8 % of its first density keep too few neighbours: 3.4
/// % energy gained in 1,242 steps to 4 us, against 7e-4 in 399 steps with 20).
struct ChargeSpec {
  int n = 2430;
  double radius_m = 0.825e-3;
  double rho = 1320.0;
  double u_j_per_kg = 5.73e6;
  double gamma = 3.0;
  Layout layout = Layout::hex;  ///< hex = concentric rings (a lattice for a disc), glass
  double h_max_factor = 20.0;
};
Problem charge_in_vacuum(const ChargeSpec& spec, const SchemeParams& params);
/// Two such charges, their edges gap_m apart along x (centres at -+(R + gap_m / 2)), in vacuum:
/// gas meeting gas across vacuum (tests/physics/sph_vacuum.cpp). The first spec.n particles
/// (ids 0 .. n - 1) are the left charge.
Problem two_charges_in_vacuum(const ChargeSpec& spec, double gap_m, const SchemeParams& params);

}  // namespace rb::sph::cases
