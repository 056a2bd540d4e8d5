// Rock module speed. Two parts:
//  * google-benchmark of each stage on the paper's 144 mm specimen (grid rebuild, contact
//    forces, gather, integration), and
//  * `bench_dem --table`: whole-case runs printing ns per disk-step on 1 and 2 threads for
//    (a) all bonds intact, a radial velocity kick at the centre, 2,000 steps, and (b) the
//    default blast case (cracking, fragments flying, frequent neighbour rebuilds).
#include <benchmark/benchmark.h>

#include <chrono>
#include <cstdio>
#include <cstring>
#include <fstream>

#include <tbb/global_control.h>

#include "../tests/support/sim.hpp"

using namespace rb;

namespace {

nlohmann::json intact_case() {
  nlohmann::json dem = {
      {"specimen", rb::test::disc_specimen(0.144, 0.00525)},
      {"density_kg_per_m3", 2661},
      {"contact", rb::test::rock_contact(100.0)},
      {"loading", rb::test::centre_kick(0.005, 1.0)}};
  return rb::test::dem_case(dem, 1.0);
}

nlohmann::json blast_case() {
  std::ifstream in(std::string(ROCKBLAST_SOURCE_DIR) + "/configs/blast-pulse-1x.json");
  auto j = nlohmann::json::parse(in);
  j.erase("comment");
  return j;
}

rb::test::Stepper& shared_intact() {
  static rb::test::Stepper s(intact_case());
  return s;
}

void BM_Stage(benchmark::State& st, int which) {
  tbb::global_control c(tbb::global_control::max_allowed_parallelism, st.range(0));
  auto& s = shared_intact();
  auto& m = s.dem();
  for (auto _ : st) {
    switch (which) {
      case 0: m.rebuild_neighbours(false); break;
      case 1: m.contact_forces(); break;
      case 2: m.gather(); break;
      case 3:
        m.predict();
        m.finish_step(0.0);
        break;
      case 4: m.update_neighbours(); break;
      default: s.step(); break;
    }
  }
  st.counters["ns_per_disk"] = benchmark::Counter(
      static_cast<double>(st.iterations()) * m.entities() * 1e-9,
      benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}

BENCHMARK_CAPTURE(BM_Stage, grid_rebuild, 0)->Arg(1)->Arg(2)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_Stage, skin_check, 4)->Arg(1)->Arg(2)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_Stage, contact_forces, 1)->Arg(1)->Arg(2)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_Stage, gather, 2)->Arg(1)->Arg(2)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_Stage, integrate, 3)->Arg(1)->Arg(2)->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_Stage, whole_step, 5)->Arg(1)->Arg(2)->Unit(benchmark::kMicrosecond);

struct Row {
  double ns_per_disk_step, wall_s, energy_error;
  std::size_t disks, rebuilds, cracks;
};

Row time_case(const nlohmann::json& doc, int threads, std::int64_t steps) {
  tbb::global_control c(tbb::global_control::max_allowed_parallelism, threads);
  rb::test::Stepper s(doc);
  s.step(10);  // warm caches and the thread pool
  auto& m = s.dem();
  const auto rebuilds0 = m.neighbour_rebuilds();
  const auto t0 = std::chrono::steady_clock::now();
  s.step(steps);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return {wall * 1e9 / (static_cast<double>(steps) * m.entities()), wall, m.energy_error(),
          static_cast<std::size_t>(m.entities()), m.neighbour_rebuilds() - rebuilds0,
          m.tensile_cracks() + m.shear_cracks()};
}

int table() {
  std::printf("%-34s %7s %7s %10s %9s %9s %9s %11s\n", "case", "threads", "disks", "steps",
              "wall_s", "ns/disk", "rebuilds", "energy_err");
  struct Spec {
    const char* name;
    nlohmann::json doc;
    std::int64_t steps;
  };
  const Spec specs[] = {{"intact bonds, centre kick", intact_case(), 2000},
                        {"blast-pulse-1x (0-60 us, cracking)", blast_case(), 1923}};
  for (const auto& sp : specs) {
    double ns1 = 0;
    for (int th : {1, 2}) {
      const Row r = time_case(sp.doc, th, sp.steps);
      if (th == 1) ns1 = r.ns_per_disk_step;
      std::printf("%-34s %7d %7zu %10lld %9.3f %9.1f %9zu %11.2e\n", sp.name, th, r.disks,
                  static_cast<long long>(sp.steps), r.wall_s, r.ns_per_disk_step, r.rebuilds,
                  r.energy_error);
      if (th == 2) std::printf("%-34s speed-up 2 vs 1 thread: %.2fx\n", "", ns1 / r.ns_per_disk_step);
    }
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
