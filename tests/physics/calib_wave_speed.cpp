// The P-wave speed of the bonded-disk rock against the one its measured static moduli give.
//
// Both are measured on the same uniaxial specimen (calib-ucs, 50 x 100 mm, bonds made
// unbreakable so that it stays linear): E and nu as the tangents over 10..50 % of the load of
// the uniaxial test, and the speed of a compression front driven up its axis by a wall (below).
//
// Which formula and which density: a disk model is a 2D medium, and E, nu are measured in its
// plane under uniaxial stress, so the P-wave modulus is that of a 2D isotropic solid,
// lambda + 2 mu = E/(1 - nu^2) (the 3D expression E(1-nu)/((1+nu)(1-2nu)) of the paper's
// Eqs. 3-5 needs the 3D E and nu; it would be 1.8 % high here). The stress of the test is the
// force over the gross section, pores included, so the inertia that goes with it is the bulk
// density, solid fraction x 2661 kg/m^3 (the specimen's own, 0.79), not the disks' 2661, which
// would give a speed 11 % too low.
//
// Measured on seeds 1, 2, 3: -0.11 %, -0.15 %, -0.20 % (picking the front at 1/4 or 3/4 of the
// wall speed instead of 1/2 moves it by +1 % / -2..-4 %: the front's shape). A short pulse
// (as in dem_wave_speed.cpp) reads 2.5-3.6 % faster at its half peak: at a wavelength of four
// disk diameters the lattice is dispersive and the pulse's leading edge runs ahead.
#include <gtest/gtest.h>
#include <spdlog/spdlog.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "support/fit.hpp"
#include "support/cli.hpp"
#include "support/sim.hpp"

using namespace rb;
using rb::test::Stepper;

namespace {

constexpr double kRho = 2661.0;

struct Wave {
  double speed_m_per_s = 0, solid_fraction = 0;
};

// A compression front up the axis of the uniaxial specimen: a seated wall under it starts to
// move up, its speed rising linearly to v = 0.5 m/s over ramp_s = 2 us, so the front is spread
// over ~10 mm (12 disk diameters) and the lattice's dispersion does not shape it. Behind the
// front the central strip |x| < 12 mm moves at v until the release from the free sides
// arrives; the arrival at each height is the time its mean vertical velocity reaches v/2
// (front time + ramp_s/2), and the speed the slope of height against arrival.
Wave measured_wave(int seed, double level = 0.5) {
  auto doc = CaseReader::from_file(
                 rb::test::source_path("configs/calib-ucs.json"),
                 {"modules.dem.specimen.seed=" + std::to_string(seed),
                  "modules.dem.contact.strength_factor=1000", "modules.dem.local_damping=0",
                  "time.end_s=1", "output.frame_interval_s=0"})
                 .json();
  const double v = 0.5, ramp_s = 2e-6;
  doc["modules"]["dem"].erase("lab_test");
  doc["modules"]["dem"]["walls"] = {{{"name", "pusher"},
                                     {"from_m", {-0.05, -0.06}},
                                     {"to_m", {0.05, -0.06}},
                                     {"velocity_m_per_s", {0.0, v}},
                                     {"ramp_time_s", ramp_s},
                                     {"snap_to_specimen", true},
                                     {"seat", true}}};
  CaseReader reader(doc);
  Simulation sim(reader, module_registry());
  auto& dem = dynamic_cast<dem::DemModule&>(*sim.modules().at(0));
  const auto& d = sim.scene().disks;
  const double y0 = -0.040, dy = 0.004, strip = 0.012;
  const int bins = 16;  // heights -40 .. +24 mm
  Wave w;
  w.solid_fraction = dem.packing_stats().solid_fraction;
  std::vector<std::vector<double>> vy(bins);
  std::vector<double> times;
  const double dt = sim.time().dt_s;
  for (std::int64_t step = 0; step * dt < 18e-6; ++step) {
    sim.advance(step);
    times.push_back((step + 1) * dt);
    std::vector<double> sum(bins, 0.0);
    std::vector<int> cnt(bins, 0);
    for (std::size_t k = 0; k < d.size(); ++k) {
      if (std::abs(d.x[k]) > strip) continue;
      const int b = static_cast<int>(std::floor((d.y[k] - y0) / dy));
      if (b < 0 || b >= bins) continue;
      sum[b] += d.vy[k];
      ++cnt[b];
    }
    for (int b = 0; b < bins; ++b) vy[b].push_back(cnt[b] ? sum[b] / cnt[b] : 0.0);
  }
  EXPECT_EQ(dem.tensile_cracks() + dem.shear_cracks(), 0u);
  std::vector<double> hs, ts;
  for (int b = 0; b < bins; ++b)
    for (std::size_t k = 0; k < times.size(); ++k)
      if (vy[b][k] >= level * v) {
        hs.push_back(y0 + (b + 0.5) * dy);
        ts.push_back(times[k]);
        break;
      }
  EXPECT_EQ(hs.size(), static_cast<std::size_t>(bins)) << "the front must reach every height";
  w.speed_m_per_s = rb::test::least_squares_slope(ts, hs);
  return w;
}

// Tangent E and nu of the elastic uniaxial test on the paper-size specimen.
std::pair<double, double> static_moduli(int seed) {
  auto reader = CaseReader::from_file(
      rb::test::source_path("configs/calib-ucs.json"),
      {"modules.dem.specimen.seed=" + std::to_string(seed),
       "modules.dem.contact.strength_factor=1000", "time.end_s=3e-4", "output.frame_interval_s=0"});
  Simulation sim(reader, module_registry());
  const auto summary = sim.run(rb::test::scratch("calib-wave-ucs-" + std::to_string(seed)), 2);
  const auto& lab = summary["modules"]["dem"]["lab_test"];
  EXPECT_EQ(summary["modules"]["dem"]["tensile_cracks"].get<int>(), 0);
  return {lab["tangent_youngs_modulus_pa"].get<double>(),
          lab["tangent_poissons_ratio"].get<double>()};
}

}  // namespace

TEST(CalibWaveSpeed, PWaveSpeedMatchesTheMeasuredStaticModuliWithinThreePercent) {
  spdlog::set_level(spdlog::level::warn);
  const int seed = 1;
  const auto [e, nu] = static_moduli(seed);
  const Wave w = measured_wave(seed);
  const double rho_bulk = w.solid_fraction * kRho;
  const double m2d = e / (1 - nu * nu);
  const double m3d = e * (1 - nu) / ((1 + nu) * (1 - 2 * nu));
  const double c2d = std::sqrt(m2d / rho_bulk);
  std::printf(
      "static: E = %.2f GPa, nu = %.4f; specimen solid fraction %.4f (bulk density %.0f "
      "kg/m^3)\n",
      e * 1e-9, nu, w.solid_fraction, rho_bulk);
  std::printf(
      "P-wave: measured %.0f m/s; sqrt(E/((1-nu^2) rho_bulk)) = %.0f m/s (%+.2f %%); with "
      "the 3D formula %.0f m/s; with the disk density %.0f m/s\n",
      w.speed_m_per_s, c2d, 100 * (w.speed_m_per_s / c2d - 1), std::sqrt(m3d / rho_bulk),
      std::sqrt(m2d / kRho));
  RecordProperty("p_wave_speed_m_per_s", std::to_string(w.speed_m_per_s));
  RecordProperty("predicted_m_per_s", std::to_string(c2d));
  EXPECT_NEAR(w.speed_m_per_s / c2d, 1.0, 0.03);
}
