#include "modules/sph/engine_shim.hpp"

#include <cmath>

namespace rb::sph::shim {

// Cell list for reaches that vary over the set (smoothing lengths across shocks and rarefactions
// differ by factors of several). Each pair is found once, by its owner: the member with the
// larger reach (the lower index on ties), which scans the cells meeting the disc of radius
// 2 reach_owner + pad, so a particle's search area scales with its own reach rather than the
// largest one. Cells are sized by the mean reach. Owner rows are collected per fixed chunk and
// regrouped by the lower index with a counting sort and short row sorts: the (i, j) order.
PairList find_pairs(std::span<const double> x, std::span<const double> y,
                    std::span<const double> reach, double pad) {
  PairList out;
  const std::size_t n = x.size();
  if (n < 2) return out;
  double rsum = 0.0, xmin = x[0], xmax = x[0], ymin = y[0], ymax = y[0];
  for (std::size_t k = 0; k < n; ++k) {
    rsum += reach[k];
    xmin = std::min(xmin, x[k]);
    xmax = std::max(xmax, x[k]);
    ymin = std::min(ymin, y[k]);
    ymax = std::max(ymax, y[k]);
  }
  // Cells of the mean reach; a particle visits only the cells that meet its search disc.
  double cell = rsum / static_cast<double>(n);
  const double span = std::max(xmax - xmin, ymax - ymin);
  cell = std::max(cell, span / std::sqrt(4.0 * static_cast<double>(n)));  // <= ~4 cells/particle
  cell = std::max(cell, 1e-300);
  const auto nx = static_cast<std::int64_t>(std::floor((xmax - xmin) / cell)) + 1;
  const auto ny = static_cast<std::int64_t>(std::floor((ymax - ymin) / cell)) + 1;
  std::vector<std::uint32_t> cell_of(n), start(static_cast<std::size_t>(nx * ny) + 1, 0), items(n);
  for (std::size_t k = 0; k < n; ++k) {
    const auto cx = std::min<std::int64_t>(nx - 1, static_cast<std::int64_t>((x[k] - xmin) / cell));
    const auto cy = std::min<std::int64_t>(ny - 1, static_cast<std::int64_t>((y[k] - ymin) / cell));
    cell_of[k] = static_cast<std::uint32_t>(cy * nx + cx);
    ++start[cell_of[k] + 1];
  }
  for (std::size_t c = 0; c + 1 < start.size(); ++c) start[c + 1] += start[c];
  {
    std::vector<std::uint32_t> fill(start.begin(), start.end() - 1);
    for (std::size_t k = 0; k < n; ++k) items[fill[cell_of[k]]++] = static_cast<std::uint32_t>(k);
  }
  // Owner scan in fixed chunks (the chunking, not the threads, fixes the layout).
  constexpr std::size_t kChunk = 512;
  const std::size_t nchunk = (n + kChunk - 1) / kChunk;
  std::vector<std::vector<std::uint32_t>> chunk_other(nchunk);
  std::vector<std::uint32_t> own_count(n, 0);
  parallel_for(nchunk, [&](std::size_t cb, std::size_t ce) {
    for (std::size_t ch = cb; ch < ce; ++ch) {
      std::vector<std::uint32_t>& buf = chunk_other[ch];
      for (std::size_t i = ch * kChunk; i < std::min(n, (ch + 1) * kChunk); ++i) {
        const double xi = x[i], yi = y[i], ri = reach[i], lim_i = 2.0 * ri + pad;
        const std::size_t before = buf.size();
        const auto y_lo = std::max<std::int64_t>(0, static_cast<std::int64_t>(std::floor((yi - lim_i - ymin) / cell)));
        const auto y_hi = std::min<std::int64_t>(ny - 1, static_cast<std::int64_t>(std::floor((yi + lim_i - ymin) / cell)));
        for (std::int64_t yy = y_lo; yy <= y_hi; ++yy) {
          const double row_lo = ymin + static_cast<double>(yy) * cell, row_hi = row_lo + cell;
          const double gap = yi < row_lo ? row_lo - yi : (yi > row_hi ? yi - row_hi : 0.0);
          if (gap >= lim_i) continue;
          const double hw = std::sqrt(lim_i * lim_i - gap * gap);
          const auto x_lo = std::max<std::int64_t>(0, static_cast<std::int64_t>(std::floor((xi - hw - xmin) / cell)));
          const auto x_hi = std::min<std::int64_t>(nx - 1, static_cast<std::int64_t>(std::floor((xi + hw - xmin) / cell)));
          for (std::uint32_t s = start[static_cast<std::size_t>(yy * nx + x_lo)];
               s < start[static_cast<std::size_t>(yy * nx + x_hi) + 1]; ++s) {
            const std::uint32_t j = items[s];
            const double rj = reach[j];
            if (rj > ri || (rj == ri && j <= i)) continue;
            const double dx = xi - x[j], dy = yi - y[j];
            const double lim = ri + rj + pad;
            if (dx * dx + dy * dy < lim * lim) buf.push_back(j);
          }
        }
        own_count[i] = static_cast<std::uint32_t>(buf.size() - before);
      }
    }
  }, 1);
  std::vector<std::size_t> own_start(n + 1, 0);
  for (std::size_t i = 0; i < n; ++i) own_start[i + 1] = own_start[i] + own_count[i];
  const std::size_t np = own_start[n];
  // Regroup by the lower index.
  std::vector<std::size_t> row(n + 1, 0);
  for (std::size_t ch = 0; ch < nchunk; ++ch) {
    std::size_t k = 0;
    for (std::size_t i = ch * kChunk; i < std::min(n, (ch + 1) * kChunk); ++i)
      for (std::uint32_t c = 0; c < own_count[i]; ++c, ++k)
        ++row[std::min<std::size_t>(i, chunk_other[ch][k]) + 1];
  }
  for (std::size_t i = 0; i < n; ++i) row[i + 1] += row[i];
  out.i.resize(np);
  out.j.resize(np);
  {
    std::vector<std::size_t> fill(row.begin(), row.end() - 1);
    for (std::size_t ch = 0; ch < nchunk; ++ch) {
      std::size_t k = 0;
      for (std::size_t i = ch * kChunk; i < std::min(n, (ch + 1) * kChunk); ++i)
        for (std::uint32_t c = 0; c < own_count[i]; ++c, ++k) {
          const std::size_t o = chunk_other[ch][k];
          const std::size_t a = std::min(i, o), b = std::max(i, o);
          const std::size_t pos = fill[a]++;
          out.i[pos] = static_cast<std::uint32_t>(a);
          out.j[pos] = static_cast<std::uint32_t>(b);
        }
    }
  }
  parallel_for(n, [&](std::size_t b, std::size_t e) {
    for (std::size_t i = b; i < e; ++i)
      std::sort(out.j.begin() + static_cast<std::ptrdiff_t>(row[i]),
                out.j.begin() + static_cast<std::ptrdiff_t>(row[i + 1]));
  }, 256);
  return out;
}

}  // namespace rb::sph::shim
