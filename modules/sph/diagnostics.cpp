#include "modules/sph/diagnostics.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <limits>
#include <numbers>
#include <vector>

namespace rb::sph::diag {

ProfileErrors profile_errors(const GasStore& s, const Profile1d& ref, double lo, double hi,
                             double bin) {
  ProfileErrors e;
  double vol = 0.0, sr = 0.0, su = 0.0, sp = 0.0, spart = 0.0;
  e.min_rho = 1e300;
  e.min_u_internal = 1e300;
  const std::size_t nb = bin > 0.0 ? static_cast<std::size_t>(std::ceil((hi - lo) / bin)) : 0;
  std::vector<double> bsum(nb, 0.0);
  std::vector<int> bcnt(nb, 0);
  for (std::size_t i = 0; i < s.count; ++i) {
    e.min_rho = std::min(e.min_rho, s.rho[i]);
    e.min_u_internal = std::min(e.min_u_internal, s.u[i]);
    const double x = s.x[i];
    if (!(x >= lo && x <= hi)) continue;
    const exact::Primitive w = ref(x);
    const double v = s.m[i] / s.rho[i];
    vol += v;
    sr += v * std::abs(s.rho[i] - w.rho);
    su += v * std::abs(s.vx[i] - w.u);
    sp += v * std::abs(s.p[i] - w.p);
    spart += std::abs(s.rho[i] - w.rho);
    ++e.n_window;
    if (nb) {
      const auto k = std::min(nb - 1, static_cast<std::size_t>((x - lo) / bin));
      bsum[k] += s.rho[i];
      ++bcnt[k];
    }
  }
  if (vol > 0.0) {
    e.l1_rho = sr / vol;
    e.l1_u = su / vol;
    e.l1_p = sp / vol;
  }
  if (e.n_window) e.l1_rho_particle = spart / static_cast<double>(e.n_window);
  for (std::size_t k = 0; k < nb; ++k)
    if (bcnt[k] && bsum[k] / bcnt[k] > e.peak_rho) {
      e.peak_rho = bsum[k] / bcnt[k];
      e.x_peak = lo + (static_cast<double>(k) + 0.5) * bin;
    }
  return e;
}

TubeErrors tube_errors(const GasStore& s, const exact::RiemannSolution& ex, double t, double x0,
                       double lo, double hi) {
  TubeErrors e;
  static_cast<ProfileErrors&>(e) = profile_errors(
      s, [&](double x) { return ex.sample((x - x0) / t); }, lo, hi);
  // Exact post-shock state and wave positions for the overshoot measure (a right-moving shock
  // when p* > p_R, as for Sod and the strong-shock tube).
  const double xs = x0 + ex.right_front_speed() * t, xc = x0 + ex.u_star() * t;
  const exact::Primitive post = ex.sample(0.5 * (ex.u_star() + ex.right_front_speed()));
  const bool shock = !ex.vacuum_generated() && post.rho > 0.0 &&
                     post.p > ex.sample(ex.right_front_speed() + 1.0).p * (1.0 + 1e-9);
  for (std::size_t i = 0; i < s.count; ++i) {
    const double x = s.x[i];
    if (shock && x > xc + 4.0 * s.h[i] && x < xs + 4.0 * s.h[i]) {
      e.particle_excess_rho = std::max(e.particle_excess_rho, (s.rho[i] - post.rho) / post.rho);
      e.particle_excess_u = std::max(e.particle_excess_u, (s.vx[i] - post.u) / post.u);
      e.particle_excess_p = std::max(e.particle_excess_p, (s.p[i] - post.p) / post.p);
    }
  }
  if (shock) {
    // Cross-section means over slabs |x_j - x_i| <= h_i / 2, from prefix sums over the particles
    // sorted by x (ties by index: a fixed order). Slabs of particles near the window's ends
    // reach beyond it; the sorted set is taken wider (largest h) on both sides so they are
    // complete.
    std::vector<std::size_t> idx;
    double hmax = 0.0;
    for (std::size_t i = 0; i < s.count; ++i) hmax = std::max(hmax, s.h[i]);
    for (std::size_t i = 0; i < s.count; ++i)
      if (s.x[i] > xc - hmax && s.x[i] < xs + 5.0 * hmax) idx.push_back(i);
    std::sort(idx.begin(), idx.end(), [&](std::size_t a, std::size_t b) {
      return s.x[a] < s.x[b] || (s.x[a] == s.x[b] && a < b);
    });
    const std::size_t n = idx.size();
    std::vector<double> xs_sorted(n), cr(n + 1, 0.0), cu(n + 1, 0.0), cp(n + 1, 0.0);
    for (std::size_t k = 0; k < n; ++k) {
      const std::size_t i = idx[k];
      xs_sorted[k] = s.x[i];
      cr[k + 1] = cr[k] + s.rho[i];
      cu[k + 1] = cu[k] + s.vx[i];
      cp[k + 1] = cp[k] + s.p[i];
    }
    for (std::size_t k = 0; k < n; ++k) {
      const std::size_t i = idx[k];
      const double x = s.x[i], w = 0.5 * s.h[i];
      if (!(x > xc + 4.0 * s.h[i] && x < xs + 4.0 * s.h[i])) continue;
      const auto a = static_cast<std::size_t>(
          std::lower_bound(xs_sorted.begin(), xs_sorted.end(), x - w) - xs_sorted.begin());
      const auto b = static_cast<std::size_t>(
          std::upper_bound(xs_sorted.begin(), xs_sorted.end(), x + w) - xs_sorted.begin());
      const double c = static_cast<double>(b - a);
      e.overshoot_rho = std::max(e.overshoot_rho, ((cr[b] - cr[a]) / c - post.rho) / post.rho);
      e.overshoot_u = std::max(e.overshoot_u, ((cu[b] - cu[a]) / c - post.u) / post.u);
      e.overshoot_p = std::max(e.overshoot_p, ((cp[b] - cp[a]) / c - post.p) / post.p);
    }
  }
  return e;
}

SedovErrors sedov_errors(const GasStore& s, const exact::SedovSolution& ex, double t, double energy,
                         double rho0, double bin, std::span<const double> initial_r2) {
  SedovErrors e;
  const double R = ex.shock_radius(t, energy, rho0), rw = 1.25 * R;
  e.r_exact = R;
  const auto nb = static_cast<std::size_t>(std::ceil(rw / bin));
  std::vector<double> bsum(nb, 0.0), bvel(nb, 0.0);
  std::vector<int> bcnt(nb, 0);
  double vol = 0.0, sa = 0.0, sp = 0.0;
  std::size_t np = 0;
  for (std::size_t i = 0; i < s.count; ++i) {
    const double r = std::hypot(s.x[i], s.y[i]);
    if (r > rw) continue;
    const double re = ex.state(r, t, energy, rho0).rho;
    const double d = std::abs(s.rho[i] - re);
    const double v = s.m[i] / s.rho[i];
    vol += v;
    sa += v * d;
    sp += d;
    ++np;
    const auto k = std::min(nb - 1, static_cast<std::size_t>(r / bin));
    bsum[k] += s.rho[i];
    if (r > 0) bvel[k] += (s.x[i] * s.vx[i] + s.y[i] * s.vy[i]) / r;
    ++bcnt[k];
  }
  if (vol > 0) e.l1_rho = sa / vol;
  if (np) e.l1_rho_particle = sp / static_cast<double>(np);
  // Radial profile: bin means against the exact profile averaged over the bin (midpoint rule on
  // 16 sub-points); empty bins (the evacuated centre) count with rho_sph = 0.
  double rad = 0.0;
  std::vector<double> prof(nb, 0.0);
  for (std::size_t k = 0; k < nb; ++k) {
    const double r0 = k * bin, r1 = std::min(rw, (k + 1) * bin);
    double ex_mean = 0.0;
    for (int q = 0; q < 16; ++q)
      ex_mean += ex.state(r0 + (q + 0.5) / 16 * (r1 - r0), t, energy, rho0).rho;
    ex_mean /= 16;
    prof[k] = bcnt[k] ? bsum[k] / bcnt[k] : 0.0;
    rad += std::abs(prof[k] - ex_mean) * (r1 - r0);
  }
  e.l1_rho_radial = rad / rw;
  std::size_t kp = 0;
  for (std::size_t k = 0; k < nb; ++k)
    if (prof[k] > prof[kp]) kp = k;
  e.peak_rho = prof[kp];
  e.r_peak = (kp + 0.5) * bin;
  const double half = 0.5 * (e.peak_rho + rho0);
  e.r_shock = e.r_peak;
  for (std::size_t k = kp; k + 1 < nb; ++k) {
    if (prof[k + 1] <= half) {
      const double ra = (k + 0.5) * bin, rb = (k + 1.5) * bin;
      e.r_shock = ra + (prof[k] - half) / (prof[k] - prof[k + 1]) * (rb - ra);
      break;
    }
  }
  if (!initial_r2.empty()) {
    // Over all particles: those the blast has not reached add exactly zero.
    double i2 = 0.0;
    for (std::size_t i = 0; i < s.count; ++i)
      i2 += s.m[i] * (s.x[i] * s.x[i] + s.y[i] * s.y[i] - initial_r2[s.id[i]]);
    const double c = 2.0 * std::numbers::pi * rho0 * ex.displaced_mass_moment();
    e.r_moment = i2 > 0.0 ? std::pow(i2 / c, 0.25) : 0.0;
  }
  {
    // Viscous share of the virial (see the header), over all particles.
    double xa = 0.0, pv = 0.0, kin2 = 0.0;
    for (std::size_t i = 0; i < s.count; ++i) {
      xa += s.m[i] * (s.x[i] * s.ax[i] + s.y[i] * s.ay[i]);
      pv += s.m[i] * s.p[i] / s.rho[i];
      kin2 += s.m[i] * (s.vx[i] * s.vx[i] + s.vy[i] * s.vy[i]);
    }
    const double rest = 2.0 * kin2 + 4.0 * pv;
    if (rest > 0.0) e.viscous_virial_share = 2.0 * (xa - 2.0 * pv) / rest;
  }
  {
    std::array<double, kShellSectors> sw{}, sr{};
    for (std::size_t i = 0; i < s.count; ++i) {
      const double r = std::hypot(s.x[i], s.y[i]);
      if (r <= 0.5 * R || r >= rw || !(s.rho[i] > rho0)) continue;
      const double th = std::atan2(s.y[i], s.x[i]) + std::numbers::pi;
      const auto k = std::min<std::size_t>(
          kShellSectors - 1,
          static_cast<std::size_t>(th / (2.0 * std::numbers::pi) * kShellSectors));
      const double w = s.m[i] * (s.rho[i] - rho0);
      sw[k] += w;
      sr[k] += w * r;
    }
    double m1 = 0.0, m2 = 0.0;
    int used = 0;
    for (int k = 0; k < kShellSectors; ++k) {
      if (!(sw[k] > 0.0)) continue;
      const double q = sr[k] / sw[k] / R;
      m1 += q;
      m2 += q * q;
      ++used;
    }
    if (used > 1) {
      m1 /= used;
      e.shell_radius_spread = std::sqrt(std::max(m2 / used - m1 * m1, 0.0));
    }
  }
  // Velocity front: outermost bin whose mean radial velocity exceeds half the exact value just
  // behind the shock, interpolated to the crossing.
  const double v2 = ex.state(R * (1.0 - 1e-9), t, energy, rho0).u;
  e.r_shock_velocity = 0.0;
  for (std::size_t k = nb; k-- > 1;) {
    const double vk = bcnt[k] ? bvel[k] / bcnt[k] : 0.0;
    const double vp = bcnt[k - 1] ? bvel[k - 1] / bcnt[k - 1] : 0.0;
    if (vp >= 0.5 * v2 && vk < 0.5 * v2) {
      const double ra = (k - 0.5) * bin, rb = (k + 0.5) * bin;
      e.r_shock_velocity = ra + (vp - 0.5 * v2) / (vp - vk) * (rb - ra);
      break;
    }
  }
  return e;
}

VortexErrors vortex_errors(const GasStore& s, double bin) {
  VortexErrors e;
  constexpr double kOuter = 0.5, kVortex = 0.4;
  const auto nb = static_cast<std::size_t>(std::ceil(kOuter / bin));
  std::vector<double> bsum(nb, 0.0);
  std::vector<int> bcnt(nb, 0);
  double vol = 0.0, sa = 0.0, vr2 = 0.0, asum = 0.0;
  std::size_t na = 0;
  for (std::size_t i = 0; i < s.count; ++i) {
    const double x = s.x[i], y = s.y[i], r = std::hypot(x, y);
    e.angular_momentum += s.m[i] * (x * s.vy[i] - y * s.vx[i]);
    if (!(r < kOuter) || r == 0.0) continue;
    const double vphi = (x * s.vy[i] - y * s.vx[i]) / r, vr = (x * s.vx[i] + y * s.vy[i]) / r;
    const double v = s.m[i] / s.rho[i];
    vol += v;
    sa += v * std::abs(vphi - exact::gresho_v_phi(r));
    vr2 += vr * vr;
    ++e.n;
    const auto k = std::min(nb - 1, static_cast<std::size_t>(r / bin));
    bsum[k] += vphi;
    ++bcnt[k];
    if (r < kVortex) {
      asum += s.alpha[i];
      e.alpha_max = std::max(e.alpha_max, s.alpha[i]);
      ++na;
    }
  }
  if (vol > 0.0) e.l1_v_phi = sa / vol;
  if (e.n) e.v_r_rms = std::sqrt(vr2 / static_cast<double>(e.n));
  if (na) e.alpha_mean = asum / static_cast<double>(na);
  for (std::size_t k = 0; k < nb; ++k)
    if (bcnt[k]) e.peak_v_phi = std::max(e.peak_v_phi, bsum[k] / bcnt[k]);
  return e;
}

double dense_squareness(const GasStore& s, const exact::PressureSquare& ex, double t,
                        std::size_t dense_count) {
  double q4 = 0.0, q22 = 0.0;
  for (std::size_t i = 0; i < s.count; ++i) {
    if (s.id[i] >= dense_count) continue;
    double dx, dy;
    ex.offset(s.x[i], s.y[i], t, dx, dy);
    const double x2 = dx * dx, y2 = dy * dy;
    q4 += s.m[i] * (x2 * x2 + y2 * y2);
    q22 += s.m[i] * (x2 + y2) * (x2 + y2);
  }
  return q22 > 0.0 ? exact::squareness(q4 / q22) : 0.0;
}

SquareErrors square_errors(const GasStore& s, const exact::PressureSquare& ex, double t,
                           std::size_t dense_count) {
  SquareErrors e;
  double vol = 0.0, sr = 0.0, sp = 0.0, v2 = 0.0;
  double mass = 0.0, mx = 0.0, my = 0.0;
  // The dense gas's offsets are taken from the carried centre, so that a drift of the whole
  // square shows in its centre of mass and is not removed from its shape.
  for (std::size_t i = 0; i < s.count; ++i) {
    const double v = s.m[i] / s.rho[i];
    vol += v;
    sr += v * std::abs(s.rho[i] - ex.density(s.x[i], s.y[i], t));
    const double dp = std::abs(s.p[i] - ex.p0) / ex.p0;
    sp += v * dp;
    e.max_p = std::max(e.max_p, dp);
    const double ux = s.vx[i] - ex.vx, uy = s.vy[i] - ex.vy;
    v2 += ux * ux + uy * uy;
    if (s.id[i] >= dense_count) continue;
    double dx, dy;
    ex.offset(s.x[i], s.y[i], t, dx, dy);
    mass += s.m[i];
    mx += s.m[i] * dx;
    my += s.m[i] * dy;
    ++e.n_dense;
  }
  if (vol > 0.0) {
    e.l1_rho = sr / vol;
    e.l1_p = sp / vol;
  }
  if (s.count) e.v_noise_mach = std::sqrt(v2 / static_cast<double>(s.count)) / ex.sound_speed_out();
  if (mass > 0.0) e.centre_offset_m = std::hypot(mx / mass, my / mass);
  e.squareness = dense_squareness(s, ex, t, dense_count);
  return e;
}

ShearModeAmplitude shear_mode_amplitude(const GasStore& s, double k) {
  double re[2] = {0.0, 0.0}, im[2] = {0.0, 0.0}, vol[2] = {0.0, 0.0};
  for (std::size_t i = 0; i < s.count; ++i) {
    const int half = s.y[i] >= 0.0 ? 1 : 0;
    const double v = s.m[i] / s.rho[i];
    re[half] += v * s.vy[i] * std::cos(k * s.x[i]);
    im[half] -= v * s.vy[i] * std::sin(k * s.x[i]);
    vol[half] += v;
  }
  ShearModeAmplitude a;
  if (vol[0] > 0.0) a.lower = std::hypot(re[0], im[0]) / vol[0];
  if (vol[1] > 0.0) a.upper = std::hypot(re[1], im[1]) / vol[1];
  a.mean = 0.5 * (a.lower + a.upper);
  return a;
}

double growth_rate_fit(std::span<const double> t, std::span<const double> a, double t_from,
                       double t_to) {
  double st = 0.0, sl = 0.0, stt = 0.0, stl = 0.0;
  std::size_t n = 0;
  for (std::size_t j = 0; j < t.size() && j < a.size(); ++j) {
    if (t[j] < t_from || t[j] > t_to) continue;
    if (!(a[j] > 0.0)) return std::numeric_limits<double>::quiet_NaN();
    const double l = std::log(a[j]);
    st += t[j];
    sl += l;
    stt += t[j] * t[j];
    stl += t[j] * l;
    ++n;
  }
  const double nn = static_cast<double>(n), den = nn * stt - st * st;
  if (n < 2 || !(den > 0.0)) return std::numeric_limits<double>::quiet_NaN();
  return (nn * stl - st * sl) / den;
}

ChargeFront charge_front(const GasStore& s, double r0_m, double c0_m_per_s, double gamma,
                         double t_s) {
  ChargeFront f;
  f.r_exact = r0_m + 2.0 * c0_m_per_s * t_s / (gamma - 1.0);
  f.min_u = s.count ? s.u[0] : 0.0;
  for (std::size_t i = 0; i < s.count; ++i) {
    f.min_u = std::min(f.min_u, s.u[i]);
    const double r = std::hypot(s.x[i], s.y[i]);
    if (r > f.r_edge) {
      f.r_edge = r;
      f.v_edge = (s.x[i] * s.vx[i] + s.y[i] * s.vy[i]) / r;
    }
  }
  f.travel_ratio = (f.r_edge - r0_m) / (f.r_exact - r0_m);
  return f;
}

NohErrors noh_errors(const GasStore& s, const exact::NohSolution& ex, double t) {
  NohErrors e;
  const double rs = ex.shock_radius(t), rw = kNohWindow * rs, e_post = 0.5 * ex.v0 * ex.v0;
  e.r_exact = rs;
  double vol = 0.0, sa = 0.0, vp = 0.0, sp = 0.0, vc = 0.0, sc = 0.0, shocked = 0.0;
  e.min_u = s.count ? s.u[0] : 0.0;
  for (std::size_t i = 0; i < s.count; ++i) {
    e.min_u = std::min(e.min_u, s.u[i]);
    shocked += s.m[i] * std::min(s.u[i] / e_post, 1.0);
    const double r = std::hypot(s.x[i], s.y[i]);
    if (!(r < rw)) continue;
    const double v = s.m[i] / s.rho[i];
    vol += v;
    sa += v * std::abs(s.rho[i] - ex.state(r, t).rho);
    if (r < 0.25 * rs) {
      vc += v;
      sc += v * s.rho[i];
    } else if (r <= 0.75 * rs) {
      vp += v;
      sp += v * s.rho[i];
    }
  }
  if (vol > 0.0) e.l1_rho = sa / vol;
  if (vp > 0.0) e.plateau_rho = sp / vp;
  if (vc > 0.0) e.core_rho = sc / vc;
  e.r_shock = std::sqrt(shocked / (std::numbers::pi * ex.rho0)) - ex.v0 * t;
  return e;
}

std::uint64_t state_hash(const GasStore& s) {
  std::uint64_t hsh = 1469598103934665603ull;
  auto add = [&](const std::vector<double>& f) {
    for (std::size_t i = 0; i < s.count; ++i) {
      unsigned char b[sizeof(double)];
      std::memcpy(b, &f[i], sizeof(double));
      for (unsigned char c : b) {
        hsh ^= c;
        hsh *= 1099511628211ull;
      }
    }
  };
  for (const auto* f : {&s.x, &s.y, &s.vx, &s.vy, &s.m, &s.h, &s.rho, &s.u, &s.alpha}) add(*f);
  return hsh;
}

}  // namespace rb::sph::diag
