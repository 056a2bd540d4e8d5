#pragma once
// Arithmetic throughput of each CPU this process may run on, measured by pinning the calling
// thread to one CPU at a time and timing a fixed loop of independent vector multiply-adds (no
// memory traffic, no dependent chains longer than the loop's twelve accumulators). On a virtual
// machine two CPUs can differ widely: a CPU whose host core is shared with another busy
// hardware thread keeps its latency but loses about half its throughput. The whole-case tables
// print the slowest-to-fastest ratio beside every row, because it caps what a second thread
// can add (a ratio of 0.6 caps the two-thread speed-up at 1.6).
#include <sched.h>

#include <algorithm>
#include <chrono>
#include <vector>

#include "engine/simd.hpp"

namespace rb::bench {

struct CoreRate {
  int cpu = 0;
  double gflops = 0;  ///< double-precision operations per nanosecond
};

/// Throughput of the calling thread on its current CPU: sixteen independent chains of lane
/// multiplies in the loops' vector width (eight doubles), more than the multiply units can
/// retire, so the time is set by how many the core issues per cycle.
inline double vector_throughput_gflops() {
  using V = simd::D8;
  constexpr int kAcc = 16;
  constexpr long kIterations = 20'000'000;  // about 50 ms
  V a[kAcc];
  for (int k = 0; k < kAcc; ++k) a[k] = V{} + (1.0 + 0.01 * k);
  const V mul = V{} + 0.99999999;
  const auto t0 = std::chrono::steady_clock::now();
  for (long i = 0; i < kIterations; ++i)
    for (int k = 0; k < kAcc; ++k) a[k] *= mul;
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  double sink = 0;
  for (int k = 0; k < kAcc; ++k) sink += simd::sum(a[k]);
  // Keeps the loop: its result is used.
  asm volatile("" : : "g"(sink) : "memory");
  return 8.0 * kAcc * static_cast<double>(kIterations) / s * 1e-9;
}

/// vector_throughput_gflops() on every CPU of the process's affinity mask, the mean of `runs`
/// runs (a host that takes a shared core away for part of the time shows as a lower mean); the
/// calling thread's mask is restored afterwards. Empty where the mask cannot be read or set.
inline std::vector<CoreRate> core_rates(int runs = 4) {
  std::vector<CoreRate> out;
  cpu_set_t old;
  if (sched_getaffinity(0, sizeof old, &old) != 0) return out;
  for (int c = 0; c < CPU_SETSIZE; ++c) {
    if (!CPU_ISSET(c, &old)) continue;
    cpu_set_t one;
    CPU_ZERO(&one);
    CPU_SET(c, &one);
    if (sched_setaffinity(0, sizeof one, &one) != 0) continue;
    double inverse = 0;  // mean rate over equal work: the harmonic mean of the runs' rates
    for (int k = 0; k < runs; ++k) inverse += 1.0 / vector_throughput_gflops();
    out.push_back({c, runs / inverse});
  }
  sched_setaffinity(0, sizeof old, &old);
  return out;
}

/// Slowest over fastest rate (1 for a single CPU or an empty list).
inline double slowest_to_fastest(const std::vector<CoreRate>& rates) {
  double lo = 0, hi = 0;
  for (const CoreRate& r : rates) {
    lo = lo == 0 ? r.gflops : std::min(lo, r.gflops);
    hi = std::max(hi, r.gflops);
  }
  return hi > 0 ? lo / hi : 1.0;
}

}  // namespace rb::bench
