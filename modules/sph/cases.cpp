#include "modules/sph/cases.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>

#include "modules/sph/initial_conditions.hpp"

namespace rb::sph::cases {

Problem shock_tube(const TubeSpec& t, const SchemeParams& params) {
  Problem pb;
  pb.params = params;
  pb.eos = {IdealGas{t.gamma}};
  const bool vacuum = t.right.rho == 0.0;
  if (!(t.left.rho > 0.0)) throw std::invalid_argument("shock_tube: left state must not be vacuum");
  const double sl = std::sqrt(t.left.rho), sr = vacuum ? 0.0 : std::sqrt(t.right.rho);
  int nl, nr;
  if (vacuum) {
    nl = t.n_along;
    nr = 0;
  } else {
    nl = static_cast<int>(std::lround(t.n_along * sl / (sl + sr)));
    nr = t.n_along - nl;
  }
  const double dxl = (t.x0 - t.x_lo) / nl;
  const double dxr = vacuum ? 0.0 : (t.x_hi - t.x0) / nr;
  // Strip width: rows_low rows on the lower-density side.
  const bool left_low = !vacuum && t.left.rho < t.right.rho;
  const double width = t.rows_low * (vacuum ? dxl : (left_low ? dxl : dxr));
  const int rows_l = vacuum || left_low ? t.rows_low : static_cast<int>(std::lround(width / dxl));
  const int rows_r = vacuum ? 0 : (left_low ? static_cast<int>(std::lround(width / dxr)) : t.rows_low);
  const double y0 = -0.5 * width, y1 = 0.5 * width;
  const double g1 = t.gamma - 1.0;
  {
    const ic::Points pts = ic::square_lattice(t.x_lo, t.x0, y0, y1, nl, rows_l);
    double m, h;
    ic::lattice_consistent_mass(params.kernel, dxl, width / rows_l, false, t.left.rho, params.eta,
                                m, h);
    const double u = t.left.p / (g1 * t.left.rho);
    const std::size_t first = pb.store.count;
    ic::add_particles(pb.store, pts, m, h, [u](double, double) { return u; });
    for (std::size_t i = first; i < pb.store.count; ++i) pb.store.vx[i] = t.left.u;
  }
  if (!vacuum) {
    const ic::Points pts = ic::square_lattice(t.x0, t.x_hi, y0, y1, nr, rows_r);
    double m, h;
    ic::lattice_consistent_mass(params.kernel, dxr, width / rows_r, false, t.right.rho,
                                params.eta, m, h);
    const double u = t.right.p / (g1 * t.right.rho);
    const std::size_t first = pb.store.count;
    ic::add_particles(pb.store, pts, m, h, [u](double, double) { return u; });
    for (std::size_t i = first; i < pb.store.count; ++i) pb.store.vx[i] = t.right.u;
  }
  pb.bounds.x = {BoundaryKind::walls, t.x_lo, vacuum ? t.x_hi_vacuum : t.x_hi};
  pb.bounds.y = {BoundaryKind::periodic, y0, y1};
  return pb;
}

Problem sedov(const SedovSpec& s, const SchemeParams& params) {
  Problem pb;
  pb.params = params;
  pb.eos = {IdealGas{s.gamma}};
  const double a = s.half_width_m;
  ic::Points pts;
  bool hex = false;
  double dx, dy;
  if (s.layout == Layout::square) {
    pts = ic::square_lattice(-a, a, -a, a, s.n_side, s.n_side);
    dx = dy = 2 * a / s.n_side;
  } else if (s.layout == Layout::hex) {
    hex = true;
    dx = 2 * a / s.n_side;
    int rows = static_cast<int>(std::lround(2 * a / (dx * std::sqrt(3.0) / 2.0)));
    rows += rows % 2;
    dy = 2 * a / rows;
    pts = ic::hex_lattice(-a, a, -a, a, s.n_side, rows);
  } else {
    pts = ic::relaxed_box(-a, a, -a, a, s.n_side * s.n_side, 12345u);
    dx = dy = 2 * a / s.n_side;
  }
  double m, h;
  if (s.layout == Layout::glass) {
    m = s.rho0 * pts.area_per_point_m2;
    h = params.eta * std::sqrt(m / s.rho0);
  } else {
    ic::lattice_consistent_mass(params.kernel, dx, dy, hex, s.rho0, params.eta, m, h);
  }
  const double u_bg = s.p_background / ((s.gamma - 1.0) * s.rho0);
  ic::add_particles(pb.store, pts, m, h, [u_bg](double, double) { return u_bg; });
  double wsum = 0.0;
  std::vector<double> w(pb.store.count, 0.0);
  for (std::size_t i = 0; i < pb.store.count; ++i) {
    const double r = std::hypot(pb.store.x[i], pb.store.y[i]);
    w[i] = params.kernel == KernelKind::cubic_spline ? kernel_w<CubicSpline>(r, h)
                                                      : kernel_w<WendlandC2>(r, h);
    wsum += m * w[i];
  }
  for (std::size_t i = 0; i < pb.store.count; ++i) pb.store.u[i] += s.energy_j * w[i] / wsum;
  pb.bounds.x = {BoundaryKind::periodic, -a, a};
  pb.bounds.y = {BoundaryKind::periodic, -a, a};
  return pb;
}

Problem charge_in_vacuum(const ChargeSpec& c, const SchemeParams& params) {
  Problem pb;
  pb.params = params;
  pb.eos = {IdealGas{c.gamma}};
  const ic::Points pts = c.layout == Layout::glass
                             ? ic::relaxed_disc(0.0, 0.0, c.radius_m, c.n, 777u)
                             : ic::disc_rings(0.0, 0.0, c.radius_m, c.n);
  const double m = c.rho * std::numbers::pi * c.radius_m * c.radius_m / c.n;
  const double h = params.eta * std::sqrt(m / c.rho);
  const double u = c.u_j_per_kg;
  ic::add_particles(pb.store, pts, m, h, [u](double, double) { return u; });
  pb.params.h_max_m = c.h_max_factor * h;
  return pb;
}

}  // namespace rb::sph::cases
