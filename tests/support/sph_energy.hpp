#pragma once
// Runs a gas to a time in equal legs and keeps the largest relative change of its total energy
// seen at the legs' ends: the measure of the tests whose gas must keep its energy through
// violent events (a front striking a wall, gases meeting across vacuum).
#include <algorithm>
#include <cmath>
#include <string>

#include "modules/sph/cases.hpp"

namespace rb::sph::test {

struct EnergyWatch {
  double worst = 0.0;  ///< largest |E / E0 - 1| at the legs' ends
  std::string health;  ///< empty if the run stayed healthy
};

inline EnergyWatch run_watching_energy(GasDynamics& g, double t_end_s, int legs) {
  EnergyWatch w;
  const double e0 = g.totals().energy_j();
  for (int k = 1; k <= legs; ++k) {
    w.health = cases::run_to(g, t_end_s * k / legs).error;
    if (!w.health.empty()) break;
    w.worst = std::max(w.worst, std::abs(g.totals().energy_j() / e0 - 1.0));
  }
  return w;
}

/// Two of the paper's charges (n particles each, their edges gap_m apart along x) thrown at each
/// other, the left one at (vx, vy) and the right one at (-vx, vy), shifted by shift_x_m, in a
/// square box [-half_m, half_m]^2 of walls or periodic faces: the random trials' set-ups that
/// broke the gas (tests/physics/sph_vacuum.cpp, sph_wall.cpp).
inline cases::Problem thrown_charges(int n, double gap_m, double vx, double vy, double shift_x_m,
                                     double half_m, BoundaryKind kind, const SchemeParams& p) {
  cases::ChargeSpec c;
  c.n = n;
  cases::Problem pb = cases::two_charges_in_vacuum(c, gap_m, p);
  GasStore& s = pb.store;
  for (std::size_t i = 0; i < s.count; ++i) {
    s.vx[i] += i < static_cast<std::size_t>(n) ? vx : -vx;
    s.vy[i] += vy;
    s.x[i] += shift_x_m;
  }
  pb.bounds.x = {kind, -half_m, half_m};
  pb.bounds.y = {kind, -half_m, half_m};
  return pb;
}

}  // namespace rb::sph::test
