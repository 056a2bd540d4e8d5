#include "modules/sph/sph_module.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <optional>
#include <sstream>
#include <stdexcept>

#include "engine/errors.hpp"
#include "modules/sph/diagnostics.hpp"
#include "modules/sph/exact/sedov.hpp"
#include "modules/sph/initial_conditions.hpp"

namespace rb::sph {
namespace {

exact::Primitive read_state(const CaseNode& n) {
  return {n.number("density_kg_per_m3", non_negative()), n.number_or("velocity_m_per_s", 0.0, any_number()),
          n.number("pressure_pa", non_negative())};
}

cases::Layout read_layout(const CaseNode& n, const std::vector<std::string>& allowed,
                          const std::string& fallback) {
  const std::string l = n.choice_or("layout", allowed, fallback);
  if (l == "square") return cases::Layout::square;
  if (l == "glass") return cases::Layout::glass;
  return cases::Layout::hex;  // "hex" and, for a disc, "rings"
}

SchemeParams read_scheme(const CaseNode& node) {
  SchemeParams p;
  const auto sc = node.object_opt("scheme");
  if (!sc) return p;
  p.kernel = sc->choice_or("kernel", {"cubic_spline", "wendland_c2"}, "cubic_spline") == "wendland_c2"
                 ? KernelKind::wendland_c2
                 : KernelKind::cubic_spline;
  p.gradient =
      sc->choice_or("gradient", {"iad", "kernel"}, "iad") == "kernel" ? GradientKind::kernel : GradientKind::iad;
  p.eta = sc->number_or("h_factor", p.kernel == KernelKind::wendland_c2 ? 1.5 : 1.2, between(0.8, 3.0));
  p.courant = sc->number_or("courant", p.courant, {0.0, 1.0, true, false});
  p.force_factor = sc->number_or("force_factor", p.force_factor, {0.0, 1.0, true, false});
  p.energy_factor = sc->number_or("energy_factor", p.energy_factor, {0.0, 1.0, true, true});
  p.h_max_m = sc->number_or("h_max_m", p.h_max_m, positive());
  p.skin = sc->number_or("skin", p.skin, {0.0, 2.0, true, false});
  if (auto v = sc->object_opt("viscosity")) {
    p.viscosity_switch = v->boolean_or("switch", p.viscosity_switch);
    p.alpha_max = v->number_or("alpha_max", p.alpha_max, between(0.0, 10.0));
    p.alpha_min = v->number_or("alpha_min", p.alpha_min, between(0.0, 10.0));
    if (p.alpha_min > p.alpha_max) v->fail("alpha_min", "must not exceed alpha_max");
    p.beta = v->number_or("beta", p.beta, between(0.0, 10.0));
    p.alpha_decay = v->number_or("decay", p.alpha_decay, {0.0, 10.0, true, false});
  }
  p.alpha_u = sc->number_or("conductivity", p.alpha_u, between(0.0, 10.0));
  if (sc->choice_or("dissipation", {"viscosity", "riemann"}, "viscosity") == "riemann") {
    p.dissipation = Dissipation::riemann;
    // The viscosity and the conductivity are not used: a value given for them would be lost.
    for (const char* key : {"viscosity", "conductivity"})
      if (sc->has(key))
        sc->fail(key,
                 "has no effect with \"dissipation\": \"riemann\" (the Riemann pair "
                 "pressure replaces the artificial viscosity and conductivity); remove it");
    p.riemann_cooling_cap =
        sc->number_or("riemann_cooling_cap", p.riemann_cooling_cap, {0.0, 1.0, true, false});
  } else if (sc->has("riemann_cooling_cap")) {
    sc->fail("riemann_cooling_cap", "applies only with \"dissipation\": \"riemann\"");
  }
  return p;
}

/// A piecewise-linear profile of the set-up's state along x, y or the distance r from the
/// set-up's centre, held at its end values beyond the first and last point. Each quantity it
/// gives replaces the set-up's uniform value: density through the particle masses (the lattice
/// is kept, so m_i = rho(s_i) times the area per particle), pressure through the specific
/// energy (u_i from the SPH density and P(s_i)), velocity along the profile's direction (x, y,
/// or radial).
struct Profile {
  enum class Along { x, y, r } along = Along::x;
  double cx = 0.0, cy = 0.0;  ///< centre for Along::r
  std::vector<double> at, rho, p, v;

  double coord(double x, double y) const {
    return along == Along::x ? x : along == Along::y ? y : std::hypot(x - cx, y - cy);
  }
  double value(const std::vector<double>& f, double q) const {
    if (q <= at.front()) return f.front();
    if (q >= at.back()) return f.back();
    const auto k = static_cast<std::size_t>(std::upper_bound(at.begin(), at.end(), q) - at.begin());
    const double w = (q - at[k - 1]) / (at[k] - at[k - 1]);
    return f[k - 1] + w * (f[k] - f[k - 1]);
  }
};

std::optional<Profile> read_profile(const CaseNode& su) {
  const auto n = su.object_opt("profile");
  if (!n) return std::nullopt;
  Profile pr;
  const std::string a = n->choice("along", {"x", "y", "r"});
  pr.along = a == "x" ? Profile::Along::x : a == "y" ? Profile::Along::y : Profile::Along::r;
  pr.at = n->numbers("at_m", 0, pr.along == Profile::Along::r ? non_negative() : any_number());
  if (pr.at.size() < 2) n->fail("at_m", "needs at least two points");
  for (std::size_t k = 1; k < pr.at.size(); ++k)
    if (!(pr.at[k] > pr.at[k - 1])) {
      std::ostringstream m;
      m << "must increase strictly: element " << k << " (" << pr.at[k]
        << ") does not exceed element " << k - 1 << " (" << pr.at[k - 1] << ")";
      n->fail("at_m", m.str());
    }
  auto values = [&](const std::string& key, Range r) {
    if (!n->has(key)) return std::vector<double>{};
    const auto& raw = n->raw(key);
    if (raw.is_array() && raw.size() != pr.at.size())
      n->fail(key, "needs one value per point of at_m (" + std::to_string(pr.at.size()) +
                       "), got " + std::to_string(raw.size()));
    return n->numbers(key, pr.at.size(), r);
  };
  pr.rho = values("density_kg_per_m3", positive());
  pr.p = values("pressure_pa", positive());
  pr.v = values("velocity_m_per_s", any_number());
  if (pr.rho.empty() && pr.p.empty() && pr.v.empty())
    n->fail(
        "at_m",
        "the profile gives no quantity: add density_kg_per_m3, pressure_pa or velocity_m_per_s");
  return pr;
}

/// Applies a profile to a set-up of uniform density rho_set: masses scaled, velocity set along
/// the profile, and the initial pressure it gives, if any.
void apply_profile(const Profile& pr, double rho_set, cases::Problem& pb) {
  GasStore& s = pb.store;
  for (std::size_t i = 0; i < s.count; ++i) {
    const double q = pr.coord(s.x[i], s.y[i]);
    if (!pr.rho.empty()) s.m[i] *= pr.value(pr.rho, q) / rho_set;
    if (pr.v.empty()) continue;
    const double v = pr.value(pr.v, q);
    if (pr.along == Profile::Along::x) {
      s.vx[i] = v;
    } else if (pr.along == Profile::Along::y) {
      s.vy[i] = v;
    } else if (q > 0.0) {
      s.vx[i] = v * (s.x[i] - pr.cx) / q;
      s.vy[i] = v * (s.y[i] - pr.cy) / q;
    }
  }
  if (!pr.p.empty())
    pb.initial_pressure = [pr](double x, double y) { return pr.value(pr.p, pr.coord(x, y)); };
}

AxisBoundary read_axis(const CaseNode& b, const std::string& key) {
  AxisBoundary a;
  const auto n = b.object_opt(key);
  if (!n) return a;
  const std::string kind = n->choice("kind", {"open", "walls", "periodic"});
  a.kind = kind == "walls" ? BoundaryKind::walls : kind == "periodic" ? BoundaryKind::periodic : BoundaryKind::open;
  if (a.kind != BoundaryKind::open) {
    const auto r = n->numbers("range_m", 2, any_number());
    if (!(r[1] > r[0])) n->fail("range_m", "must be [lo, hi] with hi > lo");
    a.lo_m = r[0];
    a.hi_m = r[1];
  }
  return a;
}

}  // namespace

SphModule::SphModule(const CaseNode& node, Scene& scene) : scene_(scene) {
  // Materials by name (object keys come back sorted, so indices are stable).
  const CaseNode mats = node.object("materials");
  for (const auto& name : mats.keys()) {
    const CaseNode m = mats.object(name);
    m.choice("eos", {"ideal_gas"});
    material_names_.push_back(name);
    eos_.push_back(IdealGas{m.number("gamma", {1.0, 10.0, true, false})});
  }
  if (eos_.empty()) mats.fail("", "define at least one material, e.g. {\"gas\": {\"eos\": \"ideal_gas\", \"gamma\": 1.4}}");
  const SchemeParams params = read_scheme(node);

  const CaseNode su = node.object("setup");
  setup_kind_ =
      su.choice("kind", {"shock_tube", "blast_waves", "sedov", "gresho_vortex", "pressure_square",
                         "kelvin_helmholtz", "noh", "disc", "rectangle"});
  const std::string mat = su.choice_or("material", material_names_, material_names_.front());
  const auto mat_index = static_cast<std::uint32_t>(
      std::find(material_names_.begin(), material_names_.end(), mat) - material_names_.begin());
  const double gamma = std::get<IdealGas>(eos_[mat_index]).gamma;
  cases::Problem pb;
  if (setup_kind_ == "shock_tube") {
    tube_.left = read_state(su.object("left"));
    tube_.right = read_state(su.object("right"));
    if (!(tube_.left.rho > 0 && tube_.left.p > 0))
      su.fail("left", "the left state needs density and pressure > 0 (a vacuum goes on the right)");
    if (tube_.right.rho > 0 && !(tube_.right.p > 0)) su.fail("right", "pressure must be > 0 unless the state is vacuum (density 0)");
    tube_.gamma = gamma;
    tube_.n_along = static_cast<int>(su.integer("particles_along_tube", between(8, 1e6)));
    tube_.rows_low = static_cast<int>(su.integer_or("rows", 6, between(2, 1e4)));
    if (tube_.rows_low % 2) su.fail("rows", "must be even (hexagonal rows tile the periodic strip in pairs)");
    const auto xr = su.has("walls_m") ? su.numbers("walls_m", 2, any_number()) : std::vector<double>{-0.75, 0.75};
    tube_.x0 = su.number_or("diaphragm_m", 0.0, any_number());
    tube_.x_lo = xr[0];
    tube_.x_hi = xr[1];
    if (tube_.right.rho == 0.0) {
      // Vacuum on the right: the gas fills [x_lo, diaphragm]; the right wall is walls_m[1] if
      // given (at the diaphragm itself: the gas streams into the wall), else 3 m beyond.
      tube_.x_hi_vacuum = su.has("walls_m") ? tube_.x_hi : tube_.x0 + 3.0;
      if (!(tube_.x_lo < tube_.x0 && tube_.x0 <= tube_.x_hi_vacuum))
        su.fail("walls_m",
                "with vacuum on the right the diaphragm (the gas's edge) must lie "
                "between the walls or on the right wall");
    } else if (!(tube_.x_lo < tube_.x0 && tube_.x0 < tube_.x_hi)) {
      su.fail("walls_m", "the diaphragm must lie between the walls");
    }
    tube_.pressure_step_spacings = su.number_or("pressure_step_spacings", tube_.pressure_step_spacings, non_negative());
    pb = cases::shock_tube(tube_, params);
  } else if (setup_kind_ == "blast_waves") {
    blasts_.gamma = gamma;
    blasts_.rho = su.number("density_kg_per_m3", positive());
    const auto p = su.numbers("pressures_pa", 3, positive());
    blasts_.p_left = p[0];
    blasts_.p_mid = p[1];
    blasts_.p_right = p[2];
    const auto w = su.numbers("walls_m", 2, any_number());
    const auto x = su.numbers("interfaces_m", 2, any_number());
    if (!(w[1] > w[0])) su.fail("walls_m", "the second wall must lie to the right of the first");
    if (!(w[0] < x[0] && x[0] < x[1] && x[1] < w[1]))
      su.fail("interfaces_m", "needs two increasing positions strictly between the walls");
    blasts_.x_lo = w[0];
    blasts_.x_left = x[0];
    blasts_.x_right = x[1];
    blasts_.x_hi = w[1];
    blasts_.n_along = static_cast<int>(su.integer("particles_per_m", between(8, 1e6)));
    if (blasts_.n_along % 2)
      su.fail("particles_per_m", "must be even (the lattice is laid from the middle out)");
    blasts_.rows = static_cast<int>(su.integer_or("rows", 6, between(2, 1e4)));
    if (blasts_.rows % 2)
      su.fail("rows", "must be even (hexagonal rows tile the periodic strip in pairs)");
    const double half = 0.5 * (w[1] - w[0]) * blasts_.n_along;
    if (std::abs(half - std::round(half)) > 1e-9 * half)
      su.fail("particles_per_m",
              "must put a whole number of particles between each wall and the middle of the "
              "tube: half the tube's length times particles_per_m is " +
                  std::to_string(half) + "; choose particles_per_m so that it is whole");
    blasts_reference_cells_ =
        static_cast<int>(su.integer_or("reference_cells", 4000, between(100, 1e6)));
    pb = cases::blast_waves(blasts_, params);
  } else if (setup_kind_ == "sedov") {
    sedov_.gamma = gamma;
    sedov_.energy_j = su.number("energy_j_per_m", positive());
    sedov_.rho0 = su.number("density_kg_per_m3", positive());
    sedov_.p_background = su.number_or("background_pressure_pa", 1e-6 * sedov_.energy_j, positive());
    sedov_.half_width_m = su.number("half_width_m", positive());
    sedov_.n_side = static_cast<int>(su.integer("particles_per_side", between(8, 1e5)));
    sedov_.layout = read_layout(su, {"hex", "square", "glass"}, "hex");
    pb = cases::sedov(sedov_, params);
  } else if (setup_kind_ == "gresho_vortex") {
    gresho_.gamma = gamma;
    gresho_.n_side = static_cast<int>(su.integer("particles_per_side", between(8, 1e5)));
    gresho_.layout = read_layout(su, {"hex", "square", "glass"}, "hex");
    pb = cases::gresho(gresho_, params);
    gresho_initial_l_ = diag::vortex_errors(pb.store, 1.0 / gresho_.n_side).angular_momentum;
  } else if (setup_kind_ == "pressure_square") {
    square_.gamma = gamma;
    square_.n_side = static_cast<int>(su.integer("particles_per_side", between(8, 1e5)));
    square_.rho_in = su.number("inner_density_kg_per_m3", positive());
    square_.rho_out = su.number("outer_density_kg_per_m3", positive());
    square_.p0 = su.number("pressure_pa", positive());
    if (su.has("velocity_m_per_s")) {
      const auto v = su.numbers("velocity_m_per_s", 2, any_number());
      square_.vx = v[0];
      square_.vy = v[1];
    }
    square_.layout = read_layout(su, {"hex", "square", "glass"}, "hex");
    pb = cases::pressure_square(square_, params);
    square_dense_ = pb.dense_count;
    square_initial_ =
        diag::dense_squareness(pb.store, cases::square_exact(square_), 0.0, square_dense_);
  } else if (setup_kind_ == "kelvin_helmholtz") {
    shear_.gamma = gamma;
    shear_.n_side = static_cast<int>(su.integer("particles_per_side", between(8, 1e5)));
    shear_.rho_in = su.number("inner_density_kg_per_m3", positive());
    shear_.rho_out = su.number("outer_density_kg_per_m3", positive());
    shear_.u_in = su.number("inner_velocity_m_per_s", any_number());
    shear_.u_out = su.number("outer_velocity_m_per_s", any_number());
    if (shear_.u_in == shear_.u_out)
      su.fail("inner_velocity_m_per_s",
              "must differ from outer_velocity_m_per_s (no shear, no instability)");
    shear_.p0 = su.number("pressure_pa", positive());
    // Each layer's tanh profile must have levelled off halfway to the other layer (4 widths).
    shear_.width_m = su.number("layer_width_m", {0.0, 0.0625, true, false});
    shear_.modes = static_cast<int>(su.integer_or("modes", shear_.modes, between(1, 1000)));
    const double ka = shear_.wavenumber() * shear_.width_m;
    // A tanh layer is unstable only for k a < 1 (Michalke 1964: neutral at k a = 1).
    if (!(ka < 0.95))
      su.fail("modes", "k a = 2 pi modes layer_width_m = " + std::to_string(ka) +
                           ": the layer is stable (or nearly) for k a >= 1; use fewer modes or a "
                           "thinner layer");
    shear_.amplitude = su.number_or("seed_amplitude", shear_.amplitude, {0.0, 0.1, true, false});
    shear_fit_from_s_ = su.number_or("growth_fit_from_s", 0.0, non_negative());
    try {
      pb = cases::kelvin_helmholtz(shear_, params);
    } catch (const std::runtime_error& e) {
      su.fail("modes", std::string(e.what()) + " (k a = " + std::to_string(ka) +
                           "); use fewer modes or a thinner layer");
    }
    shear_linear_rate_ = pb.shear_growth_per_s;
  } else if (setup_kind_ == "noh") {
    noh_.gamma = gamma;
    noh_.n = static_cast<int>(su.integer("particles", between(16, 1e8)));
    noh_.radius_m = su.number("radius_m", positive());
    noh_.rho0 = su.number("density_kg_per_m3", positive());
    noh_.v0 = su.number("inflow_speed_m_per_s", positive());
    noh_.p0 = su.number_or("cold_pressure_pa", 1e-6 * noh_.rho0 * noh_.v0 * noh_.v0, positive());
    noh_.layout = read_layout(su, {"rings", "glass"}, "rings");
    pb = cases::noh(noh_, params);
  } else if (setup_kind_ == "disc") {
    charge_.gamma = gamma;
    charge_.n = static_cast<int>(su.integer("particles", between(1, 1e8)));
    charge_.radius_m = su.number("radius_m", positive());
    charge_.rho = su.number("density_kg_per_m3", positive());
    charge_.u_j_per_kg = su.number("specific_energy_j_per_kg", positive());
    charge_.layout = read_layout(su, {"rings", "glass"}, "rings");
    // The h cap acts smoothly from kSoftCapStart h_max: at least kMinCapOverH h0 keeps the
    // charge's own gas below it.
    charge_.h_max_factor =
        su.number_or("h_max_factor", charge_.h_max_factor, at_least(kMinCapOverH));
    if (const auto sc = node.object_opt("scheme"); sc && sc->has("h_max_m"))
      sc->fail("h_max_m",
               "the disc set-up caps h at setup.h_max_factor times its own h; give "
               "h_max_factor there instead");
    pb = cases::charge_in_vacuum(charge_, params);
    std::vector<double> c{0.0, 0.0};
    if (su.has("center_m")) {
      c = su.numbers("center_m", 2, any_number());
      for (std::size_t i = 0; i < pb.store.count; ++i) {
        pb.store.x[i] += c[0];
        pb.store.y[i] += c[1];
      }
    }
    if (auto pr = read_profile(su)) {
      pr->cx = c[0];
      pr->cy = c[1];
      apply_profile(*pr, charge_.rho, pb);
    }
  } else {
    const auto lo = su.numbers("min_m", 2, any_number()), hi = su.numbers("max_m", 2, any_number());
    if (!(hi[0] > lo[0] && hi[1] > lo[1])) su.fail("max_m", "must exceed min_m in both coordinates");
    const int nx = static_cast<int>(su.integer("particles_x", between(2, 1e6)));
    const double rho = su.number("density_kg_per_m3", positive());
    const double pres = su.number("pressure_pa", positive());
    const auto layout = read_layout(su, {"hex", "square", "glass"}, "hex");
    const double dx = (hi[0] - lo[0]) / nx;
    const bool hex = layout == cases::Layout::hex;
    int ny = static_cast<int>(std::lround((hi[1] - lo[1]) / (hex ? dx * std::sqrt(3.0) / 2.0 : dx)));
    ny = std::max(2, ny + (hex ? ny % 2 : 0));
    const ic::Points pts = layout == cases::Layout::glass
                               ? ic::relaxed_box(lo[0], hi[0], lo[1], hi[1], nx * ny, 2024u)
                               : (hex ? ic::hex_lattice(lo[0], hi[0], lo[1], hi[1], nx, ny)
                                      : ic::square_lattice(lo[0], hi[0], lo[1], hi[1], nx, ny));
    double m = rho * pts.area_per_point_m2, h = params.eta * std::sqrt(m / rho);
    if (layout != cases::Layout::glass)
      ic::lattice_consistent_mass(params.kernel, dx, (hi[1] - lo[1]) / ny, hex, rho, params.eta, m, h);
    const double u = pres / ((gamma - 1.0) * rho);
    ic::add_particles(pb.store, pts, m, h, [u](double, double) { return u; }, mat_index);
    const auto v0 = su.has("velocity_m_per_s") ? su.numbers("velocity_m_per_s", 2, any_number()) : std::vector<double>{0, 0};
    for (std::size_t i = 0; i < pb.store.count; ++i) {
      pb.store.vx[i] = v0[0];
      pb.store.vy[i] = v0[1];
    }
    pb.params = params;
    if (auto pr = read_profile(su)) {
      pr->cx = 0.5 * (lo[0] + hi[0]);
      pr->cy = 0.5 * (lo[1] + hi[1]);
      apply_profile(*pr, rho, pb);
      // The uniform pressure where the profile gives none: u follows the SPH density.
      if (!pb.initial_pressure) pb.initial_pressure = [pres](double, double) { return pres; };
    }
  }
  for (std::size_t i = 0; i < pb.store.count; ++i) pb.store.material[i] = mat_index;
  if (auto b = node.object_opt("boundaries")) {
    if (setup_kind_ == "shock_tube" || setup_kind_ == "blast_waves" || setup_kind_ == "sedov" ||
        setup_kind_ == "gresho_vortex" || setup_kind_ == "pressure_square" ||
        setup_kind_ == "kelvin_helmholtz" || setup_kind_ == "noh")
      b->fail("x", "the " + setup_kind_ + " set-up defines its own boundaries; remove \"boundaries\"");
    pb.bounds.x = read_axis(*b, "x");
    pb.bounds.y = read_axis(*b, "y");
    // Every particle inside the walls and the periodic box: one outside a periodic range would
    // be wrapped onto the gas inside it, one beyond a wall would be mirrored into it.
    for (const int axis : {0, 1}) {
      const AxisBoundary& ab = axis == 0 ? pb.bounds.x : pb.bounds.y;
      if (ab.kind == BoundaryKind::open) continue;
      const std::vector<double>& q = axis == 0 ? pb.store.x : pb.store.y;
      std::size_t outside = 0;
      double q_lo = std::numeric_limits<double>::infinity(), q_hi = -q_lo;
      for (std::size_t i = 0; i < pb.store.count; ++i) {
        q_lo = std::min(q_lo, q[i]);
        q_hi = std::max(q_hi, q[i]);
        const bool in = ab.kind == BoundaryKind::periodic ? (q[i] >= ab.lo_m && q[i] < ab.hi_m)
                                                          : (q[i] > ab.lo_m && q[i] < ab.hi_m);
        if (!in) ++outside;
      }
      if (outside > 0) {
        std::ostringstream m;
        m << outside << " of the set-up's " << pb.store.count << " particles lie outside ["
          << ab.lo_m << ", " << ab.hi_m << "] (they span " << (axis == 0 ? "x" : "y") << " = ["
          << q_lo << ", " << q_hi << "] m); widen range_m to cover the set-up";
        b->object(axis == 0 ? "x" : "y").fail("range_m", m.str());
      }
    }
  }
  if (pb.store.count > 50'000'000) su.fail("kind", "more than 50,000,000 particles");

  if (std::isfinite(pb.params.h_max_m)) {
    // The cap starts to act at kSoftCapStart h_max: a cap below kMinCapOverH times the set-up's
    // own h would change the scheme inside the gas, not only where it thins out.
    double h0 = 0.0;
    for (std::size_t i = 0; i < pb.store.count; ++i) h0 = std::max(h0, pb.store.h[i]);
    if (pb.params.h_max_m < kMinCapOverH * h0) {
      std::ostringstream m;
      m << "is " << pb.params.h_max_m << " m, below " << kMinCapOverH
        << " times the set-up's largest h (" << h0 << " m); the cap acts from " << kSoftCapStart
        << " h_max, so give at least " << kMinCapOverH * h0
        << " m (or leave it out: 20 times the largest h)";
      const auto sc = node.object_opt("scheme");
      if (sc && sc->has("h_max_m")) sc->fail("h_max_m", m.str());
      su.fail("h_max_factor", m.str());
    }
  }
  sedov_initial_r2_ = std::move(pb.initial_r2_m2);
  scene_.gas = std::move(pb.store);
  try {
    solver_ = std::make_unique<GasDynamics>(scene_.gas, eos_, pb.params, pb.bounds);
    solver_->initialise();
    if (pb.initial_pressure) {
      GasStore& s = scene_.gas;
      for (std::size_t i = 0; i < s.count; ++i)
        s.u[i] = internal_energy(eos_[s.material[i]], s.rho[i], pb.initial_pressure(s.x[i], s.y[i]));
      solver_->initialise();
    }
  } catch (const std::exception& e) {
    throw InputError(su.key_path("kind") + ": the initial particle set cannot be set up (" + e.what() +
                     "); check the extent against the particle spacing and the boundaries");
  }
  if (auto bad = solver_->check_health()) throw InputError(su.key_path("kind") + ": " + *bad);
  initial_ = solver_->totals();
}

void SphModule::attach(StepGraph& g) {
  // The fast level: one gas step per substep, the substep's length from the engine (the
  // gas's own stable step, bounded by any other fast module, landing on the engine step).
  g.add(Level::kFast, Stage::kPredict, "sph.predict", {"gas.acceleration", "gas.velocity"},
        {"gas.position", "gas.velocity", "gas.energy", "gas.external_force", "gas.external_impulse"},
        [this](const StepContext& c) { predict_substep(c); });
  g.add(Level::kFast, Stage::kGrid, "sph.neighbours", {"gas.position"}, {"sph.neighbours"},
        [this](const StepContext&) { solver_->update_neighbours(); });
  g.add(Level::kFast, Stage::kForces, "sph.density_and_forces",
        {"gas.position", "gas.velocity", "gas.energy", "sph.neighbours"},
        {"gas.density", "gas.acceleration", "gas.energy_rate"},
        [this](const StepContext&) { solver_->compute_forces(); });
  g.add(Level::kFast, Stage::kIntegrate, "sph.integrate",
        {"gas.acceleration", "gas.energy_rate", "gas.external_force", "gas.external_impulse"},
        {"gas.velocity", "gas.energy"},
        [this](const StepContext&) { integrate_substep(); });
  g.add(Level::kFast, Stage::kDiagnostics, "sph.health", {"gas.density", "gas.energy"}, {},
        [this](const StepContext&) { check_health(); });
}

void SphModule::predict_substep(const StepContext& c) {
  // The external (coupling) forces are cleared: a coupling task of the substep writes them
  // anew, after the drift. Their work in this first half kick first (external_work).
  last_dt_ = c.dt_s;
  external_work_j_ += external_kick_work(0.5 * c.dt_s, false);
  solver_->predict(c.dt_s);
  if (c.substep == 0) substeps_last_ = 0;
  ++substeps_last_;
  ++substeps_total_;
  if (c.last_substep) substeps_max_ = std::max(substeps_max_, substeps_last_);
}

double SphModule::external_kick_work(double half, bool after) const {
  // A half kick takes v_a to v_b = v_a + half (a_hydro + f / m): the external force's share of
  // the kinetic energy it adds is exactly half f . (v_a + v_b) / 2. Before the first half kick
  // (predict) the store holds v_a and the whole acceleration. After the second (integrate) it
  // holds v_b; the substep's impulse j acted before that kick, on the half-step velocity v_h
  // (v_h -> v_h + j / m), and its work is j . (2 v_h + j / m) / 2.
  const GasStore& s = scene_.gas;
  return ordered_sum(s.count, [&](std::size_t b, std::size_t e) {
    double w = 0.0;
    for (std::size_t i = b; i < e; ++i) {
      const bool force = s.fx_ext[i] != 0.0 || s.fy_ext[i] != 0.0;
      const bool impulse = after && (s.jx_ext[i] != 0.0 || s.jy_ext[i] != 0.0);
      if (!force && !impulse) continue;
      const double sign = after ? -1.0 : 1.0;
      const double ox = s.vx[i] + sign * half * s.ax[i], oy = s.vy[i] + sign * half * s.ay[i];
      if (force)
        w += half * (s.fx_ext[i] * 0.5 * (s.vx[i] + ox) + s.fy_ext[i] * 0.5 * (s.vy[i] + oy));
      if (impulse) {
        // ox, oy: the half-step velocity after the impulse.
        const double bx = ox - s.jx_ext[i] / s.m[i], by = oy - s.jy_ext[i] / s.m[i];
        w += s.jx_ext[i] * 0.5 * (bx + ox) + s.jy_ext[i] * 0.5 * (by + oy);
      }
    }
    return w;
  });
}

void SphModule::integrate_substep() {
  solver_->integrate();
  external_work_j_ += external_kick_work(0.5 * last_dt_, true);
}

void SphModule::check_health() const {
  if (auto e = solver_->check_health()) throw NumericalStop(*e);
}

void SphModule::declare_output(ResultFile& out) {
  for (const auto& [n, u] : std::vector<std::pair<std::string, std::string>>{
           {"mass_kg", "kg/m"},       {"momentum_x", "kg/s"},     {"momentum_y", "kg/s"},
           {"kinetic_energy_j", "J/m"}, {"internal_energy_j", "J/m"}, {"total_energy_j", "J/m"},
           {"external_work_j", "J/m"}, {"energy_error", "1"},      {"max_speed_m_per_s", "m/s"},
           {"critical_dt_s", "s"},    {"substeps", "1"}})
    out.add_series_column("sph." + n, u);
  if (setup_kind_ == "kelvin_helmholtz") out.add_series_column("sph.shear_mode_m_per_s", "m/s");
  frames_ = out.add_frame_set("gas", scene_.gas.count);
  for (const auto& [n, u] : std::vector<std::pair<std::string, std::string>>{
           {"x_m", "m"}, {"y_m", "m"}, {"vx_m_per_s", "m/s"}, {"vy_m_per_s", "m/s"},
           {"density_kg_per_m3", "kg/m^3"}, {"pressure_pa", "Pa"}, {"specific_energy_j_per_kg", "J/kg"},
           {"h_m", "m"}, {"alpha", "1"}, {"mass_kg", "kg/m"}, {"id", "1"}})
    out.add_frame_field(frames_, n, u);
  out.set_frame_geometry(frames_, "x_m", "y_m");
}

void SphModule::post_ledger(const Totals& t) const {
  auto& L = scene_.ledger;
  L["sph.initial_j"] = initial_.energy_j();
  L["sph.total_j"] = t.energy_j();
  L["sph.kinetic_j"] = t.kinetic_j;
  L["sph.internal_j"] = t.internal_j;
  L["sph.external_work_j"] = external_work_j_;
}

void SphModule::sample_series(std::vector<double>& row) {
  const Totals t = solver_->totals();
  post_ledger(t);
  const double e0 = initial_.energy_j();
  const double err = (t.energy_j() - e0 - external_work_j_) / (std::abs(e0) > 0 ? std::abs(e0) : 1.0);
  const GasStore& s = scene_.gas;
  const double vmax = std::sqrt(ordered_max(s.count, [&](std::size_t b, std::size_t e) {
    double m = 0.0;
    for (std::size_t i = b; i < e; ++i) m = std::max(m, s.vx[i] * s.vx[i] + s.vy[i] * s.vy[i]);
    return m;
  }));
  for (double v : {t.mass_kg, t.momentum_x, t.momentum_y, t.kinetic_j, t.internal_j, t.energy_j(),
                   external_work_j_, err, vmax, solver_->critical_dt_s(), double(substeps_last_)})
    row.push_back(v);
  if (setup_kind_ == "kelvin_helmholtz") {
    const double a = diag::shear_mode_amplitude(s, shear_.wavenumber()).mean;
    row.push_back(a);
    shear_t_.push_back(solver_->time_s());
    shear_a_.push_back(a);
  }
}

void SphModule::write_frame(ResultFile& out, double t_s) {
  const GasStore& s = scene_.gas;
  const std::size_t n = s.count;
  buf_.resize(n);
  for (std::size_t i = 0; i < n; ++i) buf_[i] = static_cast<double>(s.id[i]);
  // The solver brings particles back into a periodic box only when it rebuilds its rows, which
  // gas in bulk motion rarely needs: frames show every particle inside the box.
  auto wrapped = [n](const std::vector<double>& q, const AxisBoundary& ab, std::vector<double>& o) {
    o.assign(q.begin(), q.begin() + static_cast<std::ptrdiff_t>(n));
    if (ab.kind != BoundaryKind::periodic) return;
    const double len = ab.hi_m - ab.lo_m;
    for (double& v : o) {
      v = ab.lo_m + std::fmod(v - ab.lo_m, len);
      if (v < ab.lo_m) v += len;
      if (v >= ab.hi_m) v -= len;
    }
  };
  wrapped(s.x, solver_->boundaries().x, x_out_);
  wrapped(s.y, solver_->boundaries().y, y_out_);
  auto first = [n](const std::vector<double>& v) { return std::span<const double>(v.data(), n); };
  out.append_frame(frames_, t_s,
                   {first(x_out_), first(y_out_), first(s.vx), first(s.vy), first(s.rho),
                    first(s.p), first(s.u), first(s.h), first(s.alpha), first(s.m), first(buf_)});
}

void SphModule::hash_state(StateHasher& h) const {
  const GasStore& s = scene_.gas;
  for (const auto* v : {&s.x, &s.y, &s.vx, &s.vy, &s.u, &s.h, &s.rho, &s.alpha})
    h.add(std::span<const double>(v->data(), s.count));
}

void SphModule::summarize(nlohmann::json& out) const {
  const Totals t = solver_->totals();
  post_ledger(t);
  const SolverStats& st = solver_->stats();
  out["particles"] = scene_.gas.count;
  out["gas_time_s"] = solver_->time_s();
  out["substeps"] = substeps_total_;
  out["max_substeps_per_step"] = substeps_max_;
  out["neighbour_rebuilds"] = st.rebuilds;
  out["neighbour_rebuilds_for_h"] = st.rebuilds_h;
  out["neighbour_rows_kept_by_local_bound"] = st.rows_kept_by_cells;
  out["mean_neighbours"] = st.mean_neighbours;
  out["mean_row_length"] = st.mean_row_length;
  out["iad_blended_particle_steps"] = st.iad_blended;
  out["iad_ratio_min"] = st.iad_ratio_min;
  out["h_capped_particle_steps"] = st.h_capped;
  out["h_not_converged"] = st.h_not_converged;
  out["wall_reflections"] = st.wall_reflections;
  out["exposed_particle_steps"] = st.exposed_particle_steps;
  out["steps_set_by_contact"] = st.contact_limited_steps;
  out["rebuilds_for_contact"] = st.contact_rebuilds;
  out["mass_kg"] = t.mass_kg;
  out["momentum"] = {t.momentum_x, t.momentum_y};
  out["total_energy_j"] = t.energy_j();
  out["external_work_j"] = external_work_j_;
  const double e0 = initial_.energy_j();
  out["energy_error"] = (t.energy_j() - e0 - external_work_j_) / (std::abs(e0) > 0 ? std::abs(e0) : 1.0);
  out["mass_error"] = (t.mass_kg - initial_.mass_kg) / initial_.mass_kg;
  // Verification set-ups: the error against the exact solution at the final time.
  const double tt = solver_->time_s();
  if (setup_kind_ == "shock_tube" && tt > 0) {
    // With vacuum on the right and the wall at the gas's edge, the gas streams into the wall:
    // by symmetry, the Riemann problem with its mirror state, over the window before the wall.
    const bool vacuum = tube_.right.rho == 0.0, wall = vacuum && tube_.x_hi_vacuum == tube_.x0;
    const exact::Primitive right =
        wall ? exact::Primitive{tube_.left.rho, -tube_.left.u, tube_.left.p} : tube_.right;
    const exact::RiemannSolution ex(tube_.left, right, tube_.gamma);
    // Into vacuum, the exact fan holds until its front reaches the wall.
    const double t_valid = vacuum && !wall ? (tube_.x_hi_vacuum - tube_.x0) / ex.right_front_speed()
                                           : std::numeric_limits<double>::infinity();
    if (std::isfinite(t_valid)) out["errors_valid_until_s"] = t_valid;
    if (tt <= t_valid) {
      const auto e = diag::tube_errors(scene_.gas, ex, tt, tube_.x0, tube_.x0 - 0.4,
                                       wall ? tube_.x0 : tube_.x0 + 0.4);
      out["l1_density_window_kg_per_m3"] = e.l1_rho;
      out["density_overshoot"] = e.overshoot_rho;
    }
  } else if (setup_kind_ == "blast_waves" && tt > 0) {
    // No exact solution: the fine-grid Godunov run (exact/euler1d.hpp) to the same time.
    exact::Euler1d ref = cases::blast_waves_reference(blasts_, blasts_reference_cells_);
    ref.advance_to(tt);
    const auto [e, peak] = cases::blast_waves_errors(scene_.gas, blasts_, ref);
    out["reference_cells"] = ref.cells();
    out["l1_density_kg_per_m3"] = e.l1_rho;
    out["l1_velocity_m_per_s"] = e.l1_u;
    out["l1_pressure_pa"] = e.l1_p;
    out["peak_density_kg_per_m3"] = e.peak_rho;
    out["peak_position_m"] = e.x_peak;
    out["reference_peak_density_kg_per_m3"] = peak.rho;
    out["reference_peak_position_m"] = peak.x_m;
    out["min_density_kg_per_m3"] = e.min_rho;
    out["min_specific_energy_j_per_kg"] = e.min_u_internal;
  } else if (setup_kind_ == "sedov" && tt > 0) {
    const exact::SedovSolution ex(sedov_.gamma, 2);
    const auto e = diag::sedov_errors(scene_.gas, ex, tt, sedov_.energy_j, sedov_.rho0,
                                      2.0 * sedov_.half_width_m / sedov_.n_side,
                                      sedov_initial_r2_);
    out["l1_density_kg_per_m3"] = e.l1_rho;
    out["shock_radius_m"] = e.r_shock;
    out["blast_radius_moment_m"] = e.r_moment;
    out["shock_radius_exact_m"] = e.r_exact;
  } else if (setup_kind_ == "gresho_vortex" && tt > 0) {
    const auto e = diag::vortex_errors(scene_.gas, 1.0 / gresho_.n_side);
    out["l1_azimuthal_velocity_m_per_s"] = e.l1_v_phi;
    out["peak_azimuthal_velocity_m_per_s"] = e.peak_v_phi;
    out["rms_radial_velocity_m_per_s"] = e.v_r_rms;
    out["alpha_mean_in_vortex"] = e.alpha_mean;
    out["angular_momentum_change"] = e.angular_momentum / gresho_initial_l_ - 1.0;
  } else if (setup_kind_ == "pressure_square" && tt > 0) {
    const auto e = diag::square_errors(scene_.gas, cases::square_exact(square_), tt, square_dense_);
    out["l1_density_kg_per_m3"] = e.l1_rho;
    out["l1_pressure_relative"] = e.l1_p;
    out["max_pressure_error_relative"] = e.max_p;
    out["velocity_noise_mach"] = e.v_noise_mach;
    out["squareness"] = e.squareness;
    out["squareness_initial"] = square_initial_;
    out["dense_centre_offset_m"] = e.centre_offset_m;
  } else if (setup_kind_ == "kelvin_helmholtz" && tt > 0) {
    // The growth rate of the v_y mode from the series samples at or after growth_fit_from_s.
    const double rate = diag::growth_rate_fit(shear_t_, shear_a_, shear_fit_from_s_, tt);
    out["linear_growth_rate_per_s"] = shear_linear_rate_;
    if (std::isfinite(rate)) {
      out["growth_rate_per_s"] = rate;
      out["growth_rate_over_linear"] = rate / shear_linear_rate_;
    }
    const auto a = diag::shear_mode_amplitude(scene_.gas, shear_.wavenumber());
    out["shear_mode_lower_m_per_s"] = a.lower;
    out["shear_mode_upper_m_per_s"] = a.upper;
  } else if (setup_kind_ == "noh" && tt > 0) {
    // The errors are measured over r < kNohWindow R_s, which the cold gas fills until the
    // disc's edge, streaming in at v0, reaches it: kNohWindow R_s(t) + v0 t = R.
    const exact::NohSolution ex{noh_.gamma, noh_.rho0, noh_.v0};
    const double t_valid =
        noh_.radius_m / (noh_.v0 * (1.0 + 0.5 * diag::kNohWindow * (noh_.gamma - 1.0)));
    out["errors_valid_until_s"] = t_valid;
    if (tt <= t_valid) {
      const auto e = diag::noh_errors(scene_.gas, ex, tt);
      out["l1_density_kg_per_m3"] = e.l1_rho;
      out["plateau_density_kg_per_m3"] = e.plateau_rho;
      out["plateau_density_exact_kg_per_m3"] = ex.post_shock_density();
      out["core_density_kg_per_m3"] = e.core_rho;
      out["shock_radius_m"] = e.r_shock;
      out["shock_radius_exact_m"] = e.r_exact;
    }
  }
}

double SphModule::entities() const {
  const double crit = solver_->critical_dt_s();
  const double sub = dt_s_ > 0.0 && crit > 0.0 ? std::max(1.0, std::ceil(dt_s_ / crit)) : 1.0;
  return static_cast<double>(scene_.gas.count) * sub;
}

double SphModule::ns_per_entity_step() const {
  const SchemeParams& p = solver_->params();
  return 230.0 * (p.kernel == KernelKind::wendland_c2 ? 1.3 : 1.0) *
         (p.dissipation == Dissipation::riemann ? 1.3 : 1.0);
}

nlohmann::json SphModule::describe() const {
  nlohmann::json j;
  j["setup"] = setup_kind_;
  j["particles"] = scene_.gas.count;
  j["materials"] = material_names_;
  const SchemeParams& p = solver_->params();
  j["kernel"] = p.kernel == KernelKind::cubic_spline ? "cubic_spline" : "wendland_c2";
  j["gradient"] = p.gradient == GradientKind::iad ? "iad" : "kernel";
  j["dissipation"] = p.dissipation == Dissipation::riemann ? "riemann" : "viscosity";
  j["h_factor"] = p.eta;
  j["h_max_m"] = solver_->h_max_m();
  j["critical_dt_s"] = solver_->critical_dt_s();
  return j;
}

std::unique_ptr<Module> make_sph_module(const CaseNode& node, Scene& scene) {
  return std::make_unique<SphModule>(node, scene);
}

}  // namespace rb::sph
