#pragma once
// Deterministic parallel loops. Every index is owned by exactly one task and reductions are
// evaluated over a fixed chunking of the index range and then combined in chunk order, so the
// result is bit-identical whatever the number of threads or the scheduling.
#include <algorithm>
#include <cstddef>
#include <type_traits>
#include <vector>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/partitioner.h>

namespace rb {

/// Fixed chunk length of ordered reductions. Part of the numerical definition of every reduced
/// quantity: changing it changes the last bits of sums, never their thread dependence.
inline constexpr std::size_t kReduceChunk = 4096;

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

/// body(begin, end) over [0, n) in blocks of `grain` handed out as threads become free: for
/// loops whose items cost unequal amounts (neighbour rows of different lengths). Each index is
/// still computed by one call, so results do not depend on the scheduling. (Written out like
/// parallel_for rather than through a shared helper: the extra call level cost 5 % in the gas
/// loops, measured.)
template <class Body>
void parallel_for_balanced(std::size_t n, Body&& body, std::size_t grain = 256) {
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

/// chunk(begin, end) for each fixed chunk of kReduceChunk items, in chunk order (any
/// default-constructible result: a double, or a struct of several reduced quantities).
template <class Chunk>
auto chunk_results(std::size_t n, Chunk&& chunk) {
  using Result = std::decay_t<std::invoke_result_t<Chunk&, std::size_t, std::size_t>>;
  const std::size_t chunks = (n + kReduceChunk - 1) / kReduceChunk;
  std::vector<Result> part(chunks);
  if (chunks == 1) {
    part[0] = chunk(std::size_t{0}, n);
    return part;
  }
  parallel_for(
      chunks,
      [&](std::size_t b, std::size_t e) {
        for (std::size_t c = b; c < e; ++c)
          part[c] = chunk(c * kReduceChunk, std::min(n, (c + 1) * kReduceChunk));
      },
      1);
  return part;
}

/// Sum of chunk(begin, end) over fixed chunks of kReduceChunk items, combined in order.
template <class Chunk>
double ordered_sum(std::size_t n, Chunk&& chunk) {
  if (n == 0) return 0.0;
  if (n <= kReduceChunk) return chunk(std::size_t{0}, n);
  double s = 0.0;
  for (double p : chunk_results(n, chunk)) s += p;
  return s;
}

/// Maximum of chunk(begin, end) over fixed chunks (max is order-independent, but the same
/// structure keeps one idiom for all reductions). Returns `empty` for n == 0.
template <class Chunk>
double ordered_max(std::size_t n, Chunk&& chunk, double empty = 0.0) {
  if (n == 0) return empty;
  if (n <= kReduceChunk) return chunk(std::size_t{0}, n);
  const auto part = chunk_results(n, chunk);
  return *std::max_element(part.begin(), part.end());
}

}  // namespace rb
