#pragma once
// A reference solution where no exact one exists: the 1D Euler equations of an ideal gas
// solved on a fine uniform grid by a second-order Godunov method, MUSCL-Hancock (Toro 2009,
// "Riemann Solvers and Numerical Methods for Fluid Dynamics", 3rd ed., Sec. 14.4): primitive
// variables reconstructed with van Leer's limited slopes, a half-step evolution of the face
// values from the cell's own fluxes, and the HLLC flux (Sec. 10.4) with Einfeldt's wave-speed
// bounds (Sec. 10.5). Reflecting walls at both ends (mirrored ghost cells). Where a face
// value would lose positivity the cell falls back to first order, so the scheme stays
// positive at the near-vacuum states of strong blasts.
//
// The SPH verification uses it for Woodward & Colella's interacting blast waves (J. Comput.
// Phys. 54, 115, 1984), whose reference in the literature is a run of this kind at thousands
// of cells; tests/physics/sph_interacting_blasts.cpp checks its convergence on the grid and
// against the exact Riemann solution.
#include <array>
#include <functional>
#include <vector>

#include "modules/sph/exact/riemann.hpp"

namespace rb::sph::exact {

class Euler1d {
 public:
  using Cons = std::array<double, 3>;  ///< rho, rho u, E
  using Prim = std::array<double, 3>;  ///< rho, u, p

  /// cells uniform cells on [x_lo, x_hi], state from init(x) at the cell centres (throws
  /// std::invalid_argument for cells < 4, x_hi <= x_lo, gamma <= 1 or a state with rho <= 0
  /// or p <= 0).
  Euler1d(int cells, double x_lo, double x_hi, double gamma,
          const std::function<Primitive(double)>& init, double courant = 0.5);

  /// Steps to t_s (the last step shortened to land on it). Throws std::runtime_error if no
  /// finite stable step exists (a state that lost its positivity).
  void advance_to(double t_s);

  double time_s() const { return t_; }
  long steps() const { return steps_; }
  int cells() const { return n_; }
  double dx_m() const { return dx_; }
  double centre_m(int i) const { return x_lo_ + (i + 0.5) * dx_; }
  Primitive state(int i) const;
  /// State at x by linear interpolation between cell centres (the end cells held constant).
  Primitive sample(double x) const;
  /// The densest cell: its density and centre.
  struct Peak {
    double rho = 0.0, x_m = 0.0;
  };
  Peak density_peak() const;
  /// Totals per unit cross-section: mass, momentum, energy (conserved to round-off between
  /// walls).
  void totals(double& mass, double& momentum, double& energy) const;

 private:
  void step(double dt);
  double stable_dt() const;

  int n_;
  double x_lo_, dx_, g_, courant_;
  double t_ = 0.0;
  long steps_ = 0;
  std::vector<double> q_;          ///< conserved (rho, rho u, E) per cell, 3 n
  std::vector<Prim> w_, lo_, hi_;  ///< scratch of a step: cells with ghosts, face values
  std::vector<Cons> f_;            ///< scratch: face fluxes
};

}  // namespace rb::sph::exact
