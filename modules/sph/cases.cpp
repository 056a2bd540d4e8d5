#include "modules/sph/cases.hpp"

#include <chrono>
#include <cmath>
#include <complex>
#include <limits>
#include <numbers>
#include <stdexcept>

#include "modules/sph/diagnostics.hpp"
#include "modules/sph/exact/gresho.hpp"
#include "modules/sph/initial_conditions.hpp"

namespace rb::sph::cases {

namespace {

/// The particles of a uniform gas of density rho0 filling the periodic box [-a, a]^2 with
/// n_side particles per side (hex: n_side per row and the nearest even row count), and their
/// mass and h: lattice-consistent for the lattices, the mean area per point for a glass.
struct BoxSet {
  ic::Points pts;
  double mass = 0.0, h = 0.0;
};
BoxSet box_set(double a, int n_side, Layout layout, const SchemeParams& params, double rho0,
               std::uint64_t glass_seed) {
  BoxSet b;
  bool hex = false;
  double dx, dy;
  if (layout == Layout::square) {
    b.pts = ic::square_lattice(-a, a, -a, a, n_side, n_side);
    dx = dy = 2 * a / n_side;
  } else if (layout == Layout::hex) {
    hex = true;
    dx = 2 * a / n_side;
    int rows = static_cast<int>(std::lround(2 * a / (dx * std::sqrt(3.0) / 2.0)));
    rows += rows % 2;
    dy = 2 * a / rows;
    b.pts = ic::hex_lattice(-a, a, -a, a, n_side, rows);
  } else {
    b.pts = ic::relaxed_box(-a, a, -a, a, n_side * n_side, glass_seed);
    dx = dy = 2 * a / n_side;
  }
  if (layout == Layout::glass) {
    b.mass = rho0 * b.pts.area_per_point_m2;
    b.h = params.eta * std::sqrt(b.mass / rho0);
  } else {
    ic::lattice_consistent_mass(params.kernel, dx, dy, hex, rho0, params.eta, b.mass, b.h);
  }
  return b;
}

}  // namespace

std::unique_ptr<GasDynamics> make_solver(Problem& pb) {
  auto g = std::make_unique<GasDynamics>(pb.store, pb.eos, pb.params, pb.bounds);
  g->initialise();
  if (pb.initial_pressure) {
    GasStore& s = pb.store;
    for (std::size_t i = 0; i < s.count; ++i)
      s.u[i] = internal_energy(pb.eos[s.material[i]], s.rho[i], pb.initial_pressure(s.x[i], s.y[i]));
    g->initialise();
  }
  return g;
}

RunResult run_to(GasDynamics& g, double t_end, std::int64_t max_steps) {
  RunResult r;
  const auto t0 = std::chrono::steady_clock::now();
  while (g.time_s() < t_end && r.steps < max_steps) {
    const double left = t_end - g.time_s();
    double dt = g.critical_dt_s();
    // Land on t_end without a sliver of a last step.
    if (dt >= left) dt = left;
    else if (dt > 0.5 * left) dt = 0.5 * left;
    g.step(dt);
    ++r.steps;
    if (auto e = g.check_health()) {
      r.error = *e;
      break;
    }
  }
  r.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return r;
}

Problem shock_tube(const TubeSpec& t, const SchemeParams& params) {
  Problem pb;
  pb.params = params;
  pb.eos = {IdealGas{t.gamma}};
  const bool vacuum = t.right.rho == 0.0;
  if (!(t.left.rho > 0.0)) throw std::invalid_argument("shock_tube: left state must not be vacuum");
  if (t.rows_low < 2 || t.rows_low % 2) throw std::invalid_argument("shock_tube: rows_low must be even");
  const double sl = std::sqrt(t.left.rho), sr = vacuum ? 0.0 : std::sqrt(t.right.rho);
  // Spacings along x from the count in the unit tube.
  const int nl_unit = vacuum ? t.n_along / 2
                             : static_cast<int>(std::lround(t.n_along * sl / (sl + sr)));
  const int nr_unit = vacuum ? 0 : t.n_along - nl_unit;
  const double dxl = 0.5 / nl_unit, dxr = vacuum ? 0.0 : 0.5 / nr_unit;
  const int nl = static_cast<int>(std::lround((t.x0 - t.x_lo) / dxl));
  const int nr = vacuum ? 0 : static_cast<int>(std::lround((t.x_hi - t.x0) / dxr));
  const double hex = std::sqrt(3.0) / 2.0;
  const bool left_low = !vacuum && t.left.rho < t.right.rho;
  const double width = t.rows_low * hex * (vacuum || left_low ? dxl : dxr);
  auto even_rows = [&](double dx) {
    const int r = static_cast<int>(std::lround(width / (hex * dx)));
    return std::max(2, r + (r % 2));
  };
  const int rows_l = vacuum || left_low ? t.rows_low : even_rows(dxl);
  const int rows_r = vacuum ? 0 : (left_low ? even_rows(dxr) : t.rows_low);
  const double y0 = -0.5 * width, y1 = 0.5 * width;
  const double g1 = t.gamma - 1.0;
  auto fill = [&](double xa, double xb, int nx, int ny, const exact::Primitive& st) {
    const ic::Points pts = ic::hex_lattice(xa, xb, y0, y1, nx, ny);
    double m, h;
    ic::lattice_consistent_mass(params.kernel, (xb - xa) / nx, width / ny, true, st.rho,
                                params.eta, m, h);
    const double u = st.p / (g1 * st.rho);
    const std::size_t first = pb.store.count;
    ic::add_particles(pb.store, pts, m, h, [u](double, double) { return u; });
    for (std::size_t i = first; i < pb.store.count; ++i) pb.store.vx[i] = st.u;
  };
  fill(t.x0 - nl * dxl, t.x0, nl, rows_l, t.left);
  if (!vacuum) fill(t.x0, t.x0 + nr * dxr, nr, rows_r, t.right);
  pb.bounds.x = {BoundaryKind::walls, t.x0 - nl * dxl, vacuum ? t.x_hi_vacuum : t.x0 + nr * dxr};
  if (t.pressure_step_spacings > 0.0 && !vacuum) {
    const double w = t.pressure_step_spacings * dxl, pl = t.left.p, pr = t.right.p, x0 = t.x0;
    pb.initial_pressure = [=](double x, double) {
      return pr + (pl - pr) / (1.0 + std::exp((x - x0) / w));
    };
  }
  pb.bounds.y = {BoundaryKind::periodic, y0, y1};
  return pb;
}

Problem blast_waves(const BlastWavesSpec& b, const SchemeParams& params) {
  if (!(b.x_lo < b.x_left && b.x_left < b.x_right && b.x_right < b.x_hi))
    throw std::invalid_argument("blast_waves: need x_lo < x_left < x_right < x_hi");
  if (!(b.rho > 0.0 && b.p_left > 0.0 && b.p_mid > 0.0 && b.p_right > 0.0))
    throw std::invalid_argument("blast_waves: density and pressures must be > 0");
  if (b.n_along < 2 || b.n_along % 2)
    throw std::invalid_argument("blast_waves: n_along must be even and >= 2");
  // The shock tube's lattice with one state on both sides of a diaphragm midway between the
  // walls: one lattice of spacing 1 / n_along, then the three bands of pressure.
  TubeSpec t;
  t.left = t.right = {b.rho, 0.0, b.p_mid};
  t.gamma = b.gamma;
  t.n_along = b.n_along;
  t.rows_low = b.rows;
  t.x_lo = b.x_lo;
  t.x_hi = b.x_hi;
  t.x0 = 0.5 * (b.x_lo + b.x_hi);
  t.pressure_step_spacings = 0.0;
  Problem pb = shock_tube(t, params);
  GasStore& s = pb.store;
  for (std::size_t i = 0; i < s.count; ++i) s.u[i] = b.pressure(s.x[i]) / ((b.gamma - 1.0) * b.rho);
  pb.initial_pressure = [b](double x, double) { return b.pressure(x); };
  return pb;
}

exact::Euler1d blast_waves_reference(const BlastWavesSpec& b, int cells) {
  return exact::Euler1d(cells, b.x_lo, b.x_hi, b.gamma, [&](double x) {
    return exact::Primitive{b.rho, 0.0, b.pressure(x)};
  });
}

BlastWavesErrors blast_waves_errors(const GasStore& s, const BlastWavesSpec& b,
                                    const exact::Euler1d& ref) {
  return {diag::profile_errors(
              s, [&](double x) { return ref.sample(x); }, b.x_lo, b.x_hi, 2.0 / b.n_along),
          ref.density_peak()};
}

Problem sedov(const SedovSpec& s, const SchemeParams& params) {
  Problem pb;
  pb.params = params;
  pb.eos = {IdealGas{s.gamma}};
  const double a = s.half_width_m;
  const BoxSet box = box_set(a, s.n_side, s.layout, params, s.rho0, 12345u);
  const ic::Points& pts = box.pts;
  const double m = box.mass, h = box.h;
  const double u_bg = s.p_background / ((s.gamma - 1.0) * s.rho0);
  ic::add_particles(pb.store, pts, m, h, [u_bg](double, double) { return u_bg; });
  double wsum = 0.0;
  std::vector<double> w(pb.store.count, 0.0);
  for (std::size_t i = 0; i < pb.store.count; ++i) {
    const double r = std::hypot(pb.store.x[i], pb.store.y[i]), hd = s.deposit_h_factor * h;
    w[i] = params.kernel == KernelKind::cubic_spline ? kernel_w<CubicSpline>(r, hd)
                                                      : kernel_w<WendlandC2>(r, hd);
    wsum += m * w[i];
  }
  for (std::size_t i = 0; i < pb.store.count; ++i) pb.store.u[i] += s.energy_j * w[i] / wsum;
  pb.initial_r2_m2.resize(pb.store.count);
  for (std::size_t i = 0; i < pb.store.count; ++i)
    pb.initial_r2_m2[pb.store.id[i]] = pb.store.x[i] * pb.store.x[i] + pb.store.y[i] * pb.store.y[i];
  pb.bounds.x = {BoundaryKind::periodic, -a, a};
  pb.bounds.y = {BoundaryKind::periodic, -a, a};
  return pb;
}

Problem gresho(const GreshoSpec& g, const SchemeParams& params) {
  Problem pb;
  pb.params = params;
  pb.eos = {IdealGas{g.gamma}};
  constexpr double a = 0.5, rho0 = 1.0;
  const BoxSet box = box_set(a, g.n_side, g.layout, params, rho0, 4242u);
  const double gm1 = g.gamma - 1.0;
  ic::add_particles(pb.store, box.pts, box.mass, box.h, [gm1](double x, double y) {
    return exact::gresho_pressure(std::hypot(x, y)) / (gm1 * rho0);
  });
  GasStore& s = pb.store;
  for (std::size_t i = 0; i < s.count; ++i) {
    const double r = std::hypot(s.x[i], s.y[i]);
    if (r == 0.0) continue;
    const double v = exact::gresho_v_phi(r);
    s.vx[i] = -v * s.y[i] / r;
    s.vy[i] = v * s.x[i] / r;
  }
  pb.initial_pressure = [](double x, double y) { return exact::gresho_pressure(std::hypot(x, y)); };
  pb.bounds.x = {BoundaryKind::periodic, -a, a};
  pb.bounds.y = {BoundaryKind::periodic, -a, a};
  return pb;
}

exact::PressureSquare square_exact(const SquareSpec& q) {
  exact::PressureSquare ex;
  ex.rho_in = q.rho_in;
  ex.rho_out = q.rho_out;
  ex.p0 = q.p0;
  ex.vx = q.vx;
  ex.vy = q.vy;
  ex.gamma = q.gamma;
  return ex;
}

Problem pressure_square(const SquareSpec& q, const SchemeParams& params) {
  if (!(q.rho_in > 0.0 && q.rho_out > 0.0 && q.p0 > 0.0))
    throw std::invalid_argument("pressure_square: densities and pressure must be positive");
  Problem pb;
  pb.params = params;
  pb.eos = {IdealGas{q.gamma}};
  const exact::PressureSquare ex = square_exact(q);
  const double a = ex.box_half_m, s = ex.half_side_m;
  // The lattices are cut a hair inside the edge, so that rows lying on it (to rounding) go to
  // the outer gas on every side alike.
  const double edge = s * (1.0 - 1e-9);
  const int n_in = static_cast<int>(std::lround(q.n_side * std::sqrt(q.rho_in / q.rho_out)));
  const double gm1 = q.gamma - 1.0;
  auto add = [&](int n_side, double rho, bool inner, std::uint64_t seed) {
    const BoxSet box = box_set(a, n_side, q.layout, params, rho, seed);
    ic::Points cut;
    for (std::size_t k = 0; k < box.pts.x.size(); ++k) {
      const double d = std::max(std::abs(box.pts.x[k]), std::abs(box.pts.y[k]));
      if ((d < edge) == inner) {
        cut.x.push_back(box.pts.x[k]);
        cut.y.push_back(box.pts.y[k]);
      }
    }
    const double u = q.p0 / (gm1 * rho);
    ic::add_particles(pb.store, cut, box.mass, box.h, [u](double, double) { return u; });
  };
  add(n_in, q.rho_in, true, 9191u);
  pb.dense_count = pb.store.count;
  add(q.n_side, q.rho_out, false, 9292u);
  GasStore& st = pb.store;
  std::fill(st.vx.begin(), st.vx.end(), q.vx);
  std::fill(st.vy.begin(), st.vy.end(), q.vy);
  pb.bounds.x = {BoundaryKind::periodic, -a, a};
  pb.bounds.y = {BoundaryKind::periodic, -a, a};
  return pb;
}

exact::ShearLayer shear_layer(const ShearSpec& q) {
  exact::ShearLayer L;
  L.rho1 = q.rho_out;
  L.rho2 = q.rho_in;
  L.u1 = q.u_out;
  L.u2 = q.u_in;
  L.width_m = q.width_m;
  return L;
}

Problem kelvin_helmholtz(const ShearSpec& q, const SchemeParams& params) {
  if (!(q.rho_in > 0.0 && q.rho_out > 0.0 && q.p0 > 0.0 && q.width_m > 0.0 && q.modes >= 1))
    throw std::invalid_argument(
        "kelvin_helmholtz: densities, pressure and width must be positive, modes >= 1");
  Problem pb;
  pb.params = params;
  pb.eos = {IdealGas{q.gamma}};
  constexpr double a = 0.5, y_layer = 0.25;
  const BoxSet box = box_set(a, q.n_side, Layout::hex, params, 1.0, 0u);
  const exact::ShearLayer L = shear_layer(q);
  const double k = q.wavenumber();
  const exact::ShearMode mode = exact::shear_layer_mode(L, k);
  pb.shear_growth_per_s = mode.growth_rate_per_s();
  const double amp = q.amplitude * std::abs(q.u_in - q.u_out) / k;
  GasStore& s = pb.store;
  for (std::size_t j = 0; j < box.pts.x.size(); ++j) {
    const double x = box.pts.x[j], y = box.pts.y[j];
    const double S =
        0.5 * (std::tanh((y + y_layer) / q.width_m) - std::tanh((y - y_layer) / q.width_m));
    const double rho = q.rho_out + (q.rho_in - q.rho_out) * S;
    const std::size_t i = add_particle(s, x, y, 0.0, 0.0, box.mass * rho, box.h, 0.0);
    // The lower layer's mode psi = Re[A phi(y + 1/4) e^{ikx}] and the upper one's, its mirror
    // psi(x, y) = -Re[A phi(1/4 - y) e^{ikx}]: u' = d psi / dy = A Re[phi' e^{ikx}] from both,
    // v' = -d psi / dx = k A Im[phi e^{ikx}] (lower) - k A Im[phi e^{ikx}] (upper). Written out
    // in real arithmetic: GCC vectorises complex products into fused multiply-adds where FMA is
    // available (modules/sph/CMakeLists.txt), which would change the bits between builds.
    const double cx = std::cos(k * x), sx = std::sin(k * x);
    std::complex<double> pl, dpl, pu, dpu;
    mode.at(y + y_layer, pl, dpl);
    mode.at(y_layer - y, pu, dpu);
    const double du_l = cx * dpl.real() - sx * dpl.imag(), du_u = cx * dpu.real() - sx * dpu.imag();
    const double dv_l = cx * pl.imag() + sx * pl.real(), dv_u = cx * pu.imag() + sx * pu.real();
    s.vx[i] = q.u_out + (q.u_in - q.u_out) * S + amp * (du_l + du_u);
    s.vy[i] = k * amp * (dv_l - dv_u);
  }
  const double p0 = q.p0;
  pb.initial_pressure = [p0](double, double) { return p0; };
  pb.bounds.x = {BoundaryKind::periodic, -a, a};
  pb.bounds.y = {BoundaryKind::periodic, -a, a};
  return pb;
}

ShearGrowth run_shear_growth(GasDynamics& g, const Problem& pb, const ShearSpec& spec) {
  const double k = spec.wavenumber();
  ShearGrowth r;
  r.linear_per_s = pb.shear_growth_per_s;
  std::vector<double> t{g.time_s()}, a{diag::shear_mode_amplitude(g.store(), k).mean};
  for (int j = 1; j <= 12 && r.run.error.empty(); ++j) {
    const RunResult leg = run_to(g, 0.05 * j);
    r.run.steps += leg.steps;
    r.run.wall_s += leg.wall_s;
    r.run.error = leg.error;
    t.push_back(g.time_s());
    a.push_back(diag::shear_mode_amplitude(g.store(), k).mean);
  }
  r.rate_per_s = r.run.error.empty() ? diag::growth_rate_fit(t, a, 0.1, 0.6)
                                     : std::numeric_limits<double>::quiet_NaN();
  const diag::ShearModeAmplitude end = diag::shear_mode_amplitude(g.store(), k);
  r.lower_end = end.lower;
  r.upper_end = end.upper;
  return r;
}

Problem noh(const NohSpec& n, const SchemeParams& params) {
  ChargeSpec c;
  c.n = n.n;
  c.radius_m = n.radius_m;
  c.rho = n.rho0;
  c.u_j_per_kg = n.p0 / ((n.gamma - 1.0) * n.rho0);
  c.gamma = n.gamma;
  c.layout = n.layout;
  Problem pb = charge_in_vacuum(c, params);
  // The charge caps h at a few times its start for its expansion into vacuum; this gas only
  // converges, so it keeps the caller's cap.
  pb.params.h_max_m = params.h_max_m;
  GasStore& s = pb.store;
  for (std::size_t i = 0; i < s.count; ++i) {
    const double r = std::hypot(s.x[i], s.y[i]);
    if (r == 0.0) continue;
    s.vx[i] = -n.v0 * s.x[i] / r;
    s.vy[i] = -n.v0 * s.y[i] / r;
  }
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

Problem two_charges_in_vacuum(const ChargeSpec& c, double gap_m, const SchemeParams& params) {
  if (!(gap_m >= 0.0)) throw std::invalid_argument("two_charges_in_vacuum: gap_m must be >= 0");
  Problem pb = charge_in_vacuum(c, params);
  GasStore& s = pb.store;
  const double shift = c.radius_m + 0.5 * gap_m;
  for (std::size_t i = 0; i < s.count; ++i) s.x[i] -= shift;
  const ic::Points pts = c.layout == Layout::glass
                             ? ic::relaxed_disc(shift, 0.0, c.radius_m, c.n, 777u)
                             : ic::disc_rings(shift, 0.0, c.radius_m, c.n);
  const double m = s.m[0], h = s.h[0], u = c.u_j_per_kg;
  ic::add_particles(s, pts, m, h, [u](double, double) { return u; });
  return pb;
}

}  // namespace rb::sph::cases
