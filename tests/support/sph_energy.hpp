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

}  // namespace rb::sph::test
