#pragma once
// Temporary stand-ins for engine/parallel.hpp and engine/grid.hpp (same signatures and
// semantics as the planned engine API). Removed when the engine lands: one mechanism only.
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

namespace rb::sph::shim {

/// Static partition of [0, n): every index is handled by exactly one task.
template <class F>
void parallel_for(std::size_t n, F&& body, std::size_t grain = 1024) {
  if (n == 0) return;
  if (n <= grain) {
    body(std::size_t{0}, n);
    return;
  }
  tbb::parallel_for(
      tbb::blocked_range<std::size_t>(0, n, grain),
      [&](const tbb::blocked_range<std::size_t>& r) { body(r.begin(), r.end()); },
      tbb::simple_partitioner());
}

inline constexpr std::size_t kReduceChunk = 4096;

/// Sum of chunk(begin, end) over fixed 4096-item chunks, combined in chunk order: the result
/// does not depend on the thread count.
template <class F>
double ordered_sum(std::size_t n, F&& chunk) {
  const std::size_t nc = (n + kReduceChunk - 1) / kReduceChunk;
  std::vector<double> part(nc, 0.0);
  parallel_for(
      nc,
      [&](std::size_t b, std::size_t e) {
        for (std::size_t c = b; c < e; ++c)
          part[c] = chunk(c * kReduceChunk, std::min(n, (c + 1) * kReduceChunk));
      },
      1);
  double s = 0.0;
  for (double v : part) s += v;
  return s;
}

template <class F>
double ordered_max(std::size_t n, F&& chunk) {
  const std::size_t nc = (n + kReduceChunk - 1) / kReduceChunk;
  std::vector<double> part(nc, -1.0e308);
  parallel_for(
      nc,
      [&](std::size_t b, std::size_t e) {
        for (std::size_t c = b; c < e; ++c)
          part[c] = chunk(c * kReduceChunk, std::min(n, (c + 1) * kReduceChunk));
      },
      1);
  double s = -1.0e308;
  for (double v : part) s = std::max(s, v);
  return s;
}

struct PairList {
  std::vector<std::uint32_t> i, j;  ///< i < j, sorted by (i, j)
};

/// All pairs with |x_i - x_j| < reach_i + reach_j + pad, sorted by (i, j).
PairList find_pairs(std::span<const double> x, std::span<const double> y,
                    std::span<const double> reach, double pad);

}  // namespace rb::sph::shim
