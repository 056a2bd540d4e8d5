#pragma once
// Deterministic loop helpers of the FEM module. Every index is owned by exactly one task and
// reductions are taken over a fixed chunking of the index range, combined in chunk order, so
// results are bit-identical for any thread count. (Same contract as the engine's
// rb::parallel_for / rb::ordered_sum; the module switches to those once they are on its branch.)
#include <algorithm>
#include <cstddef>
#include <vector>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/partitioner.h>

namespace rb::fem {

/// Fixed chunk of ordered reductions: part of the definition of every reduced quantity.
inline constexpr std::size_t kChunk = 4096;

/// body(begin, end) over [0, n), statically partitioned.
template <class Body>
void parallel_for(std::size_t n, Body&& body, std::size_t grain = 1024) {
  if (n == 0) return;
  if (n <= grain) {
    body(std::size_t{0}, n);
    return;
  }
  tbb::parallel_for(
      tbb::blocked_range<std::size_t>(0, n, grain),
      [&](const tbb::blocked_range<std::size_t>& r) { body(r.begin(), r.end()); },
      tbb::static_partitioner());
}

/// chunk(begin, end) -> double over fixed chunks of kChunk items, combined in order by `join`.
template <class Chunk, class Join>
double ordered_reduce(std::size_t n, double empty, Chunk&& chunk, Join&& join) {
  if (n == 0) return empty;
  const std::size_t chunks = (n + kChunk - 1) / kChunk;
  if (chunks == 1) return chunk(std::size_t{0}, n);
  std::vector<double> part(chunks);
  parallel_for(
      chunks,
      [&](std::size_t b, std::size_t e) {
        for (std::size_t c = b; c < e; ++c)
          part[c] = chunk(c * kChunk, std::min(n, (c + 1) * kChunk));
      },
      1);
  double acc = part[0];
  for (std::size_t c = 1; c < chunks; ++c) acc = join(acc, part[c]);
  return acc;
}

template <class Chunk>
double ordered_sum(std::size_t n, Chunk&& chunk) {
  return ordered_reduce(n, 0.0, chunk, [](double a, double b) { return a + b; });
}

template <class Chunk>
double ordered_min(std::size_t n, Chunk&& chunk, double empty) {
  return ordered_reduce(n, empty, chunk, [](double a, double b) { return std::min(a, b); });
}

/// Smallest index i in [0, n) with pred(i), or n if none; the same answer for any thread count.
template <class Pred>
std::size_t first_index(std::size_t n, Pred&& pred) {
  const double found = ordered_min(
      n,
      [&](std::size_t b, std::size_t e) {
        for (std::size_t i = b; i < e; ++i)
          if (pred(i)) return static_cast<double>(i);
        return static_cast<double>(n);
      },
      static_cast<double>(n));
  return static_cast<std::size_t>(found);
}

}  // namespace rb::fem
