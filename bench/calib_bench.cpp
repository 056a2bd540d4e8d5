// Laboratory-test speed. Two parts:
//  * google-benchmark of the platen stage (walls.compute: every disk-wall contact of the two
//    seated platens) against one whole step of the paper-size uniaxial case, and
//  * `bench_calib --table`: the whole calib-ucs (50 x 100 mm, ~6,900 disks) and calib-brazil
//    (50 mm, ~2,700 disks) tests from the first step to their automatic stop past the peak, on
//    1 and 2 threads: wall time, steps, ns per disk-step and the measured figures.
#include <benchmark/benchmark.h>
#include <spdlog/spdlog.h>
#include <tbb/global_control.h>

#include <chrono>
#include <cstdio>
#include <cstring>

#include "engine/simulation.hpp"
#include "modules/dem/dem_module.hpp"
#include "modules/registry.hpp"

using namespace rb;

namespace {

std::string config(const char* name) {
  return std::string(ROCKBLAST_SOURCE_DIR) + "/configs/" + name;
}

struct Shared {
  CaseReader reader = CaseReader::from_file(config("calib-ucs.json"), {});
  Simulation sim{reader, module_registry()};
  std::int64_t step = 0;
  dem::DemModule& dem() { return dynamic_cast<dem::DemModule&>(*sim.modules().at(0)); }
  void advance() {
    sim.advance(step);
    ++step;
  }
};

Shared& shared() {
  static Shared s;
  return s;
}

void BM_Calib(benchmark::State& st, int which) {
  tbb::global_control c(tbb::global_control::max_allowed_parallelism, st.range(0));
  auto& s = shared();
  while (s.step < 2000) s.advance();  // platens moving and loaded
  // The platen stage runs on a copy, so that repeating it does not wind up the contacts'
  // shear springs of the simulation the whole-step benchmark continues.
  dem::Walls walls = s.dem().walls();
  const double dt = s.sim.time().dt_s;
  for (auto _ : st) {
    if (which == 0)
      walls.compute(s.sim.scene().disks, static_cast<double>(s.step) * dt, dt);
    else
      s.advance();
  }
  st.counters["ns_per_disk"] =
      benchmark::Counter(static_cast<double>(st.iterations()) * s.dem().entities() * 1e-9,
                         benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
  st.counters["wall_contacts"] = static_cast<double>(walls[0].disk.size() + walls[1].disk.size());
}

BENCHMARK_CAPTURE(BM_Calib, platens, 0)->Arg(1)->Arg(2)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_Calib, whole_step, 1)->Arg(1)->Arg(2)->Unit(benchmark::kMicrosecond);

int table() {
  spdlog::set_level(spdlog::level::warn);
  std::printf("%-13s %7s %6s %8s %9s %9s %s\n", "case", "threads", "disks", "steps", "wall_s",
              "ns/disk", "result");
  for (const char* name : {"calib-ucs.json", "calib-brazil.json"})
    for (int th : {1, 2}) {
      tbb::global_control c(tbb::global_control::max_allowed_parallelism, th);
      auto reader = CaseReader::from_file(config(name), {"output.frame_interval_s=0"});
      Simulation sim(reader, module_registry());
      const auto t0 = std::chrono::steady_clock::now();
      const auto s = sim.run(std::filesystem::temp_directory_path() / "rockblast-bench-calib", th);
      const double wall =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      const auto& d = s["modules"]["dem"];
      const auto& lab = d["lab_test"];
      const double steps = s["steps"].get<double>(), disks = d["disks"].get<double>();
      char result[160];
      if (lab["kind"] == "uniaxial")
        std::snprintf(result, sizeof result, "E50 %.2f GPa, nu50 %.3f, UCS %.2f MPa",
                      lab["youngs_modulus_pa"].get<double>() * 1e-9,
                      lab["poissons_ratio"].get<double>(), lab["ucs_pa"].get<double>() * 1e-6);
      else
        std::snprintf(result, sizeof result, "sigma_t %.3f MPa",
                      lab["tensile_strength_pa"].get<double>() * 1e-6);
      std::printf("%-13s %7d %6.0f %8.0f %9.2f %9.1f %s\n", name, th, disks, steps, wall,
                  wall * 1e9 / (steps * disks), result);
      std::fflush(stdout);
    }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  for (int k = 1; k < argc; ++k)
    if (std::strcmp(argv[k], "--table") == 0) return table();
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
