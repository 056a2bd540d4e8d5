#pragma once
// A reference for the tests: a charge of ideal gas, a cylinder at rest, expanding into vacuum
// inside a rigid cylindrical wall, solved in 1D (radius) by staggered Lagrangian hydrodynamics
// (von Neumann & Richtmyer 1950; the compatible energy update of Caramana, Shashkov & Whalen,
// J. Comput. Phys. 146 (1998) 227, so that total energy is conserved to round-off), with a
// quadratic and a linear artificial viscosity. Independent of the SPH solver: no kernels, no
// particles. Per metre of thickness, SI.
#include <algorithm>
#include <cmath>
#include <vector>

namespace rb::test {

class CylinderLagrange {
 public:
  /// cells over the charge radius r0; rho0, e0 the charge's density and specific energy;
  /// the wall at r_wall > r0.
  CylinderLagrange(int cells, double r0, double rho0, double e0, double gamma, double r_wall)
      : n_(cells), gamma_(gamma), r_wall_(r_wall) {
    r_.resize(n_ + 1);
    u_.assign(n_ + 1, 0.0);
    for (int i = 0; i <= n_; ++i) r_[i] = r0 * i / n_;
    mass_.resize(n_);
    e_.assign(n_, e0);
    for (int j = 0; j < n_; ++j) mass_[j] = rho0 * volume(j);
    node_mass_.assign(n_ + 1, 0.0);
    for (int j = 0; j < n_; ++j) {
      node_mass_[j] += 0.5 * mass_[j];
      node_mass_[j + 1] += 0.5 * mass_[j];
    }
  }

  double time() const { return t_; }
  bool at_wall() const { return at_wall_; }
  /// Pressure (with viscosity) of the outer cell: what the wall carries once the gas is on it.
  double wall_pressure_pa() const { return at_wall_ ? p_total(n_ - 1) : 0.0; }
  double energy_j() const {
    double e = 0.0;
    for (int j = 0; j < n_; ++j) e += mass_[j] * e_[j];
    for (int i = 0; i <= n_; ++i) e += 0.5 * node_mass_[i] * u_[i] * u_[i];
    return e;
  }

  /// One step of at most dt_max, Courant number 0.25.
  void step(double dt_max) {
    double dt = dt_max;
    for (int j = 0; j < n_; ++j) {
      const double c = std::sqrt(gamma_ * (gamma_ - 1.0) * std::max(e_[j], 0.0));
      const double dr = r_[j + 1] - r_[j];
      dt = std::min(dt, 0.25 * dr / (c + 2.0 * std::abs(u_[j + 1] - u_[j]) + 1e-30));
    }
    // Forces on the nodes from the cells' pressures, over the nodes' circumferences.
    std::vector<double> p(n_);
    for (int j = 0; j < n_; ++j) p[j] = p_total(j);
    std::vector<double> u_old = u_;
    for (int i = 1; i <= n_; ++i) {
      if (i == n_ && at_wall_) {
        u_[i] = 0.0;
        continue;
      }
      const double inside = p[i - 1], outside = i < n_ ? p[i] : 0.0;
      u_[i] += dt * 2.0 * M_PI * r_[i] * (inside - outside) / node_mass_[i];
    }
    // Energy: each cell's work from the forces on its two faces at the mid-step velocity
    // (the compatible update: kinetic plus internal energy is conserved exactly).
    for (int j = 0; j < n_; ++j) {
      const double ua = 0.5 * (u_old[j] + u_[j]), ub = 0.5 * (u_old[j + 1] + u_[j + 1]);
      const double work = p[j] * 2.0 * M_PI * (r_[j + 1] * ub - r_[j] * ua) * dt;
      e_[j] -= work / mass_[j];
    }
    for (int i = 1; i <= n_; ++i) r_[i] += dt * u_[i];
    if (!at_wall_ && r_[n_] >= r_wall_) {
      // The front reaches the wall: the outer node is held there from now on (its kinetic
      // energy is lost to the wall in this model, a small share at the front's low density).
      r_[n_] = r_wall_;
      u_[n_] = 0.0;
      at_wall_ = true;
    }
    t_ += dt;
  }

 private:
  double volume(int j) const { return M_PI * (r_[j + 1] * r_[j + 1] - r_[j] * r_[j]); }
  double p_total(int j) const {
    const double rho = mass_[j] / volume(j);
    const double p = (gamma_ - 1.0) * rho * std::max(e_[j], 0.0);
    const double du = u_[j + 1] - u_[j];
    if (du >= 0.0) return p;
    const double c = std::sqrt(gamma_ * (gamma_ - 1.0) * std::max(e_[j], 0.0));
    return p + rho * (1.0 * du * du + 0.5 * c * std::abs(du));
  }

  int n_;
  double gamma_, r_wall_;
  std::vector<double> r_, u_, mass_, e_, node_mass_;
  double t_ = 0.0;
  bool at_wall_ = false;
};

}  // namespace rb::test
