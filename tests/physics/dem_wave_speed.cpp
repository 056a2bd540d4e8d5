// P-wave speed of the bonded-disk specimen: a short pressure pulse in the borehole, the arrival
// of the front (half of each annulus's peak radial velocity) along the radius, and the slope of
// radius against arrival time.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "support/fit.hpp"
#include "support/sim.hpp"

using namespace rb;
using rb::test::Stepper;

namespace {

double measured_wave_speed(int seed) {
  nlohmann::json dem = {
      {"specimen", rb::test::disc_specimen(0.1, 0.00525, seed)},
      {"density_kg_per_m3", 2661},
      {"contact", rb::test::rock_contact(1e3)},  // elastic: no bond may fail
      {"loading",
       {{"borehole_pressure", {{"peak_pa", 5e7}, {"rise_time_s", 0.5e-6}, {"decay_time_s", 2e-6}}}}}};
  Stepper s(rb::test::dem_case(dem, 1.0));
  const double r0 = 0.008, dr = 0.002;
  const int bins = 16;  // 8 .. 40 mm
  std::vector<std::vector<double>> vr(bins);
  std::vector<double> times;
  const double t_end = 12e-6;  // before the reflection from the 50 mm edge returns to 40 mm
  while (s.t() < t_end) {
    s.step();
    times.push_back(s.t());
    const auto& d = s.sim().scene().disks;
    std::vector<double> sum(bins, 0.0);
    std::vector<int> cnt(bins, 0);
    for (std::size_t k = 0; k < d.size(); ++k) {
      const double r = std::hypot(d.x[k], d.y[k]);
      const int b = static_cast<int>((r - r0) / dr);
      if (r < r0 || b >= bins) continue;
      sum[b] += (d.vx[k] * d.x[k] + d.vy[k] * d.y[k]) / r;
      ++cnt[b];
    }
    for (int b = 0; b < bins; ++b) vr[b].push_back(cnt[b] ? sum[b] / cnt[b] : 0.0);
  }
  EXPECT_EQ(s.dem().tensile_cracks() + s.dem().shear_cracks(), 0u);
  // Arrival: first time the annulus's mean radial velocity reaches half its maximum.
  std::vector<double> rs, ts;
  for (int b = 0; b < bins; ++b) {
    double vmax = 0;
    for (double v : vr[b]) vmax = std::max(vmax, v);
    for (std::size_t k = 0; k < times.size(); ++k)
      if (vr[b][k] >= 0.5 * vmax) {
        rs.push_back(r0 + (b + 0.5) * dr);
        ts.push_back(times[k]);
        break;
      }
  }
  return rb::test::least_squares_slope(ts, rs);  // dr/dt
}

}  // namespace

TEST(DemWaveSpeed, PWaveSpeedAgainstTheSpecimensOwnModuli) {
  const double cp = measured_wave_speed(1);
  // The P-wave speed of a 2D medium from its in-plane moduli, sqrt(E/((1 - nu^2) rho_bulk)),
  // with this packing's static E = 47.3 GPa and nu = 0.155 (uniaxial tests, mean of 3 seeds,
  // bench/NOTES.md "Calibration") and its bulk density, solid fraction 0.79 x 2661 kg/m^3:
  // 4,800 m/s. The cylindrical front from the borehole arrives with a small lead at half peak,
  // so the band is 5 %. The paper's 3,947.8 m/s (Eqs. 3-5: its E = 40.1 GPa, nu = 0.12 and the
  // disks' density 2661) is printed for comparison; our packing is stiffer (E +18 %) and its
  // bulk density is 21 % below 2661.
  const double e = 47.3e9, nu = 0.155, rho_bulk = 0.79 * 2661.0;
  const double expected = std::sqrt(e / ((1 - nu * nu) * rho_bulk));
  const double paper = 3947.8;
  std::printf("P-wave speed: measured %.1f m/s; from the specimen's E, nu and bulk density %.1f "
              "m/s (%+.1f %%); the paper's %.1f m/s (%+.1f %%)\n",
              cp, expected, 100 * (cp / expected - 1), paper, 100 * (cp / paper - 1));
  RecordProperty("p_wave_speed_m_per_s", std::to_string(cp));
  EXPECT_NEAR(cp / expected, 1.0, 0.05);
}
