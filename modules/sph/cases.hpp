#pragma once
// Set-ups of the verification problems, shared by the tests, the benchmarks and the module's
// case reader: shock tubes in a periodic 2D strip between reflecting end walls, the cylindrical
// Sedov-Taylor blast, and the paper's PETN charge expanding into vacuum.
#include <string>
#include <vector>

#include "modules/sph/exact/riemann.hpp"
#include "modules/sph/gas_store.hpp"
#include "modules/sph/solver.hpp"

namespace rb::sph::cases {

struct Problem {
  GasStore store;
  std::vector<Eos> eos;
  SchemeParams params;
  Boundaries bounds;
};

/// Riemann problem along x in [x_lo, x_hi], diaphragm at x0, y periodic. Equal-mass particles
/// on square lattices: spacings scale as rho^(-1/2) so the side with the lower density has
/// `rows_low` rows across the strip. n_along counts the particles in one row across the whole
/// tube (as for a 1D tube with the same particle masses, e.g. 720 = 532 + 188 for Sod).
struct TubeSpec {
  exact::Primitive left{1.0, 0.0, 1.0};
  exact::Primitive right{0.125, 0.0, 0.1};
  double gamma = 1.4;
  int n_along = 720;
  int rows_low = 6;
  double x_lo = -0.5, x_hi = 0.5, x0 = 0.0;
  /// If right.rho == 0 (vacuum), the right wall sits at x_hi_vacuum (far away) and particles
  /// only fill [x_lo, x0].
  double x_hi_vacuum = 2.0;
};
Problem shock_tube(const TubeSpec& spec, const SchemeParams& params);

enum class Layout { square, hex, glass };

/// Cylindrical blast: energy E (J per metre) released at the origin of a uniform gas of density
/// rho0 at pressure p_background in the periodic box [-half, half]^2, n_side^2 particles
/// (hex: n_side per row and the nearest even row count), energy spread over the particles
/// within 2 h of the origin with weights W(r, h).
struct SedovSpec {
  double gamma = 1.4;
  double energy_j = 1.0;
  double rho0 = 1.0;
  double p_background = 1.0e-6;
  double half_width_m = 0.5;
  int n_side = 100;
  Layout layout = Layout::square;
};
Problem sedov(const SedovSpec& spec, const SchemeParams& params);

/// PETN charge of the paper (Lanari & Fakhimi 2015, Sec. 2.2): n particles in a disc of diameter
/// 1.65 mm, rho = 1320 kg/m^3, u = 5.73 MJ/kg, gamma = 3, in vacuum (no boundaries). Uniform
/// particle mass = rho pi R^2 / n so the charge carries exactly rho pi R^2 kg/m and
/// 16.2 kJ/m. h_max = h_max_factor * initial h.
struct ChargeSpec {
  int n = 2430;
  double radius_m = 0.825e-3;
  double rho = 1320.0;
  double u_j_per_kg = 5.73e6;
  double gamma = 3.0;
  Layout layout = Layout::hex;  ///< hex = concentric rings (a lattice for a disc), glass
  double h_max_factor = 4.0;
};
Problem charge_in_vacuum(const ChargeSpec& spec, const SchemeParams& params);

}  // namespace rb::sph::cases
