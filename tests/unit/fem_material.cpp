// Element laws: plane-strain Hooke's law and the von Mises radial return, against hand-derived
// values.
#include <gtest/gtest.h>

#include <cmath>

#include "modules/fem/material.hpp"

namespace rb::fem {
namespace {

const Material kCu = make_material(MaterialKind::kElastic, 8960.0, 119e9, 0.34);
const Material kCuY = make_material(MaterialKind::kJ2Plastic, 8960.0, 119e9, 0.34, 440e6);

TEST(FemMaterial, DerivedModuliOfCopper) {
  EXPECT_NEAR(kCu.shear_modulus_pa, 119e9 / 2.68, 1.0);
  EXPECT_NEAR(kCu.lame_lambda_pa, 119e9 * 0.34 / (1.34 * 0.32), 10.0);
  // c = sqrt((lambda + 2 mu) / rho) = 4521.3 m/s for E = 119 GPa, nu = 0.34, rho = 8960.
  EXPECT_NEAR(kCu.dilatational_speed_m_per_s(), 4521.3, 0.05);
}

TEST(FemMaterial, UniaxialStrainIsHooke) {
  Stress s;
  elastic_increment(kCu, {1e-4, 0.0, 0.0}, s);
  EXPECT_NEAR(s.xx, kCu.p_wave_modulus_pa * 1e-4, 1e-3);
  EXPECT_NEAR(s.yy, kCu.lame_lambda_pa * 1e-4, 1e-3);
  EXPECT_NEAR(s.zz, kCu.lame_lambda_pa * 1e-4, 1e-3);
  EXPECT_EQ(s.xy, 0.0);
  // Plane strain: sigma_zz = nu (sigma_xx + sigma_yy) for elastic states.
  EXPECT_NEAR(s.zz, 0.34 * (s.xx + s.yy), 1e-3);
}

TEST(FemMaterial, ElasticEnergyDensityIsHalfSigmaEpsilon) {
  Stress s;
  const StrainIncrement de{2e-4, -0.5e-4, 0.7e-4};
  elastic_increment(kCu, de, s);
  const double w = 0.5 * (s.xx * de.xx + s.yy * de.yy + 2.0 * s.xy * de.xy);
  EXPECT_NEAR(elastic_energy_density(kCu, s), w, 1e-9 * w);
}

TEST(FemMaterial, RadialReturnLandsOnTheYieldSurfaceAndKeepsPressure) {
  Stress s;
  const StrainIncrement de{5e-3, -1e-3, 2e-3};  // far beyond yield (yield strain ~ 3.7e-3)
  Stress trial;
  elastic_increment(kCuY, de, trial);
  const double dep = j2_increment(kCuY, de, s);
  EXPECT_NEAR(von_mises_pa(s), 440e6, 1e-6);
  EXPECT_NEAR(s.xx + s.yy + s.zz, trial.xx + trial.yy + trial.zz, 1e-3);
  EXPECT_NEAR(dep, (von_mises_pa(trial) - 440e6) / (3.0 * kCuY.shear_modulus_pa), 1e-15);
  // The plastic strain increment d_eps - C^-1 d_sigma, contracted with the final stress, is the
  // dissipation sigma_y * d_eps_p.
  const double mu = kCuY.shear_modulus_pa, lam = kCuY.lame_lambda_pa, E = 119e9, nu = 0.34;
  (void)lam;
  auto compliance = [&](const Stress& t, double& exx, double& eyy, double& ezz, double& exy) {
    exx = (t.xx - nu * (t.yy + t.zz)) / E;
    eyy = (t.yy - nu * (t.xx + t.zz)) / E;
    ezz = (t.zz - nu * (t.xx + t.yy)) / E;
    exy = t.xy / (2 * mu);
  };
  double exx, eyy, ezz, exy;
  compliance(s, exx, eyy, ezz, exy);
  const double pxx = de.xx - exx, pyy = de.yy - eyy, pzz = 0.0 - ezz, pxy = de.xy - exy;
  const double dissipation = s.xx * pxx + s.yy * pyy + s.zz * pzz + 2 * s.xy * pxy;
  EXPECT_NEAR(dissipation, 440e6 * dep, 1e-9 * 440e6 * dep);
}

TEST(FemMaterial, ElasticBelowYieldUnchangedByJ2) {
  Stress a, b;
  const StrainIncrement de{1e-4, 0.5e-4, -0.3e-4};
  elastic_increment(kCuY, de, a);
  EXPECT_EQ(j2_increment(kCuY, de, b), 0.0);
  EXPECT_EQ(a.xx, b.xx);
  EXPECT_EQ(a.xy, b.xy);
  EXPECT_EQ(a.zz, b.zz);
}

// Pure shear in small increments: the shear stress rises with 2 mu and saturates at the von Mises
// shear yield k = sigma_y / sqrt(3).
TEST(FemMaterial, PureShearSaturatesAtSigmaYOverSqrt3) {
  Stress s;
  double eps_p = 0.0;
  for (int k = 0; k < 1000; ++k) eps_p += j2_increment(kCuY, {0.0, 0.0, 1e-5}, s);
  EXPECT_NEAR(s.xy, 440e6 / std::sqrt(3.0), 1e-3);
  EXPECT_NEAR(s.xx, 0.0, 1e-6);
  // Total shear strain 2 * 1e-2; elastic part k / mu; the rest is plastic:
  // eps_p = (gamma - k / mu) / sqrt(3).
  const double k_shear = 440e6 / std::sqrt(3.0);
  EXPECT_NEAR(eps_p, (2e-2 - k_shear / kCuY.shear_modulus_pa) / std::sqrt(3.0), 1e-9);
}

TEST(FemMaterial, RejectsBadParameters) {
  EXPECT_THROW(make_material(MaterialKind::kElastic, 8960, 119e9, 0.5), std::invalid_argument);
  EXPECT_THROW(make_material(MaterialKind::kElastic, -1, 119e9, 0.3), std::invalid_argument);
  EXPECT_THROW(make_material(MaterialKind::kJ2Plastic, 8960, 119e9, 0.3, 0.0),
               std::invalid_argument);
}

}  // namespace
}  // namespace rb::fem
