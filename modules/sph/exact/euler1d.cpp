#include "modules/sph/exact/euler1d.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>
#include <string>

namespace rb::sph::exact {
namespace {

using Cons = Euler1d::Cons;
using Prim = Euler1d::Prim;

Prim to_prim(const Cons& q, double g) {
  const double u = q[1] / q[0];
  return {q[0], u, (g - 1.0) * (q[2] - 0.5 * q[0] * u * u)};
}
Cons to_cons(const Prim& w, double g) {
  return {w[0], w[0] * w[1], w[2] / (g - 1.0) + 0.5 * w[0] * w[1] * w[1]};
}
Cons flux(const Prim& w, double g) {
  const double e = w[2] / (g - 1.0) + 0.5 * w[0] * w[1] * w[1];
  return {w[0] * w[1], w[0] * w[1] * w[1] + w[2], w[1] * (e + w[2])};
}

/// van Leer's limiter of two one-sided differences: their harmonic mean where they agree in
/// sign, zero at an extremum.
double van_leer(double a, double b) {
  return a * b > 0.0 ? 2.0 * a * b / (a + b) : 0.0;
}

/// HLLC flux (Toro Sec. 10.4) with the Einfeldt (HLLE) bounds on the wave speeds: the extreme
/// of the face states' characteristic speeds and of the Roe average's (Sec. 10.5).
Cons hllc(const Prim& l, const Prim& r, double g) {
  const double cl = std::sqrt(g * l[2] / l[0]), cr = std::sqrt(g * r[2] / r[0]);
  const double sl_rho = std::sqrt(l[0]), sr_rho = std::sqrt(r[0]);
  const double hl = (g / (g - 1.0)) * l[2] / l[0] + 0.5 * l[1] * l[1];
  const double hr = (g / (g - 1.0)) * r[2] / r[0] + 0.5 * r[1] * r[1];
  const double u_roe = (sl_rho * l[1] + sr_rho * r[1]) / (sl_rho + sr_rho);
  const double h_roe = (sl_rho * hl + sr_rho * hr) / (sl_rho + sr_rho);
  const double c_roe = std::sqrt(std::max((g - 1.0) * (h_roe - 0.5 * u_roe * u_roe), 0.0));
  const double s_l = std::min(l[1] - cl, u_roe - c_roe);
  const double s_r = std::max(r[1] + cr, u_roe + c_roe);
  if (s_l >= 0.0) return flux(l, g);
  if (s_r <= 0.0) return flux(r, g);
  const double s_star = (r[2] - l[2] + l[0] * l[1] * (s_l - l[1]) - r[0] * r[1] * (s_r - r[1])) /
                        (l[0] * (s_l - l[1]) - r[0] * (s_r - r[1]));
  // Star state of side k (Toro Eq. 10.39), its flux F_k + S_k (U*_k - U_k).
  const auto star_flux = [&](const Prim& w, double s) {
    const Cons q = to_cons(w, g), f = flux(w, g);
    const double a = w[0] * (s - w[1]) / (s - s_star);
    const Cons qs = {a, a * s_star,
                     a * (q[2] / w[0] + (s_star - w[1]) * (s_star + w[2] / (w[0] * (s - w[1]))))};
    return Cons{f[0] + s * (qs[0] - q[0]), f[1] + s * (qs[1] - q[1]), f[2] + s * (qs[2] - q[2])};
  };
  return s_star >= 0.0 ? star_flux(l, s_l) : star_flux(r, s_r);
}

}  // namespace

Euler1d::Euler1d(int cells, double x_lo, double x_hi, double gamma,
                 const std::function<Primitive(double)>& init, double courant)
    : n_(cells), x_lo_(x_lo), dx_((x_hi - x_lo) / cells), g_(gamma), courant_(courant) {
  if (cells < 4) throw std::invalid_argument("euler1d: cells must be >= 4");
  if (!(x_hi > x_lo)) throw std::invalid_argument("euler1d: x_hi must be > x_lo");
  if (!(gamma > 1.0)) throw std::invalid_argument("euler1d: gamma must be > 1");
  if (!(courant > 0.0 && courant < 1.0))
    throw std::invalid_argument("euler1d: courant must be in (0, 1)");
  q_.resize(3 * static_cast<std::size_t>(n_));
  w_.resize(n_ + 2);
  lo_.resize(n_ + 2);
  hi_.resize(n_ + 2);
  f_.resize(n_ + 1);
  for (int i = 0; i < n_; ++i) {
    const Primitive w = init(centre_m(i));
    if (!(w.rho > 0.0) || !(w.p > 0.0))
      throw std::invalid_argument("euler1d: the initial density and pressure must be > 0");
    const Cons q = to_cons({w.rho, w.u, w.p}, g_);
    std::copy(q.begin(), q.end(), q_.begin() + 3 * i);
  }
}

Primitive Euler1d::state(int i) const {
  const Prim w = to_prim({q_[3 * i], q_[3 * i + 1], q_[3 * i + 2]}, g_);
  return {w[0], w[1], w[2]};
}

Primitive Euler1d::sample(double x) const {
  const double s = (x - x_lo_) / dx_ - 0.5;
  if (s <= 0.0) return state(0);
  if (s >= n_ - 1) return state(n_ - 1);
  const int i = static_cast<int>(s);
  const double f = s - i;
  const Primitive a = state(i), b = state(i + 1);
  return {a.rho + f * (b.rho - a.rho), a.u + f * (b.u - a.u), a.p + f * (b.p - a.p)};
}

Euler1d::Peak Euler1d::density_peak() const {
  Peak pk;
  for (int i = 0; i < n_; ++i)
    if (q_[3 * i] > pk.rho) pk = {q_[3 * i], centre_m(i)};
  return pk;
}

void Euler1d::totals(double& mass, double& momentum, double& energy) const {
  mass = momentum = energy = 0.0;
  for (int i = 0; i < n_; ++i) {
    mass += q_[3 * i] * dx_;
    momentum += q_[3 * i + 1] * dx_;
    energy += q_[3 * i + 2] * dx_;
  }
}

double Euler1d::stable_dt() const {
  double smax = 0.0;
  for (int i = 0; i < n_; ++i) {
    const Primitive w = state(i);
    smax = std::max(smax, std::abs(w.u) + std::sqrt(g_ * w.p / w.rho));
  }
  return courant_ * dx_ / smax;
}

void Euler1d::advance_to(double t_s) {
  while (t_ < t_s) {
    double dt = stable_dt();
    if (!(dt > 0.0 && std::isfinite(dt)))
      throw std::runtime_error("euler1d: no stable step at t = " + std::to_string(t_) +
                               " s (a cell lost its positivity)");
    const bool last = t_ + dt >= t_s;
    if (last) dt = t_s - t_;
    step(dt);
    t_ = last ? t_s : t_ + dt;
    ++steps_;
  }
}

void Euler1d::step(double dt) {
  // Cells with one mirrored ghost on each side (reflecting walls: u changes sign).
  const int m = n_ + 2;
  std::vector<Prim>& w = w_;
  std::vector<Prim>& lo = lo_;
  std::vector<Prim>& hi = hi_;
  std::vector<Cons>& f = f_;
  for (int i = 0; i < n_; ++i) w[i + 1] = to_prim({q_[3 * i], q_[3 * i + 1], q_[3 * i + 2]}, g_);
  w[0] = {w[1][0], -w[1][1], w[1][2]};
  w[m - 1] = {w[m - 2][0], -w[m - 2][1], w[m - 2][2]};
  // Face values of each cell, evolved by half a step (Toro Eq. 14.27).
  const double half = 0.5 * dt / dx_;
  for (int i = 0; i < m; ++i) {
    Prim d{};
    if (i > 0 && i < m - 1)
      for (int k = 0; k < 3; ++k) d[k] = van_leer(w[i][k] - w[i - 1][k], w[i + 1][k] - w[i][k]);
    Prim a, b;
    for (int k = 0; k < 3; ++k) {
      a[k] = w[i][k] - 0.5 * d[k];
      b[k] = w[i][k] + 0.5 * d[k];
    }
    if (a[0] > 0.0 && b[0] > 0.0 && a[2] > 0.0 && b[2] > 0.0) {
      const Cons fa = flux(a, g_), fb = flux(b, g_);
      Cons qa = to_cons(a, g_), qb = to_cons(b, g_);
      for (int k = 0; k < 3; ++k) {
        qa[k] += half * (fa[k] - fb[k]);
        qb[k] += half * (fa[k] - fb[k]);
      }
      a = to_prim(qa, g_);
      b = to_prim(qb, g_);
    }
    if (!(a[0] > 0.0 && b[0] > 0.0 && a[2] > 0.0 && b[2] > 0.0)) a = b = w[i];  // first order
    lo[i] = a;
    hi[i] = b;
  }
  // The walls' ghost faces mirror the wall cells' own face values, so that the two states at a
  // wall are exact mirror images and its mass and energy fluxes vanish.
  hi[0] = {lo[1][0], -lo[1][1], lo[1][2]};
  lo[m - 1] = {hi[m - 2][0], -hi[m - 2][1], hi[m - 2][2]};
  // Fluxes through the n + 1 faces between the cells (and ghosts), then the update.
  for (int j = 0; j <= n_; ++j) f[j] = hllc(hi[j], lo[j + 1], g_);
  const double r = dt / dx_;
  for (int i = 0; i < n_; ++i)
    for (int k = 0; k < 3; ++k) q_[3 * i + k] += r * (f[i][k] - f[i + 1][k]);
}

}  // namespace rb::sph::exact
