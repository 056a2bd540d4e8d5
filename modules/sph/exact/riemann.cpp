#include "modules/sph/exact/riemann.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace rb::sph::exact {

RiemannSolution::RiemannSolution(Primitive left, Primitive right, double gamma)
    : l_(left), r_(right), g_(gamma) {
  if (!(gamma > 1.0)) throw std::invalid_argument("riemann: gamma must be > 1");
  if (l_.rho < 0 || r_.rho < 0 || l_.p < 0 || r_.p < 0)
    throw std::invalid_argument("riemann: density and pressure must be >= 0");
  cl_ = l_.rho > 0 ? std::sqrt(g_ * l_.p / l_.rho) : 0.0;
  cr_ = r_.rho > 0 ? std::sqrt(g_ * r_.p / r_.rho) : 0.0;
  const bool lvac = l_.rho == 0.0, rvac = r_.rho == 0.0;
  if (lvac && rvac) throw std::invalid_argument("riemann: both states are vacuum");
  if (lvac || rvac) {
    vacuum_ = false;  // one-sided: a single rarefaction into vacuum, no star region
    return;
  }
  // Pressure positivity condition (Toro Eq. 4.40): otherwise vacuum is generated.
  if (2.0 * (cl_ + cr_) / (g_ - 1.0) <= r_.u - l_.u) {
    vacuum_ = true;
    return;
  }
  // Initial guess: two-rarefaction approximation (Toro Eq. 4.46), robust for all cases here.
  const double z = (g_ - 1.0) / (2.0 * g_);
  double p = std::pow((cl_ + cr_ - 0.5 * (g_ - 1.0) * (r_.u - l_.u)) /
                          (cl_ / std::pow(l_.p, z) + cr_ / std::pow(r_.p, z)),
                      1.0 / z);
  p = std::max(p, 1e-14 * std::max(l_.p, r_.p));
  for (int it = 0; it < 200; ++it) {
    double dl, dr;
    const double f = pressure_function(p, l_, cl_, dl) + pressure_function(p, r_, cr_, dr) +
                     (r_.u - l_.u);
    double pn = p - f / (dl + dr);
    if (pn <= 0.0) pn = 0.1 * p;
    const double change = 2.0 * std::abs(pn - p) / (pn + p);
    p = pn;
    if (change < 1e-14) break;
  }
  p_star_ = p;
  double dl, dr;
  u_star_ = 0.5 * (l_.u + r_.u) +
            0.5 * (pressure_function(p, r_, cr_, dr) - pressure_function(p, l_, cl_, dl));
}

// f_K(p) and its derivative (Toro Eqs. 4.6-4.7, 4.37).
double RiemannSolution::pressure_function(double p, const Primitive& k, double c,
                                          double& dfdp) const {
  if (p > k.p) {
    const double a = 2.0 / ((g_ + 1.0) * k.rho), b = (g_ - 1.0) / (g_ + 1.0) * k.p;
    const double s = std::sqrt(a / (p + b));
    dfdp = s * (1.0 - 0.5 * (p - k.p) / (b + p));
    return (p - k.p) * s;
  }
  const double pr = p / k.p;
  dfdp = std::pow(pr, -(g_ + 1.0) / (2.0 * g_)) / (k.rho * c);
  return 2.0 * c / (g_ - 1.0) * (std::pow(pr, (g_ - 1.0) / (2.0 * g_)) - 1.0);
}

double RiemannSolution::left_front_speed() const {
  if (l_.rho == 0.0) return r_.u - 2.0 * cr_ / (g_ - 1.0);
  if (!vacuum_ && r_.rho > 0.0 && p_star_ > l_.p)
    return l_.u - cl_ * std::sqrt((g_ + 1.0) / (2.0 * g_) * p_star_ / l_.p + (g_ - 1.0) / (2.0 * g_));
  return l_.u - cl_;
}

double RiemannSolution::right_front_speed() const {
  if (r_.rho == 0.0) return l_.u + 2.0 * cl_ / (g_ - 1.0);
  if (!vacuum_ && l_.rho > 0.0 && p_star_ > r_.p)
    return r_.u + cr_ * std::sqrt((g_ + 1.0) / (2.0 * g_) * p_star_ / r_.p + (g_ - 1.0) / (2.0 * g_));
  return r_.u + cr_;
}

// Left (or, mirrored, right) side of the wave pattern for a star state (Toro Sec. 4.5), or a
// rarefaction into vacuum (Sec. 4.6) when there is no star region on that side.
Primitive RiemannSolution::sample_side(double s, bool left) const {
  const Primitive k = left ? l_ : r_;
  const double c = left ? cl_ : cr_;
  const double sg = left ? 1.0 : -1.0;  // mirror: right side seen as a left side of -s
  const double ss = sg * s, uk = sg * k.u;
  const double gm = g_ - 1.0, gp = g_ + 1.0;
  const bool star = !vacuum_ && l_.rho > 0.0 && r_.rho > 0.0;
  // Rarefaction fan sampler shared by the star and vacuum cases.
  auto fan = [&](double) {
    const double cf = 2.0 / gp * (c + 0.5 * gm * (uk - ss));
    Primitive w;
    w.rho = k.rho * std::pow(cf / c, 2.0 / gm);
    w.u = sg * (2.0 / gp * (c + 0.5 * gm * uk + ss));
    w.p = k.p * std::pow(cf / c, 2.0 * g_ / gm);
    return w;
  };
  if (!star) {
    // Rarefaction into vacuum: head at uk - c, tail (vacuum front) at uk + 2c/(gamma-1).
    if (ss <= uk - c) return k;
    if (ss >= uk + 2.0 * c / gm) return {0.0, 0.0, 0.0};
    return fan(ss);
  }
  const double ps = p_star_, us = sg * u_star_;
  if (ps > k.p) {
    const double sh = uk - c * std::sqrt(gp / (2.0 * g_) * ps / k.p + gm / (2.0 * g_));
    if (ss <= sh) return k;
    const double pr = ps / k.p;
    return {k.rho * (pr + gm / gp) / (gm / gp * pr + 1.0), sg * us, ps};
  }
  const double head = uk - c;
  const double cstar = c * std::pow(ps / k.p, gm / (2.0 * g_));
  const double tail = us - cstar;
  if (ss <= head) return k;
  if (ss >= tail) return {k.rho * std::pow(ps / k.p, 1.0 / g_), sg * us, ps};
  return fan(ss);
}

Primitive RiemannSolution::sample(double s) const {
  if (l_.rho == 0.0) return sample_side(s, false);
  if (r_.rho == 0.0) return sample_side(s, true);
  if (vacuum_) {
    // Two rarefactions into the generated vacuum (Toro Sec. 4.6.3).
    const double sl = l_.u + 2.0 * cl_ / (g_ - 1.0), sr = r_.u - 2.0 * cr_ / (g_ - 1.0);
    if (s <= sl) return sample_side(s, true);
    if (s >= sr) return sample_side(s, false);
    return {0.0, 0.0, 0.0};
  }
  return s <= u_star_ ? sample_side(s, true) : sample_side(s, false);
}

}  // namespace rb::sph::exact
