#pragma once
// The engine's deterministic loops (engine/parallel.hpp) plus the two reductions the FEM module
// also needs, built on them: every result is the same for any thread count.
#include <cstddef>

#include "engine/parallel.hpp"

namespace rb::fem {

using rb::ordered_sum;
using rb::parallel_for;

/// Minimum of chunk(begin, end) over the engine's fixed chunks.
template <class Chunk>
double ordered_min(std::size_t n, Chunk&& chunk, double empty) {
  return -rb::ordered_max(
      n, [&](std::size_t b, std::size_t e) { return -chunk(b, e); }, -empty);
}

/// Smallest index i in [0, n) with pred(i), or n if none.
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
