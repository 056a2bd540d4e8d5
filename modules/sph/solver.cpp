#include "modules/sph/solver.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace rb::sph {

namespace {

constexpr double kOmegaFloor = 0.2;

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
    s_.ax[i] = s_.ay[i] = s_.du[i] = 0.0;
    s_.fx_ext[i] = s_.fy_ext[i] = 0.0;
    s_.div_v[i] = s_.curl_v[i] = 0.0;
  }
  h_max_ = std::isfinite(params_.h_max_m) ? params_.h_max_m : 20.0 * hmax0;
  for (std::size_t i = 0; i < s_.count; ++i) s_.h[i] = std::min(s_.h[i], h_max_);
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

void GasDynamics::predict(double dt_s, bool zero_external) {
  dt_ = dt_s;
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
      // dh/dt = (h / d) div v for h proportional to rho^(-1/d): a starting guess for Newton.
      s_.h[i] = std::min(h_max_, s_.h[i] * std::exp(0.5 * s_.div_v[i] * dt_s));
      if (zero_external) {
        s_.fx_ext[i] = 0.0;
        s_.fy_ext[i] = 0.0;
      }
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

void GasDynamics::update_neighbours() {
  if (lists_valid_) {
    const double d2 = rb::ordered_max(s_.count, [&](std::size_t b, std::size_t e) {
      double m = 0.0;
      for (std::size_t i = b; i < e; ++i) {
        const double dx = s_.x[i] - x_build_[i], dy = s_.y[i] - y_build_[i];
        m = std::max(m, dx * dx + dy * dy);
      }
      return m;
    });
    // Any pair's separation changed by at most 2 max|displacement| since the build.
    if (4.0 * d2 >= pad_ * pad_) lists_valid_ = false;
  }
  if (!lists_valid_) {
    rebuild();
  } else {
    refresh_image_kinematics();
  }
}

void GasDynamics::make_images() {
  images_.clear();
  double rmax = 0.0;
  for (std::size_t i = 0; i < s_.count; ++i) rmax = std::max(rmax, kSupport * s_.h[i]);
  const double layer = rmax * (1.0 + params_.reach_margin) + pad_;
  // Source kinematics of the images built so far, as transforms of real particles.
  struct Src {
    std::uint32_t source;
    double sx, ox, sy, oy;
  };
  std::vector<Src> all;
  all.reserve(s_.count);
  for (std::size_t i = 0; i < s_.count; ++i)
    all.push_back({static_cast<std::uint32_t>(i), 1.0, 0.0, 1.0, 0.0});
  for (const int axis : {0, 1}) {
    const AxisBoundary& ab = axis == 0 ? bounds_.x : bounds_.y;
    if (ab.kind == BoundaryKind::open) continue;
    const double len = ab.hi_m - ab.lo_m;
    if (ab.kind == BoundaryKind::walls && layer >= len)
      throw std::runtime_error("sph: walls closer together than one neighbour layer");
    // A periodic axis narrower than the layer (a thin strip whose gas has expanded) needs
    // images several periods away.
    const int periods = ab.kind == BoundaryKind::periodic
                            ? static_cast<int>(std::ceil(layer / len))
                            : 1;
    const std::size_t n_now = all.size();
    for (std::size_t k = 0; k < n_now; ++k) {
      const Src src = all[k];
      const std::size_t i = src.source;
      const double q = axis == 0 ? src.sx * s_.x[i] + src.ox : src.sy * s_.y[i] + src.oy;
      auto push = [&](double s, double o) {
        Src img = src;
        if (axis == 0) {
          img.sx = s * src.sx;
          img.ox = s * src.ox + o;
        } else {
          img.sy = s * src.sy;
          img.oy = s * src.oy + o;
        }
        all.push_back(img);
      };
      if (ab.kind == BoundaryKind::periodic) {
        for (int m = 0; m < periods; ++m) {
          if (q - ab.lo_m + m * len < layer) push(1.0, (m + 1) * len);
          if (ab.hi_m - q + m * len < layer) push(1.0, -(m + 1) * len);
        }
      } else {
        if (q - ab.lo_m < layer) push(-1.0, 2.0 * ab.lo_m);
        if (ab.hi_m - q < layer) push(-1.0, 2.0 * ab.hi_m);
      }
    }
  }
  for (std::size_t k = s_.count; k < all.size(); ++k)
    images_.push_back({all[k].source, all[k].sx, all[k].ox, all[k].sy, all[k].oy});
  s_.resize(s_.count + images_.size());
  refresh_image_kinematics();
  refresh_image_scalars();
  refresh_image_accelerations();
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

void GasDynamics::refresh_image_scalars() {
  const std::size_t n = s_.count;
  rb::parallel_for(images_.size(), [&](std::size_t b, std::size_t e) {
    for (std::size_t k = b; k < e; ++k) {
      const std::size_t g = n + k, i = images_[k].source;
      s_.id[g] = s_.id[i];
      s_.material[g] = s_.material[i];
      s_.m[g] = s_.m[i];
      s_.h[g] = s_.h[i];
      s_.rho[g] = s_.rho[i];
      s_.u[g] = s_.u[i];
      s_.p[g] = s_.p[i];
      s_.cs[g] = s_.cs[i];
      s_.omega[g] = s_.omega[i];
      s_.alpha[g] = s_.alpha[i];
      if (c00_.size() == s_.total()) {
        // C transforms as S C S with S = diag(sx, sy) under a mirror.
        c00_[g] = c00_[i];
        c11_[g] = c11_[i];
        c01_[g] = images_[k].sx * images_[k].sy * c01_[i];
      }
    }
  });
}

void GasDynamics::refresh_image_accelerations() {
  const std::size_t n = s_.count;
  rb::parallel_for(images_.size(), [&](std::size_t b, std::size_t e) {
    for (std::size_t k = b; k < e; ++k) {
      const Image& im = images_[k];
      const std::size_t g = n + k, i = im.source;
      s_.ax[g] = im.sx * s_.ax[i];
      s_.ay[g] = im.sy * s_.ay[i];
    }
  });
}

void GasDynamics::rebuild() {
  ++stats_.rebuilds;
  const double t_start = now_s();
  // Periodic axes: bring particles back into the box (only here, so displacements between
  // rebuilds stay continuous).
  for (const int axis : {0, 1}) {
    const AxisBoundary& ab = axis == 0 ? bounds_.x : bounds_.y;
    if (ab.kind != BoundaryKind::periodic) continue;
    std::vector<double>& q = axis == 0 ? s_.x : s_.y;
    const double len = ab.hi_m - ab.lo_m;
    for (std::size_t i = 0; i < s_.count; ++i) {
      if (q[i] < ab.lo_m) q[i] += len;
      else if (q[i] >= ab.hi_m) q[i] -= len;
    }
  }
  const std::size_t n = s_.count;
  double hsum = 0.0;
  for (std::size_t i = 0; i < n; ++i) hsum += s_.h[i];
  pad_ = params_.skin * kSupport * (n > 0 ? hsum / static_cast<double>(n) : 0.0);
  make_images();
  const std::size_t nt = s_.total();
  std::vector<double>& reach = scratch_reach_;
  reach.resize(nt);
  for (std::size_t k = 0; k < nt; ++k)
    reach[k] = kSupport * s_.h[k] * (1.0 + params_.reach_margin);
  // The grid returns pairs with r < q_a + q_b + pad; we need r < max(R_a, R_b) + pad with
  // R = reach. The grid sizes its cells by the largest reach of a call, and smoothing lengths
  // vary by factors of several (across shocks, contacts, into vacuum), so the particles are
  // split into classes of R within a factor 2 (m_c = the smallest R of class c) and the grid is
  // asked within each class and between each two. With q = R - m_c / 2 for class c (and for both
  // sides of a pair of classes c < d), q_a + q_b = max(R) + min(R) - m_c >= max(R): a superset
  // for any spread of h, tight (q = R / 2) where h is uniform.
  double rmin = std::numeric_limits<double>::infinity();
  for (std::size_t k = 0; k < nt; ++k) rmin = std::min(rmin, reach[k]);
  constexpr int kClasses = 8;
  std::array<std::vector<std::uint32_t>, kClasses> members;
  std::array<double, kClasses> cmin;
  cmin.fill(std::numeric_limits<double>::infinity());
  for (std::size_t k = 0; k < nt; ++k) {
    int c = 0;
    while (c + 1 < kClasses && reach[k] >= rmin * static_cast<double>(2 << c)) ++c;
    members[c].push_back(static_cast<std::uint32_t>(k));
    cmin[c] = std::min(cmin[c], reach[k]);
  }
  struct Sub {
    std::vector<double> x, y, r;
  };
  std::array<Sub, kClasses> sub;
  for (int c = 0; c < kClasses; ++c)
    for (std::uint32_t k : members[c]) {
      sub[c].x.push_back(s_.x[k]);
      sub[c].y.push_back(s_.y[k]);
      sub[c].r.push_back(reach[k]);
    }
  auto shifted = [&](int c, double m) {
    std::vector<double> v(sub[c].r);
    for (double& r : v) r -= 0.5 * m;
    return v;
  };
  pa_.clear();
  pb_.clear();
  const double tfp = now_s();
  std::size_t ncand = 0;
  auto keep = [&](const rb::PairList& pl, const std::vector<std::uint32_t>& ma,
                  const std::vector<std::uint32_t>& mb) {
    ncand += pl.size();
    for (std::size_t t = 0; t < pl.size(); ++t) {
      const std::uint32_t i = ma[pl.i[t]], j = mb[pl.j[t]];
      const std::uint32_t a = std::min(i, j), b = std::max(i, j);
      if (a >= n) continue;  // two images
      const double dx = s_.x[a] - s_.x[b], dy = s_.y[a] - s_.y[b];
      const double lim = std::max(reach[a], reach[b]) + pad_;
      if (dx * dx + dy * dy < lim * lim) {
        pa_.push_back(a);
        pb_.push_back(b);
      }
    }
  };
  for (int c = 0; c < kClasses; ++c) {
    if (members[c].size() < 2) continue;
    keep(rb::find_pairs(sub[c].x, sub[c].y, shifted(c, cmin[c]), pad_), members[c], members[c]);
  }
  for (int c = 0; c < kClasses; ++c)
    for (int d = c + 1; d < kClasses; ++d) {
      if (members[c].empty() || members[d].empty()) continue;
      keep(rb::find_cross_pairs(sub[c].x, sub[c].y, shifted(c, cmin[c]), sub[d].x, sub[d].y,
                                shifted(d, cmin[c]), pad_),
           members[c], members[d]);
    }
  if (std::getenv("SPH_DEBUG"))
    std::fprintf(stderr, "grid+keep: %zu points, %zu candidates, %zu kept, %.4f s\n", nt, ncand,
                 pa_.size(), now_s() - tfp);
  // Incidence lists of real particles, each in increasing pair order (fixed gather order).
  inc_offset_.assign(n + 1, 0);
  for (std::size_t p = 0; p < pa_.size(); ++p) {
    ++inc_offset_[pa_[p] + 1];
    if (pb_[p] < n) ++inc_offset_[pb_[p] + 1];
  }
  for (std::size_t i = 0; i < n; ++i) inc_offset_[i + 1] += inc_offset_[i];
  inc_pair_.resize(inc_offset_[n]);
  inc_other_.resize(inc_offset_[n]);
  {
    std::vector<std::uint32_t> fill(inc_offset_.begin(), inc_offset_.end() - 1);
    for (std::size_t p = 0; p < pa_.size(); ++p) {
      const std::uint32_t k = fill[pa_[p]]++;
      inc_pair_[k] = static_cast<std::uint32_t>(p);
      inc_other_[k] = pb_[p];
      if (pb_[p] < n) {
        const std::uint32_t k2 = fill[pb_[p]]++;
        inc_pair_[k2] = static_cast<std::uint32_t>(p);
        inc_other_[k2] = pa_[p];
      }
    }
  }
  x_build_.assign(s_.x.begin(), s_.x.begin() + static_cast<std::ptrdiff_t>(n));
  y_build_.assign(s_.y.begin(), s_.y.begin() + static_cast<std::ptrdiff_t>(n));
  reach_build_.assign(reach.begin(), reach.begin() + static_cast<std::ptrdiff_t>(n));
  pair_out_.resize(pa_.size());
  if (std::getenv("SPH_DEBUG"))
    std::fprintf(stderr, "compacted pairs=%zu (%.1f per real particle), images=%zu\n", pa_.size(),
                 2.0 * static_cast<double>(pa_.size()) / static_cast<double>(n), images_.size());
  vsig_.resize(n);
  nnb_.resize(n);
  lists_valid_ = true;
  stats_.time_rebuild_s += now_s() - t_start;
}

// Density, h, Omega and velocity gradients for every real particle (P12 Sec. 2.4), then the
// viscosity switch. Each Newton step sweeps the particle's neighbour list once.
template <class K>
void GasDynamics::density_pass(bool& need_rebuild) {
  const std::size_t n = s_.count;
  const double eta2 = params_.eta * params_.eta;
  const double tol = params_.h_tolerance;
  const int max_it = params_.h_max_iterations;
  const double dt = dt_;
  const SchemeParams& prm = params_;
  // Per-particle outcome, summed after the parallel loop: passes, and bits 0 rebuild needed,
  // 1 not converged, 2 capped at h_max, 3 Omega floored.
  std::vector<std::uint32_t>& passes = scratch_passes_;
  std::vector<std::uint8_t>& state = scratch_state_;
  passes.assign(n, 0);
  state.assign(n, 0);
  const std::size_t nt = s_.total();
  c00_.resize(nt);
  c01_.resize(nt);
  c11_.resize(nt);
  dpack_.resize(nt);
  rb::parallel_for(nt, [&](std::size_t b, std::size_t e) {
    for (std::size_t j = b; j < e; ++j)
      dpack_[j] = {s_.x[j], s_.y[j], s_.vx[j], s_.vy[j], s_.ax[j], s_.ay[j], s_.m[j], 0.0};
  });
  const DensityPack* dp = dpack_.data();
  const std::uint32_t* nbr = inc_other_.data();
  rb::parallel_for(n, [&](std::size_t b, std::size_t e) {
    for (std::size_t i = b; i < e; ++i) {
      const DensityPack& me = dp[i];
      const double xi = me.x, yi = me.y, vxi = me.vx, vyi = me.vy;
      const double axi = me.ax, ayi = me.ay, mi = me.m;
      const std::uint32_t k0 = inc_offset_[i], k1 = inc_offset_[i + 1];
      double h = s_.h[i];
      double rho = 0.0, drho_dh = 0.0;
      double t00 = 0, t01 = 0, t11 = 0;           // T = sum (-m F / r) d d^T, d = x_i - x_j
      double v00 = 0, v01 = 0, v10 = 0, v11 = 0;  // Dv = sum (-m F / r) v_ij d^T
      double a00 = 0, a11 = 0, a01 = 0, a10 = 0;         // Da (only its trace-relevant parts)
      double w00 = 0, w01 = 0, w11 = 0;                  // sum m W d d^T (IAD)
      std::uint32_t nb = 0;
      bool capped = false, converged = false;
      int it = 0;
      for (; it < max_it; ++it) {
        rho = mi * kernel_w<K>(0.0, h);
        drho_dh = mi * kernel_dwdh<K>(0.0, h);
        t00 = t01 = t11 = v00 = v01 = v10 = v11 = a00 = a01 = a10 = a11 = 0.0;
        w00 = w01 = w11 = 0.0;
        nb = 0;
        const double inv_h = 1.0 / h, support2 = kSupport * kSupport * h * h;
        const double cw = K::kSigma * inv_h * inv_h, cf = cw * inv_h;
        // Branch-free over the candidates: beyond the support w = dw = 0 and the terms vanish.
        for (std::uint32_t k = k0; k < k1; ++k) {
          const DensityPack& o = dp[nbr[k]];
          const double dx = xi - o.x, dy = yi - o.y;
          const double r2 = dx * dx + dy * dy;
          nb += r2 < support2 ? 1u : 0u;
          const double r = std::sqrt(r2), q = r * inv_h;
          const double w = K::w(q), dw = K::dw(q), mj = o.m;
          rho += mj * cw * w;
          drho_dh -= mj * cf * (2.0 * w + q * dw);
          {
            const double mw = mj * cw * w;
            w00 += mw * dx * dx;
            w01 += mw * dx * dy;
            w11 += mw * dy * dy;
          }
          {
            const double g = -mj * cf * dw / (r > 0.0 ? r : 1.0);  // -m F / r  (>= 0)
            t00 += g * dx * dx;
            t01 += g * dx * dy;
            t11 += g * dy * dy;
            const double dvx = vxi - o.vx, dvy = vyi - o.vy;
            v00 += g * dvx * dx;
            v01 += g * dvx * dy;
            v10 += g * dvy * dx;
            v11 += g * dvy * dy;
            const double dax = axi - o.ax, day = ayi - o.ay;
            a00 += g * dax * dx;
            a01 += g * dax * dy;
            a10 += g * day * dx;
            a11 += g * day * dy;
          }
        }
        if (capped) break;
        const double rho_h = mi * eta2 / (h * h);
        const double f = rho - rho_h;
        const double fp = drho_dh + 2.0 * rho_h / h;
        double h_new = fp > 0.0 ? h - f / fp : (f > 0.0 ? 0.8 * h : 1.25 * h);
        h_new = std::clamp(h_new, 0.7 * h, 1.4 * h);
        if (h_new >= h_max_) {
          h_new = h_max_;
          if (h == h_max_) {
            capped = true;
            break;
          }
        }
        if (std::abs(h_new - h) < tol * h) {
          converged = true;
          break;
        }
        h = h_new;
        if (h == h_max_) capped = true;  // one more sweep at the cap, then stop
      }
      passes[i] = static_cast<std::uint32_t>(std::min(it + 1, max_it));
      double omega = 1.0;
      if (!capped) {
        omega = 1.0 + h * drho_dh / (2.0 * rho);
        if (omega < kOmegaFloor) {
          omega = kOmegaFloor;
          state[i] |= 8;
        }
      } else {
        state[i] |= 4;
      }
      if (!converged && !capped) state[i] |= 2;
      if (kSupport * h > reach_build_[i]) state[i] |= 1;
      s_.h[i] = h;
      s_.rho[i] = rho;
      s_.omega[i] = omega;
      nnb_[i] = nb;
      // Velocity gradient G = Dv T^-1 (exact for linear fields, CD10 Eq. 16); fall back to the
      // plain SPH estimate (T = rho Omega I) when T is near singular (a particle with few or
      // collinear neighbours at a free surface).
      const double det = t00 * t11 - t01 * t01;
      double i00, i01, i11;
      if (det > 1e-6 * (t00 + t11) * (t00 + t11) && det > 0.0) {
        i00 = t11 / det;
        i11 = t00 / det;
        i01 = -t01 / det;
      } else {
        const double s = 1.0 / (rho * omega);
        i00 = i11 = s;
        i01 = 0.0;
      }
      // T = sum m (x_j - x_i) (x) grad_i W ~ rho I and Dv = sum m (v_j - v_i) (x) grad_i W, so
      // that grad v = Dv T^-1 exactly for a linear velocity field.
      const double g00 = v00 * i00 + v01 * i01, g01 = v00 * i01 + v01 * i11;
      const double g10 = v10 * i00 + v11 * i01, g11 = v10 * i01 + v11 * i11;
      const double div = g00 + g11, curl = g10 - g01;
      const double diva = (a00 * i00 + a01 * i01) + (a10 * i01 + a11 * i11);
      s_.div_v[i] = div;
      s_.curl_v[i] = curl;
      {
        // IAD matrix with V_b ~ m_b / rho_a: C = rho_a [sum m W d d^T]^-1; isotropic fallback
        // (the kernel's second moment) where the neighbourhood is degenerate.
        const double dw = w00 * w11 - w01 * w01, tr = w00 + w11;
        if (dw > 1e-6 * tr * tr && dw > 0.0) {
          c00_[i] = rho * w11 / dw;
          c11_[i] = rho * w00 / dw;
          c01_[i] = -rho * w01 / dw;
        } else {
          c00_[i] = c11_[i] = tr > 0.0 ? 2.0 * rho / tr : 0.0;
          c01_[i] = 0.0;
        }
      }
      // Cullen & Dehnen 2010 switch (Phantom Eqs. 46-48) with the sound speed of the new state:
      // d(div v)/dt = div a - tr(grad v . grad v) (CD10 Eq. 9), a from the previous force pass.
      const double ddiv_dt = diva - (g00 * g00 + 2.0 * g01 * g10 + g11 * g11);
      const EosState st = evaluate(eos_[s_.material[i]], rho, s_.u[i]);
      s_.p[i] = st.pressure_pa;
      s_.cs[i] = st.sound_speed_m_per_s;
      if (prm.viscosity_switch) {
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
        } else if (dt > 0.0 && c > 0.0) {
          const double tau = kSupport * h / (prm.alpha_decay * c);
          alpha = a_loc + (alpha - a_loc) * std::exp(-dt / tau);
        }
        s_.alpha[i] = std::max(alpha, prm.alpha_min);
      }
    }
  }, 64);
  for (std::size_t i = 0; i < n; ++i) {
    if (state[i] & 1) need_rebuild = true;
    stats_.density_passes += passes[i];
    if (state[i] & 2) ++stats_.h_not_converged;
    if (state[i] & 4) ++stats_.h_capped;
    if (state[i] & 8) ++stats_.omega_floored;
  }
}

// Pair forces (P12 Eqs. 35, 37 with grad-h; AV and conductivity as in Phantom Eqs. 39-43).
// The force is stored once per pair and applied with opposite signs; the pair's heating of a
// and b is split so that m_a du_a + m_b du_b = -v_ab . F_ab exactly in exact arithmetic.
template <class K, bool kIad>
void GasDynamics::force_pass() {
  const std::size_t np = pa_.size(), nt = s_.total();
  const double beta = params_.beta, alpha_u = params_.alpha_u;
  fpack_.resize(nt);
  rb::parallel_for(nt, [&](std::size_t b, std::size_t e) {
    for (std::size_t j = b; j < e; ++j) {
      const double ro = s_.omega[j] * s_.rho[j];
      const double c00 = kIad ? c00_[j] : 0.0, c01 = kIad ? c01_[j] : 0.0;
      const double c11 = kIad ? c11_[j] : 0.0;
      fpack_[j] = {s_.x[j],  s_.y[j],     s_.vx[j],     s_.vy[j], s_.h[j],
                   s_.m[j],  ro,          1.0 / (ro * s_.rho[j]),   s_.cs[j],
                   s_.alpha[j], s_.u[j],  s_.p[j],      s_.rho[j],
                   s_.p[j] / (s_.rho[j] * s_.rho[j]), c00, c01, c11};
    }
  });
  const ForcePack* fp = fpack_.data();
  PairOut* out = pair_out_.data();
  rb::parallel_for(np, [&](std::size_t b0, std::size_t e0) {
    for (std::size_t p = b0; p < e0; ++p) {
      const ForcePack& A = fp[pa_[p]];
      const ForcePack& B = fp[pb_[p]];
      // Branch-free: F = 0 beyond both supports, and the viscous terms carry min(w, 0).
      const double dx = A.x - B.x, dy = A.y - B.y;
      const double r2 = dx * dx + dy * dy;
      const double smax = kSupport * (A.h > B.h ? A.h : B.h);
      const double active = r2 < smax * smax && r2 > 0.0 ? 1.0 : 0.0;
      const double r = std::sqrt(r2), inv_r = r2 > 0.0 ? 1.0 / r : 0.0;
      const double ex = dx * inv_r, ey = dy * inv_r;
      const double fa = kernel_f<K>(r, A.h), fb = kernel_f<K>(r, B.h);
      const double w = (A.vx - B.vx) * ex + (A.vy - B.vy) * ey;
      const double wn = w < 0.0 ? w : 0.0;
      const double qa = -0.5 * A.rho * (A.alpha * A.cs - beta * wn) * wn;
      const double qb = -0.5 * B.rho * (B.alpha * B.cs - beta * wn) * wn;
      const double vsig = active * ((A.cs > B.cs ? A.cs : B.cs) - beta * wn);
      double fx, fy, dua, dub;
      if constexpr (kIad) {
        // Pressure with the IAD gradient A_a = C_a (x_b - x_a) W_ab(h_a) (pointing to b, as
        // grad_a W_ab does), viscosity with the kernel gradient.
        const double wa = kernel_w<K>(r, A.h), wb = kernel_w<K>(r, B.h);
        const double ax_ = -(A.c00 * dx + A.c01 * dy) * wa, ay_ = -(A.c01 * dx + A.c11 * dy) * wa;
        const double bx_ = -(B.c00 * dx + B.c01 * dy) * wb, by_ = -(B.c01 * dx + B.c11 * dy) * wb;
        const double vxab = A.vx - B.vx, vyab = A.vy - B.vy;
        const double mm = A.m * B.m;
        const double va = qa * A.p_term, vb = qb * B.p_term;
        const double fvis = -mm * (va * fa + vb * fb);
        fx = -mm * (A.p_rho2 * ax_ + B.p_rho2 * bx_) + fvis * ex;
        fy = -mm * (A.p_rho2 * ay_ + B.p_rho2 * by_) + fvis * ey;
        dua = A.p_rho2 * B.m * (vxab * ax_ + vyab * ay_) + va * B.m * w * fa;
        dub = B.p_rho2 * A.m * (vxab * bx_ + vyab * by_) + vb * A.m * w * fb;
      } else {
        const double ta = (A.p + qa) * A.p_term, tb = (B.p + qb) * B.p_term;
        const double fmag = -A.m * B.m * (ta * fa + tb * fb);
        fx = fmag * ex;
        fy = fmag * ey;
        dua = ta * B.m * w * fa;
        dub = tb * A.m * w * fb;
      }
      if (alpha_u > 0.0) {
        const double vu = std::sqrt(std::abs(A.p - B.p) / (0.5 * (A.rho + B.rho)));
        const double k = alpha_u * vu * (A.u - B.u) * 0.5 * (fa / A.rho_omega + fb / B.rho_omega);
        dua += B.m * k;
        dub -= A.m * k;
      }
      out[p] = {fx, fy, dua, dub, vsig};
    }
  }, 512);
}

void GasDynamics::gather_forces() {
  const std::size_t n = s_.count;
  const PairOut* out = pair_out_.data();
  rb::parallel_for(n, [&](std::size_t b, std::size_t e) {
    for (std::size_t i = b; i < e; ++i) {
      double fx = 0.0, fy = 0.0, du = 0.0, vs = s_.cs[i];
      for (std::uint32_t k = inc_offset_[i]; k < inc_offset_[i + 1]; ++k) {
        const PairOut& o = out[inc_pair_[k]];
        if (inc_other_[k] > i) {  // i is the pair's first member
          fx += o.fx;
          fy += o.fy;
          du += o.dua;
        } else {
          fx -= o.fx;
          fy -= o.fy;
          du += o.dub;
        }
        vs = std::max(vs, o.vsig);
      }
      s_.ax[i] = fx / s_.m[i];
      s_.ay[i] = fy / s_.m[i];
      s_.du[i] = du;
      vsig_[i] = vs;
    }
  }, 256);
}

void GasDynamics::compute_density() {
  for (int attempt = 0;; ++attempt) {
    bool need_rebuild = false;
    const double t0 = now_s();
    for_kernel(params_.kernel, [&](auto k) { density_pass<decltype(k)>(need_rebuild); });
    stats_.time_density_s += now_s() - t0;
    if (!need_rebuild) break;
    if (attempt > 8) throw std::runtime_error("sph: neighbour lists do not converge with h");
    lists_valid_ = false;
    rebuild();
  }
  refresh_image_scalars();
}

void GasDynamics::compute_hydro_forces() {
  const double t1 = now_s();
  for_kernel(params_.kernel, [&](auto k) {
    if (params_.gradient == GradientKind::iad)
      force_pass<decltype(k), true>();
    else
      force_pass<decltype(k), false>();
  });
  gather_forces();
  stats_.time_force_s += now_s() - t1;
  refresh_image_accelerations();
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
      s_.vx[i] = vx_half_[i] + half * s_.ax[i];
      s_.vy[i] = vy_half_[i] + half * s_.ay[i];
      s_.u[i] = u_half_[i] + half * s_.du[i];
    }
  });
  ++stats_.steps;
  compute_critical_dt();
}

void GasDynamics::compute_critical_dt() {
  const SchemeParams& prm = params_;
  critical_dt_ = -rb::ordered_max(s_.count, [&](std::size_t b, std::size_t e) {
    double best = -std::numeric_limits<double>::infinity();
    for (std::size_t i = b; i < e; ++i) {
      double dt = std::numeric_limits<double>::infinity();
      if (vsig_[i] > 0.0) dt = prm.courant * s_.h[i] / vsig_[i];
      const double a = std::hypot(s_.ax[i], s_.ay[i]);
      if (a > 0.0) dt = std::min(dt, prm.force_factor * std::sqrt(s_.h[i] / a));
      if (s_.du[i] < 0.0) dt = std::min(dt, prm.energy_factor * s_.u[i] / -s_.du[i]);
      best = std::max(best, -dt);
    }
    return best;
  });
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

std::optional<std::string> GasDynamics::check_health() const {
  for (std::size_t i = 0; i < s_.count; ++i) {
    const bool finite = std::isfinite(s_.x[i]) && std::isfinite(s_.y[i]) &&
                        std::isfinite(s_.vx[i]) && std::isfinite(s_.vy[i]) &&
                        std::isfinite(s_.u[i]) && std::isfinite(s_.rho[i]);
    if (!finite || !(s_.u[i] > 0.0) || !(s_.rho[i] > 0.0)) {
      std::ostringstream os;
      os << "sph: particle id " << s_.id[i] << " at (" << s_.x[i] << ", " << s_.y[i]
         << ") m has " << (!finite ? "a non-finite state" : "non-positive u or rho")
         << " (rho=" << s_.rho[i] << " kg/m^3, u=" << s_.u[i] << " J/kg) at t=" << time_
         << " s";
      return os.str();
    }
  }
  return std::nullopt;
}

}  // namespace rb::sph
