// The numerical laboratory on small specimens (configs/calib-ucs-small.json, 20 x 40 mm, and
// configs/calib-brazil-small.json, 20 mm), with the paper's 1x micro-parameters.
//
// Where the bands come from: the same cases on packing seeds 1..8 measured E = 46.3 +- 1.1 GPa,
// nu = 0.153 +- 0.014, UCS = 24.8 +- 3.6 MPa, sigma_t = 4.8 +- 1.0 MPa (mean +- standard
// deviation); the bands are the mean +- 3 sd of that seed-to-seed scatter. E also has a bound
// from mechanics: no network can be stiffer than its affine (Voigt) estimate from the bonded
// contacts, computed here from the specimen itself. The Brazilian split must lie along the
// loaded diameter: a band of +-0.1 D around it holds 25 % of the disc, so uniform damage would
// put 25 % of the broken bonds there; the eight seeds put 54..83 % there.
#include <gtest/gtest.h>
#include <spdlog/spdlog.h>

#include <cmath>
#include <numbers>

#include "support/cli.hpp"
#include "support/sim.hpp"

using namespace rb;

namespace {

nlohmann::json run_case(const std::string& rel, const std::vector<std::string>& sets,
                        const std::string& name, double* voigt_e = nullptr,
                        double* voigt_nu = nullptr) {
  auto reader = CaseReader::from_file(rb::test::source_path(rel), sets);
  Simulation sim(reader, module_registry());
  if (voigt_e) {
    // Affine (Voigt) estimate of the bonded network: with strains e = (e_xx, e_yy, g_xy) each
    // bond stretches by l a_n.e and shears by l a_t.e, a_n = (nx^2, ny^2, nx ny),
    // a_t = (-nx ny, nx ny, (nx^2 - ny^2)/2), so C = (1/A) sum l^2 (kn a_n a_n' + ks a_t a_t').
    // Its uniaxial modulus 1/S_yy (S = C^-1) bounds the network's from above, up to the end
    // restraint of the platens, which the height of two widths keeps small.
    const auto& d = sim.scene().disks;
    const auto& c = sim.scene().contacts;
    auto& dem = dynamic_cast<dem::DemModule&>(*sim.modules().at(0));
    const auto& m = dem.materials()[0];
    double C[3][3] = {};
    for (std::size_t k = 0; k < c.size(); ++k) {
      if (!(c.flags[k] & kBonded)) continue;
      const double lx = d.x[c.j[k]] - d.x[c.i[k]], ly = d.y[c.j[k]] - d.y[c.i[k]];
      const double l2 = lx * lx + ly * ly, nx = lx / std::sqrt(l2), ny = ly / std::sqrt(l2);
      const double an[3] = {nx * nx, ny * ny, nx * ny};
      const double at[3] = {-nx * ny, nx * ny, 0.5 * (nx * nx - ny * ny)};
      for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j)
          C[i][j] += l2 * (m.kn_pa * an[i] * an[j] + m.ks_pa * at[i] * at[j]);
    }
    const double area = dem.lab_test()->initial_height_m() * dem.lab_test()->initial_width_m();
    for (auto& row : C)
      for (double& v : row) v /= area;
    // S_yy and S_xy of the inverse by cofactors.
    const double det = C[0][0] * (C[1][1] * C[2][2] - C[1][2] * C[2][1]) -
                       C[0][1] * (C[1][0] * C[2][2] - C[1][2] * C[2][0]) +
                       C[0][2] * (C[1][0] * C[2][1] - C[1][1] * C[2][0]);
    const double s_yy = (C[0][0] * C[2][2] - C[0][2] * C[2][0]) / det;
    const double s_xy = -(C[1][0] * C[2][2] - C[1][2] * C[2][0]) / det;
    *voigt_e = 1.0 / s_yy;
    *voigt_nu = -s_xy / s_yy;
  }
  return sim.run(rb::test::scratch(name), 2);
}

const nlohmann::json& lab_of(const nlohmann::json& summary) {
  return summary["modules"]["dem"]["lab_test"];
}

}  // namespace

TEST(CalibUniaxial, SmallSpecimenPropertiesInsideTheSeedBands) {
  spdlog::set_level(spdlog::level::warn);
  double e_voigt = 0, nu_voigt = 0;
  const auto s =
      run_case("configs/calib-ucs-small.json", {}, "calib-ucs-small", &e_voigt, &nu_voigt);
  const auto& lab = lab_of(s);
  const double e = lab["youngs_modulus_pa"], nu = lab["poissons_ratio"], ucs = lab["ucs_pa"];
  std::printf(
      "uniaxial (small): E50 = %.2f GPa (affine bound %.2f), nu50 = %.4f (affine %.4f), "
      "UCS = %.2f MPa, %d steps, energy balance %.2e\n",
      e * 1e-9, e_voigt * 1e-9, nu, nu_voigt, ucs * 1e-6, s["steps"].get<int>(),
      s["modules"]["dem"]["energy_balance_error"].get<double>());
  ASSERT_TRUE(s.contains("stop_reason")) << "the test must stop by itself past the peak";
  EXPECT_EQ(s["status"], "completed");
  EXPECT_TRUE(lab["peak_passed"].get<bool>());
  EXPECT_LT(e, e_voigt);
  EXPECT_GT(e, 42.9e9);
  EXPECT_LT(e, 49.7e9);
  EXPECT_GT(nu, 0.111);
  EXPECT_LT(nu, 0.195);
  EXPECT_GT(ucs, 13.9e6);
  EXPECT_LT(ucs, 35.7e6);
  // Secant and tangent agree before the peak (no seating toe: the platens are seated).
  EXPECT_NEAR(lab["tangent_youngs_modulus_pa"].get<double>() / e, 1.0, 0.02);
  EXPECT_GT(lab["cracks_at_peak"].get<double>(), 0.0);
  // The platens' work is in the energy balance (without it the error would be ~ -1).
  EXPECT_LT(std::abs(s["modules"]["dem"]["energy_balance_error"].get<double>()), 0.01);
}

TEST(CalibBrazilian, SmallDiscSplitsAlongTheLoadedDiameterInsideTheSeedBand) {
  spdlog::set_level(spdlog::level::warn);
  const auto s = run_case("configs/calib-brazil-small.json", {}, "calib-brazil-small");
  const auto& lab = lab_of(s);
  const double st = lab["tensile_strength_pa"];
  const double d = lab["diameter_m"], f = lab["peak_force_n_per_m"];
  std::printf("Brazilian (small): sigma_t = %.3f MPa, %.0f %% of %d broken bonds within 0.1 D\n",
              st * 1e-6, 100 * lab["central_band_fraction"].get<double>(),
              lab["broken_bonds"].get<int>());
  ASSERT_TRUE(lab["peak_passed"].get<bool>());
  EXPECT_NEAR(st, 2 * f / (std::numbers::pi * d * 1.0), 1e-9 * st);
  EXPECT_GT(st, 1.7e6);
  EXPECT_LT(st, 7.9e6);
  EXPECT_GT(lab["central_band_fraction"].get<double>(), 0.45);
}

TEST(CalibUniaxial, HalvingTheLoadingRateChangesThePeakByLessThanTwoPercent) {
  spdlog::set_level(spdlog::level::warn);
  const auto fast = run_case("configs/calib-ucs-small.json", {}, "calib-rate-fast");
  const auto slow = run_case("configs/calib-ucs-small.json",
                             {"modules.dem.lab_test.strain_rate_per_s=0.5"}, "calib-rate-slow");
  const double a = lab_of(fast)["ucs_pa"], b = lab_of(slow)["ucs_pa"];
  const double ea = lab_of(fast)["youngs_modulus_pa"], eb = lab_of(slow)["youngs_modulus_pa"];
  std::printf("UCS at 1/s %.3f MPa, at 0.5/s %.3f MPa (%+.2f %%); E %+.2f %%\n", a * 1e-6, b * 1e-6,
              100 * (b / a - 1), 100 * (eb / ea - 1));
  EXPECT_LT(std::abs(b / a - 1), 0.02);
  EXPECT_LT(std::abs(eb / ea - 1), 0.01);
}
