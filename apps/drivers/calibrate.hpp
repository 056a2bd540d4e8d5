#pragma once
// Automatic calibration of the rock's micro-parameters (kn, ks, nb, sb) against target macro
// properties (E, nu, sigma_t and optionally the UCS), by repeated numerical uniaxial and
// Brazilian tests (lab_test.hpp).
//
// The update uses the exact scaling of a quasi-static bonded-disk specimen: multiplying kn and
// ks by k multiplies E by k and leaves nu unchanged; multiplying nb and sb by s multiplies both
// strengths by s (linear springs, force thresholds and Coulomb friction are all homogeneous).
// So nu and UCS/sigma_t depend only on the ratios rho = ks/kn and beta = sb/nb, while
// E/kn = g(rho, beta) and sigma_t/nb = s(rho, beta). Each iteration measures all four, takes a
// Newton step on (ln rho, ln beta) for nu (and ln UCS/sigma_t) with a Jacobian refined by
// Broyden updates from the runs so far, predicts g and s at the new ratios with the same
// Jacobian, and sets kn = E*/g, nb = sigma_t*/s. Without a UCS target beta is kept.
#include <filesystem>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "engine/module.hpp"
#include "modules/dem/contact_law.hpp"

namespace rb::dem {

/// Exit code of `rockblast calibrate` when the targets were not met within max_iterations.
inline constexpr int kExitNotConverged = 5;

struct CalibrationTargets {
  double youngs_modulus_pa = 0.0;
  double poissons_ratio = 0.0;
  double tensile_strength_pa = 0.0;
  double ucs_pa = 0.0;  // 0: not a target
};

struct CalibrationRequest {
  nlohmann::json uniaxial_case, brazilian_case;  // complete cases with a lab_test each
  CalibrationTargets targets;
  double tolerance = 0.03;  // relative, on every target
  int max_iterations = 8;
  ContactMaterial start;
};

/// What one pair of tests measured.
struct CalibrationMeasure {
  double youngs_modulus_pa = 0, poissons_ratio = 0, tensile_strength_pa = 0, ucs_pa = 0;
};

struct CalibrationIteration {
  ContactMaterial material;
  CalibrationMeasure measured;
  double worst_error = 0.0;  // largest relative miss over the targets
  double wall_s = 0.0;
};

struct CalibrationResult {
  bool converged = false;
  ContactMaterial material;  // the last (on success: the accepted) micro-parameters
  CalibrationMeasure measured;
  std::vector<CalibrationIteration> history;
  int simulations = 0;
};

/// Reads TARGETS.json (see CALIBRATION.md): targets, tolerance, max_iterations,
/// uniaxial_case and brazilian_case (paths relative to the file), optional start (a contact
/// block). Throws InputError naming the key.
CalibrationRequest read_calibration_request(const std::filesystem::path& file);

/// Runs the loop; each test run writes into out_dir/runs/NN-uniaxial and NN-brazilian.
/// `progress` is called after every iteration.
CalibrationResult calibrate(const CalibrationRequest& request, const ModuleRegistry& registry,
                            const std::filesystem::path& out_dir, int threads,
                            const std::function<void(const CalibrationIteration&)>& progress = {});

/// The uniaxial and Brazilian tests of one material; figures from their summaries.
CalibrationMeasure measure_material(const CalibrationRequest& request, const ContactMaterial& m,
                                    const ModuleRegistry& registry,
                                    const std::filesystem::path& dir_uniaxial,
                                    const std::filesystem::path& dir_brazilian, int threads);

/// A contact block of a case (modules.dem.contact) holding m.
nlohmann::json material_json(const ContactMaterial& m);

/// Largest relative miss of `m` over the targets that are set.
double worst_error(const CalibrationTargets& t, const CalibrationMeasure& m);

}  // namespace rb::dem
