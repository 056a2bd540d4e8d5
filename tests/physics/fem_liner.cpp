#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "modules/fem/verification.hpp"

namespace rb::fem {
namespace {

TEST(FemLiner, Explore) {
  for (double E : {119e9, 11.9e9})
    for (double Y : {0.0, 440e6})
      for (double p : {1e9, 15e9})
        for (double tau : {1e-6, 0.0}) {
          verification::LinerSpec s;
          s.youngs_modulus_pa = E;
          s.yield_stress_pa = Y;
          s.pressure_pa = p;
          s.decay_s = tau;
          s.end_s = 500e-6;
          const auto r = verification::liner_ring(s);
          const auto& en = r.energies;
          std::printf("E %.3g Y %.3g p %.3g tau %.1g: end %.3g s stopped %d steps %lld (%.2f s) rmax %.3g Win %.4g Wout %.4g KE %.4g el %.4g sw %.4g pl %.4g hg %.4g visc %.4g bal %.3g intbal %.3g\n  %s\n",
                      E, Y, p, tau, r.end_s, r.stopped, (long long)r.steps, r.seconds, r.max_radius_m,
                      r.inner_work_j, r.outer_work_j, en.kinetic, en.elastic, en.stress_work, en.plastic, en.hourglass, en.viscous,
                      en.balance_error() / r.inner_work_j, (en.internal_work - en.stress_work - en.hourglass - en.viscous)/r.inner_work_j, r.stop_message.c_str());
        }
}

}  // namespace
}  // namespace rb::fem
