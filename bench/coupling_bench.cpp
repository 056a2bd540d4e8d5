// Gas-rock blast speed and the multi-rate error. Two parts:
//  * google-benchmark of the gas-disk contact task alone (one substep's pair pass, rebuild
//    excluded) on blast-small after the gas has reached the wall: ns per listed pair;
//  * `bench_coupling --table`: blast-small (10x rock, so that the cracking does not saturate)
//    to 10 us with the rock's slow step at 1, 1/2 and 1/4 of its default, and the paper's way,
//    one common fixed step of 1 ns for everything (each engine step one gas substep), the
//    reference: crack counts and rock energies against the reference, wall time, and the cost
//    split into gas, coupling and rock.
#include <benchmark/benchmark.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>

#include <tbb/global_control.h>

#include "../tests/support/sim.hpp"
#include "modules/coupling/coupling_module.hpp"
#include <spdlog/spdlog.h>

using namespace rb;

namespace {

nlohmann::json blast_small(double strength) {
  std::ifstream in(std::string(ROCKBLAST_SOURCE_DIR) + "/configs/blast-small.json");
  auto j = nlohmann::json::parse(in);
  j["modules"]["dem"]["contact"] = {{"kn_pa", 6.2e10},           {"ks_pa", 3.54e10},
                                    {"normal_bond_n_per_m", 10.5e3}, {"shear_bond_n_per_m", 105e3},
                                    {"friction", 0.5},           {"strength_factor", strength}};
  return j;
}

void BM_GasDiskPairs(benchmark::State& st) {
  tbb::global_control c(tbb::global_control::max_allowed_parallelism, st.range(0));
  static rb::test::Stepper s([] {
    auto j = blast_small(10.0);
    return j;
  }());
  static bool warm = false;
  if (!warm) {
    s.step(40);  // 1.25 us: the gas is on the wall
    warm = true;
  }
  auto& cpl = dynamic_cast<coupling::CouplingModule&>(*s.sim().modules().back());
  StepContext ctx;
  ctx.t_s = ctx.slow_t_s = s.t();
  ctx.dt_s = 1e-12;  // a tiny substep: the pass, not the state, is timed
  ctx.slow_dt_s = s.dt();
  ctx.substep = 1;
  for (auto _ : st) cpl.gas_disk_forces(ctx);
  st.counters["pairs"] = static_cast<double>(cpl.pairs());
  st.counters["ns_per_pair"] = benchmark::Counter(
      static_cast<double>(cpl.pairs()), benchmark::Counter::kIsIterationInvariantRate |
                                            benchmark::Counter::kInvert);
}
BENCHMARK(BM_GasDiskPairs)->Arg(1)->Arg(2)->Unit(benchmark::kMicrosecond);

struct Row {
  std::string name;
  double dt_s = 0, wall_s = 0, cracks = 0, tensile = 0, shear = 0, ke = 0, diss = 0;
  double substeps = 0, audit = 0, pen = 0;
};

Row run(const std::string& name, nlohmann::json j, int threads) {
  tbb::global_control c(tbb::global_control::max_allowed_parallelism, threads);
  CaseReader reader(j);
  Simulation sim(reader, module_registry());
  const auto dir = std::filesystem::temp_directory_path() / ("rb-bench-coupling-" + name);
  std::filesystem::remove_all(dir);
  const auto s = sim.run(dir, threads);
  std::filesystem::remove_all(dir);
  Row r;
  r.name = name;
  r.dt_s = s["dt_s"];
  r.wall_s = s["wall_time_s"];
  const auto& d = s["modules"]["dem"];
  r.tensile = d["tensile_cracks"];
  r.shear = d["shear_cracks"];
  r.cracks = r.tensile + r.shear;
  r.ke = d["kinetic_energy_j"];
  r.diss = d["dissipated_energy_j"];
  r.substeps = s.value("fast_substeps", 0.0);
  r.audit = s["modules"]["coupling"]["energy_audit_error"];
  r.pen = s["modules"]["coupling"]["max_penetration_over_radius"];
  return r;
}

int table() {
  spdlog::set_level(spdlog::level::warn);
  const double end = 10e-6;
  std::vector<Row> rows;
  auto base = blast_small(10.0);
  base["time"]["end_s"] = end;
  base["output"] = {{"series_interval_s", end}};
  {
    auto j = base;  // the reference: one common step of 1 ns
    j["time"]["dt_s"] = 1e-9;
    rows.push_back(run("common 1 ns", j, 2));
  }
  for (double f : {1.0, 0.5, 0.25}) {
    auto j = base;
    j["modules"]["dem"]["safety_factor"] = 0.25 * f;
    char name[64];
    std::snprintf(name, sizeof name, "rock step x %.2f", f);
    rows.push_back(run(name, j, 2));
  }
  const Row& ref = rows.front();
  std::printf("blast-small, 10x rock, to %.0f us, 2 threads; reference: one common 1 ns step\n",
              end * 1e6);
  std::printf("| run | rock step (ns) | gas substeps | wall (s) | cracks (t + s) | vs ref | rock KE (J/m) | vs ref | rock dissipated (J/m) | vs ref | audit | max pen. / R |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|---|---|---|\n");
  for (const Row& r : rows)
    std::printf("| %s | %.2f | %.0f | %.2f | %.0f (%.0f + %.0f) | %+.2f %% | %.1f | %+.2f %% | %.1f | %+.2f %% | %.2e | %.3f |\n",
                r.name.c_str(), r.dt_s * 1e9, r.substeps, r.wall_s, r.cracks, r.tensile, r.shear,
                100 * (r.cracks / ref.cracks - 1), r.ke, 100 * (r.ke / ref.ke - 1), r.diss,
                100 * (r.diss / ref.diss - 1), r.audit, r.pen);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  for (int k = 1; k < argc; ++k)
    if (std::strcmp(argv[k], "--table") == 0) return table();
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  return 0;
}
