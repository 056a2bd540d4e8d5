// Per-stage costs of the SPH step on a uniform hex lattice in a periodic box (about 18
// neighbours per particle for the cubic spline at h = 1.2 dx, 30 for Wendland C2 at 1.5 dx):
// the density/h solve, the force pass (each particle summing its row), and a whole step with
// a neighbour rebuild when one is due. Items per second = particles per second. Also the cost
// of one of the step's parallel loops itself: two tasks of a fixed amount of work through
// rb::parallel_for, against one task alone (counter overhead_us).
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <memory>

#include "engine/parallel.hpp"
#include "modules/sph/cases.hpp"
#include "modules/sph/initial_conditions.hpp"
#include "modules/sph/solver.hpp"

namespace {

using namespace rb::sph;

struct Box {
  cases::Problem pb;
  std::unique_ptr<GasDynamics> g;
};

std::unique_ptr<Box> make_box(int n_side, KernelKind k, double eta, GradientKind grad) {
  auto b = std::make_unique<Box>();
  SchemeParams p;
  p.kernel = k;
  p.eta = eta;
  p.gradient = grad;
  cases::SedovSpec s;
  s.n_side = n_side;
  s.layout = cases::Layout::hex;
  s.energy_j = 1e-3;  // a gentle bump so velocities are not all zero after a few steps
  b->pb = cases::sedov(s, p);
  b->g = cases::make_solver(b->pb);
  for (int k2 = 0; k2 < 5; ++k2) b->g->step(b->g->critical_dt_s());
  return b;
}

void args(benchmark::internal::Benchmark* b) {
  for (int n : {50, 100, 200}) b->Arg(n);
  b->Unit(benchmark::kMicrosecond);
}

template <KernelKind K, GradientKind G>
void BM_SphDensity(benchmark::State& st) {
  auto b = make_box(static_cast<int>(st.range(0)), K, K == KernelKind::cubic_spline ? 1.2 : 1.5, G);
  for (auto _ : st) b->g->compute_density();
  st.SetItemsProcessed(st.iterations() * static_cast<std::int64_t>(b->pb.store.count));
  st.counters["neighbours"] = b->g->stats().mean_neighbours;
}

template <KernelKind K, GradientKind G>
void BM_SphForces(benchmark::State& st) {
  auto b = make_box(static_cast<int>(st.range(0)), K, K == KernelKind::cubic_spline ? 1.2 : 1.5, G);
  b->g->compute_density();
  for (auto _ : st) b->g->compute_hydro_forces();
  st.SetItemsProcessed(st.iterations() * static_cast<std::int64_t>(b->pb.store.count));
}

template <KernelKind K, GradientKind G>
void BM_SphStep(benchmark::State& st) {
  auto b = make_box(static_cast<int>(st.range(0)), K, K == KernelKind::cubic_spline ? 1.2 : 1.5, G);
  for (auto _ : st) b->g->step(b->g->critical_dt_s());
  st.SetItemsProcessed(st.iterations() * static_cast<std::int64_t>(b->pb.store.count));
}

// A chain of dependent additions (the benchmark sizes it to take the argument's microseconds).
double busy(std::int64_t adds) {
  double x = 0.0;
  for (std::int64_t k = 0; k < adds; ++k) benchmark::DoNotOptimize(x += 1.0);
  return x;
}

void BM_ParallelLoopOverhead(benchmark::State& st) {
  using clock = std::chrono::steady_clock;
  auto time_us = [](std::int64_t adds) {
    double best = 1e300;
    for (int r = 0; r < 50; ++r) {
      const auto t0 = clock::now();
      busy(adds);
      best = std::min(best, std::chrono::duration<double, std::micro>(clock::now() - t0).count());
    }
    return best;
  };
  const double per_add_us = time_us(1'000'000) / 1e6;
  const auto adds = static_cast<std::int64_t>(static_cast<double>(st.range(0)) / per_add_us);
  const double task_us = time_us(adds);
  double loops_us = 0.0;
  for (auto _ : st) {
    const auto t0 = clock::now();
    rb::parallel_for(
        2,
        [&](std::size_t b, std::size_t e) {
          for (std::size_t k = b; k < e; ++k) busy(adds);
        },
        1);
    loops_us += std::chrono::duration<double, std::micro>(clock::now() - t0).count();
  }
  st.counters["task_us"] = task_us;
  st.counters["overhead_us"] = loops_us / static_cast<double>(st.iterations()) - task_us;
}

constexpr auto kM4 = KernelKind::cubic_spline;
constexpr auto kWC2 = KernelKind::wendland_c2;
constexpr auto kIad = GradientKind::iad;
constexpr auto kGradh = GradientKind::kernel;

BENCHMARK(BM_SphDensity<kM4, kIad>)->Apply(args);
BENCHMARK(BM_SphForces<kM4, kIad>)->Apply(args);
BENCHMARK(BM_SphForces<kM4, kGradh>)->Apply(args);
BENCHMARK(BM_SphStep<kM4, kIad>)->Apply(args);
BENCHMARK(BM_SphDensity<kWC2, kIad>)->Apply(args);
BENCHMARK(BM_SphForces<kWC2, kIad>)->Apply(args);
BENCHMARK(BM_SphStep<kWC2, kIad>)->Apply(args);
BENCHMARK(BM_ParallelLoopOverhead)
    ->Arg(5)
    ->Arg(30)
    ->Arg(300)
    ->UseRealTime()
    ->Unit(benchmark::kMicrosecond);

}  // namespace
