#include "engine/grid.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <numeric>

#include "engine/parallel.hpp"
#include "engine/simd.hpp"

namespace rb {
namespace {

// Lanes of the row scan: eight with AVX-512, else four.
#if defined(__AVX512F__)
using Dv = simd::D8;
using Iv = simd::I8;
constexpr unsigned kScan = 8;
const Iv kLaneIds = {0, 1, 2, 3, 4, 5, 6, 7};
inline Dv load_v(const double* p) {
  return simd::load<Dv>(p);
}
inline Iv load_index(const std::uint32_t* p) {
  using U8 = std::uint32_t __attribute__((vector_size(32)));
  U8 u;
  std::memcpy(&u, p, sizeof u);
  return __builtin_convertvector(u, Iv);
}
#else
using Dv = simd::D4;
using Iv = simd::I4;
constexpr unsigned kScan = 4;
const Iv kLaneIds = {0, 1, 2, 3};
inline Dv load_v(const double* p) {
  return simd::load(p);
}
inline Iv load_index(const std::uint32_t* p) {
  return Iv{p[0], p[1], p[2], p[3]};
}
#endif

// Sets v to n copies of value, keeping spare capacity: assign() on its own reallocates to the
// exact size whenever n grows, and a grid rebuilt every few steps then pays fresh pages each
// time.
template <class T>
void assign_keep(std::vector<T>& v, std::size_t n, const T& value) {
  if (v.capacity() < n) v.reserve(n + n / 2);
  v.assign(n, value);
}

// Uniform cells over the bounding box of the points; each cell's points in index order.
struct Cells {
  double x0 = 0, y0 = 0, size = 1, inv_size = 1;
  std::int64_t nx = 1, ny = 1;
  std::vector<std::uint32_t> start, items, cell_of, fill;

  void build(std::span<const double> x, std::span<const double> y, double cell, double min_x,
             double min_y, double max_x, double max_y) {
    size = cell;
    // Keep the number of cells proportional to the number of points even when a few points
    // have flown far away: coarser cells stay correct, only slower.
    const std::size_t n = x.size();
    const double cap = 4.0 * static_cast<double>(std::max<std::size_t>(n, 16));
    while (((max_x - min_x) / size + 1) * ((max_y - min_y) / size + 1) > cap) size *= 2;
    inv_size = 1.0 / size;
    x0 = min_x;
    y0 = min_y;
    nx = static_cast<std::int64_t>((max_x - min_x) / size) + 1;
    ny = static_cast<std::int64_t>((max_y - min_y) / size) + 1;
    assign_keep(start, static_cast<std::size_t>(nx * ny) + 1, 0u);
    items.resize(n);
    cell_of.resize(n);
    for (std::size_t k = 0; k < n; ++k) {
      cell_of[k] = static_cast<std::uint32_t>(cx(x[k]) + nx * cy(y[k]));
      ++start[cell_of[k] + 1];
    }
    for (std::size_t c = 1; c < start.size(); ++c) start[c] += start[c - 1];
    if (fill.capacity() < start.size()) fill.reserve(start.size() + start.size() / 2);
    fill.assign(start.begin(), start.end() - 1);
    for (std::size_t k = 0; k < n; ++k) items[fill[cell_of[k]]++] = static_cast<std::uint32_t>(k);
  }
  // Monotone in x (a product, not a quotient, for speed): points and queries use the same map,
  // so a scan from cx(x - r) to cx(x + r) covers every point within r.
  std::int64_t cx(double x) const {
    return std::clamp<std::int64_t>(static_cast<std::int64_t>((x - x0) * inv_size), 0, nx - 1);
  }
  std::int64_t cy(double y) const {
    return std::clamp<std::int64_t>(static_cast<std::int64_t>((y - y0) * inv_size), 0, ny - 1);
  }
};

void bounds(std::span<const double> x, std::span<const double> y, double& lx, double& ly,
            double& hx, double& hy) {
  for (std::size_t k = 0; k < x.size(); ++k) {
    lx = std::min(lx, x[k]);
    hx = std::max(hx, x[k]);
    ly = std::min(ly, y[k]);
    hy = std::max(hy, y[k]);
  }
}

double max_of(std::span<const double> v) {
  double m = 0.0;
  for (double r : v) m = std::max(m, r);
  return m;
}

// Runs query(a, out_j) for every a in [0, na) in fixed blocks and concatenates the results in
// block order, so the list is canonical whatever the thread count.
template <class Query>
PairList collect(std::size_t na, Query&& query) {
  constexpr std::size_t kBlock = 2048;
  const std::size_t blocks = (na + kBlock - 1) / kBlock;
  std::vector<PairList> part(blocks);
  parallel_for(
      blocks,
      [&](std::size_t b0, std::size_t b1) {
        std::vector<std::uint32_t> js;
        for (std::size_t b = b0; b < b1; ++b) {
          PairList& p = part[b];
          for (std::size_t a = b * kBlock; a < std::min(na, (b + 1) * kBlock); ++a) {
            js.clear();
            query(a, js);
            if (!std::is_sorted(js.begin(), js.end())) std::sort(js.begin(), js.end());
            for (auto j : js) {
              p.i.push_back(static_cast<std::uint32_t>(a));
              p.j.push_back(j);
            }
          }
        }
      },
      1);
  PairList out;
  std::size_t total = 0;
  for (const auto& p : part) total += p.size();
  out.i.reserve(total);
  out.j.reserve(total);
  for (const auto& p : part) {
    out.i.insert(out.i.end(), p.i.begin(), p.i.end());
    out.j.insert(out.j.end(), p.j.begin(), p.j.end());
  }
  return out;
}

}  // namespace

PairList find_pairs(std::span<const double> x, std::span<const double> y,
                    std::span<const double> reach, double pad) {
  const std::size_t n = x.size();
  if (n < 2) return {};
  double lx = std::numeric_limits<double>::infinity(), ly = lx, hx = -lx, hy = -lx;
  bounds(x, y, lx, ly, hx, hy);
  Cells cells;
  const double rmax = max_of(reach);
  cells.build(x, y, std::max(2.0 * rmax + pad, 1e-300), lx, ly, hx, hy);
  return collect(n, [&](std::size_t a, std::vector<std::uint32_t>& js) {
    const std::int64_t cx = cells.cx(x[a]), cy = cells.cy(y[a]);
    const std::int64_t gx0 = std::max<std::int64_t>(cx - 1, 0);
    const std::int64_t gx1 = std::min(cx + 1, cells.nx - 1);
    const double xa = x[a], ya = y[a], ra = reach[a] + pad;
    for (std::int64_t gy = std::max<std::int64_t>(cy - 1, 0); gy <= std::min(cy + 1, cells.ny - 1);
         ++gy) {
      // The three cells of a row are adjacent in the cell order: one contiguous run of items.
      const std::uint32_t s0 = cells.start[static_cast<std::size_t>(gx0 + cells.nx * gy)];
      const std::uint32_t s1 = cells.start[static_cast<std::size_t>(gx1 + cells.nx * gy) + 1];
      for (std::uint32_t s = s0; s < s1; ++s) {
        const std::uint32_t b = cells.items[s];
        if (b <= a) continue;
        const double dx = x[b] - xa, dy = y[b] - ya, cut = ra + reach[b];
        if (dx * dx + dy * dy < cut * cut) js.push_back(b);
      }
    }
  });
}

PairList find_cross_pairs(std::span<const double> xa, std::span<const double> ya,
                          std::span<const double> reach_a, std::span<const double> xb,
                          std::span<const double> yb, std::span<const double> reach_b, double pad) {
  if (xa.empty() || xb.empty()) return {};
  double lx = std::numeric_limits<double>::infinity(), ly = lx, hx = -lx, hy = -lx;
  bounds(xb, yb, lx, ly, hx, hy);
  Cells cells;
  const double rmax_b = max_of(reach_b), rmax_a = max_of(reach_a);
  const double cell = std::max(rmax_a + rmax_b + pad, 1e-300);
  cells.build(xb, yb, cell, lx, ly, hx, hy);
  // A point of set a may lie outside b's box: look over as many cells as its reach needs.
  return collect(xa.size(), [&](std::size_t a, std::vector<std::uint32_t>& js) {
    const double r = reach_a[a] + rmax_b + pad;
    const std::int64_t gx0 = cells.cx(xa[a] - r), gx1 = cells.cx(xa[a] + r);
    const std::int64_t gy0 = cells.cy(ya[a] - r), gy1 = cells.cy(ya[a] + r);
    if (xa[a] + r < lx || xa[a] - r > hx || ya[a] + r < ly || ya[a] - r > hy) return;
    for (std::int64_t gy = gy0; gy <= gy1; ++gy)
      for (std::int64_t gx = gx0; gx <= gx1; ++gx) {
        const auto c = static_cast<std::size_t>(gx + cells.nx * gy);
        for (std::uint32_t s = cells.start[c]; s < cells.start[c + 1]; ++s) {
          const std::uint32_t b = cells.items[s];
          const double dx = xb[b] - xa[a], dy = yb[b] - ya[a], cut = reach_a[a] + reach_b[b] + pad;
          if (dx * dx + dy * dy < cut * cut) js.push_back(b);
        }
      }
  });
}

// Working memory of NeighbourRows::build, kept between builds.
struct NeighbourRows::Work {
  Cells cells;
  // Points in cell order, padded with kScan unused entries so that vector loads at the end of
  // a run stay inside: position, squared scan radius and index.
  std::vector<double> cx, cy, cs2;
  std::vector<std::uint32_t> cidx;
  std::vector<double> cell_s2min;  ///< per cell, the smallest squared scan radius of a row point
  struct Part {
    std::vector<std::uint32_t> count, items, extra_to, extra_from;
    std::size_t used = 0;  ///< items in use (items keeps spare room for a four-lane store)
  };
  std::vector<Part> part;
  std::vector<std::uint32_t> extra_count, fill;
};

NeighbourRows::NeighbourRows() : work_(std::make_unique<Work>()) {}
NeighbourRows::~NeighbourRows() = default;
NeighbourRows::NeighbourRows(NeighbourRows&&) noexcept = default;
NeighbourRows& NeighbourRows::operator=(NeighbourRows&&) noexcept = default;

const Csr& NeighbourRows::build(std::span<const double> x, std::span<const double> y,
                                std::span<const double> reach, double pad, std::size_t n_rows,
                                std::uint32_t lanes, std::uint32_t filler) {
  if (lanes == 0) lanes = 1;
  const std::size_t n = x.size();
  Csr& out = rows_;
  assign_keep(out.offset, n_rows + 1, 0u);
  if (n < 2 || n_rows == 0) {
    out.item.clear();
    return out;
  }
  double lx = std::numeric_limits<double>::infinity(), ly = lx, hx = -lx, hy = -lx;
  bounds(x, y, lx, ly, hx, hy);
  double smin = std::numeric_limits<double>::infinity();
  for (double r : reach) smin = std::min(smin, r + pad);
  Cells& cells = work_->cells;
  cells.build(x, y, std::max(smin, 1e-300), lx, ly, hx, hy);
  // Scan of point a: every b with |x_a - x_b| < s_a = reach_a + pad. b joins a's row (if a has
  // one); if b's own scan cannot see a (the distance is beyond s_b), b also needs a in its row:
  // an "extra", emitted here as (b, a).
  constexpr std::size_t kBlock = 256;
  const std::size_t blocks = (n + kBlock - 1) / kBlock;
  std::vector<Work::Part>& part = work_->part;
  if (part.size() < blocks) part.resize(blocks);
  {
    const std::size_t m = cells.items.size();
    Work& w = *work_;
    w.cx.resize(m + kScan);
    w.cy.resize(m + kScan);
    w.cs2.resize(m + kScan);
    w.cidx.resize(m + kScan);
    for (std::size_t k = 0; k < m; ++k) {
      const std::uint32_t b = cells.items[k];
      const double sb = reach[b] + pad;
      w.cx[k] = x[b];
      w.cy[k] = y[b];
      w.cs2[k] = sb * sb;
      w.cidx[k] = b;
    }
    // A point without a row (an image) is scanned only to hand itself to rows that cannot see
    // it; a cell whose row points all reach at least as far as the image needs no look.
    const std::size_t nc = cells.start.size() - 1;
    if (w.cell_s2min.capacity() < nc) w.cell_s2min.reserve(nc + nc / 2);
    w.cell_s2min.assign(nc, std::numeric_limits<double>::infinity());
    for (std::size_t c = 0; c < nc; ++c)
      for (std::uint32_t k = cells.start[c]; k < cells.start[c + 1]; ++k)
        if (w.cidx[k] < n_rows) w.cell_s2min[c] = std::min(w.cell_s2min[c], w.cs2[k]);
    for (std::size_t k = m; k < m + kScan; ++k) {
      w.cx[k] = w.cy[k] = w.cs2[k] = 0.0;
      w.cidx[k] = 0;
    }
  }
  const double* cxp = work_->cx.data();
  const double* cyp = work_->cy.data();
  const double* cs2p = work_->cs2.data();
  const std::uint32_t* cip = work_->cidx.data();
  const double* cell_s2min = work_->cell_s2min.data();
  // Blocks of rows cost more than blocks of images: hand them out as threads become free.
  parallel_for_balanced(
      blocks,
      [&](std::size_t b0, std::size_t b1) {
        for (std::size_t blk = b0; blk < b1; ++blk) {
          Work::Part& p = part[blk];
          p.used = 0;
          p.extra_to.clear();
          p.extra_from.clear();
          const std::size_t a0 = blk * kBlock, a1 = std::min(n, a0 + kBlock);
          assign_keep(p.count, a0 < n_rows ? std::min(a1, n_rows) - a0 : 0, 0u);
          // Locals, not the Part's members: the row stores below are uint32 like the counts,
          // and through memory every store would force the counts to be reloaded.
          std::uint32_t* items = p.items.data();
          std::size_t used = 0;
          for (std::size_t a = a0; a < a1; ++a) {
            const double xa = x[a], ya = y[a], sa = reach[a] + pad, sa2 = sa * sa;
            const bool row = a < n_rows;
            const auto self = static_cast<std::int64_t>(a);
            const auto n_rows_i = static_cast<std::int64_t>(n_rows);
            std::uint32_t count = 0;
            const std::int64_t gy0 = cells.cy(ya - sa), gy1 = cells.cy(ya + sa);
            for (std::int64_t gy = gy0; gy <= gy1; ++gy) {
              // Only the cells of this row that the circle reaches.
              const double ylo = cells.y0 + static_cast<double>(gy) * cells.size;
              const double dy = ya < ylo ? ylo - ya : std::max(0.0, ya - (ylo + cells.size));
              if (gy != cells.cy(ya) && dy >= sa) continue;
              const double hw = std::sqrt(std::max(0.0, sa2 - dy * dy));
              const std::int64_t gx0 = cells.cx(xa - hw), gx1 = cells.cx(xa + hw);
              const std::uint32_t s0 = cells.start[static_cast<std::size_t>(gx0 + cells.nx * gy)];
              const std::uint32_t s1 =
                  cells.start[static_cast<std::size_t>(gx1 + cells.nx * gy) + 1];
              if (!row) {
                double lowest = std::numeric_limits<double>::infinity();
                for (std::int64_t gx = gx0; gx <= gx1; ++gx)
                  lowest =
                      std::min(lowest, cell_s2min[static_cast<std::size_t>(gx + cells.nx * gy)]);
                if (lowest >= sa2) continue;
              }
              if (row && p.items.size() < used + (s1 - s0) + kScan) {
                p.items.resize(2 * (used + (s1 - s0) + kScan));
                items = p.items.data();
              }
              // kScan candidates at a time: distance test, then the hits are packed into the
              // row in index order (the same rows for either vector width).
              for (std::uint32_t s = s0; s < s1; s += kScan) {
                const Dv ex = load_v(cxp + s) - xa, ey = load_v(cyp + s) - ya;
                const Dv d2 = ex * ex + ey * ey;
                const Iv lane = static_cast<std::int64_t>(s) + kLaneIds;
                const Iv b = load_index(cip + s);
                const Iv hit = (d2 < sa2) & (lane < static_cast<std::int64_t>(s1)) & (b != self);
                if (row) {
                  const unsigned k = simd::compress(hit, cip + s, items + used);
                  used += k;
                  count += k;
                }
                const Iv extra = hit & (b < n_rows_i) & (d2 >= load_v(cs2p + s));
                if (simd::bits(extra) != 0)
                  for (unsigned l = 0; l < kScan; ++l)
                    if (extra[l]) {
                      p.extra_to.push_back(cip[s + l]);
                      p.extra_from.push_back(static_cast<std::uint32_t>(a));
                    }
              }
            }
            if (row) p.count[a - a0] = count;
          }
          p.used = used;
        }
      },
      1);
  // Row lengths: own scan plus extras; extras placed by a stable counting sort on the target,
  // so each row's extras come in increasing source index.
  std::vector<std::uint32_t>& extra_count = work_->extra_count;
  assign_keep(extra_count, n_rows, 0u);
  for (std::size_t blk = 0; blk < blocks; ++blk)
    for (std::uint32_t t : part[blk].extra_to) ++extra_count[t];
  for (std::size_t blk = 0; blk < blocks; ++blk) {
    const std::size_t a0 = blk * kBlock;
    for (std::size_t k = 0; k < part[blk].count.size(); ++k) {
      const std::uint32_t len = part[blk].count[k] + extra_count[a0 + k];
      out.offset[a0 + k + 1] = (len + lanes - 1) / lanes * lanes;
    }
  }
  for (std::size_t i = 0; i < n_rows; ++i) out.offset[i + 1] += out.offset[i];
  if (out.item.capacity() < out.offset[n_rows])
    out.item.reserve(out.offset[n_rows] + out.offset[n_rows] / 2);
  out.item.resize(out.offset[n_rows]);
  parallel_for(
      blocks,
      [&](std::size_t b0, std::size_t b1) {
        for (std::size_t blk = b0; blk < b1; ++blk) {
          const Work::Part& p = part[blk];
          const std::size_t a0 = blk * kBlock;
          std::size_t src = 0;
          for (std::size_t k = 0; k < p.count.size(); ++k) {
            std::copy_n(p.items.begin() + static_cast<std::ptrdiff_t>(src), p.count[k],
                        out.item.begin() + out.offset[a0 + k]);
            src += p.count[k];
            // The padding after the row's extras.
            std::fill(out.item.begin() + out.offset[a0 + k] + p.count[k] + extra_count[a0 + k],
                      out.item.begin() + out.offset[a0 + k + 1], filler);
          }
        }
      },
      1);
  std::vector<std::uint32_t>& fill = work_->fill;
  fill.resize(n_rows);
  for (std::size_t blk = 0; blk < blocks; ++blk) {
    const std::size_t a0 = blk * kBlock;
    for (std::size_t k = 0; k < part[blk].count.size(); ++k)
      fill[a0 + k] = out.offset[a0 + k] + part[blk].count[k];
  }
  for (std::size_t blk = 0; blk < blocks; ++blk) {
    const Work::Part& p = part[blk];
    for (std::size_t k = 0; k < p.extra_to.size(); ++k)
      out.item[fill[p.extra_to[k]]++] = p.extra_from[k];
  }
  return out;
}

Csr rows_of(std::span<const std::uint32_t> keys, std::size_t n) {
  Csr csr;
  csr.offset.assign(n + 1, 0);
  for (auto k : keys) ++csr.offset[k + 1];
  for (std::size_t e = 1; e <= n; ++e) csr.offset[e] += csr.offset[e - 1];
  csr.item.resize(keys.size());
  std::vector<std::uint32_t> fill(csr.offset.begin(), csr.offset.end() - 1);
  for (std::size_t k = 0; k < keys.size(); ++k)
    csr.item[fill[keys[k]]++] = static_cast<std::uint32_t>(k);
  return csr;
}

std::vector<std::uint32_t> morton_order(std::span<const double> x, std::span<const double> y,
                                        double cell_m) {
  const std::size_t n = x.size();
  std::vector<std::uint32_t> order(n);
  std::iota(order.begin(), order.end(), 0u);
  if (n == 0) return order;
  double lx = std::numeric_limits<double>::infinity(), ly = lx, hx = -lx, hy = -lx;
  bounds(x, y, lx, ly, hx, hy);
  auto spread = [](std::uint64_t v) {  // interleave the low 32 bits with zeros
    v &= 0xffffffffull;
    v = (v | (v << 16)) & 0x0000ffff0000ffffull;
    v = (v | (v << 8)) & 0x00ff00ff00ff00ffull;
    v = (v | (v << 4)) & 0x0f0f0f0f0f0f0f0full;
    v = (v | (v << 2)) & 0x3333333333333333ull;
    v = (v | (v << 1)) & 0x5555555555555555ull;
    return v;
  };
  std::vector<std::uint64_t> code(n);
  for (std::size_t k = 0; k < n; ++k) {
    const auto ix = static_cast<std::uint64_t>(std::clamp((x[k] - lx) / cell_m, 0.0, 4.0e9));
    const auto iy = static_cast<std::uint64_t>(std::clamp((y[k] - ly) / cell_m, 0.0, 4.0e9));
    code[k] = spread(ix) | (spread(iy) << 1);
  }
  std::stable_sort(order.begin(), order.end(),
                   [&](std::uint32_t a, std::uint32_t b) { return code[a] < code[b]; });
  return order;
}

}  // namespace rb
