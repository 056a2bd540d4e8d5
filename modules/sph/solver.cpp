#include "modules/sph/solver.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "engine/simd.hpp"

namespace rb::sph {

namespace {

constexpr double kOmegaFloor = 0.2;

/// The h cap, made smooth (kSoftCapStart in solver.hpp). Below kSoftCapStart h_max, h solves
/// rho_sum(h) = m eta^2 / h^2 as everywhere; above, the target density is multiplied by phi(y) = (1
/// - t^3)^2, y = h / h_max, t = (y - kSoftCapStart) / (1 - kSoftCapStart), which falls smoothly
/// (phi, phi' and phi'' continuous) from 1 to 0 at h_max. So every density has an h below h_max (a
/// lone particle, rho = its own m W(0), sits at t = 0.76, h = 0.95 h_max, with the cubic spline),
/// and h(rho) is smooth: Omega = 1 + share h (d rho_sum / dh) / (2 rho), where share = 2 / slope,
/// slope = -d ln(rho_target) / d ln h = 2 - y phi' / phi, falls smoothly from 1 to 0. A hard cap (h
/// = min(h(rho), h_max), Omega = 1 at the cap) switched a particle near the cap between Omega ~ 0.3
/// and 1 from one step to the next as its Newton iteration ended above or below h_max; its
/// neighbours' accelerations changed 3-fold each step, and kick-drift-kick turned that into a
/// steady gain of energy (random trials of charges in boxes, run to 12 us: 1-2 %).
struct SoftCap {
  double phi = 1.0;           ///< target density factor
  double slope = 2.0;         ///< -d ln(rho_target) / d ln h
  double share = 1.0;         ///< 2 / slope: the grad-h term's share in Omega
  double kernel_share = 0.0;  ///< share of the kernel gradient in place of IAD
};

inline SoftCap soft_cap(double y) {
  if (y <= kSoftCapStart) return {};
  const double t = (y - kSoftCapStart) / (1.0 - kSoftCapStart);
  const double a = std::max(1.0 - t * t * t, 1e-150);
  SoftCap c;
  c.phi = a * a;
  c.slope = 2.0 + 6.0 * y * t * t / (a * (1.0 - kSoftCapStart));
  c.share = 2.0 / c.slope;
  // Near the cap a particle has fewer neighbours than its support should hold, so its IAD
  // matrix is as unreliable as at a free surface: the gradient turns into the kernel gradient
  // by t = 1/2 (smoothly, so that the forces stay continuous). (Random trials of charges in
  // boxes, 100 per set: with the IAD matrix, a hot particle at the cap at a wall with the
  // Riemann scheme was flung off its mirror image at 31 km/s in one step, +1.3 % energy.)
  const double k = std::min(2.0 * t, 1.0);
  c.kernel_share = k * k * (3.0 - 2.0 * k);
  return c;
}
/// A particle is exposed (its support is partly empty: a free surface, gas flying into vacuum)
/// when the kernel-weighted centre of its neighbours' mass lies more than this many h from it:
/// about 0 inside uniform gas, 0.25-0.3 h at the charge's edge (cubic spline), 0.10-0.15 h at
/// the edge of a gas that has thinned out smoothly, 0.09 h at the front of a cold cloud flying
/// at 7 km/s into another (which 0.1 missed: the two met in one step, +16 % energy), up to
/// 0.45 h in the Sedov shell (measured).
constexpr double kExposedOffset = 0.05;

double now_s() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

template <class F>
void for_kernel(KernelKind k, F&& f) {
  switch (k) {
    case KernelKind::cubic_spline:
      f(CubicSpline{});
      return;
    case KernelKind::wendland_c2:
      f(WendlandC2{});
      return;
  }
}

}  // namespace

GasDynamics::GasDynamics(GasStore& store, std::vector<Eos> eos, SchemeParams params,
                         Boundaries bounds)
    : s_(store), eos_(std::move(eos)), params_(params), bounds_(bounds) {
  if (eos_.empty()) throw std::invalid_argument("sph: at least one equation of state is needed");
  for (std::size_t i = 0; i < s_.count; ++i)
    if (s_.material[i] >= eos_.size())
      throw std::invalid_argument("sph: particle material index out of range");
  for (const AxisBoundary* a : {&bounds_.x, &bounds_.y})
    if (a->kind != BoundaryKind::open && !(a->hi_m > a->lo_m))
      throw std::invalid_argument("sph: boundary needs hi_m > lo_m");
}

void GasDynamics::initialise() {
  s_.resize(s_.count);  // drop any stale images
  double hmax0 = 0.0;
  for (std::size_t i = 0; i < s_.count; ++i) {
    hmax0 = std::max(hmax0, s_.h[i]);
    s_.alpha[i] = params_.viscosity_switch ? params_.alpha_initial : params_.alpha_max;
    s_.ax[i] = s_.ay[i] = s_.du[i] = 0.0;  // (fx_ext, fy_ext are the caller's: kept)
    s_.div_v[i] = s_.curl_v[i] = 0.0;
  }
  h_max_ = std::isfinite(params_.h_max_m) ? params_.h_max_m : 20.0 * hmax0;
  for (std::size_t i = 0; i < s_.count; ++i)
    if (s_.h[i] >= h_max_) s_.h[i] = 0.9 * h_max_;  // h only approaches h_max (soft_cap)
  vx_half_.assign(s_.count, 0.0);
  vy_half_.assign(s_.count, 0.0);
  u_half_.assign(s_.count, 0.0);
  lists_valid_ = false;
  dt_ = 0.0;
  update_neighbours();
  compute_forces();
  // Accelerations now known: rerun the density pass so the switch sees d(div v)/dt at t = 0.
  compute_forces();
  for (std::size_t i = 0; i < s_.count; ++i) {
    s_.ax[i] += s_.fx_ext[i] / s_.m[i];
    s_.ay[i] += s_.fy_ext[i] / s_.m[i];
  }
  compute_critical_dt();
}

void GasDynamics::predict(double dt_s) {
  dt_ = dt_s;
  pairs_valid_ = false;
  const double half = 0.5 * dt_s;
  rb::parallel_for(s_.count, [&](std::size_t b, std::size_t e) {
    for (std::size_t i = b; i < e; ++i) {
      vx_half_[i] = s_.vx[i] + half * s_.ax[i];
      vy_half_[i] = s_.vy[i] + half * s_.ay[i];
      u_half_[i] = s_.u[i] + half * s_.du[i];
      s_.x[i] += dt_s * vx_half_[i];
      s_.y[i] += dt_s * vy_half_[i];
      s_.vx[i] = vx_half_[i] + half * s_.ax[i];
      s_.vy[i] = vy_half_[i] + half * s_.ay[i];
      s_.u[i] = u_half_[i] + half * s_.du[i];
      // dh/dt = (h / d) div v for h proportional to rho^(-1/d): a starting guess for Newton,
      // h exp(g) with g = div v dt / 2 to second order (1 + g + g^2/2 > 0 for every g).
      const double g = 0.5 * s_.div_v[i] * dt_s;
      // (Below h_max, which h only approaches: soft_cap.)
      s_.h[i] = std::min(0.5 * (s_.h[i] + h_max_), s_.h[i] * (1.0 + g * (1.0 + 0.5 * g)));
      s_.fx_ext[i] = 0.0;
      s_.fy_ext[i] = 0.0;
      s_.jx_ext[i] = 0.0;
      s_.jy_ext[i] = 0.0;
    }
  });
  // Walls: a particle that crossed one (possible only if the images could not stop it within
  // a step) is reflected specularly, and counted.
  for (const int axis : {0, 1}) {
    const AxisBoundary& ab = axis == 0 ? bounds_.x : bounds_.y;
    if (ab.kind != BoundaryKind::walls) continue;
    std::vector<double>& q = axis == 0 ? s_.x : s_.y;
    std::vector<double>& v = axis == 0 ? s_.vx : s_.vy;
    std::vector<double>& vh = axis == 0 ? vx_half_ : vy_half_;
    for (std::size_t i = 0; i < s_.count; ++i) {
      if (q[i] < ab.lo_m || q[i] > ab.hi_m) {
        const double wall = q[i] < ab.lo_m ? ab.lo_m : ab.hi_m;
        q[i] = 2.0 * wall - q[i];
        v[i] = -v[i];
        vh[i] = -vh[i];
        ++stats_.wall_reflections;
        lists_valid_ = false;
      }
    }
  }
  time_ += dt_s;
}

// The walls within the largest reach of particle i (lo, hi on each axis): only these mirror it
// into an image that can pair with a real particle, so the drift bounds take its mirrored
// displacement for these alone (both bounds from this one test, which their proof shares).
GasDynamics::WallsNear GasDynamics::walls_near(std::size_t i) const {
  const AxisBoundary &bx = bounds_.x, &by = bounds_.y;
  const bool wx = bx.kind == BoundaryKind::walls, wy = by.kind == BoundaryKind::walls;
  const double near = reach_max_;
  return {{wx && s_.x[i] - bx.lo_m < near, wx && bx.hi_m - s_.x[i] < near},
          {wy && s_.y[i] - by.lo_m < near, wy && by.hi_m - s_.y[i] < near}};
}

// A pair's separation has changed since the build by at most |D_a - D_b|, D the displacements
// (an image's is its source's, mirrored across a wall), and |D_a - D_b| <= 2 max_k |D_k - c|
// for any vector c. c = 0 gives the plain Verlet bound 2 max |D|; c = the centre of the box
// around all D gives 2 x the box's half-diagonal, the bound for gas in bulk motion: a tube whose
// shocked gas has moved by L and whose unshocked gas is at rest has a box L long and thin, so its
// lists last twice as long. The smaller of the two is taken. Mirrored displacements enter only
// for particles within the largest reach of a wall: any other's image is farther than every
// reach from every real particle, so it pairs with none. One pass of exact reductions (max,
// min) in fixed chunks, so the result does not depend on the threads.
double GasDynamics::pair_drift_bound() const {
  const std::size_t n = s_.count;
  if (n == 0) return 0.0;
  constexpr double kInf = std::numeric_limits<double>::infinity();
  struct Box {
    double r2 = 0.0, x_lo = kInf, x_hi = -kInf, y_lo = kInf, y_hi = -kInf;
    void add(double dx, double dy) {
      r2 = std::max(r2, dx * dx + dy * dy);
      x_lo = std::min(x_lo, dx);
      x_hi = std::max(x_hi, dx);
      y_lo = std::min(y_lo, dy);
      y_hi = std::max(y_hi, dy);
    }
  };
  const std::vector<Box> part = rb::chunk_results(n, [&](std::size_t b, std::size_t e) {
    Box box;
    for (std::size_t i = b; i < e; ++i) {
      const double dx = s_.x[i] - x_build_[i], dy = s_.y[i] - y_build_[i];
      box.add(dx, dy);
      const WallsNear w = walls_near(i);
      const bool nx = w.x[0] || w.x[1], ny = w.y[0] || w.y[1];
      if (nx) box.add(-dx, dy);
      if (ny) box.add(dx, -dy);
      if (nx && ny) box.add(-dx, -dy);
    }
    return box;
  });
  Box all;
  for (const Box& p : part) {
    all.r2 = std::max(all.r2, p.r2);
    all.x_lo = std::min(all.x_lo, p.x_lo);
    all.x_hi = std::max(all.x_hi, p.x_hi);
    all.y_lo = std::min(all.y_lo, p.y_lo);
    all.y_hi = std::max(all.y_hi, p.y_hi);
  }
  const double hx = 0.5 * (all.x_hi - all.x_lo), hy = 0.5 * (all.y_hi - all.y_lo);
  return 2.0 * std::sqrt(std::min(all.r2, hx * hx + hy * hy));
}

// The local form of the bound. A pair whose build separation d0 was beyond its rows can only
// have come within a reach (at most reach_max_ - pad_) if d0 < reach_max_ - pad_ + G, G the
// global bound above; with cells of side L >= reach_max_ + G laid over the build positions,
// such a pair lies in one cell or two adjacent ones. In each cell the displacements have a box,
// and |D_a - D_b| is at most the distance between the far corners of the two boxes; the bound
// is the largest of these over adjacent cells. A gas that expands or rotates moves a
// neighbourhood far less than it moves its edge. Images enter as the global bound has them:
// mirrored points (build position and displacement mirrored) for particles within reach_max_
// of a wall; a periodic axis wraps its cells around (one cell across if fewer than three fit).
// The grid spans the build positions (their box, from the rebuild) and a reach beyond each
// wall; points outside it are clamped into its edge cells, which only merges cells (points in
// adjacent cells stay in the same or adjacent ones). The boxes are exact minima and maxima,
// filled in particle order: the bound does not depend on the threads.
namespace {
constexpr double kNoBox = std::numeric_limits<double>::infinity();
}  // namespace

void GasDynamics::build_drift_grid() {
  const std::size_t n = s_.count;
  DriftGrid& g = drift_;
  if (n == 0) return;
  const auto [x_lo, x_hi] = std::minmax_element(x_build_.begin(), x_build_.end());
  const auto [y_lo, y_hi] = std::minmax_element(y_build_.begin(), y_build_.end());
  g.lo = {*x_lo, *y_lo};
  g.hi = {*x_hi, *y_hi};
  for (int k = 0; k < 2; ++k) {
    const AxisBoundary& ab = k == 0 ? bounds_.x : bounds_.y;
    if (ab.kind == BoundaryKind::walls) {
      g.lo[k] = std::min(g.lo[k], ab.lo_m - reach_max_);
      g.hi[k] = std::max(g.hi[k], ab.hi_m + reach_max_);
    } else if (ab.kind == BoundaryKind::periodic) {
      g.lo[k] = ab.lo_m;
      g.hi[k] = ab.hi_m;
    }
  }
}

void GasDynamics::collect_mirrored_points() {
  DriftGrid& g = drift_;
  g.mirrored.clear();
  const AxisBoundary &bx = bounds_.x, &by = bounds_.y;
  if (bx.kind != BoundaryKind::walls && by.kind != BoundaryKind::walls) return;
  for (std::size_t i = 0; i < s_.count; ++i) {
    const WallsNear w = walls_near(i);
    const bool(&on_x)[2] = w.x;
    const bool(&on_y)[2] = w.y;
    if (!(on_x[0] || on_x[1] || on_y[0] || on_y[1])) continue;
    const double xb = x_build_[i], yb = y_build_[i];
    const double dx = s_.x[i] - xb, dy = s_.y[i] - yb;
    const double mx[2] = {2.0 * bx.lo_m - xb, 2.0 * bx.hi_m - xb};
    const double my[2] = {2.0 * by.lo_m - yb, 2.0 * by.hi_m - yb};
    for (int a = 0; a < 2; ++a) {
      if (on_x[a]) g.mirrored.push_back({mx[a], yb, -dx, dy});
      if (on_y[a]) g.mirrored.push_back({xb, my[a], dx, -dy});
      for (int b = 0; b < 2; ++b)
        if (on_x[a] && on_y[b]) g.mirrored.push_back({mx[a], my[b], -dx, -dy});
    }
  }
}

double GasDynamics::cell_drift_bound(double cell_m) {
  const std::size_t n = s_.count;
  DriftGrid& g = drift_;
  // Cells of side cell_m from the grid's low corner; a periodic axis in whole cells of its
  // period. At most about one cell per point: larger cells keep the bound valid, only less
  // tight.
  const double cap = static_cast<double>(n + g.mirrored.size()) + 16.0;
  if (!std::isfinite(g.hi[0] - g.lo[0]) || !std::isfinite(g.hi[1] - g.lo[1]) || !(cell_m > 0.0))
    return kNoBox;  // no grid to lay: the rows are rebuilt
  std::int64_t cells[2];
  double inv_width[2];
  bool wrap[2];
  for (;;) {
    for (int a = 0; a < 2; ++a) {
      const AxisBoundary& ab = a == 0 ? bounds_.x : bounds_.y;
      const double span = g.hi[a] - g.lo[a];
      if (ab.kind == BoundaryKind::periodic) {
        cells[a] = static_cast<std::int64_t>(std::floor(span / cell_m));
        if (cells[a] < 3) cells[a] = 1;
        inv_width[a] = static_cast<double>(cells[a]) / span;
      } else {
        cells[a] = static_cast<std::int64_t>(std::floor(span / cell_m)) + 1;
        inv_width[a] = 1.0 / cell_m;
      }
      wrap[a] = ab.kind == BoundaryKind::periodic && cells[a] > 1;
    }
    if (static_cast<double>(cells[0]) * static_cast<double>(cells[1]) <= cap) break;
    cell_m *= 1.5;
  }
  const double top[2] = {static_cast<double>(cells[0] - 1), static_cast<double>(cells[1] - 1)};
  auto cell_of = [&](double x, double y) {
    const double fx = std::clamp(std::floor((x - g.lo[0]) * inv_width[0]), 0.0, top[0]);
    const double fy = std::clamp(std::floor((y - g.lo[1]) * inv_width[1]), 0.0, top[1]);
    return static_cast<std::size_t>(fx) +
           static_cast<std::size_t>(cells[0]) * static_cast<std::size_t>(fy);
  };
  g.box.assign(static_cast<std::size_t>(cells[0] * cells[1]), Box{});
  for (std::size_t i = 0; i < n; ++i) {
    const double xb = x_build_[i], yb = y_build_[i];
    g.box[cell_of(xb, yb)].widen(s_.x[i] - xb, s_.y[i] - yb);
  }
  for (const DriftGrid::Point& p : g.mirrored) g.box[cell_of(p.x, p.y)].widen(p.dx, p.dy);
  double worst2 = 0.0;
  for (std::int64_t iy = 0; iy < cells[1]; ++iy)
    for (std::int64_t ix = 0; ix < cells[0]; ++ix) {
      const Box& c1 = g.box[static_cast<std::size_t>(ix + cells[0] * iy)];
      if (c1.empty()) continue;
      for (std::int64_t oy = -1; oy <= 1; ++oy)
        for (std::int64_t ox = -1; ox <= 1; ++ox) {
          std::int64_t jx = ix + ox, jy = iy + oy;
          if (wrap[0]) jx = (jx + cells[0]) % cells[0];
          if (wrap[1]) jy = (jy + cells[1]) % cells[1];
          if (jx < 0 || jx >= cells[0] || jy < 0 || jy >= cells[1]) continue;
          const Box& c2 = g.box[static_cast<std::size_t>(jx + cells[0] * jy)];
          if (c2.empty()) continue;
          const double sx = std::max(c1.x_hi - c2.x_lo, c2.x_hi - c1.x_lo);
          const double sy = std::max(c1.y_hi - c2.y_lo, c2.y_hi - c1.y_lo);
          worst2 = std::max(worst2, sx * sx + sy * sy);
        }
    }
  return std::sqrt(worst2);
}

GasDynamics::DriftBound GasDynamics::drift_bounds() {
  DriftBound d;
  d.global = d.bound = pair_drift_bound();
  if (d.bound < pad_) return d;
  collect_mirrored_points();
  // Each local bound B covers the pairs within reach_max_ + B (the rest cannot have come within
  // a reach), so a smaller B allows smaller cells, and those a smaller B again.
  for (int pass = 0; pass < 4 && d.bound >= pad_; ++pass) {
    const double next = cell_drift_bound(reach_max_ + d.bound);
    const bool gain = next < 0.9 * d.bound;
    d.bound = std::min(d.bound, next);
    if (!gain) break;
  }
  return d;
}

void GasDynamics::update_neighbours() {
  if (lists_valid_) {
    const double t_start = now_s();
    const DriftBound d = drift_bounds();
    drift_now_ = d.bound;
    if (d.bound >= pad_)
      lists_valid_ = false;
    else if (d.global >= pad_)
      ++stats_.rows_kept_by_cells;
    stats_.time_drift_test_s += now_s() - t_start;
  }
  if (!lists_valid_) {
    rebuild();
  } else {
    refresh_image_kinematics();
  }
}

void GasDynamics::make_images() {
  images_.clear();
  const std::size_t n = s_.count;
  auto reach_of = [&](std::size_t i) { return reach_build_[i] + pad_; };
  // An image across a face at distance d_j behind it is at least d_i + d_j from a real particle
  // i at distance d_i in front of it, so it can be a neighbour only if d_j < max(L, R_j) with
  // L = max_i (R_i - d_i) the deepest reach across the face (R = reach + pad). L follows the
  // particles at the face, not the largest smoothing length anywhere (the hot, rarefied centre
  // of a blast would otherwise image most of the box).
  struct FaceReach {
    double lo = 0.0, hi = 0.0;
  };
  auto face_reach = [&](int axis) {
    const AxisBoundary& ab = axis == 0 ? bounds_.x : bounds_.y;
    const std::vector<double>& q = axis == 0 ? s_.x : s_.y;
    FaceReach f;
    f.lo = rb::ordered_max(n, [&](std::size_t b, std::size_t e) {
      double m = 0.0;
      for (std::size_t i = b; i < e; ++i) m = std::max(m, reach_of(i) - (q[i] - ab.lo_m));
      return m;
    });
    f.hi = rb::ordered_max(n, [&](std::size_t b, std::size_t e) {
      double m = 0.0;
      for (std::size_t i = b; i < e; ++i) m = std::max(m, reach_of(i) - (ab.hi_m - q[i]));
      return m;
    });
    return f;
  };
  // Images as transforms of real particles. Each bounded axis scans the real particles and then
  // the images made so far (so a corner gets the image of an image), in fixed chunks whose
  // results are joined in chunk order: the same list, in the same order, on any thread count.
  for (const int axis : {0, 1}) {
    const AxisBoundary& ab = axis == 0 ? bounds_.x : bounds_.y;
    if (ab.kind == BoundaryKind::open) continue;
    const double len = ab.hi_m - ab.lo_m;
    const FaceReach f = face_reach(axis);
    const double rmax = reach_max_;  // max over i of reach_of(i), set by rebuild()
    if (ab.kind == BoundaryKind::walls && std::max(f.lo, f.hi) >= len)
      throw std::runtime_error("sph: walls closer together than one neighbour layer");
    // A periodic axis narrower than the layer (a thin strip whose gas has expanded) needs
    // images several periods away.
    const int periods = ab.kind == BoundaryKind::periodic
                            ? static_cast<int>(std::ceil(std::max({f.lo, f.hi, rmax}) / len))
                            : 1;
    const std::size_t n_now = n + images_.size();
    auto scan = [&](std::size_t b, std::size_t e) {
      std::vector<Image> out;
      for (std::size_t k = b; k < e; ++k) {
        const Image src =
            k < n ? Image{static_cast<std::uint32_t>(k), 1.0, 0.0, 1.0, 0.0} : images_[k - n];
        const std::size_t i = src.source;
        const double q = axis == 0 ? src.sx * s_.x[i] + src.ox : src.sy * s_.y[i] + src.oy;
        const double own = reach_of(i);
        auto push = [&](double sc, double o) {
          Image img = src;
          if (axis == 0) {
            img.sx = sc * src.sx;
            img.ox = sc * src.ox + o;
          } else {
            img.sy = sc * src.sy;
            img.oy = sc * src.oy + o;
          }
          out.push_back(img);
        };
        // Seen across lo: the particle's image lands below lo (a mirror of a particle near lo,
        // or the periodic copy of one near hi); across hi likewise.
        const double need_lo = std::max(f.lo, own), need_hi = std::max(f.hi, own);
        if (ab.kind == BoundaryKind::periodic) {
          for (int m = 0; m < periods; ++m) {
            if (q - ab.lo_m + m * len < need_hi) push(1.0, (m + 1) * len);
            if (ab.hi_m - q + m * len < need_lo) push(1.0, -(m + 1) * len);
          }
        } else {
          if (q - ab.lo_m < need_lo) push(-1.0, 2.0 * ab.lo_m);
          if (ab.hi_m - q < need_hi) push(-1.0, 2.0 * ab.hi_m);
        }
      }
      return out;
    };
    for (const std::vector<Image>& part : rb::chunk_results(n_now, scan))
      images_.insert(images_.end(), part.begin(), part.end());
  }
  s_.resize(n + images_.size());
  refresh_image_kinematics();
  set_image_identity();
}

void GasDynamics::refresh_image_kinematics() {
  const std::size_t n = s_.count;
  rb::parallel_for(images_.size(), [&](std::size_t b, std::size_t e) {
    for (std::size_t k = b; k < e; ++k) {
      const Image& im = images_[k];
      const std::size_t g = n + k, i = im.source;
      s_.x[g] = im.sx * s_.x[i] + im.ox;
      s_.y[g] = im.sy * s_.y[i] + im.oy;
      s_.vx[g] = im.sx * s_.vx[i];
      s_.vy[g] = im.sy * s_.vy[i];
    }
  });
}

// What an image is: its source's identity, material and mass (set once per rebuild). The loops
// take every other field of an image from its source's packs.
void GasDynamics::set_image_identity() {
  const std::size_t n = s_.count;
  rb::parallel_for(images_.size(), [&](std::size_t b, std::size_t e) {
    for (std::size_t k = b; k < e; ++k) {
      const std::size_t g = n + k, i = images_[k].source;
      s_.id[g] = s_.id[i];
      s_.material[g] = s_.material[i];
      s_.m[g] = s_.m[i];
    }
  });
}

void GasDynamics::rebuild() {
  ++stats_.rebuilds;
  pairs_valid_ = false;
  const double t_start = now_s();
  // Periodic axes: bring particles back into the box (only here, so displacements between
  // rebuilds stay continuous).
  for (const int axis : {0, 1}) {
    const AxisBoundary& ab = axis == 0 ? bounds_.x : bounds_.y;
    if (ab.kind != BoundaryKind::periodic) continue;
    std::vector<double>& q = axis == 0 ? s_.x : s_.y;
    const double len = ab.hi_m - ab.lo_m;
    rb::parallel_for(s_.count, [&](std::size_t b, std::size_t e) {
      for (std::size_t i = b; i < e; ++i) {
        if (q[i] < ab.lo_m)
          q[i] += len;
        else if (q[i] >= ab.hi_m)
          q[i] -= len;
      }
    });
  }
  const std::size_t n = s_.count;
  const double hsum = rb::ordered_sum(n, [&](std::size_t b, std::size_t e) {
    double t = 0.0;
    for (std::size_t i = b; i < e; ++i) t += s_.h[i];
    return t;
  });
  pad_ = params_.skin * kSupport * (n > 0 ? hsum / static_cast<double>(n) : 0.0);
  // Reach of each row: 2 h (1 + margin), and where the gas expands (div v > 0) also the growth
  // of h that div v predicts over the next reach_growth_steps steps (dh/dt = h div v / 2), so
  // that the rarefying centre of a blast does not outgrow its rows every few steps.
  reach_build_.resize(n);
  const double horizon = 0.5 * params_.reach_growth_steps * dt_;
  rb::parallel_for(n, [&](std::size_t b, std::size_t e) {
    for (std::size_t i = b; i < e; ++i) {
      const double g = s_.div_v[i] > 0.0 ? std::exp(std::min(s_.div_v[i] * horizon, 1.0)) : 1.0;
      reach_build_[i] = kSupport * s_.h[i] * (1.0 + params_.reach_margin) * g;
    }
  });
  reach_max_ = pad_ + rb::ordered_max(n, [&](std::size_t b, std::size_t e) {
                 double m = 0.0;
                 for (std::size_t i = b; i < e; ++i) m = std::max(m, reach_build_[i]);
                 return m;
               });
  make_images();
  const std::size_t nt = s_.total();
  std::vector<double>& reach = scratch_reach_;
  reach.resize(nt);
  std::copy(reach_build_.begin(), reach_build_.end(), reach.begin());
  rb::parallel_for(images_.size(), [&](std::size_t b, std::size_t e) {
    for (std::size_t k = b; k < e; ++k) reach[n + k] = reach_build_[images_[k].source];
  });
  // Rows padded to whole chunks with the dummy (the last pack entry).
  const rb::Csr& rows = rows_.build(std::span<const double>(s_.x.data(), nt),
                                    std::span<const double>(s_.y.data(), nt), reach, pad_, n,
                                    kLanes, static_cast<std::uint32_t>(nt));
  stats_.mean_row_length = n ? static_cast<double>(rows.item.size()) / static_cast<double>(n) : 0.0;
  x_build_.assign(s_.x.begin(), s_.x.begin() + static_cast<std::ptrdiff_t>(n));
  y_build_.assign(s_.y.begin(), s_.y.begin() + static_cast<std::ptrdiff_t>(n));
  build_drift_grid();
  drift_now_ = 0.0;
  vsig_.resize(n);
  nnb_.resize(n);
  lists_valid_ = true;
  stats_.time_rebuild_s += now_s() - t_start;
}

namespace {

/// Position of the dummy neighbour that pads rows to whole lanes: far enough that every kernel
/// term is exactly zero, near enough that squared distances stay finite.
constexpr double kFar = 1.0e100;

/// The density loop keeps the candidates within 2 h (1 + kCoverGrowth) of its first h, so that
/// Newton steps that grow h by less than this need no new pass over the row.
constexpr double kCoverGrowth = 0.05;
/// Growth of a neighbour's h during the density pass that the force pass's pairs allow for.
constexpr double kPairGrowth = 1.05;
/// The Riemann step's closing term takes a closing pair's speed times h_a / max(r, this h_a):
/// below it, twice the closing speed (beta = 2 of the viscosity scheme), so that particles
/// passing through each other, whose pair force vanishes at r = 0, do not stop the step.
constexpr double kClosingFloor = 0.5;

// The loops take their rows in chunks of GasDynamics::kLanes = 8 neighbours, neighbour k in
// lane k mod 8. A chunk is one eight-lane vector with AVX-512, else two four-lane vectors (lanes
// 0-3, then 4-7) with their own accumulators; totals add lanes in the same pairing either way
// (total below), so every build gives the same bits, and neither spills registers.
#if defined(__AVX512F__)
using V = simd::D8;
constexpr unsigned kParts = 1;
#else
using V = simd::D4;
constexpr unsigned kParts = 2;
#endif
constexpr unsigned kWidth = 8 / kParts;  ///< lanes per vector

inline V splat(double v) {
  return V{} + v;
}

// 1 where a neighbour at squared distance r2 lies within the particle's own support 2h (and is
// not the particle itself), else 0. The step's signal velocity is taken over these pairs only:
// a pair within the neighbour's larger support alone is coupled by the neighbour's kernel, and
// the neighbour's own step, C h_b / v_sig, which counts the same pair, bounds it. Counting it
// at the smaller h as well set the Sedov blast's step by dense-shell particles against the
// sound speed of the hot interior 4-6 of their h away (297 steps instead of 237).
inline V own_support(V r2, double inv_h) {
  return simd::select((r2 * (inv_h * inv_h) < kSupport * kSupport) & (r2 > 0.0), splat(1.0), V{});
}

/// Fields [first, first + 4) of base[idx[0 .. kWidth)].
template <class Pack>
inline void gather(const Pack* base, const std::uint32_t* idx, std::size_t first, V& c0, V& c1,
                   V& c2, V& c3) {
  if constexpr (kParts == 1)
    simd::gather8(base, idx, first, c0, c1, c2, c3);
  else
    simd::gather4(base, idx, first, c0, c1, c2, c3);
}

/// The first 16 fields of base[idx[0 .. kWidth)].
template <class Pack>
inline void gather16(const Pack* base, const std::uint32_t* idx, V (&f)[16]) {
  static_assert(sizeof(Pack) >= 16 * sizeof(double));
  if constexpr (kParts == 1) {
    simd::gather8x8(base, idx, 0, reinterpret_cast<V(&)[8]>(f[0]));
    simd::gather8x8(base, idx, 8, reinterpret_cast<V(&)[8]>(f[8]));
  } else {
    for (unsigned g = 0; g < 4; ++g)
      simd::gather4(base, idx, 4 * g, f[4 * g], f[4 * g + 1], f[4 * g + 2], f[4 * g + 3]);
  }
}

/// Sum of a chunk accumulator's eight lanes, ((l0 + l1) + (l2 + l3)) + ((l4 + l5) + (l6 + l7)).
template <unsigned N>
inline double total(const V (&a)[N]) {
  static_assert(N == kParts);
  if constexpr (N == 1)
    return simd::sum(a[0]);
  else
    return simd::sum(a[0]) + simd::sum(a[1]);
}
template <unsigned N>
inline double total_max(const V (&a)[N]) {
  if constexpr (N == 1)
    return simd::hmax(a[0]);
  else
    return std::max(simd::hmax(a[0]), simd::hmax(a[1]));
}
/// A force pass's per-particle chunk sums (both pair forms): force, heating, signal velocity.
struct PairSums {
  V fx[kParts] = {}, fy[kParts] = {}, du[kParts] = {}, vs[kParts] = {};
};
/// Particle i's acceleration, heating and step signal velocity from its row's sums; m and c its
/// mass and sound speed.
inline void store_pair_sums(GasStore& s, std::vector<double>& vsig, std::size_t i, double m,
                            double c, const PairSums& S) {
  s.ax[i] = total(S.fx) / m;
  s.ay[i] = total(S.fy) / m;
  s.du[i] = total(S.du);
  vsig[i] = std::max(c, total_max(S.vs));
}

/// total() of eight accumulators at once.
template <unsigned N>
inline std::array<double, 8> totals8(const V (&a)[N][8]) {
  std::array<double, 8> t;
  if constexpr (N == 1) {
    const simd::D8 s = simd::sum8(a[0]);
    for (int f = 0; f < 8; ++f) t[f] = s[f];
  } else {
    for (int f = 0; f < 8; ++f) t[f] = simd::sum(a[0][f]) + simd::sum(a[1][f]);
  }
  return t;
}

/// Particle i's row filtered to the pairs within either support, r < 2 max(h_a, h_b) (from the
/// reach pack's x, y, 1/h), padded to whole chunks with the dummy; returns the count. The force
/// passes use it when an h outgrew the density pass's pair lists.
template <class Reach>
inline std::uint32_t compact_row(const Reach* rp, const std::uint32_t* nbr,
                                 const std::uint32_t* row_offset, std::size_t i,
                                 std::uint32_t dummy, std::vector<std::uint32_t>& act) {
  constexpr std::uint32_t lanes = kParts * kWidth;  // GasDynamics::kLanes
  act.resize(row_offset[i + 1] - row_offset[i] + lanes);
  std::uint32_t na = 0;
  const Reach& Ar = rp[i];
  for (std::uint32_t k = row_offset[i]; k < row_offset[i + 1]; k += kWidth) {
    V bx, by, b_ih, unused;
    gather(rp, nbr + k, 0, bx, by, b_ih, unused);
    const V dx = Ar.x - bx, dy = Ar.y - by;
    const V ih = simd::min(splat(Ar.inv_h), b_ih);
    na += simd::compress((dx * dx + dy * dy) * (ih * ih) < kSupport * kSupport, nbr + k,
                         act.data() + na);
  }
  while (na % lanes) act[na++] = dummy;
  return na;
}

/// The row loop of both force passes: particles [b0, e0) two at a time, their chunks
/// interleaved (independent chains of dependent operations, which the processor overlaps);
/// pairs_of(i, scratch, n) gives particle i's pair list and its length, chunk(A, idx, sums,
/// part) adds one chunk part, finish(i, sums) stores the totals. Each particle's sums are the
/// same as alone.
template <class Sums, class Pack, class PairsOf, class Chunk, class Finish>
inline void interleaved_rows(const Pack* fp, std::size_t b0, std::size_t e0,
                             std::vector<std::uint32_t>& act_a, std::vector<std::uint32_t>& act_b,
                             PairsOf&& pairs_of, Chunk&& chunk, Finish&& finish) {
  for (std::size_t i = b0; i < e0; i += 2) {
    const bool two = i + 1 < e0;
    std::uint32_t na_a = 0, na_b = 0;
    const std::uint32_t* pa = pairs_of(i, act_a, na_a);
    const std::uint32_t* pb = two ? pairs_of(i + 1, act_b, na_b) : pa;
    const Pack& A = fp[i];
    const Pack& B = fp[two ? i + 1 : i];
    Sums sa, sb;
    const std::uint32_t n_max = std::max(na_a, na_b);
    for (std::uint32_t k = 0; k < n_max; k += kParts * kWidth)  // GasDynamics::kLanes
      for (unsigned part = 0; part < kParts; ++part) {
        if (k < na_a) chunk(A, pa + k + part * kWidth, sa, part);
        if (k < na_b) chunk(B, pb + k + part * kWidth, sb, part);
      }
    finish(i, sa);
    if (two) finish(i + 1, sb);
  }
}
}  // namespace

// The density pass's pack of every particle and image, and the far dummy that pads the rows.
// With Dissipation::riemann the acceleration slots carry u (and 0): the same gradient sums then
// give grad u, for the pressure gradient the reconstruction needs (the switch that needs the
// acceleration gradient is not used).
void GasDynamics::fill_density_pack() {
  const std::size_t n = s_.count, nt = s_.total();
  const bool riemann = params_.dissipation == Dissipation::riemann;
  dpack_.resize(nt + 1);
  rb::parallel_for(n, [&](std::size_t b, std::size_t e) {
    for (std::size_t j = b; j < e; ++j)
      dpack_[j] = {s_.x[j],
                   s_.y[j],
                   s_.m[j],
                   s_.h[j],
                   s_.vx[j],
                   s_.vy[j],
                   riemann ? s_.u[j] : s_.ax[j],
                   riemann ? 0.0 : s_.ay[j]};
  });
  // Images: their refreshed kinematics, the source's mass and mirrored acceleration.
  rb::parallel_for(images_.size(), [&](std::size_t b, std::size_t e) {
    for (std::size_t k = b; k < e; ++k) {
      const Image& im = images_[k];
      const std::size_t g = n + k, i = im.source;
      dpack_[g] = {s_.x[g],
                   s_.y[g],
                   s_.m[i],
                   s_.h[i],
                   s_.vx[g],
                   s_.vy[g],
                   riemann ? s_.u[i] : im.sx * s_.ax[i],
                   riemann ? 0.0 : im.sy * s_.ay[i]};
    }
  });
  dpack_[nt] = {kFar, kFar, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0};
}

// Density, h, Omega and velocity gradients for every real particle (P12 Sec. 2.4), then the
// viscosity switch. The Newton iteration on h sweeps the row's candidates within the cover
// radius with the density sums only; the gradient sums are taken once, at the final h. Each
// sweep runs in kLanes lanes (neighbour k goes to lane k mod kLanes, and the lanes are added in
// a fixed order), so the compiler can use vector instructions and the result does not depend
// on whether it does.
template <class K>
void GasDynamics::density_pass(bool& need_rebuild) {
  const std::size_t n = s_.count;
  const double eta2 = params_.eta * params_.eta;
  const double tol = params_.h_tolerance;
  const int max_it = params_.h_max_iterations;
  const double dt = dt_;
  const SchemeParams& prm = params_;
  // Per-particle outcome, summed after the parallel loop: passes, and bits 0 rebuild needed,
  // 1 not converged, 2 near the h cap (soft_cap acting), 3 Omega floored.
  std::vector<std::uint32_t>& passes = scratch_passes_;
  std::vector<std::uint8_t>& state = scratch_state_;
  passes.assign(n, 0);
  state.assign(n, 0);
  const std::size_t nt = s_.total();
  c00_.resize(n);
  exposed_.resize(n);
  c01_.resize(n);
  c11_.resize(n);
  blend_.resize(n);
  scratch_ratio_.resize(n);
  // With Dissipation::riemann the pack's acceleration slots carry u (fill_density_pack).
  const bool riemann = params_.dissipation == Dissipation::riemann;
  if (riemann)
    for (auto* v :
         {&grad_rho_x_, &grad_rho_y_, &grad_p_x_, &grad_p_y_, &gv00_, &gv01_, &gv11_, &gamma1_})
      v->resize(n);
  fill_density_pack();
  const DensityPack* dp = dpack_.data();
  pairs_.resize(rows_.rows().item.size());
  pairs_len_.resize(n);
  std::uint32_t* pair_out = pairs_.data();
  const std::uint32_t* nbr = rows_.rows().item.data();
  const std::uint32_t* row_offset = rows_.rows().offset.data();
  const double w0 = K::w(0.0);
  const double accept = std::sqrt(tol);
  const double inv_hmax = 1.0 / h_max_;
  const std::uint32_t dummy = static_cast<std::uint32_t>(nt);
  rb::parallel_for_balanced(
      n,
      [&](std::size_t b, std::size_t e) {
        // The row's candidates within the cover radius 2 h_c (h_c >= every h swept) or within
        // 2 kPairGrowth h_b0 of the neighbour's own starting h, as contiguous lanes: index,
        // separation, distance and mass, padded with the dummy (r = kFar, m = 0). The sweeps and
        // the gradient sums need no other candidate (W = 0 beyond 2h; the candidates kept for
        // their own h add exact zeros), so the Newton iteration reads them without a gather or a
        // square root. The indices are written to the particle's slot of the rows: the same
        // list serves the force pass, which needs every b within 2 max(h_a, h_b) (pairs_).
        std::vector<double> adx, ady, ar, am;
        for (std::size_t i = b; i < e; ++i) {
          const DensityPack& me = dp[i];
          const double xi = me.x, yi = me.y, vxi = me.vx, vyi = me.vy;
          const double axi = me.ax, ayi = me.ay, mi = me.m;
          const std::uint32_t k0 = row_offset[i], k1 = row_offset[i + 1];
          const std::size_t room = k1 - k0 + 2 * kLanes;
          // The candidates' indices go to the particle's slot of the rows, where the force
          // pass finds them.
          std::uint32_t* const act = pair_out + k0;
          if (adx.size() < room) {
            adx.resize(room);
            ady.resize(room);
            ar.resize(room);
            am.resize(room);
          }
          std::uint32_t na = 0;
          double h_cover = 0.0;
          // Both helpers are forced inline: as calls (which the compiler's unit-wide inlining
          // budget chose for `cover` after an unrelated change elsewhere in this file) the
          // loop's state goes through memory and the pass is 15-20 % slower.
          auto cover = [&](double h) __attribute__((always_inline)) {
            h_cover = h * (1.0 + kCoverGrowth);
            na = 0;
            for (std::uint32_t k = k0; k < k1; k += kWidth) {
              V ox, oy, om, oh;
              gather(dp, nbr + k, 0, ox, oy, om, oh);
              const V dx = xi - ox, dy = yi - oy;
              const V r2 = dx * dx + dy * dy;
              // Within 2 h_cover for the sums; within 2 kPairGrowth h_b0 for the force pass.
              const V hp = simd::max(splat(h_cover), kPairGrowth * oh);
              const auto in = r2 < (kSupport * kSupport) * (hp * hp);
              simd::compress(in, dx, adx.data() + na);
              simd::compress(in, dy, ady.data() + na);
              simd::compress(in, simd::sqrt(r2), ar.data() + na);
              simd::compress(in, om, am.data() + na);
              na += simd::compress(in, nbr + k, act + na);
            }
            // Pad to whole chunks with the dummy (whole-vector stores; the arrays have room; the
            // indices only up to the next whole chunk, which the row's slot holds).
            for (unsigned part = 0; part < kParts; ++part) {
              const std::uint32_t c = na + part * kWidth;
              simd::store(adx.data() + c, V{});
              simd::store(ady.data() + c, V{});
              simd::store(am.data() + c, V{});
              simd::store(ar.data() + c, splat(kFar));
            }
            while (na % kLanes) act[na++] = dummy;
            pairs_len_[i] = na;
          };
          // rho(h) and d rho / dh: rho = sigma/h^2 sum m w,
          // d rho / dh = -sigma/h^3 sum m (2 w + q w').
          auto density_sums = [&](double h, double& rho, double& drho_dh)
              __attribute__((always_inline)) {
            if (h > h_cover) cover(h);
            const double inv_h = 1.0 / h;
            V sw[kParts] = {}, sd[kParts] = {};
            for (std::uint32_t k = 0; k < na; k += kLanes)
              for (unsigned part = 0; part < kParts; ++part) {
                const std::uint32_t c = k + part * kWidth;
                const V om = simd::load<V>(am.data() + c);
                const V q = simd::load<V>(ar.data() + c) * inv_h;
                const V w = K::w(q);
                sw[part] += om * w;
                sd[part] += om * (2.0 * w + q * K::dw(q));
              }
            const double cw = K::kSigma * inv_h * inv_h;
            rho = cw * (mi * w0 + total(sw));
            drho_dh = -cw * inv_h * (2.0 * mi * w0 + total(sd));
          };
          double h = s_.h[i];
          double rho = 0.0, drho_dh = 0.0;
          bool converged = false;
          int it = 1;
          density_sums(h, rho, drho_dh);
          for (;;) {
            const SoftCap cap = soft_cap(h * inv_hmax);
            const double rho_h = cap.phi * (mi * eta2 / (h * h));
            const double f = rho - rho_h;
            const double fp = drho_dh + cap.slope * rho_h / h;
            double h_new = fp > 0.0 ? h - f / fp : (f > 0.0 ? 0.8 * h : 1.25 * h);
            h_new = std::clamp(h_new, 0.7 * h, 1.4 * h);
            // Approach the asymptote h_max by at most half the gap per iteration.
            h_new = std::min(h_new, 0.5 * (h + h_max_));
            const double step = std::abs(h_new - h);
            if (step < tol * h) {
              converged = true;
              break;
            }
            if (step < accept * h) {
              // Newton converges quadratically: after a step of relative size s < sqrt(tol) the
              // error is about s^2 h < tol h, so h_new needs no further density sweep (the
              // gradient sweep below takes rho and Omega at h_new).
              h = h_new;
              converged = true;
              break;
            }
            if (it >= max_it) break;  // keep the last swept h: rho stays consistent with it
            h = h_new;
            density_sums(h, rho, drho_dh);
            ++it;
          }
          const SoftCap cap = soft_cap(h * inv_hmax);
          const bool capped = cap.phi < 1.0;
          passes[i] = static_cast<std::uint32_t>(it + 1);
          if (h > h_cover) cover(h);
          // Gradient sums at the final h: T = sum (-m F / r) d d^T, Dv = sum (-m F / r) v_ij d^T
          // and Da likewise (d = x_i - x_j), W = sum m W d d^T (IAD), and the neighbour count.
          const double inv_h = 1.0 / h, support = kSupport * h;
          // Accumulators, added in groups of eight (simd::sum8): the kernel sums sw, sd, W00, W01,
          // W11, T00, T01, T11, then the velocity and acceleration gradients.
          V ka[kParts][8] = {}, ga[kParts][8] = {};
          V grx_sum[kParts] = {}, gry_sum[kParts] = {};  // sum (-m F / r / cf) d (riemann)
          V fmx[kParts] = {}, fmy[kParts] = {};          // first moment sum m W d (exposure)
          unsigned cnt = 0;
          for (std::uint32_t k0c = 0; k0c < na; k0c += kLanes)
            for (unsigned part = 0; part < kParts; ++part) {
              const std::uint32_t k = k0c + part * kWidth;
              V ovx, ovy, oax, oay;
              gather(dp, act + k, 4, ovx, ovy, oax, oay);
              const V dx = simd::load<V>(adx.data() + k), dy = simd::load<V>(ady.data() + k);
              const V r = simd::load<V>(ar.data() + k), om = simd::load<V>(am.data() + k);
              cnt += static_cast<unsigned>(__builtin_popcount(simd::bits(r < support)));
              const V q = r * inv_h;
              const V wq = K::w(q), dwq = K::dw(q);
              ka[part][0] += om * wq;
              ka[part][1] += om * (2.0 * wq + q * dwq);
              const V mw = om * wq;
              ka[part][2] += mw * dx * dx;
              ka[part][3] += mw * dx * dy;
              ka[part][4] += mw * dy * dy;
              fmx[part] += mw * dx;
              fmy[part] += mw * dy;
              // -m F / r / cf (>= 0); r = 0 only for the row's own duplicates, which do not occur.
              const V g = -om * dwq / simd::select(r > 0.0, r, splat(1.0));
              ka[part][5] += g * dx * dx;
              ka[part][6] += g * dx * dy;
              ka[part][7] += g * dy * dy;
              const V dvx = vxi - ovx, dvy = vyi - ovy;
              ga[part][0] += g * dvx * dx;
              ga[part][1] += g * dvx * dy;
              ga[part][2] += g * dvy * dx;
              ga[part][3] += g * dvy * dy;
              const V dax = axi - oax, day = ayi - oay;
              ga[part][4] += g * dax * dx;
              ga[part][5] += g * dax * dy;
              ga[part][6] += g * day * dx;
              ga[part][7] += g * day * dy;
              if (riemann) {
                grx_sum[part] += g * dx;
                gry_sum[part] += g * dy;
              }
            }
          const std::array<double, 8> ks = totals8(ka), gs = totals8(ga);
          const double cw = K::kSigma * inv_h * inv_h, cf = cw * inv_h;
          rho = cw * (mi * w0 + ks[0]);
          drho_dh = -cf * (2.0 * mi * w0 + ks[1]);
          const double W00 = cw * ks[2], W01 = cw * ks[3], W11 = cw * ks[4];
          const double T00 = cf * ks[5], T01 = cf * ks[6], T11 = cf * ks[7];
          const double V00 = cf * gs[0], V01 = cf * gs[1];
          const double V10 = cf * gs[2], V11 = cf * gs[3];
          const double A00 = cf * gs[4], A01 = cf * gs[5];
          const double A10 = cf * gs[6], A11 = cf * gs[7];
          // Omega = 1 - (dh/drho) (d rho_sum/dh) with h(rho) the soft cap's: the grad-h term
          // scaled by its share s, which falls from 1 to 0 as h nears h_max.
          double omega = 1.0 + cap.share * (h * drho_dh / (2.0 * rho));
          if (omega < kOmegaFloor) {
            omega = kOmegaFloor;
            state[i] |= 8;
          }
          if (capped) state[i] |= 4;
          if (!converged) state[i] |= 2;
          if (kSupport * h > reach_build_[i]) state[i] |= 1;
          s_.h[i] = h;
          s_.rho[i] = rho;
          s_.omega[i] = omega;
          nnb_[i] = cnt;
          {
            // Exposure: the kernel-weighted mean of d = x_i - x_j over the support (the particle
            // itself included, d = 0) is about 0 inside gas and 0.25-0.3 h at a free surface. A
            // capped h means the gas around has thinned out: exposed as well.
            const double fx = total(fmx), fy = total(fmy), sw = mi * w0 + ks[0];
            const double lim = kExposedOffset * h * sw;
            exposed_[i] = capped || fx * fx + fy * fy > lim * lim;
          }
          // Velocity gradient G = Dv T^-1 (exact for linear fields, CD10 Eq. 16); fall back to the
          // plain SPH estimate (T = rho Omega I) when T is near singular (a particle with few or
          // collinear neighbours at a free surface).
          const double det = T00 * T11 - T01 * T01;
          double i00, i01, i11;
          if (det > 1e-6 * (T00 + T11) * (T00 + T11) && det > 0.0) {
            i00 = T11 / det;
            i11 = T00 / det;
            i01 = -T01 / det;
          } else {
            const double sc = 1.0 / (rho * omega);
            i00 = i11 = sc;
            i01 = 0.0;
          }
          // T = sum m (x_j - x_i) (x) grad_i W ~ rho I and Dv = sum m (v_j - v_i) (x) grad_i W, so
          // that grad v = Dv T^-1 exactly for a linear velocity field.
          const double g00 = V00 * i00 + V01 * i01, g01 = V00 * i01 + V01 * i11;
          const double g10 = V10 * i00 + V11 * i01, g11 = V10 * i01 + V11 * i11;
          const double div = g00 + g11, curl = g10 - g01;
          const double diva = (A00 * i00 + A01 * i01) + (A10 * i01 + A11 * i11);
          s_.div_v[i] = div;
          s_.curl_v[i] = curl;
          {
            // IAD matrix with V_b ~ m_b / rho_a: C = rho_a [sum m W d d^T]^-1, scaled by 1 - f, the
            // IAD share. C amplifies the error of any gradient by 1 / lambda_min of that matrix:
            // where the neighbourhood is nearly one-dimensional (the detaching edge of a gas
            // expanding into vacuum, a lone row) the ratio r = lambda_min / lambda_max drops to
            // 1e-9 and round-off in the positions became forces far beyond the physical ones. There
            // the gradient blends smoothly into the kernel gradient (f -> 1, SchemeParams).
            const double dw = W00 * W11 - W01 * W01, tr = W00 + W11;
            const double hd = 0.5 * (W00 - W11);
            const double disc = std::sqrt(hd * hd + W01 * W01);
            const double lmax = 0.5 * tr + disc;
            const double ratio = lmax > 0.0 ? std::max(0.5 * tr - disc, 0.0) / lmax : 0.0;
            scratch_ratio_[i] = ratio;
            // Near the cap the gradient blends into the kernel gradient (soft_cap).
            double f = cap.kernel_share;
            if (ratio < prm.iad_blend_hi) {
              const double t =
                  std::max(ratio - prm.iad_blend_lo, 0.0) / (prm.iad_blend_hi - prm.iad_blend_lo);
              f = std::max(f, 1.0 - t * t * (3.0 - 2.0 * t));
            }
            blend_[i] = f;
            if (f < 1.0 && dw > 0.0) {
              const double sc = (1.0 - f) * rho / dw;
              c00_[i] = sc * W11;
              c11_[i] = sc * W00;
              c01_[i] = -sc * W01;
            } else {
              c00_[i] = c11_[i] = c01_[i] = 0.0;
              blend_[i] = 1.0;
            }
          }
          // Cullen & Dehnen 2010 switch (Phantom Eqs. 46-48) with the sound speed of the new state:
          // d(div v)/dt = div a - tr(grad v . grad v) (CD10 Eq. 9), a from the previous force pass.
          const double ddiv_dt = diva - (g00 * g00 + 2.0 * g01 * g10 + g11 * g11);
          const EosState st = evaluate(eos_[s_.material[i]], rho, s_.u[i]);
          s_.p[i] = st.pressure_pa;
          s_.cs[i] = st.sound_speed_m_per_s;
          if (riemann) {
            // grad rho of the summation density, sum_b m_b grad_a W_ab(h_a); grad u by the
            // linear-exact estimator (from the u in the acceleration slots, as grad v); grad P
            // = (dP/drho)_u grad rho + (dP/du)_rho grad u from the EOS. The velocity gradient
            // enters the reconstruction only as e.G e along pair lines, so its symmetric part is
            // kept.
            const double grx = -cf * total(grx_sum), gry = -cf * total(gry_sum);
            const double gux = A00 * i00 + A01 * i01, guy = A00 * i01 + A01 * i11;
            grad_rho_x_[i] = grx;
            grad_rho_y_[i] = gry;
            grad_p_x_[i] = st.dp_drho_m2_per_s2 * grx + st.dp_du_kg_per_m3 * gux;
            grad_p_y_[i] = st.dp_drho_m2_per_s2 * gry + st.dp_du_kg_per_m3 * guy;
            gv00_[i] = g00;
            gv01_[i] = g01 + g10;
            gv11_[i] = g11;
            gamma1_[i] = st.gamma1;
          } else if (prm.viscosity_switch) {
            const double c = st.sound_speed_m_per_s;
            const double xi_b = div * div / (div * div + curl * curl + 1e-300);
            const double A = xi_b * std::max(-ddiv_dt, 0.0);
            // CD10 write h for the kernel's support radius (their N_h = pi h^2 rho / m in 2D):
            // H = 2h here, in alpha_loc (CD10 Eq. 13) and in the decay time tau = H / (sigma c).
            const double H2 = kSupport * kSupport * h * h;
            const double a_loc = prm.alpha_max * H2 * A / (c * c + H2 * A + 1e-300);
            double alpha = s_.alpha[i];
            if (a_loc >= alpha) {
              alpha = a_loc;
            } else if (dt > 0.0 && c > 0.0 && alpha > prm.alpha_min) {
              // (At the floor the decay cannot go below it: alpha_min stays, exp or not.)
              const double tau = kSupport * h / (prm.alpha_decay * c);
              alpha = a_loc + (alpha - a_loc) * std::exp(-dt / tau);
            }
            s_.alpha[i] = std::max(alpha, prm.alpha_min);
          }
        }
      },
      256);
  bool pairs_ok = true;
  for (std::size_t i = 0; i < n; ++i) {
    if (s_.h[i] > kPairGrowth * dpack_[i].h0) pairs_ok = false;
    if (state[i] & 1) need_rebuild = true;
    stats_.density_passes += passes[i];
    if (state[i] & 2) ++stats_.h_not_converged;
    if (state[i] & 4) ++stats_.h_capped;
    if (state[i] & 8) ++stats_.omega_floored;
    if (blend_[i] > 0.0) ++stats_.iad_blended;
    stats_.iad_ratio_min = std::min(stats_.iad_ratio_min, scratch_ratio_[i]);
  }
  pairs_valid_ = pairs_ok;
}

// Pair forces (P12 Eqs. 35, 37 with grad-h; AV and conductivity as in Phantom Eqs. 39-43),
// summed per particle over its row: every pair is evaluated from both of its ends, with the
// same expression written so that swapping a and b negates the force and swaps the heating
// terms bit for bit (products and sums of exactly negated operands), hence momentum and the
// pair's energy exchange m_a du_a + m_b du_b = -v_ab . F_ab balance as in a pair loop, without
// storing pair results or a second gather pass.
template <class K, bool kIad>
void GasDynamics::force_pass() {
  const std::size_t n = s_.count, nt = s_.total();
  const double beta = params_.beta, alpha_u = params_.alpha_u;
  fpack_.resize(nt + 1);
  rpack_.resize(nt + 1);
  rb::parallel_for(n, [&](std::size_t b, std::size_t e) {
    for (std::size_t j = b; j < e; ++j) {
      rpack_[j] = {s_.x[j], s_.y[j], 1.0 / s_.h[j], 0.0};
      const double ro = s_.omega[j] * s_.rho[j];
      const double p_kernel = s_.p[j] / (ro * s_.rho[j]);
      const double p_iad = kIad ? s_.p[j] / (s_.rho[j] * s_.rho[j]) : 0.0;
      const double p_term = kIad ? blend_[j] * p_kernel : p_kernel;
      fpack_[j] = {s_.x[j],
                   s_.y[j],
                   s_.vx[j],
                   s_.vy[j],
                   1.0 / s_.h[j],
                   s_.m[j],
                   s_.cs[j],
                   s_.alpha[j] * s_.cs[j],
                   s_.u[j],
                   s_.p[j],
                   s_.rho[j],
                   p_term,
                   kIad ? p_iad * c00_[j] : 0.0,
                   kIad ? p_iad * c01_[j] : 0.0,
                   kIad ? p_iad * c11_[j] : 0.0,
                   1.0 / ro};
    }
  });
  // Images: the source's entry at the image's refreshed position and velocity; C transforms as
  // S C S with S = diag(sx, sy) under a mirror.
  rb::parallel_for(images_.size(), [&](std::size_t b, std::size_t e) {
    for (std::size_t k = b; k < e; ++k) {
      const Image& im = images_[k];
      const std::size_t g = n + k, i = im.source;
      ForcePack f = fpack_[i];
      f.x = s_.x[g];
      f.y = s_.y[g];
      f.vx = s_.vx[g];
      f.vy = s_.vy[g];
      f.c01 *= im.sx * im.sy;
      fpack_[g] = f;
      rpack_[g] = {s_.x[g], s_.y[g], rpack_[i].inv_h, 0.0};
    }
  });
  // The padding dummy: massless and far, with unit 1/h, rho and 1/(rho Omega) so no term is
  // 0 / 0.
  fpack_[nt] = {kFar, kFar, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 1.0};
  rpack_[nt] = {kFar, kFar, 1.0, 0.0};
  const ForcePack* fp = fpack_.data();
  const ReachPack* rp = rpack_.data();
  const std::uint32_t* nbr = rows_.rows().item.data();
  const std::uint32_t* row_offset = rows_.rows().offset.data();
  const std::uint32_t dummy = static_cast<std::uint32_t>(nt);
  const bool pairs_valid = pairs_valid_;
  const std::uint32_t* pair_rows = pairs_.data();
  const std::uint32_t* pair_len = pairs_len_.data();
  if (!pairs_valid) ++stats_.force_row_filters;
  rb::parallel_for_balanced(
      n,
      [&](std::size_t b0, std::size_t e0) {
        // Two particles at a time: their chunks are independent chains of dependent operations
        // (square root, division, kernel), so interleaving them lets the processor overlap one
        // particle's latency with the other's work. Each particle's sums are the same as alone.
        // Each particle's pairs come from the density pass (pairs_), or, if some h outgrew
        // them there, from its row filtered here to r < 2 max(h_a, h_b) (the row also holds the
        // skin's candidates). Either list holds every pair within either support, so a pair
        // that interacts is evaluated from both ends; a listed pair beyond both supports adds
        // exact zeros (W = F = 0 there, and v_sig is masked).
        std::vector<std::uint32_t> act_a, act_b;  // interacting neighbours, padded to whole lanes
        using Sums = PairSums;
        // One chunk part of particle A's row: idx points at kWidth neighbour indices.
        auto chunk = [&](const ForcePack& A, const std::uint32_t* idx, Sums& S, unsigned part)
            __attribute__((always_inline)) {
          V f[16];
          gather16(fp, idx, f);
          const V bx = f[0], by = f[1], bvx = f[2], bvy = f[3], b_ih = f[4], bm = f[5];
          const V bcs = f[6], b_acs = f[7], bu = f[8], bp = f[9], brho = f[10], b_pt = f[11];
          const V bc00 = f[12], bc01 = f[13], bc11 = f[14], b_iro = f[15];
          // Branch-free: F = 0 beyond both supports, and the viscous terms carry min(w, 0).
          const V dx = A.x - bx, dy = A.y - by;
          const V r2 = dx * dx + dy * dy;
          const V r = simd::sqrt(r2);
          const V inv_r = simd::select(r2 > 0.0, 1.0 / r, V{});
          const V ex = dx * inv_r, ey = dy * inv_r;
          const V fa = kernel_f_inv<K>(r, A.inv_h), fb = kernel_f_inv<K>(r, b_ih);
          const V vxab = A.vx - bvx, vyab = A.vy - bvy;
          const V w = vxab * ex + vyab * ey;
          const V wn = simd::min(w, V{});
          // Viscous terms q / (Omega rho^2) with q = -rho v_sig w / 2,
          // v_sig = alpha c - beta w.
          const V va = -0.5 * (A.alpha_cs - beta * wn) * wn * A.inv_rho_omega;
          const V vb = -0.5 * (b_acs - beta * wn) * wn * b_iro;
          // The signal velocity over the pairs within a's own support (a pair beyond it but
          // within b's limits b's step, by b's h).
          const V vsig = own_support(r2, A.inv_h) * (simd::max(splat(A.cs), bcs) - beta * wn);
          const V mm = A.m * bm;
          V fx, fy, du;
          if constexpr (kIad) {
            // Pressure with the blended gradient
            // (1 - f_a) C_a (x_b - x_a) W_ab(h_a) + f_a grad_a W_ab (both pointing to b):
            // the IAD part with c = (1 - f) P / rho^2 C, and the kernel part,
            // f P / (Omega rho^2), added to the viscous term, which has the kernel gradient.
            const V wa = kernel_w_inv<K>(r, A.inv_h), wb = kernel_w_inv<K>(r, b_ih);
            const V ax_ = -(A.c00 * dx + A.c01 * dy) * wa;
            const V ay_ = -(A.c01 * dx + A.c11 * dy) * wa;
            const V bx_ = -(bc00 * dx + bc01 * dy) * wb;
            const V by_ = -(bc01 * dx + bc11 * dy) * wb;
            const V ta = A.p_term + va, tb = b_pt + vb;
            const V fker = -mm * (ta * fa + tb * fb);
            fx = -mm * (ax_ + bx_) + fker * ex;
            fy = -mm * (ay_ + by_) + fker * ey;
            du = bm * (vxab * ax_ + vyab * ay_) + ta * bm * w * fa;
          } else {
            const V ta = A.p_term + va, tb = b_pt + vb;
            const V fmag = -mm * (ta * fa + tb * fb);
            fx = fmag * ex;
            fy = fmag * ey;
            du = ta * bm * w * fa;
          }
          if (alpha_u > 0.0) {
            V dp_abs = A.p - bp;
            dp_abs = simd::max(dp_abs, -dp_abs);
            const V vu = simd::sqrt(dp_abs / (0.5 * (A.rho + brho)));
            du += bm * alpha_u * vu * (A.u - bu) * 0.5 * (fa * A.inv_rho_omega + fb * b_iro);
          }
          S.fx[part] += fx;
          S.fy[part] += fy;
          S.du[part] += du;
          S.vs[part] = simd::max(S.vs[part], vsig);
        };
        auto finish = [&](std::size_t i, const Sums& S) {
          store_pair_sums(s_, vsig_, i, fp[i].m, fp[i].cs, S);
        };
        // The density pass's pairs if they are complete, else the row filtered here.
        auto pairs_of = [&](std::size_t i, std::vector<std::uint32_t>& act, std::uint32_t& na) {
          if (pairs_valid) {
            na = pair_len[i];
            return pair_rows + row_offset[i];
          }
          na = compact_row(rp, nbr, row_offset, i, dummy, act);
          return static_cast<const std::uint32_t*>(act.data());
        };
        interleaved_rows<Sums>(fp, b0, e0, act_a, act_b, pairs_of, chunk, finish);
      },
      256);
}

// The reach pack (x, y, 1/h) of the real particles, their images and the dummy, for
// compact_row; force_pass writes it with its own pack, the Riemann pass only when it needs it.
void GasDynamics::fill_reach_pack() {
  const std::size_t n = s_.count, nt = s_.total();
  rpack_.resize(nt + 1);
  rb::parallel_for(n, [&](std::size_t b, std::size_t e) {
    for (std::size_t j = b; j < e; ++j) rpack_[j] = {s_.x[j], s_.y[j], 1.0 / s_.h[j], 0.0};
  });
  rb::parallel_for(images_.size(), [&](std::size_t b, std::size_t e) {
    for (std::size_t k = b; k < e; ++k) {
      const std::size_t g = n + k;
      rpack_[g] = {s_.x[g], s_.y[g], rpack_[images_[k].source].inv_h, 0.0};
    }
  });
  rpack_[nt] = {kFar, kFar, 1.0, 0.0};
}

// Dissipation::riemann (see solver.hpp): the pair's pressure P* from an HLLC Riemann problem
// between face states reconstructed to the pair's midpoint, on the pressure gradient's pair
// vector; each end's heating from the work at the contact velocity, with the cooling cap. Each
// particle sums its own row as in force_pass; the pair's expression is antisymmetric in exact
// arithmetic (swapping the ends negates the normal, swaps left and right and negates S*), so
// momentum and energy are conserved to round-off, not bit for bit as in force_pass.
template <class K>
void GasDynamics::riemann_force_pass() {
  const std::size_t n = s_.count, nt = s_.total();
  const bool iad = params_.gradient == GradientKind::iad;
  const double cap = params_.riemann_cooling_cap, dt = dt_;
  std::vector<RiemannPack>& pk = riemann_pack_;
  pk.resize(nt + 1);
  rb::parallel_for(n, [&](std::size_t b, std::size_t e) {
    for (std::size_t j = b; j < e; ++j) {
      const double ro = s_.omega[j] * s_.rho[j];
      const double f = iad ? blend_[j] : 1.0;  // kernel-gradient share
      const double ci = iad ? 1.0 / (s_.rho[j] * s_.rho[j]) : 0.0;
      // The cooling this particle may give to each of its pairs in this step.
      const double allow = dt > 0.0 ? cap * s_.u[j] / (dt * std::max(1.0, double(nnb_[j])))
                                    : std::numeric_limits<double>::infinity();
      pk[j] = {s_.x[j],
               s_.y[j],
               s_.vx[j],
               s_.vy[j],
               1.0 / s_.h[j],
               s_.m[j],
               s_.cs[j],
               s_.p[j],
               s_.rho[j],
               f / (ro * s_.rho[j]),
               ci * c00_[j],
               ci * c01_[j],
               ci * c11_[j],
               grad_rho_x_[j],
               grad_rho_y_[j],
               grad_p_x_[j],
               grad_p_y_[j],
               gv00_[j],
               gv01_[j],
               gv11_[j],
               gamma1_[j],
               allow,
               0.0,
               0.0};
    }
  });
  // Images: the source's entry at the image's position and velocity; under a mirror S =
  // diag(sx, sy), vectors go to S g and matrices to S M S.
  rb::parallel_for(images_.size(), [&](std::size_t b, std::size_t e) {
    for (std::size_t k = b; k < e; ++k) {
      const Image& im = images_[k];
      const std::size_t g = n + k, i = im.source;
      RiemannPack f = pk[i];
      f.x = s_.x[g];
      f.y = s_.y[g];
      f.vx = s_.vx[g];
      f.vy = s_.vy[g];
      const double sxy = im.sx * im.sy;
      f.c01 *= sxy;
      f.gsym *= sxy;
      f.grx *= im.sx;
      f.gry *= im.sy;
      f.gpx *= im.sx;
      f.gpy *= im.sy;
      pk[g] = f;
    }
  });
  // The padding dummy: far, massless, unit rho and 1/h so no term is 0 / 0.
  pk[nt] = RiemannPack{};
  pk[nt].x = pk[nt].y = kFar;
  pk[nt].inv_h = pk[nt].rho = 1.0;
  const RiemannPack* fp = pk.data();
  const std::uint32_t* nbr = rows_.rows().item.data();
  const std::uint32_t* row_offset = rows_.rows().offset.data();
  const std::uint32_t dummy = static_cast<std::uint32_t>(nt);
  const bool pairs_valid = pairs_valid_;
  const std::uint32_t* pair_rows = pairs_.data();
  const std::uint32_t* pair_len = pairs_len_.data();
  if (!pairs_valid) {
    ++stats_.force_row_filters;
    fill_reach_pack();
  }
  rb::parallel_for_balanced(
      n,
      [&](std::size_t b0, std::size_t e0) {
        // Two particles at a time, their chunks interleaved (as force_pass): independent chains
        // of dependent operations that the processor overlaps. Each particle's sums are the
        // same as alone.
        std::vector<std::uint32_t> act_a, act_b;
        auto pairs_of = [&](std::size_t i, std::vector<std::uint32_t>& act, std::uint32_t& na) {
          if (pairs_valid) {
            na = pair_len[i];
            return pair_rows + row_offset[i];
          }
          na = compact_row(rpack_.data(), nbr, row_offset, i, dummy, act);
          return static_cast<const std::uint32_t*>(act.data());
        };
        using Sums = PairSums;
        auto chunk = [&](const RiemannPack& A, const std::uint32_t* idx, Sums& S, unsigned part)
            __attribute__((always_inline)) {
          V f[16], q[8];
          gather16(fp, idx, f);
          gather(fp, idx, 16, q[0], q[1], q[2], q[3]);
          gather(fp, idx, 20, q[4], q[5], q[6], q[7]);
          const V bx = f[0], by = f[1], bvx = f[2], bvy = f[3], b_ih = f[4], bm = f[5];
          const V bp = f[7], brho = f[8], bpt = f[9], bc00 = f[10];  // f[6]: c
          const V bc01 = f[11], bc11 = f[12], bgrx = f[13], bgry = f[14], bgpx = f[15];
          const V bgpy = q[0], bg00 = q[1], bgsym = q[2], bg11 = q[3], bgam = q[4];
          const V b_allow = q[5];
          const V dx = A.x - bx, dy = A.y - by;
          const V r2 = dx * dx + dy * dy;
          const V r = simd::sqrt(r2);
          const V inv_r = simd::select(r2 > 0.0, 1.0 / r, V{});
          const V ex = dx * inv_r, ey = dy * inv_r;  // from b to a; the normal a -> b is -e
          // The kernel-gradient share of the pair vector is non-zero only where an end's IAD
          // matrix is blended into the kernel gradient (free surfaces): elsewhere a chunk skips
          // its kernel gradients (same bits; 7 % of this pass in the Sedov blast).
          const bool blended = A.p_term != 0.0 || simd::bits(bpt != 0.0) != 0;
          const V fa = blended ? kernel_f_inv<K>(r, A.inv_h) : V{};
          const V fb = blended ? kernel_f_inv<K>(r, b_ih) : V{};
          const V wa = kernel_w_inv<K>(r, A.inv_h), wb = kernel_w_inv<K>(r, b_ih);
          // The pair vector: the pressure force is -m_a m_b P* (G_a + G_b).
          const V gx = (-(A.c00 * dx + A.c01 * dy) * wa + A.p_term * fa * ex) +
                       (-(bc00 * dx + bc01 * dy) * wb + bpt * fb * ex);
          const V gy = (-(A.c01 * dx + A.c11 * dy) * wa + A.p_term * fa * ey) +
                       (-(bc01 * dx + bc11 * dy) * wb + bpt * fb * ey);
          // Face states at the midpoint (a moves by -d/2, b by +d/2), each limited to lie
          // between its own value and the pair mean, so that the two never cross.
          auto lim = [](V v, V own, V mean) {
            return simd::min(simd::max(v, simd::min(own, mean)), simd::max(own, mean));
          };
          const V hx = 0.5 * dx, hy = 0.5 * dy;
          const V rm = 0.5 * (A.rho + brho), pm = 0.5 * (A.p + bp);
          const V rL = lim(A.rho - (A.grx * hx + A.gry * hy), splat(A.rho), rm);
          const V rR = lim(brho + (bgrx * hx + bgry * hy), brho, rm);
          const V pL = lim(A.p - (A.gpx * hx + A.gpy * hy), splat(A.p), pm);
          const V pR = lim(bp + (bgpx * hx + bgpy * hy), bp, pm);
          const V ua = -(A.vx * ex + A.vy * ey), ub = -(bvx * ex + bvy * ey);
          const V um = 0.5 * (ua + ub);
          // The normal velocity -v.e at the face: a's is ua + (r/2) e.G_a e, b's ub - (r/2)
          // e.G_b e (gsym = G01 + G10).
          const V exx = ex * ex, exy = ex * ey, eyy = ey * ey, hr = 0.5 * r;
          const V uL = lim(ua + hr * ((A.g00 * exx + A.gsym * exy) + A.g11 * eyy), ua, um);
          const V uR = lim(ub - hr * ((bg00 * exx + bgsym * exy) + bg11 * eyy), ub, um);
          // Face sound speeds sqrt(Gamma_1 P / rho) of the face states, Gamma_1 = rho c^2 / P
          // of each particle's own state.
          const V cL = simd::sqrt(A.gamma1 * pL / rL);
          const V cR = simd::sqrt(bgam * pR / rR);
          // HLLC star state (Toro 2009, Eqs. 10.37, 10.42) with Davis's wave speeds.
          const V SL = simd::min(uL - cL, uR - cR), SR = simd::max(uL + cL, uR + cR);
          const V den0 = rL * (SL - uL) - rR * (SR - uR);  // < 0 unless both c are 0
          const V den = simd::select(den0 < 0.0, den0, splat(-1e-300));
          const V Ss = (pR - pL + rL * uL * (SL - uL) - rR * uR * (SR - uR)) / den;
          const V Ps = simd::max(pL + rL * (SL - uL) * (Ss - uL), V{});
          // Contact velocity: the pair's mean tangential velocity and normal speed S*.
          const V mx = 0.5 * (A.vx + bvx), my = 0.5 * (A.vy + bvy);
          const V mn = -(mx * ex + my * ey);
          const V vsx = mx - (Ss - mn) * ex, vsy = my - (Ss - mn) * ey;
          const V mm = A.m * bm;
          S.fx[part] += -mm * Ps * gx;
          S.fy[part] += -mm * Ps * gy;
          // Heating per unit mass of a: the pair's total Q = F_a . (v_b - v_a) / m_a, a's
          // share F_a . (v* - v_a) / m_a, clamped so that neither end cools by more than
          // its allowance (the other end takes the rest); if the pair cools by more than
          // both allowances, they share it in proportion to them.
          const V q_all = -bm * Ps * (gx * (bvx - A.vx) + gy * (bvy - A.vy));
          const V share = -bm * Ps * (gx * (vsx - A.vx) + gy * (vsy - A.vy));
          // b's allowance in a's units (per unit mass of a), so that the clamp holds the
          // energies: m_a share_a + m_b share_b = m_a q_all for any masses.
          const V b_allow_a = b_allow * (bm / A.m);
          const V lo = -splat(A.cool_allow), hi = q_all + b_allow_a;
          const V both =
              simd::max(splat(A.cool_allow) + b_allow_a, splat(std::numeric_limits<double>::min()));
          S.du[part] += simd::select(lo <= hi, simd::min(simd::max(share, lo), hi),
                                     q_all * (splat(A.cool_allow) / both));
          // The step's signal velocity, over a's own support: the fastest wave of the pair's
          // Riemann fan relative to a (Davis's speeds SL, SR against a's normal velocity ua),
          // and for a closing pair its closing speed times h_a / max(r, kClosingFloor h_a), so
          // that the step C h_a / v_sig lets no pair close by more than C of its separation
          // (or of kClosingFloor h_a, if closer). The fan alone bounds the waves, not the
          // particles: four hot, isolated particles colliding head-on at 23 km/s, a pair at r =
          // 0.47 h_a closed 58 % of r in one step, and three such steps gained 1.2 % of the
          // energy (bench_sph --trials, boxes, seed 2, trial 80).
          const V closing = simd::max(ua - ub, V{}) / simd::max(r * A.inv_h, splat(kClosingFloor));
          S.vs[part] = simd::max(S.vs[part], own_support(r2, A.inv_h) *
                                                 simd::max(simd::max(SR - ua, ua - SL), closing));
        };
        auto finish = [&](std::size_t i, const Sums& S) {
          store_pair_sums(s_, vsig_, i, fp[i].m, fp[i].cs, S);
        };
        interleaved_rows<Sums>(fp, b0, e0, act_a, act_b, pairs_of, chunk, finish);
      },
      256);
}

void GasDynamics::compute_density() {
  for (int attempt = 0;; ++attempt) {
    bool need_rebuild = false;
    const double t0 = now_s();
    for_kernel(params_.kernel, [&](auto k) { density_pass<decltype(k)>(need_rebuild); });
    stats_.time_density_s += now_s() - t0;
    if (!need_rebuild) break;
    if (attempt > 8) throw std::runtime_error("sph: neighbour lists do not converge with h");
    ++stats_.rebuilds_h;
    lists_valid_ = false;
    rebuild();
  }
}

void GasDynamics::compute_hydro_forces() {
  const double t1 = now_s();
  for_kernel(params_.kernel, [&](auto k) {
    if (params_.dissipation == Dissipation::riemann)
      riemann_force_pass<decltype(k)>();
    else if (params_.gradient == GradientKind::iad)
      force_pass<decltype(k), true>();
    else
      force_pass<decltype(k), false>();
  });
  stats_.time_force_s += now_s() - t1;
  double nb = 0.0;
  for (std::size_t i = 0; i < s_.count; ++i) nb += nnb_[i];
  stats_.mean_neighbours = s_.count ? nb / static_cast<double>(s_.count) : 0.0;
}

void GasDynamics::integrate() {
  const double half = 0.5 * dt_;
  rb::parallel_for(s_.count, [&](std::size_t b, std::size_t e) {
    for (std::size_t i = b; i < e; ++i) {
      s_.ax[i] += s_.fx_ext[i] / s_.m[i];
      s_.ay[i] += s_.fy_ext[i] / s_.m[i];
      // The substep's impulse (if any) acted on the half-step velocity, after the drift.
      double vhx = vx_half_[i], vhy = vy_half_[i];
      if (s_.jx_ext[i] != 0.0 || s_.jy_ext[i] != 0.0) {
        vhx += s_.jx_ext[i] / s_.m[i];
        vhy += s_.jy_ext[i] / s_.m[i];
      }
      s_.vx[i] = vhx + half * s_.ax[i];
      s_.vy[i] = vhy + half * s_.ay[i];
      s_.u[i] = u_half_[i] + half * s_.du[i];
    }
  });
  ++stats_.steps;
  compute_critical_dt();
}

// The Courant step's signal velocity is taken over the pairs within a particle's support. A
// particle flying at a wall through vacuum has none ahead until its own mirror image
// (approaching at twice its normal speed v_n) enters, and a step chosen before that can carry
// the two deep into each other: the paper's charge in a 5.25 mm box of walls gained 19 %
// energy in one step that way. At distance d from the wall the image enters the support (2h)
// at (d - h) / v_n; the step may reach that far, and then only as far again as the Courant step
// of the pair with its image, C h / (c + beta 2 v_n), so that the image enters at most C / beta
// of h deep in one step (once inside, d < h, this is the pair's own term). The step is global,
// so the particle nearest the wall holds back the gas behind it. Gas with other gas between it
// and the wall (the shock tube's end walls, gas streaming into a wall) is not held back.
void GasDynamics::compute_critical_dt() {
  const SchemeParams& prm = params_;
  const AxisBoundary &bx = bounds_.x, &by = bounds_.y;
  const bool walls = bx.kind == BoundaryKind::walls || by.kind == BoundaryKind::walls;
  auto wall_dt = [&](const AxisBoundary& ab, double q, double v, double h, double c) {
    if (ab.kind != BoundaryKind::walls || v == 0.0) return std::numeric_limits<double>::infinity();
    const double d = v < 0.0 ? q - ab.lo_m : ab.hi_m - q, vn = std::abs(v);
    return std::max(0.0, (d - h) / vn) + prm.courant * h / (c + prm.beta * 2.0 * vn);
  };
  critical_dt_ = -rb::ordered_max(s_.count, [&](std::size_t b, std::size_t e) {
    double best = -std::numeric_limits<double>::infinity();
    for (std::size_t i = b; i < e; ++i) {
      double dt = std::numeric_limits<double>::infinity();
      if (vsig_[i] > 0.0) dt = prm.courant * s_.h[i] / vsig_[i];
      if (walls)
        dt = std::min({dt, wall_dt(bx, s_.x[i], s_.vx[i], s_.h[i], s_.cs[i]),
                       wall_dt(by, s_.y[i], s_.vy[i], s_.h[i], s_.cs[i])});
      const double a = std::sqrt(s_.ax[i] * s_.ax[i] + s_.ay[i] * s_.ay[i]);
      if (a > 0.0) dt = std::min(dt, prm.force_factor * std::sqrt(s_.h[i] / a));
      if (s_.du[i] < 0.0) dt = std::min(dt, prm.energy_factor * s_.u[i] / -s_.du[i]);
      best = std::max(best, -dt);
    }
    return best;
  });
  double contact = contact_dt(critical_dt_);
  if (unlisted_cut_ && drift_now_ > 0.0) {
    // Matter the rows do not list would cut the step. Their lists reach R + pad - D; listed
    // anew from here they reach R + pad, and what then still cuts the step is matter that does
    // close that fast (two gases meeting across vacuum), not the rows' age.
    rebuild();
    ++stats_.contact_rebuilds;
    fill_density_pack();  // the new rows index the new images
    contact = contact_dt(critical_dt_);
  }
  if (contact < critical_dt_) {
    critical_dt_ = contact;
    ++stats_.contact_limited_steps;
  }
}

// A pair's signal velocity once inside the support, from particle a's sound speed alone (the
// force passes take viscosity: max(c_a, c_b) + beta w; Riemann: about max(c_a, c_b + w), the
// fastest wave of the pair's fan): a lower bound, as the wall term takes it.
double GasDynamics::contact_vsig(double c_a, double w) const {
  return params_.dissipation == Dissipation::riemann ? std::max(c_a, w) : c_a + params_.beta * w;
}

// Matter no row of particle i lists was built at least R_i + pad from it and has closed by at
// most the drift bound since: its distance from i's support now is at least this.
double GasDynamics::unlisted_gap(std::size_t i) const {
  return std::max(0.0, reach_build_[i] + pad_ - drift_now_ - kSupport * s_.h[i]);
}

// The Courant step sees the pairs inside a particle's support. Inside gas that is enough: matter
// can reach a particle only through the neighbours around it, which already bound the step.
// Where the support is partly empty (an exposed particle: a free surface, gas flying into
// vacuum), matter can arrive from beyond it: two charges expanding into each other across
// vacuum met at 9.8 km/s in a step of 89 ns, six h of closing in one step, and one particle's u
// went negative. For each exposed particle a this bounds the step twice more, each time by the
// time matter needs to reach the support plus the Courant step of the pair there (the wall
// term's reasoning, for any pair; with a mirror image the first is that term):
//  - listed pairs beyond the support that approach at w: (r - 2 h_a) / w + C h_a / v_sig(w);
//  - matter no row lists: it was built at least max(R_a, R_b) + pad from a and has closed by at
//    most the drift bound D since, so it is at least g_a = R_a + pad - D - 2 h_a from the
//    support, and it closes at most at |v_a| + max |v|. Where that coarse bound would cut the
//    step, refine_unlisted takes the speeds from a grid of cells instead; should the bound still
//    cut it, compute_critical_dt lists the matter anew first (D = 0), so that only matter that
//    does close that fast holds the step back, not the rows' age.
// v_sig is contact_vsig. Neither bound binds where nothing approaches an exposed particle faster
// than its neighbours do: gas without free surfaces keeps its steps (and its bits).
// unlisted_cut_ tells whether the unlisted matter set the result.
double GasDynamics::contact_dt(double dt_now) {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  const std::size_t n = s_.count;
  if (n == 0 || exposed_.size() != n || rows_.rows().offset.size() < n + 1) return kInf;
  std::vector<std::uint32_t>& who = scratch_exposed_;
  who.clear();
  for (std::size_t i = 0; i < n; ++i)
    if (exposed_[i]) who.push_back(static_cast<std::uint32_t>(i));
  stats_.exposed_particle_steps += static_cast<std::int64_t>(who.size());
  if (who.empty()) return kInf;
  const SchemeParams& prm = params_;
  const std::size_t nt = s_.total();
  const double v_max = std::sqrt(rb::ordered_max(nt, [&](std::size_t b, std::size_t e) {
    double m = 0.0;
    for (std::size_t i = b; i < e; ++i) m = std::max(m, s_.vx[i] * s_.vx[i] + s_.vy[i] * s_.vy[i]);
    return m;
  }));
  const bool riemann = prm.dissipation == Dissipation::riemann;
  const rb::Csr& rows = rows_.rows();
  // First: the listed pairs, and unlisted matter closing at the fastest it could, |v_a| +
  // max |v|. Where that bound would cut the step, the grid below takes its place.
  std::vector<double>& t_all = scratch_contact_t_;  // both bounds
  t_all.resize(who.size());
  std::vector<double>& t_pairs = scratch_contact_listed_;
  t_pairs.resize(who.size());
  std::vector<std::uint8_t>& refine = scratch_contact_refine_;
  refine.assign(who.size(), 0);
  // The rows' candidates from the density pass's pack (this step's positions; velocities the
  // predicted ones of the step, which differ from the final ones by (a_new - a_old) dt / 2), in
  // lanes as the other row loops take them; the rows are padded with the pack's far dummy.
  const DensityPack* dp = dpack_.data();
  const std::uint32_t* nbr = rows.item.data();
  rb::parallel_for_balanced(
      who.size(),
      [&](std::size_t b, std::size_t e) {
        for (std::size_t k = b; k < e; ++k) {
          const std::size_t i = who[k];
          const double h = s_.h[i], two_h = kSupport * h, xi = s_.x[i], yi = s_.y[i];
          const double vxi = s_.vx[i], vyi = s_.vy[i], ci = s_.cs[i];
          const double ch = prm.courant * h;
          const double v_any = std::sqrt(vxi * vxi + vyi * vyi) + v_max;
          // No matter closes faster than v_any, so neither bound can fall below the Courant step
          // of a pair closing at v_any: where that is dt_now already, they cannot cut the step.
          if (ch >= dt_now * contact_vsig(ci, v_any)) {
            t_pairs[k] = t_all[k] = kInf;
            continue;
          }
          // A pair farther than this cannot reach the support within dt_now.
          const double reach = two_h + v_any * dt_now;
          double t = kInf;
          for (std::uint32_t r_k = rows.offset[i]; r_k < rows.offset[i + 1]; r_k += kWidth) {
            V ox, oy, om, oh, ovx, ovy, oax, oay;
            gather(dp, nbr + r_k, 0, ox, oy, om, oh);
            gather(dp, nbr + r_k, 4, ovx, ovy, oax, oay);
            const V dx = xi - ox, dy = yi - oy;
            const V r2 = dx * dx + dy * dy;
            const V closing = dx * (ovx - vxi) + dy * (ovy - vyi);  // -(x_i - x_j).(v_i - v_j)
            const auto m = (r2 > two_h * two_h) & (r2 < reach * reach) & (closing > 0.0);
            if (!simd::bits(m)) continue;
            const V r = simd::sqrt(simd::select(m, r2, splat(1.0)));
            const V w = simd::select(m, closing / r, splat(1.0));
            // contact_vsig in lanes.
            const V vs = riemann ? simd::max(splat(ci), w) : ci + prm.beta * w;
            const V tl = simd::select(m, (r - two_h) / w + ch / vs, splat(kInf));
            t = std::min(t, -simd::hmax(V{} - tl));
          }
          t_pairs[k] = t;
          if (v_any > 0.0) {
            const double t_any = unlisted_gap(i) / v_any + ch / contact_vsig(ci, v_any);
            if (t_any < std::min(t, dt_now)) refine[k] = 1;
            t = std::min(t, t_any);
          }
          t_all[k] = t;
        }
      },
      32);
  bool any_refine = false;
  for (const std::uint8_t f : refine) any_refine = any_refine || f;
  if (any_refine) {
    ++stats_.contact_grids;
    refine_unlisted(dt_now, v_max);
  }
  double dt = kInf, dt_pairs = kInf;
  for (const double t : t_all) dt = std::min(dt, t);
  for (const double t : t_pairs) dt_pairs = std::min(dt_pairs, t);
  unlisted_cut_ = dt < std::min(dt_pairs, dt_now);
  return dt;
}

// The unlisted-matter bound of contact_dt from a grid of the current positions (particles and
// images), cells of side about the largest reach + pad: matter in a cell at distance d from
// exposed particle a closes at most at w_c = max |v - v_a| over the cell's velocity box, so dt <=
// max(gap_a, d - 2 h_a) / w_c + C h_a / v_sig(w_c), over the cells that could reach a within the
// step. A periodic axis wraps: its cells tile the period, a point is filed by its position
// wrapped into it (an image with its source), and a is measured against every copy of a cell
// within its reach, however many periods away. So the bound sees all matter, also the copies
// that no image stands for (a copy without an image was built at least R_a + pad from a, as
// unlisted matter is).
void GasDynamics::refine_unlisted(double dt_now, double v_max) {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  const std::size_t nt = s_.total();
  const SchemeParams& prm = params_;
  Box span;
  for (std::size_t i = 0; i < nt; ++i) span.widen(s_.x[i], s_.y[i]);
  // Per axis: its origin, length, cells and their side; periodic axes span their period.
  struct Axis {
    bool periodic;
    double lo, len;
    std::size_t cells = 1;
    double side = 1.0;
  };
  Axis ax[2] = {{bounds_.x.kind == BoundaryKind::periodic, span.x_lo, span.x_hi - span.x_lo},
                {bounds_.y.kind == BoundaryKind::periodic, span.y_lo, span.y_hi - span.y_lo}};
  for (int k = 0; k < 2; ++k) {
    const AxisBoundary& ab = k == 0 ? bounds_.x : bounds_.y;
    if (ax[k].periodic) {
      ax[k].lo = ab.lo_m;
      ax[k].len = ab.hi_m - ab.lo_m;
    }
  }
  double side = std::max(reach_max_, 1e-300);
  // At most about 4 cells per point, however far a particle has flown.
  const double per_point = 4.0 * static_cast<double>(nt) + 16.0;
  const double cells_wanted = (ax[0].len / side + 1.0) * (ax[1].len / side + 1.0);
  if (cells_wanted > per_point) side *= std::sqrt(cells_wanted / per_point);
  for (Axis& a : ax) {
    if (a.periodic) {
      a.cells = std::max<std::size_t>(1, static_cast<std::size_t>(a.len / side));
      a.side = a.len / static_cast<double>(a.cells);
    } else {
      a.cells = static_cast<std::size_t>(a.len / side) + 1;
      a.side = side;
    }
  }
  // A coordinate wrapped into a periodic axis's period (others unchanged), and its cell.
  auto wrapped = [](const Axis& a, double q) {
    return a.periodic ? q - a.len * std::floor((q - a.lo) / a.len) : q;
  };
  auto cell_index = [](const Axis& a, double q) {
    const double f =
        std::clamp(std::floor((q - a.lo) / a.side), 0.0, static_cast<double>(a.cells - 1));
    return static_cast<std::size_t>(f);
  };
  const std::size_t ncx = ax[0].cells;
  std::vector<ContactCell>& cells = scratch_contact_cells_;
  cells.assign(ncx * ax[1].cells, ContactCell{});
  for (std::size_t i = 0; i < nt; ++i) {
    const double x = wrapped(ax[0], s_.x[i]), y = wrapped(ax[1], s_.y[i]);
    ContactCell& c = cells[cell_index(ax[1], y) * ncx + cell_index(ax[0], x)];
    c.pos.widen(x, y);
    c.vel.widen(s_.vx[i], s_.vy[i]);
  }
  // The cells a particle at q reaches within `horizon` along an axis: unwrapped indices (a
  // periodic axis's run through its copies; the others clamp to the grid).
  struct Run {
    std::int64_t first, last;
  };
  auto run_of = [](const Axis& a, double q, double horizon) {
    const double f0 = std::floor((q - horizon - a.lo) / a.side);
    const double f1 = std::floor((q + horizon - a.lo) / a.side);
    if (a.periodic) return Run{static_cast<std::int64_t>(f0), static_cast<std::int64_t>(f1)};
    const double top = static_cast<double>(a.cells - 1);
    return Run{static_cast<std::int64_t>(std::clamp(f0, 0.0, top)),
               static_cast<std::int64_t>(std::clamp(f1, 0.0, top))};
  };
  // An unwrapped index's cell and the shift of that copy.
  auto copy_of = [](const Axis& a, std::int64_t c) {
    const auto n = static_cast<std::int64_t>(a.cells);
    const std::int64_t w = ((c % n) + n) % n;
    return std::pair{static_cast<std::size_t>(w), static_cast<double>((c - w) / n) * a.len};
  };
  const std::vector<std::uint32_t>& who = scratch_exposed_;
  std::vector<double>& t_out = scratch_contact_t_;
  const std::vector<std::uint8_t>& refine = scratch_contact_refine_;
  rb::parallel_for_balanced(
      who.size(),
      [&](std::size_t b, std::size_t e) {
        for (std::size_t k = b; k < e; ++k) {
          if (!refine[k]) continue;
          const std::size_t i = who[k];
          const double h = s_.h[i], two_h = kSupport * h, xi = s_.x[i], yi = s_.y[i];
          const double vxi = s_.vx[i], vyi = s_.vy[i], ci = s_.cs[i];
          const double ch = prm.courant * h;
          const double gap = unlisted_gap(i);
          const double v_any = std::sqrt(vxi * vxi + vyi * vyi) + v_max;
          const double horizon = two_h + v_any * dt_now;  // matter beyond cannot reach the support
          double t = kInf;
          const Run rx = run_of(ax[0], xi, horizon), ry = run_of(ax[1], yi, horizon);
          for (std::int64_t uy = ry.first; uy <= ry.last; ++uy) {
            const auto [cy, sy] = copy_of(ax[1], uy);
            for (std::int64_t ux = rx.first; ux <= rx.last; ++ux) {
              const auto [cx, sx] = copy_of(ax[0], ux);
              const Box &p = cells[cy * ncx + cx].pos, &v = cells[cy * ncx + cx].vel;
              if (p.empty()) continue;
              const double dx = std::max({0.0, p.x_lo + sx - xi, xi - p.x_hi - sx});
              const double dy = std::max({0.0, p.y_lo + sy - yi, yi - p.y_hi - sy});
              const double d = std::sqrt(dx * dx + dy * dy);
              const double wx = std::max(std::abs(v.x_lo - vxi), std::abs(v.x_hi - vxi));
              const double wy = std::max(std::abs(v.y_lo - vyi), std::abs(v.y_hi - vyi));
              const double w = std::sqrt(wx * wx + wy * wy);
              if (w > 0.0) t = std::min(t, std::max(gap, d - two_h) / w + ch / contact_vsig(ci, w));
            }
          }
          // The listed pairs' term stays; the grid's bound replaces the coarser one.
          t_out[k] = std::min(scratch_contact_listed_[k], t);
        }
      },
      32);
}

Totals GasDynamics::totals() const {
  Totals t;
  const std::size_t n = s_.count;
  t.mass_kg = rb::ordered_sum(n, [&](std::size_t b, std::size_t e) {
    double s = 0.0;
    for (std::size_t i = b; i < e; ++i) s += s_.m[i];
    return s;
  });
  t.momentum_x = rb::ordered_sum(n, [&](std::size_t b, std::size_t e) {
    double s = 0.0;
    for (std::size_t i = b; i < e; ++i) s += s_.m[i] * s_.vx[i];
    return s;
  });
  t.momentum_y = rb::ordered_sum(n, [&](std::size_t b, std::size_t e) {
    double s = 0.0;
    for (std::size_t i = b; i < e; ++i) s += s_.m[i] * s_.vy[i];
    return s;
  });
  t.kinetic_j = rb::ordered_sum(n, [&](std::size_t b, std::size_t e) {
    double s = 0.0;
    for (std::size_t i = b; i < e; ++i)
      s += 0.5 * s_.m[i] * (s_.vx[i] * s_.vx[i] + s_.vy[i] * s_.vy[i]);
    return s;
  });
  t.internal_j = rb::ordered_sum(n, [&](std::size_t b, std::size_t e) {
    double s = 0.0;
    for (std::size_t i = b; i < e; ++i) s += s_.m[i] * s_.u[i];
    return s;
  });
  return t;
}

std::size_t GasDynamics::missing_pairs() const {
  const std::size_t n = s_.count;
  struct Map {
    double s, o;
  };
  auto maps = [](const AxisBoundary& ab) {
    std::vector<Map> m{{1.0, 0.0}};
    const double len = ab.hi_m - ab.lo_m;
    if (ab.kind == BoundaryKind::periodic) {
      m.push_back({1.0, len});
      m.push_back({1.0, -len});
    } else if (ab.kind == BoundaryKind::walls) {
      m.push_back({-1.0, 2.0 * ab.lo_m});
      m.push_back({-1.0, 2.0 * ab.hi_m});
    }
    return m;
  };
  const std::vector<Map> mx = maps(bounds_.x), my = maps(bounds_.y);
  const rb::Csr& rows = rows_.rows();
  auto same = [](double a, double b) { return std::abs(a - b) <= 1e-12 * (1.0 + std::abs(b)); };
  std::size_t missing = 0;
  for (std::size_t a = 0; a < n; ++a) {
    for (std::size_t j = 0; j < n; ++j)
      for (const Map& tx : mx)
        for (const Map& ty : my) {
          const bool identity = tx.s == 1.0 && tx.o == 0.0 && ty.s == 1.0 && ty.o == 0.0;
          if (identity && j == a) continue;
          const double bx = tx.s * s_.x[j] + tx.o, by = ty.s * s_.y[j] + ty.o;
          const double reach = kSupport * std::max(s_.h[a], s_.h[j]);
          const double dx = s_.x[a] - bx, dy = s_.y[a] - by;
          if (dx * dx + dy * dy >= reach * reach) continue;
          bool found = false;
          const std::uint32_t end =
              pairs_valid_ ? rows.offset[a] + pairs_len_[a] : rows.offset[a + 1];
          const std::uint32_t* items = pairs_valid_ ? pairs_.data() : rows.item.data();
          for (std::uint32_t k = rows.offset[a]; k < end && !found; ++k) {
            const std::uint32_t g = items[k];
            if (g < n) {
              found = identity && g == j;
            } else if (g - n < images_.size()) {
              const Image& im = images_[g - n];
              found = im.source == j && same(im.sx, tx.s) && same(im.ox, tx.o) &&
                      same(im.sy, ty.s) && same(im.oy, ty.o);
            }
          }
          if (!found) ++missing;
        }
  }
  return missing;
}

double GasDynamics::brute_force_drift(double within_m) const {
  const std::size_t n = s_.count;
  struct Map {
    double s, o;
    bool mirror_lo, mirror_hi;
  };
  auto maps = [](const AxisBoundary& ab) {
    std::vector<Map> m{{1.0, 0.0, false, false}};
    const double len = ab.hi_m - ab.lo_m;
    if (ab.kind == BoundaryKind::periodic) {
      m.push_back({1.0, len, false, false});
      m.push_back({1.0, -len, false, false});
    } else if (ab.kind == BoundaryKind::walls) {
      m.push_back({-1.0, 2.0 * ab.lo_m, true, false});
      m.push_back({-1.0, 2.0 * ab.hi_m, false, true});
    }
    return m;
  };
  const std::vector<Map> mx = maps(bounds_.x), my = maps(bounds_.y);
  // A mirror counts for a particle within the largest reach of its wall, as in the bounds.
  auto counts = [&](const Map& t, const AxisBoundary& ab, double q) {
    return (!t.mirror_lo || q - ab.lo_m < reach_max_) && (!t.mirror_hi || ab.hi_m - q < reach_max_);
  };
  double worst = 0.0;
  for (std::size_t a = 0; a < n; ++a)
    for (std::size_t j = 0; j < n; ++j)
      for (const Map& tx : mx)
        for (const Map& ty : my) {
          if (!counts(tx, bounds_.x, s_.x[j]) || !counts(ty, bounds_.y, s_.y[j])) continue;
          const double bx = tx.s * x_build_[j] + tx.o, by = ty.s * y_build_[j] + ty.o;
          const double ex = x_build_[a] - bx, ey = y_build_[a] - by;
          if (ex * ex + ey * ey >= within_m * within_m) continue;
          const double dx = (s_.x[a] - x_build_[a]) - tx.s * (s_.x[j] - x_build_[j]);
          const double dy = (s_.y[a] - y_build_[a]) - ty.s * (s_.y[j] - y_build_[j]);
          worst = std::max(worst, std::hypot(dx, dy));
        }
  return worst;
}

std::optional<std::string> GasDynamics::check_health() const {
  auto finite = [&](std::size_t i) {
    return std::isfinite(s_.x[i]) && std::isfinite(s_.y[i]) && std::isfinite(s_.vx[i]) &&
           std::isfinite(s_.vy[i]) && std::isfinite(s_.u[i]) && std::isfinite(s_.rho[i]);
  };
  auto bad = [&](std::size_t i) { return !finite(i) || !(s_.u[i] > 0.0) || !(s_.rho[i] > 0.0); };
  // The first bad particle (the smallest index), found in parallel: max of -index.
  const double neg_first = rb::ordered_max(
      s_.count,
      [&](std::size_t b, std::size_t e) {
        for (std::size_t i = b; i < e; ++i)
          if (bad(i)) return -static_cast<double>(i);
        return -std::numeric_limits<double>::infinity();
      },
      -std::numeric_limits<double>::infinity());
  if (!std::isfinite(neg_first)) return std::nullopt;
  const auto i = static_cast<std::size_t>(-neg_first);
  std::ostringstream os;
  os << "sph: particle id " << s_.id[i] << " at (" << s_.x[i] << ", " << s_.y[i] << ") m has "
     << (!finite(i) ? "a non-finite state" : "non-positive u or rho") << " (rho=" << s_.rho[i]
     << " kg/m^3, u=" << s_.u[i] << " J/kg) at t=" << time_ << " s";
  return os.str();
}

}  // namespace rb::sph
