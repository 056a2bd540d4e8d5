// The calibration loop (apps/drivers/calibrate.hpp) on the small laboratory cases: targets made
// by the model itself at known micro-parameters must be met within 3 % from the paper's 1x
// start, in a few iterations, and the material block it writes must be usable by a case.
#include <gtest/gtest.h>
#include <spdlog/spdlog.h>

#include <cmath>

#include "apps/drivers/calibrate.hpp"
#include "support/cli.hpp"
#include "support/sim.hpp"

using namespace rb;
using namespace rb::dem;

TEST(CalibCalibrate, ConvergesOnTargetsMadeAtKnownMicroParameters) {
  spdlog::set_level(spdlog::level::warn);
  CalibrationRequest req;
  req.uniaxial_case =
      CaseReader::from_file(rb::test::source_path("configs/calib-ucs-small.json"), {}).json();
  req.brazilian_case =
      CaseReader::from_file(rb::test::source_path("configs/calib-brazil-small.json"), {}).json();
  req.start = {6.2e10, 3.54e10, 10.5e3, 105e3, 0.5};  // the paper's 1x values
  req.tolerance = 0.03;
  req.max_iterations = 8;
  // The hidden answer: stiffer in shear relative to normal, softer, stronger than the start.
  const ContactMaterial hidden{4.5e10, 0.40 * 4.5e10, 16e3, 160e3, 0.5};
  const auto dir = rb::test::scratch("calib-loop");
  const CalibrationMeasure t = measure_material(
      req, hidden, module_registry(), dir / "hidden-uniaxial", dir / "hidden-brazilian", 2);
  req.targets = {t.youngs_modulus_pa, t.poissons_ratio, t.tensile_strength_pa, 0.0};
  std::printf("targets: E %.2f GPa, nu %.4f, sigma_t %.3f MPa\n", t.youngs_modulus_pa * 1e-9,
              t.poissons_ratio, t.tensile_strength_pa * 1e-6);
  const CalibrationResult r = calibrate(req, module_registry(), dir, 2, [](const auto& it) {
    std::printf(
        "  kn %.4g ks/kn %.4f nb %.4g -> E %.2f GPa nu %.4f sigma_t %.3f MPa (miss %.1f %%)\n",
        it.material.kn_pa, it.material.ks_pa / it.material.kn_pa, it.material.nb_n_per_m,
        it.measured.youngs_modulus_pa * 1e-9, it.measured.poissons_ratio,
        it.measured.tensile_strength_pa * 1e-6, 100 * it.worst_error);
  });
  ASSERT_TRUE(r.converged);
  EXPECT_LE(r.history.size(), 6u);
  EXPECT_EQ(r.simulations, 2 * static_cast<int>(r.history.size()));
  EXPECT_LE(worst_error(req.targets, r.measured), 0.03);
  // nu is set by ks/kn alone: the ratio found must be near the hidden one (nu moves by ~0.02
  // per 10 % of ks/kn here, so 3 % on nu allows ~10 % on the ratio).
  EXPECT_NEAR(r.material.ks_pa / r.material.kn_pa / 0.40, 1.0, 0.15);
  EXPECT_NEAR(r.material.kn_pa / hidden.kn_pa, 1.0, 0.15);
  EXPECT_NEAR(r.material.nb_n_per_m / hidden.nb_n_per_m, 1.0, 0.15);

  // The material block: a case that includes it runs with these micro-parameters.
  ASSERT_TRUE(std::filesystem::exists(dir / "material.json"));
  ASSERT_TRUE(std::filesystem::exists(dir / "calibration.json"));
  const auto rec = rb::test::read_json(dir / "calibration.json");
  EXPECT_EQ(rec["converged"], true);
  EXPECT_EQ(rec["iterations"].get<std::size_t>(), r.history.size());
  nlohmann::json doc = req.uniaxial_case;
  doc["modules"]["dem"]["contact"] = {{"include", (dir / "material.json").string()}};
  rb::test::write_file(dir / "uses-material.json", doc.dump(2));
  const auto check = rb::test::run_cli("check " + (dir / "uses-material.json").string());
  ASSERT_EQ(check.exit_code, 0) << check.output;
  const auto resolved = nlohmann::json::parse(check.output.substr(check.output.find('{')));
  EXPECT_EQ(resolved["case"]["modules"]["dem"]["contact"]["kn_pa"].get<double>(), r.material.kn_pa);
  EXPECT_EQ(resolved["case"]["modules"]["dem"]["contact"]["ks_pa"].get<double>(), r.material.ks_pa);
}
