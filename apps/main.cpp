// rockblast: loads a JSON case and runs it.
//   rockblast run CASE.json --out DIR [--threads N] [--set key=value ...]
//   rockblast check CASE.json [--set key=value ...]
//   rockblast calibrate TARGETS.json --out DIR [--threads N]
// Exit codes: 0 success, 2 invalid input, 3 numerical stop, 4 interrupted by a signal (the
// output written until then is kept), 5 calibration not converged.
#include <fstream>
#include <iostream>
#include <memory>

#include <CLI/CLI.hpp>
#include <spdlog/spdlog.h>
#include <tbb/global_control.h>

#include "engine/errors.hpp"
#include "engine/simulation.hpp"
#include "apps/drivers/calibrate.hpp"
#include "modules/registry.hpp"

int main(int argc, char** argv) {
  rb::Simulation::install_signal_handlers();
  CLI::App app{"rockblast: 2D rock blasting with bonded disks, smoothed particles and finite elements"};
  app.require_subcommand(1);
  std::string case_file, out_dir, dot_file;
  int threads = 2;
  std::vector<std::string> sets;
  std::string log_level = "info";

  auto* run = app.add_subcommand("run", "run a case");
  run->add_option("case", case_file, "case file (JSON)")->required();
  run->add_option("--out", out_dir, "output folder (result.h5, result.xmf, summary.json)")
      ->required();
  run->add_option("--threads", threads, "worker threads")->check(CLI::Range(1, 256));
  run->add_option("--set", sets, "override a case key: key.path=value (value as JSON)");
  run->add_option("--log", log_level, "log level: debug, info, warn, error");

  auto* check = app.add_subcommand("check", "validate a case and print the resolved set-up");
  check->add_option("case", case_file, "case file (JSON)")->required();
  check->add_option("--set", sets, "override a case key: key.path=value (value as JSON)");
  check->add_option("--dot", dot_file, "also write the step graph as Graphviz DOT to this file");

  auto* calibrate = app.add_subcommand(
      "calibrate",
      "find rock micro-parameters (kn, ks, nb, sb) for target E, nu, sigma_t (UCS) "
      "by numerical uniaxial and Brazilian tests");
  calibrate->add_option("targets", case_file, "targets file (JSON, see modules/dem/CALIBRATION.md)")
      ->required();
  calibrate->add_option("--out", out_dir, "output folder (material.json, calibration.json, runs/)")
      ->required();
  calibrate->add_option("--threads", threads, "worker threads")->check(CLI::Range(1, 256));
  calibrate->add_option("--log", log_level, "log level of the test runs: debug, info, warn, error");

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : rb::kExitInput;
  }
  spdlog::set_level(spdlog::level::from_str(log_level));
  spdlog::set_pattern("[%H:%M:%S.%e] %^%l%$ %v");
  tbb::global_control limit(tbb::global_control::max_allowed_parallelism,
                            static_cast<std::size_t>(threads));
  try {
    if (*calibrate) {
      const auto request = rb::dem::read_calibration_request(case_file);
      if (log_level == "info") spdlog::set_level(spdlog::level::warn);  // one line per iteration
      int k = 0;
      const auto result = rb::dem::calibrate(
          request, rb::module_registry(), out_dir, threads,
          [&](const rb::dem::CalibrationIteration& it) {
            const auto& m = it.material;
            const auto& me = it.measured;
            std::printf(
                "iteration %d: kn %.4g Pa, ks %.4g Pa, nb %.4g N/m, sb %.4g N/m -> E %.2f GPa, "
                "nu %.4f, sigma_t %.3f MPa, UCS %.1f MPa; worst miss %.1f %% (%.0f s)\n",
                ++k, m.kn_pa, m.ks_pa, m.nb_n_per_m, m.sb_n_per_m, me.youngs_modulus_pa * 1e-9,
                me.poissons_ratio, me.tensile_strength_pa * 1e-6, me.ucs_pa * 1e-6,
                100 * it.worst_error, it.wall_s);
            std::fflush(stdout);
          });
      std::printf("%s after %zu iterations (%d simulations); material block: %s\n",
                  result.converged ? "converged" : "NOT converged", result.history.size(),
                  result.simulations, (std::filesystem::path(out_dir) / "material.json").c_str());
      return result.converged ? rb::kExitOk : rb::dem::kExitNotConverged;
    }
    auto reader = rb::CaseReader::from_file(case_file, sets);
    rb::Simulation sim(reader, rb::module_registry());
    if (*check) {
      auto d = sim.describe();
      if (!dot_file.empty()) {
        std::ofstream(dot_file) << d["graph_dot"].get<std::string>();
      }
      d.erase("graph_dot");
      d["case"] = reader.json();
      std::cout << d.dump(2) << std::endl;
      return rb::kExitOk;
    }
    auto d = sim.describe();
    for (auto& [name, m] : d["modules"].items()) spdlog::info("{}: {}", name, m.dump());
    const auto summary = sim.run(out_dir, threads);
    return summary["status"] == "completed" ? rb::kExitOk : rb::kExitInterrupted;
  } catch (const rb::InputError& e) {
    spdlog::error("invalid input: {}", e.what());
    return rb::kExitInput;
  } catch (const rb::NumericalStop& e) {
    return rb::kExitNumerical;
  } catch (const std::exception& e) {
    spdlog::error("{}", e.what());
    return 1;
  }
}
