// FEM module benchmarks.
//   BM_FemStep/<mesh>/<threads>: one whole explicit step (kick, drift, element pass, loads,
//     gather, kick) of a copper ring under a sustained pressure; reports ns per element-step.
//     mesh 0: the liner (4 x 96 = 384 elements); mesh 1: a ~100k-element ring (50 x 2000).
//   BM_FemStage/<stage>/<threads> on the 100k mesh: element pass, gather, kick alone.
//   BM_FemLame/<through>, BM_FemCollapse/<through>, BM_FemWave/<elements>: the verification
//     problems at increasing resolution, reporting the error next to the cost (one iteration).
#include <benchmark/benchmark.h>
#include <tbb/global_control.h>

#include <cmath>
#include <memory>

#include "modules/fem/mesh.hpp"
#include "modules/fem/model.hpp"
#include "modules/fem/verification.hpp"

using namespace rb::fem;

namespace {

std::unique_ptr<Model> make_ring(int which) {
  RingSpec ring;
  ring.inner_radius_m = 5.25e-3 / 2;
  ring.outer_radius_m = 6.45e-3 / 2;
  ring.elements_through = which == 0 ? 4 : 50;
  ring.elements_around = which == 0 ? 96 : 2000;
  const Mesh mesh = rb::fem::make_ring(ring);
  auto m = std::make_unique<Model>(
      mesh,
      std::vector<Material>{make_material(MaterialKind::kJ2Plastic, 8960.0, 119e9, 0.34, 440e6)});
  m->add_pressure(mesh.edge_sets.at("inner"), TimeHistory::constant(1e9));
  m->add_support(mesh.edge_sets.at("outer"), 1.11e13, 1.05e7);
  m->initialize(0.0);
  return m;
}

void BM_FemStep(benchmark::State& state) {
  tbb::global_control limit(tbb::global_control::max_allowed_parallelism, state.range(1));
  auto model = make_ring(static_cast<int>(state.range(0)));
  const double dt = model->critical_dt_s();
  double t = 0.0;
  // Warm up into the plastic regime so the timed steps include the radial return.
  for (int k = 0; k < 200; ++k) {
    model->step(t, dt);
    t += dt;
  }
  for (auto _ : state) {
    model->step(t, dt);
    t += dt;
    benchmark::ClobberMemory();
  }
  model->check_health(t);
  const double elements = static_cast<double>(model->elements.size());
  state.counters["elements"] = elements;
  // An inverted rate: seconds per element-step (printed with an SI prefix, e.g. 220ns).
  state.counters["per_element_step"] =
      benchmark::Counter(elements * static_cast<double>(state.iterations()),
                         benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
  state.SetLabel(state.range(0) == 0 ? "liner 4x96" : "ring 50x2000");
}
BENCHMARK(BM_FemStep)
    ->ArgsProduct({{0, 1}, {1, 2}})
    ->ArgNames({"mesh", "threads"})
    ->Unit(benchmark::kMicrosecond)
    ->UseRealTime();

void BM_FemStage(benchmark::State& state) {
  tbb::global_control limit(tbb::global_control::max_allowed_parallelism, state.range(1));
  auto model = make_ring(1);
  const double dt = model->critical_dt_s();
  double t = 0.0;
  for (int k = 0; k < 50; ++k) {
    model->step(t, dt);
    t += dt;
  }
  const int stage = static_cast<int>(state.range(0));
  for (auto _ : state) {
    if (stage == 0) model->compute_forces(t, dt);
    if (stage == 1) model->gather_forces();
    if (stage == 2) model->integrate(t, dt);
    benchmark::ClobberMemory();
  }
  const double elements = static_cast<double>(model->elements.size());
  state.counters["per_element"] =
      benchmark::Counter(elements * static_cast<double>(state.iterations()),
                         benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
  state.SetLabel(stage == 0 ? "elements+loads" : stage == 1 ? "gather" : "kick");
}
BENCHMARK(BM_FemStage)
    ->ArgsProduct({{0, 1, 2}, {1, 2}})
    ->ArgNames({"stage", "threads"})
    ->Unit(benchmark::kMicrosecond)
    ->UseRealTime();

void BM_FemLame(benchmark::State& state) {
  verification::LameResult r;
  for (auto _ : state) r = verification::lame_cylinder(static_cast<int>(state.range(0)));
  state.counters["elements"] = r.elements;
  state.counters["steps"] = static_cast<double>(r.steps);
  state.counters["u_r_error_pct"] = 100 * r.displacement_error;
  state.counters["hoop_error_pct"] = 100 * r.hoop_error;
  state.counters["ns_per_element_step"] = 1e9 * r.seconds / (r.elements * double(r.steps));
}
BENCHMARK(BM_FemLame)
    ->Arg(4)
    ->Arg(8)
    ->Arg(16)
    ->Arg(32)
    ->Iterations(1)
    ->Unit(benchmark::kMillisecond);

void BM_FemCollapse(benchmark::State& state) {
  std::vector<verification::CollapseSample> s;
  for (auto _ : state) s = verification::thick_cylinder_collapse(static_cast<int>(state.range(0)));
  double worst = 0.0;
  for (const auto& v : s)
    if (v.inner_strain >= 0.008)
      worst = std::fmax(worst, std::fabs(v.pressure_pa / v.limit_pa - 1));
  state.counters["limit_pressure_error_pct"] = 100 * worst;
}
BENCHMARK(BM_FemCollapse)->Arg(8)->Arg(16)->Arg(32)->Iterations(1)->Unit(benchmark::kMillisecond);

void BM_FemWave(benchmark::State& state) {
  verification::WaveResult w;
  for (auto _ : state) w = verification::bar_wave(static_cast<int>(state.range(0)));
  state.counters["speed_error_pct"] = 100 * w.relative_error();
}
BENCHMARK(BM_FemWave)->Arg(100)->Arg(400)->Arg(1600)->Iterations(1)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
