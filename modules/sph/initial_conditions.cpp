#include "modules/sph/initial_conditions.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <numeric>
#include <stdexcept>

#include "engine/grid.hpp"
#include "engine/parallel.hpp"

namespace rb::sph::ic {

double uniform01(std::uint64_t& state) {
  state += 0x9E3779B97F4A7C15ull;
  std::uint64_t z = state;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  z ^= z >> 31;
  return static_cast<double>(z >> 11) * 0x1.0p-53;
}

Points square_lattice(double x0, double x1, double y0, double y1, int nx, int ny) {
  if (nx < 1 || ny < 1) throw std::invalid_argument("square_lattice: need nx, ny >= 1");
  Points p;
  const double dx = (x1 - x0) / nx, dy = (y1 - y0) / ny;
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      p.x.push_back(x0 + (i + 0.5) * dx);
      p.y.push_back(y0 + (j + 0.5) * dy);
    }
  p.area_per_point_m2 = dx * dy;
  return p;
}

Points hex_lattice(double x0, double x1, double y0, double y1, int nx, int ny) {
  if (nx < 1 || ny < 1) throw std::invalid_argument("hex_lattice: need nx, ny >= 1");
  Points p;
  const double dx = (x1 - x0) / nx, dy = (y1 - y0) / ny;
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      p.x.push_back(x0 + (i + (j % 2 == 0 ? 0.25 : 0.75)) * dx);
      p.y.push_back(y0 + (j + 0.5) * dy);
    }
  p.area_per_point_m2 = dx * dy;
  return p;
}

Points disc_rings(double cx, double cy, double radius_m, int n) {
  if (n < 1 || !(radius_m > 0)) throw std::invalid_argument("disc_rings: need n >= 1, R > 0");
  const int rings = std::max(1, static_cast<int>(std::lround(std::sqrt(n / std::numbers::pi))));
  const double dr = radius_m / rings;
  // Counts proportional to (k + 1/2); largest-remainder rounding so they add up to n.
  std::vector<double> want(rings);
  double tot = 0.0;
  for (int k = 0; k < rings; ++k) tot += (k + 0.5);
  std::vector<int> cnt(rings);
  int sum = 0;
  std::vector<std::pair<double, int>> rem;
  for (int k = 0; k < rings; ++k) {
    want[k] = n * (k + 0.5) / tot;
    cnt[k] = static_cast<int>(std::floor(want[k]));
    sum += cnt[k];
    rem.push_back({want[k] - cnt[k], k});
  }
  std::sort(rem.begin(), rem.end(), [](auto a, auto b) {
    return a.first != b.first ? a.first > b.first : a.second < b.second;
  });
  for (int k = 0; sum < n; ++k, ++sum) ++cnt[rem[k].second];
  Points p;
  for (int k = 0; k < rings; ++k) {
    const double r = (k + 0.5) * dr;
    const double phase = (k % 2) * std::numbers::pi / std::max(1, cnt[k]);
    for (int m = 0; m < cnt[k]; ++m) {
      const double a = phase + 2.0 * std::numbers::pi * m / cnt[k];
      p.x.push_back(cx + r * std::cos(a));
      p.y.push_back(cy + r * std::sin(a));
    }
  }
  p.area_per_point_m2 = std::numbers::pi * radius_m * radius_m / n;
  return p;
}

Points relaxed_box(double x0, double x1, double y0, double y1, int n, std::uint64_t seed,
                   int iterations) {
  if (n < 4) throw std::invalid_argument("relaxed_box: need n >= 4");
  const double lx = x1 - x0, ly = y1 - y0;
  const double area = lx * ly / n, dx = std::sqrt(area);
  Points p;
  p.area_per_point_m2 = area;
  std::uint64_t st = seed;
  for (int k = 0; k < n; ++k) {
    p.x.push_back(x0 + lx * uniform01(st));
    p.y.push_back(y0 + ly * uniform01(st));
  }
  const double h = 1.2 * dx, support = kSupport * h;
  std::vector<double> gx(n), gy(n);
  for (int it = 0; it < iterations; ++it) {
    // Periodic images within one support of the edges, then all pairs in range.
    std::vector<double> ex(p.x), ey(p.y);
    std::vector<std::uint32_t> src(n);
    std::iota(src.begin(), src.end(), 0u);
    for (int axis = 0; axis < 2; ++axis) {
      const std::size_t m = ex.size();
      for (std::size_t k = 0; k < m; ++k) {
        const double q = axis == 0 ? ex[k] : ey[k];
        const double lo = axis == 0 ? x0 : y0, len = axis == 0 ? lx : ly;
        for (const double shift : {len, -len}) {
          if ((shift > 0 && q - lo < support) || (shift < 0 && lo + len - q < support)) {
            ex.push_back(axis == 0 ? ex[k] + shift : ex[k]);
            ey.push_back(axis == 1 ? ey[k] + shift : ey[k]);
            src.push_back(src[k]);
          }
        }
      }
    }
    std::vector<double> reach(ex.size(), 0.5 * support);
    const rb::PairList pl = rb::find_pairs(ex, ey, reach, 0.0);
    std::fill(gx.begin(), gx.end(), 0.0);
    std::fill(gy.begin(), gy.end(), 0.0);
    for (std::size_t k = 0; k < pl.i.size(); ++k) {
      const std::uint32_t a = pl.i[k], b = pl.j[k];
      const double ddx = ex[a] - ex[b], ddy = ey[a] - ey[b];
      const double r = std::sqrt(ddx * ddx + ddy * ddy);
      if (r <= 0.0 || r >= support) continue;
      // grad_a of the number density: area * F(r) (x_a - x_b) / r, applied to both ends.
      const double f = area * kernel_f<CubicSpline>(r, h) / r;
      if (a < static_cast<std::uint32_t>(n)) {
        gx[a] += f * ddx;
        gy[a] += f * ddy;
      }
      if (b < static_cast<std::uint32_t>(n)) {
        gx[b] -= f * ddx;
        gy[b] -= f * ddy;
      }
    }
    // Step of a fixed fraction of h^2 times the gradient (dimensionless ~ 1/h), capped at
    // 0.1 dx so early iterations from the random start cannot jump across neighbours.
    for (int k = 0; k < n; ++k) {
      double sx = -0.2 * h * h * gx[k], sy = -0.2 * h * h * gy[k];
      const double len = std::hypot(sx, sy), cap = 0.1 * dx;
      if (len > cap) {
        sx *= cap / len;
        sy *= cap / len;
      }
      p.x[k] += sx;
      p.y[k] += sy;
      if (p.x[k] < x0) p.x[k] += lx;
      if (p.x[k] >= x1) p.x[k] -= lx;
      if (p.y[k] < y0) p.y[k] += ly;
      if (p.y[k] >= y1) p.y[k] -= ly;
    }
  }
  return p;
}

Points relaxed_disc(double cx, double cy, double radius_m, int n, std::uint64_t seed,
                    int iterations) {
  // Box of side 2R holding n * 4/pi points, so that the disc holds about n.
  const int nbox = static_cast<int>(std::ceil(n * 4.0 / std::numbers::pi * 1.02));
  const Points box = relaxed_box(-radius_m, radius_m, -radius_m, radius_m, nbox, seed, iterations);
  std::vector<std::size_t> order(box.x.size());
  std::iota(order.begin(), order.end(), 0);
  auto r2 = [&](std::size_t k) { return box.x[k] * box.x[k] + box.y[k] * box.y[k]; };
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return r2(a) < r2(b); });
  // The n innermost points fill a radius r_n; scale so that the mean area per point is
  // pi R^2 / n (r_n sits half a spacing beyond the outermost points' mean area boundary).
  const double area = std::numbers::pi * radius_m * radius_m / n;
  const double rn = std::sqrt(r2(order[n - 1])) + 0.5 * std::sqrt(box.area_per_point_m2);
  const double scale = radius_m / rn;
  Points p;
  for (int k = 0; k < n; ++k) {
    p.x.push_back(cx + scale * box.x[order[k]]);
    p.y.push_back(cy + scale * box.y[order[k]]);
  }
  p.area_per_point_m2 = area;
  return p;
}

double lattice_density_factor(KernelKind k, double dx, double dy, bool hex, double h) {
  const int nx = static_cast<int>(std::ceil(kSupport * h / dx)) + 2;
  const int ny = static_cast<int>(std::ceil(kSupport * h / dy)) + 2;
  double s = 0.0;
  for (int j = -ny; j <= ny; ++j)
    for (int i = -nx; i <= nx; ++i) {
      const double off = hex && (j % 2 != 0) ? 0.5 : 0.0;
      const double x = (i + off) * dx, y = j * dy;
      const double r = std::sqrt(x * x + y * y);
      s += k == KernelKind::cubic_spline ? kernel_w<CubicSpline>(r, h) : kernel_w<WendlandC2>(r, h);
    }
  return s * dx * dy;
}

void lattice_consistent_mass(KernelKind k, double dx, double dy, bool hex, double rho, double eta,
                             double& mass, double& h) {
  const double area = dx * dy;
  mass = rho * area;
  for (int it = 0; it < 100; ++it) {
    h = eta * std::sqrt(mass / rho);
    const double m_new = rho * area / lattice_density_factor(k, dx, dy, hex, h);
    if (std::abs(m_new - mass) < 1e-15 * mass) break;
    mass = m_new;
  }
  h = eta * std::sqrt(mass / rho);
}

void add_particles(GasStore& s, const Points& pts, double mass, double h,
                   const std::function<double(double, double)>& u, std::uint32_t mat) {
  for (std::size_t k = 0; k < pts.x.size(); ++k)
    add_particle(s, pts.x[k], pts.y[k], 0.0, 0.0, mass, h, u(pts.x[k], pts.y[k]), mat);
}

}  // namespace rb::sph::ic
