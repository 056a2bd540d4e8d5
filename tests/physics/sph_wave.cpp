// A linear sound wave set up through the case's profile keys: a periodic strip of gas at rest
// (gamma = 5/3, rho0 = 1, p0 = 0.6, so c = 1) carrying the right-moving wave
// rho = rho0 (1 + e sin kx), p = p0 (1 + gamma e sin kx), v_x = c e sin kx with e = 1e-3 and
// one wavelength across the strip. After a quarter period the phase of v_x has advanced by
// k c t: the measured phase speed must be c, to the scheme's dispersion error, and converge
// with resolution; the amplitude must survive (the viscosity switch keeps dissipation low).
#include <gtest/gtest.h>
#include <hdf5.h>

#include <cmath>
#include <numbers>

#include "support/cli.hpp"
#include "support/h5.hpp"

using namespace rb::test;

namespace {

struct Wave {
  double speed = 0.0, amplitude_ratio = 0.0;
};

Wave run_wave(int per_wavelength) {
  constexpr double kEps = 1e-3, kGamma = 5.0 / 3.0, kP0 = 0.6, kPi = std::numbers::pi;
  const double c = std::sqrt(kGamma * kP0), dx = 1.0 / per_wavelength;
  const double height = 8 * dx * std::sqrt(3.0) / 2.0;  // 8 hexagonal rows tile the strip
  nlohmann::json at = nlohmann::json::array(), rho = at, p = at, v = at;
  for (int k = 0; k <= 64; ++k) {
    const double s = k / 64.0, w = std::sin(2 * kPi * s);
    at.push_back(s);
    rho.push_back(1.0 + kEps * w);
    p.push_back(kP0 * (1.0 + kGamma * kEps * w));
    v.push_back(c * kEps * w);
  }
  const nlohmann::json cfg = {
      {"modules",
       {{"sph",
         {{"materials", {{"gas", {{"eos", "ideal_gas"}, {"gamma", kGamma}}}}},
          {"setup",
           {{"kind", "rectangle"},
            {"min_m", {0.0, 0.0}},
            {"max_m", {1.0, height}},
            {"particles_x", per_wavelength},
            {"density_kg_per_m3", 1.0},
            {"pressure_pa", kP0},
            {"profile",
             {{"along", "x"},
              {"at_m", at},
              {"density_kg_per_m3", rho},
              {"pressure_pa", p},
              {"velocity_m_per_s", v}}}}},
          {"boundaries",
           {{"x", {{"kind", "periodic"}, {"range_m", {0.0, 1.0}}}},
            {"y", {{"kind", "periodic"}, {"range_m", {0.0, height}}}}}}}}}},
      {"time", {{"end_s", 0.25}, {"dt_s", "auto"}}},
      {"output", {{"series_interval_s", 0.05}, {"frame_interval_s", 0.25}}}};
  const auto dir = scratch("sph_wave_" + std::to_string(per_wavelength));
  const auto r = run_case_json(cfg, dir);
  EXPECT_EQ(r.exit_code, 0) << r.output;
  hid_t f = H5Fopen((dir / "out" / "result.h5").c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  EXPECT_GE(f, 0);
  if (f < 0) return {};
  const auto t = read_all(f, "/frames/gas/time_s");
  const auto x = read_2d(f, "/frames/gas/x_m"), vx = read_2d(f, "/frames/gas/vx_m_per_s");
  const auto rho_sph = read_2d(f, "/frames/gas/density_kg_per_m3");
  H5Fclose(f);
  EXPECT_EQ(t.size(), 2u);
  if (t.size() != 2) return {};
  const std::size_t n = x.size() / 2;
  // Fourier coefficients of v_x: v ~ A sin(kx - phi), so a = A cos(phi) / 2, b = -A sin(phi) / 2.
  auto mode = [&](const std::vector<double>& q, std::size_t frame, double& amp, double& phase) {
    double a = 0.0, b = 0.0;
    for (std::size_t i = frame * n; i < (frame + 1) * n; ++i) {
      a += q[i] * std::sin(2 * kPi * x[i]);
      b += q[i] * std::cos(2 * kPi * x[i]);
    }
    amp = 2.0 * std::hypot(a, b) / static_cast<double>(n);
    phase = std::atan2(-b, a);
  };
  double a0, p0, a1, p1, ad, pd;
  mode(vx, 0, a0, p0);
  mode(vx, 1, a1, p1);
  EXPECT_NEAR(a0, c * kEps, 2e-3 * c * kEps);
  EXPECT_NEAR(p0, 0.0, 1e-6);
  // The density profile arrives through the particle masses: the summation density carries
  // the wave's e sin kx (less the kernel's smoothing of a sine, under 1 % here).
  mode(rho_sph, 0, ad, pd);
  EXPECT_NEAR(ad, kEps, 0.03 * kEps);
  EXPECT_NEAR(pd, 0.0, 1e-2);
  return {(p1 - p0) / (2 * kPi * t[1]) / c, a1 / a0};
}

}  // namespace

TEST(SphSoundWave, TravelsAtTheSoundSpeedAndConverges) {
  // Measured: phase speed / c - 1 = 0.61 % at 32 particles per wavelength, 0.19 % at 64
  // (0.065 % at 128); amplitude 0.9995 of its start at 64.
  const Wave coarse = run_wave(32), fine = run_wave(64);
  EXPECT_NEAR(fine.speed, 1.0, 0.005);
  EXPECT_NEAR(coarse.speed, 1.0, 0.015);
  EXPECT_LT(std::abs(fine.speed - 1.0), 0.5 * std::abs(coarse.speed - 1.0));
  EXPECT_GT(fine.amplitude_ratio, 0.99);
  EXPECT_LT(fine.amplitude_ratio, 1.005);
}

// A radial profile on the paper's charge: the homologous velocity v_r = a r (a = 1e6 1/s, 825 m/s
// at the rim) carries E_kin = pi rho a^2 R^4 / 4 per metre (the integral of rho (a r)^2 / 2 over
// the disc), and a density profile rho(r) moves the mass outward as the masses say. The first
// series row is the set-up. Measured: E_kin -0.13 %, mass -0.03 % (the rings' discretisation).
TEST(SphProfiles, RadialProfilesOfADiscGiveTheirIntegrals) {
  constexpr double kRho = 1320.0, kR = 0.825e-3, kA = 1e6, kPi = std::numbers::pi;
  const auto dir = scratch("sph_profile_disc");
  const std::string base = "run " + source_path("configs/sph-petn-vacuum.json") +
                           " --set time.end_s=2e-9 --log warn --out ";
  // v_r = a r, sampled at the rim and the centre (linear, so two points are exact).
  const auto r1 =
      run_cli(base + (dir / "v").string() +
              " --set 'modules.sph.setup.profile={\"along\": \"r\", \"at_m\": [0, 0.825e-3], "
              "\"velocity_m_per_s\": [0, 825]}'");
  ASSERT_EQ(r1.exit_code, 0) << r1.output;
  // rho(r) = rho0 (1 + r / R): mass pi rho0 R^2 (1 + 2/3).
  const auto r2 =
      run_cli(base + (dir / "rho").string() +
              " --set 'modules.sph.setup.profile={\"along\": \"r\", \"at_m\": [0, 0.825e-3], "
              "\"density_kg_per_m3\": [1320, 2640]}'");
  ASSERT_EQ(r2.exit_code, 0) << r2.output;
  auto first = [&](const char* run, const char* series) {
    hid_t f = H5Fopen((dir / run / "result.h5").c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
    EXPECT_GE(f, 0);
    const auto v = read_all(f, series);
    H5Fclose(f);
    return v.empty() ? -1.0 : v.front();
  };
  const double ek = first("v", "/series/sph.kinetic_energy_j");
  EXPECT_NEAR(ek, kPi * kRho * kA * kA * std::pow(kR, 4) / 4.0, 0.01 * ek);
  const double mass = first("rho", "/series/sph.mass_kg");
  EXPECT_NEAR(mass, kPi * kRho * kR * kR * (5.0 / 3.0), 0.01 * mass);
}
