#include "apps/drivers/calibrate.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "engine/case.hpp"
#include "engine/errors.hpp"
#include "engine/simulation.hpp"

namespace rb::dem {
namespace {

std::string fmt(double v, int precision = 4) {
  std::ostringstream os;
  os.precision(precision);
  os << v;
  return os.str();
}

std::string two_digits(int k) {
  char buf[16];
  std::snprintf(buf, sizeof buf, "%02d", k);
  return buf;
}

ContactMaterial material_from_json(const nlohmann::json& c, const std::string& where) {
  auto get = [&](const char* key) {
    if (!c.is_object() || !c.contains(key) || !c[key].is_number())
      throw InputError(where + "." + key +
                       ": missing; the calibration starts from a complete "
                       "contact block (kn_pa, ks_pa, normal_bond_n_per_m, "
                       "shear_bond_n_per_m, friction)");
    return c[key].get<double>();
  };
  ContactMaterial m;
  const double factor = c.contains("strength_factor") ? c["strength_factor"].get<double>() : 1.0;
  m.kn_pa = get("kn_pa");
  m.ks_pa = get("ks_pa");
  m.nb_n_per_m = get("normal_bond_n_per_m") * factor;
  m.sb_n_per_m = get("shear_bond_n_per_m") * factor;
  m.friction = get("friction");
  return m;
}

nlohmann::json measure_json(const CalibrationMeasure& m) {
  return {{"youngs_modulus_pa", m.youngs_modulus_pa},
          {"poissons_ratio", m.poissons_ratio},
          {"tensile_strength_pa", m.tensile_strength_pa},
          {"ucs_pa", m.ucs_pa}};
}

nlohmann::json run_lab_case(nlohmann::json doc, const ContactMaterial& m,
                            const ModuleRegistry& registry, const std::filesystem::path& dir,
                            int threads, const char* what) {
  doc["modules"]["dem"]["contact"] = material_json(m);
  CaseReader reader(std::move(doc));
  Simulation sim(reader, registry);
  const nlohmann::json summary = sim.run(dir, threads);
  const auto& lab = summary["modules"]["dem"]["lab_test"];
  if (!lab.value("peak_passed", false))
    throw std::runtime_error(std::string("the ") + what + " test in " + dir.string() +
                             " did not pass its peak before time.end_s; raise time.end_s of "
                             "its case");
  return lab;
}

}  // namespace

nlohmann::json material_json(const ContactMaterial& m) {
  return {{"kn_pa", m.kn_pa},
          {"ks_pa", m.ks_pa},
          {"normal_bond_n_per_m", m.nb_n_per_m},
          {"shear_bond_n_per_m", m.sb_n_per_m},
          {"friction", m.friction}};
}

double worst_error(const CalibrationTargets& t, const CalibrationMeasure& m) {
  double w = std::max({std::abs(m.youngs_modulus_pa / t.youngs_modulus_pa - 1),
                       std::abs(m.poissons_ratio / t.poissons_ratio - 1),
                       std::abs(m.tensile_strength_pa / t.tensile_strength_pa - 1)});
  if (t.ucs_pa > 0) w = std::max(w, std::abs(m.ucs_pa / t.ucs_pa - 1));
  return w;
}

CalibrationRequest read_calibration_request(const std::filesystem::path& file) {
  CaseReader reader = CaseReader::from_file(file, {});
  CaseNode root = reader.root();
  CalibrationRequest req;
  {
    CaseNode t = root.object("targets");
    req.targets.youngs_modulus_pa = t.number("youngs_modulus_pa", positive());
    req.targets.poissons_ratio = t.number("poissons_ratio", {0.0, 0.5, true, true});
    req.targets.tensile_strength_pa = t.number("tensile_strength_pa", positive());
    req.targets.ucs_pa = t.number_or("ucs_pa", 0.0, positive());
  }
  req.tolerance = root.number_or("tolerance", 0.03, {0.0, 0.5, true, false});
  req.max_iterations = static_cast<int>(root.integer_or("max_iterations", 8, between(1, 50)));
  const auto dir = file.parent_path();
  auto load = [&](const char* key, const char* kind) {
    const auto path = dir / root.string(key);
    nlohmann::json doc = CaseReader::from_file(path, {}).json();
    const nlohmann::json* lab = nullptr;
    if (doc.contains("modules") && doc["modules"].contains("dem") &&
        doc["modules"]["dem"].contains("lab_test"))
      lab = &doc["modules"]["dem"]["lab_test"];
    if (!lab || lab->value("kind", "") != kind)
      root.fail(key, path.string() + " has no modules.dem.lab_test of kind \"" + kind +
                         "\"; name a " + kind + " test case (e.g. calib-ucs.json)");
    return doc;
  };
  req.uniaxial_case = load("uniaxial_case", "uniaxial");
  req.brazilian_case = load("brazilian_case", "brazilian");
  if (root.has("start")) {
    req.start = material_from_json(root.raw("start"), root.key_path("start"));
  } else {
    req.start = material_from_json(req.uniaxial_case["modules"]["dem"]["contact"],
                                   root.key_path("uniaxial_case") + " modules.dem.contact");
  }
  reader.check_all_read();
  return req;
}

CalibrationMeasure measure_material(const CalibrationRequest& req, const ContactMaterial& m,
                                    const ModuleRegistry& registry,
                                    const std::filesystem::path& dir_uniaxial,
                                    const std::filesystem::path& dir_brazilian, int threads) {
  CalibrationMeasure out;
  const auto ucs = run_lab_case(req.uniaxial_case, m, registry, dir_uniaxial, threads, "uniaxial");
  out.youngs_modulus_pa = ucs.at("youngs_modulus_pa").get<double>();
  out.poissons_ratio = ucs.at("poissons_ratio").get<double>();
  out.ucs_pa = ucs.at("ucs_pa").get<double>();
  const auto br =
      run_lab_case(req.brazilian_case, m, registry, dir_brazilian, threads, "Brazilian");
  out.tensile_strength_pa = br.at("tensile_strength_pa").get<double>();
  return out;
}

CalibrationResult calibrate(const CalibrationRequest& req, const ModuleRegistry& registry,
                            const std::filesystem::path& out_dir, int threads,
                            const std::function<void(const CalibrationIteration&)>& progress) {
  const CalibrationTargets& tg = req.targets;
  const bool with_ucs = tg.ucs_pa > 0;
  // Unknowns x = (ln rho, ln beta); responses F = (nu, ln UCS/sigma_t, ln E/kn, ln sigma_t/nb).
  double kn = req.start.kn_pa, nb = req.start.nb_n_per_m;
  std::array<double, 2> x{std::log(req.start.ks_pa / kn), std::log(req.start.sb_n_per_m / nb)};
  // First guesses of the slopes, from the regular triangular lattice (nu = (1 - rho)/(3 + rho)
  // gives d nu/d ln rho = -0.18 at rho = 0.57) and the trend of E with the shear springs; the
  // Broyden updates replace them with what the runs show.
  std::array<std::array<double, 2>, 4> J{{{-0.15, 0.0}, {0.0, 0.3}, {0.3, 0.0}, {0.0, 0.0}}};
  std::array<double, 2> prev_x{};
  std::array<double, 4> prev_f{};
  CalibrationResult result;
  std::filesystem::create_directories(out_dir / "runs");
  for (int it = 0; it < req.max_iterations; ++it) {
    ContactMaterial m = req.start;
    m.kn_pa = kn;
    m.ks_pa = kn * std::exp(x[0]);
    m.nb_n_per_m = nb;
    m.sb_n_per_m = nb * std::exp(x[1]);
    const auto t0 = std::chrono::steady_clock::now();
    const std::string tag = two_digits(it + 1);
    CalibrationIteration step;
    step.material = m;
    step.measured = measure_material(req, m, registry, out_dir / "runs" / (tag + "-uniaxial"),
                                     out_dir / "runs" / (tag + "-brazilian"), threads);
    step.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    step.worst_error = worst_error(tg, step.measured);
    result.history.push_back(step);
    result.simulations += 2;
    result.material = m;
    result.measured = step.measured;
    if (progress) progress(step);
    if (step.worst_error <= req.tolerance) {
      result.converged = true;
      break;
    }
    const CalibrationMeasure& me = step.measured;
    const std::array<double, 4> f{me.poissons_ratio, std::log(me.ucs_pa / me.tensile_strength_pa),
                                  std::log(me.youngs_modulus_pa / kn),
                                  std::log(me.tensile_strength_pa / nb)};
    if (it > 0) {
      // Broyden's rank-one update: J += (dF - J dx) dx^T / |dx|^2.
      const std::array<double, 2> dx{x[0] - prev_x[0], x[1] - prev_x[1]};
      const double dd = dx[0] * dx[0] + dx[1] * dx[1];
      if (dd > 1e-12)
        for (int r = 0; r < 4; ++r) {
          const double miss = (f[r] - prev_f[r]) - (J[r][0] * dx[0] + J[r][1] * dx[1]);
          for (int c = 0; c < 2; ++c) J[r][c] += miss * dx[c] / dd;
        }
    }
    // nu falls as ks/kn rises, UCS/sigma_t rises with sb/nb; a slope of the wrong sign (noise
    // of a small specimen) falls back to the first guess.
    if (!(J[0][0] < -0.01)) J[0][0] = -0.15;
    if (with_ucs && !(J[1][1] > 0.02)) J[1][1] = 0.3;
    std::array<double, 2> dx{0.0, 0.0};
    const double r0 = tg.poissons_ratio - me.poissons_ratio;
    if (with_ucs) {
      const double r1 = std::log(tg.ucs_pa / tg.tensile_strength_pa) - f[1];
      const double det = J[0][0] * J[1][1] - J[0][1] * J[1][0];
      if (std::abs(det) > 1e-6) {
        dx[0] = (r0 * J[1][1] - J[0][1] * r1) / det;
        dx[1] = (J[0][0] * r1 - J[1][0] * r0) / det;
      } else {
        dx[0] = r0 / J[0][0];
        dx[1] = r1 / J[1][1];
      }
    } else {
      dx[0] = r0 / J[0][0];
    }
    const double max_step = std::log(2.5);
    for (double& d : dx) d = std::clamp(d, -max_step, max_step);
    prev_x = x;
    prev_f = f;
    x[0] += dx[0];
    x[1] += dx[1];
    // E/kn and sigma_t/nb at the new ratios, predicted with the same Jacobian.
    const double g = f[2] + J[2][0] * dx[0] + J[2][1] * dx[1];
    const double s = f[3] + J[3][0] * dx[0] + J[3][1] * dx[1];
    kn = tg.youngs_modulus_pa / std::exp(g);
    nb = tg.tensile_strength_pa / std::exp(s);
  }

  // The material block a case includes (modules.dem.contact: {"include": ".../material.json"}),
  // and the record of the runs.
  nlohmann::json mat = material_json(result.material);
  const auto& me = result.measured;
  mat["comment"] = std::string(result.converged ? "Found" : "NOT converged: last tried") +
                   " by rockblast calibrate in " + std::to_string(result.history.size()) +
                   " iterations (" + std::to_string(result.simulations) +
                   " simulations): measured E = " + fmt(me.youngs_modulus_pa * 1e-9) +
                   " GPa, nu = " + fmt(me.poissons_ratio, 3) +
                   ", sigma_t = " + fmt(me.tensile_strength_pa * 1e-6) +
                   " MPa, UCS = " + fmt(me.ucs_pa * 1e-6) +
                   " MPa, against targets E = " + fmt(tg.youngs_modulus_pa * 1e-9) +
                   " GPa, nu = " + fmt(tg.poissons_ratio, 3) +
                   ", sigma_t = " + fmt(tg.tensile_strength_pa * 1e-6) + " MPa" +
                   (with_ucs ? ", UCS = " + fmt(tg.ucs_pa * 1e-6) + " MPa" : std::string()) +
                   " (tolerance " + fmt(100 * req.tolerance, 3) + " %).";
  std::ofstream(out_dir / "material.json") << mat.dump(2) << "\n";
  nlohmann::json rec;
  rec["converged"] = result.converged;
  rec["iterations"] = result.history.size();
  rec["simulations"] = result.simulations;
  rec["tolerance"] = req.tolerance;
  rec["targets"] = {{"youngs_modulus_pa", tg.youngs_modulus_pa},
                    {"poissons_ratio", tg.poissons_ratio},
                    {"tensile_strength_pa", tg.tensile_strength_pa}};
  if (with_ucs) rec["targets"]["ucs_pa"] = tg.ucs_pa;
  rec["material"] = material_json(result.material);
  rec["measured"] = measure_json(result.measured);
  for (std::size_t k = 0; k < result.history.size(); ++k) {
    const auto& h = result.history[k];
    rec["history"].push_back({{"iteration", k + 1},
                              {"material", material_json(h.material)},
                              {"measured", measure_json(h.measured)},
                              {"worst_relative_error", h.worst_error},
                              {"wall_s", h.wall_s}});
  }
  std::ofstream(out_dir / "calibration.json") << rec.dump(2) << "\n";
  return result;
}

}  // namespace rb::dem
