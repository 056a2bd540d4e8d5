#include "modules/fem/verification.hpp"

#include <chrono>
#include <cmath>

#include "modules/fem/driver.hpp"
#include "modules/fem/errors.hpp"
#include "modules/fem/mesh.hpp"

namespace rb::fem::verification {
namespace {

constexpr double kRho = 8960.0, kE = 119e9, kNu = 0.34;

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

Mesh quarter_ring(double a, double b, int through, int around) {
  RingSpec spec;
  spec.inner_radius_m = a;
  spec.outer_radius_m = b;
  spec.elements_through = through;
  spec.elements_around = around;
  spec.end_angle_rad = 0.5 * M_PI;
  return make_ring(spec);
}

void symmetry_planes(Model& model, const Mesh& mesh) {
  model.prescribe_velocity(mesh.node_sets.at("start"), Direction::kY, TimeHistory::constant(0));
  model.prescribe_velocity(mesh.node_sets.at("end"), Direction::kX, TimeHistory::constant(0));
}

}  // namespace

LameResult lame_cylinder(int through) {
  // Exact plane-strain solution (Timoshenko & Goodier, Theory of Elasticity, §33):
  //   sigma_theta = C (1 + b^2 / r^2), u_r = (1 + nu) / E [(1 - 2 nu) C r + C b^2 / r],
  //   C = p a^2 / (b^2 - a^2).
  constexpr double a = 0.1, b = 0.2, p = 1e5;
  const double c = p * a * a / (b * b - a * a);
  auto exact_ur = [&](double r) {
    return (1 + kNu) / kE * ((1 - 2 * kNu) * c * r + c * b * b / r);
  };
  auto exact_hoop = [&](double r) { return c * (1 + b * b / (r * r)); };

  const Mesh mesh = quarter_ring(a, b, through, 2 * through);
  Controls controls;
  // Damping ratio ~0.5 for the breathing mode (omega ~ c / r_mean ~ 3e4 1/s); see the test.
  controls.mass_damping_per_s = 3e4;
  Model model(mesh, {make_material(MaterialKind::kElastic, kRho, kE, kNu)}, controls);
  model.add_pressure(mesh.edge_sets.at("inner"), TimeHistory::ramp(p, 1e-3));
  symmetry_planes(model, mesh);
  model.initialize(0.0);
  LameResult res;
  res.elements = static_cast<int>(mesh.element_count());
  const auto t0 = std::chrono::steady_clock::now();
  run(model, 0.0, 3e-3, [&](double, std::int64_t s) { res.steps = s; });
  res.seconds = seconds_since(t0);

  const double u_ref = exact_ur(a), s_ref = exact_hoop(a);
  for (std::size_t n = 0; n < mesh.node_count(); ++n) {
    const double x0 = model.nodes.x0[n], y0 = model.nodes.y0[n];
    const double r0 = std::hypot(x0, y0);
    const double ur = ((model.nodes.x[n] - x0) * x0 + (model.nodes.y[n] - y0) * y0) / r0;
    res.displacement_error =
        std::fmax(res.displacement_error, std::fabs(ur - exact_ur(r0)) / u_ref);
    res.max_speed_m_per_s =
        std::fmax(res.max_speed_m_per_s, std::hypot(model.nodes.vx[n], model.nodes.vy[n]));
  }
  for (std::size_t e = 0; e < mesh.element_count(); ++e) {
    double cx, cy;
    model.element_centroid(e, cx, cy);
    const double r = std::hypot(cx, cy), cs = cx / r, sn = cy / r;
    const Stress st = model.element_stress(e);
    const double hoop = st.xx * sn * sn - 2 * st.xy * sn * cs + st.yy * cs * cs;
    res.hoop_error = std::fmax(res.hoop_error, std::fabs(hoop - exact_hoop(r)) / s_ref);
  }
  return res;
}

WaveResult bar_wave(int along, double safety_factor) {
  constexpr double length = 1.0, v0 = 1.0;
  const Mesh mesh = make_rectangle({0.0, 0.0, length, length / along, along, 1, 0});
  Controls controls;
  controls.safety_factor = safety_factor;
  const Material mat = make_material(MaterialKind::kElastic, kRho, kE, kNu);
  Model model(mesh, {mat}, controls);
  std::vector<std::uint32_t> all(mesh.node_count());
  for (std::size_t n = 0; n < all.size(); ++n) all[n] = static_cast<std::uint32_t>(n);
  model.prescribe_velocity(all, Direction::kY, TimeHistory::constant(0.0));  // uniaxial strain
  model.prescribe_velocity(mesh.node_sets.at("left"), Direction::kX, TimeHistory::constant(v0));
  model.initialize(0.0);

  WaveResult res;
  res.exact_m_per_s = mat.dilatational_speed_m_per_s();
  // Station nodes: the bottom node at x = 0.25 and 0.75 (node index i * 2 on a 1-high strip).
  const std::uint32_t s1 = static_cast<std::uint32_t>(2 * (along / 4));
  const std::uint32_t s2 = static_cast<std::uint32_t>(2 * (3 * along / 4));
  const double x1 = mesh.x_m[s1], x2 = mesh.x_m[s2];
  double t1 = -1, t2 = -1, prev_t = 0, prev1 = 0, prev2 = 0;
  // Until the reflection from the free right end could reach the second station.
  run(model, 0.0, 0.95 * (2 * length - x2) / res.exact_m_per_s, [&](double t, std::int64_t) {
    const double v1 = model.nodes.vx[s1], v2 = model.nodes.vx[s2];
    if (t1 < 0 && v1 >= 0.5 * v0) t1 = prev_t + (t - prev_t) * (0.5 * v0 - prev1) / (v1 - prev1);
    if (t2 < 0 && v2 >= 0.5 * v0) t2 = prev_t + (t - prev_t) * (0.5 * v0 - prev2) / (v2 - prev2);
    prev_t = t;
    prev1 = v1;
    prev2 = v2;
  });
  res.measured_m_per_s = (t1 > 0 && t2 > t1) ? (x2 - x1) / (t2 - t1) : 0.0;
  return res;
}

std::vector<CollapseSample> thick_cylinder_collapse(int through, double end_s) {
  constexpr double a = 0.1, b = 0.2, sigma_y = 220e6, v_max = 1.0, ramp_s = 1e-3;
  const int around = 2 * through;
  const Mesh mesh = quarter_ring(a, b, through, around);
  Model model(mesh, {make_material(MaterialKind::kJ2Plastic, kRho, kE, kNu, sigma_y)});
  symmetry_planes(model, mesh);
  // Smooth start v = v_max (1 - cos(pi t / ramp)) / 2, tabulated, so the drive excites little
  // ringing; a pressure reading then needs no damping (which would add a drag ~ alpha m v).
  std::vector<double> ts, vs;
  for (int k = 0; k <= 32; ++k) {
    ts.push_back(ramp_s * k / 32);
    vs.push_back(v_max * 0.5 * (1 - std::cos(M_PI * k / 32)));
  }
  const auto& inner = mesh.node_sets.at("inner");
  const auto& outer = mesh.node_sets.at("outer");
  model.prescribe_velocity(inner, Direction::kRadial, TimeHistory(ts, vs));
  model.initialize(0.0);

  std::vector<CollapseSample> out;
  const double dtheta = 0.5 * M_PI / around;
  double next_sample = 0.0;
  run(model, 0.0, end_s, [&](double t, std::int64_t) {
    if (t < next_sample) return;
    next_sample += end_s / 40;
    // Pressure from the reactions: pressure p on the N chords of the polygon gives radial nodal
    // forces summing to p N a sin(dtheta) (a the current inner radius).
    double fr = 0.0, ra = 0.0, rb = 0.0;
    for (auto n : inner) {
      const double r = std::hypot(model.nodes.x[n], model.nodes.y[n]);
      fr +=
          (model.nodes.fx_rct[n] * model.nodes.x[n] + model.nodes.fy_rct[n] * model.nodes.y[n]) / r;
      ra += r / inner.size();
    }
    for (auto n : outer) rb += std::hypot(model.nodes.x[n], model.nodes.y[n]) / outer.size();
    CollapseSample s;
    s.inner_strain = ra / a - 1.0;
    s.pressure_pa = fr / (around * ra * std::sin(dtheta));
    s.limit_pa = 2.0 / std::sqrt(3.0) * sigma_y * std::log(rb / ra);
    out.push_back(s);
  });
  return out;
}

LinerRun liner_ring(const LinerSpec& spec) {
  RingSpec ring;
  ring.inner_radius_m = 5.25e-3 / 2;
  ring.outer_radius_m = 6.45e-3 / 2;
  ring.elements_through = spec.elements_through;
  ring.elements_around = spec.elements_around;
  const Mesh mesh = make_ring(ring);
  const Material mat =
      spec.yield_stress_pa > 0
          ? make_material(MaterialKind::kJ2Plastic, kRho, spec.youngs_modulus_pa, kNu,
                          spec.yield_stress_pa)
          : make_material(MaterialKind::kElastic, kRho, spec.youngs_modulus_pa, kNu);
  Controls controls;
  controls.safety_factor = spec.safety_factor;
  Model model(mesh, {mat}, controls);
  if (spec.rock_support) {
    const Material rock = make_material(MaterialKind::kElastic, 2661.0, 40.1e9, 0.12);
    model.add_support(mesh.edge_sets.at("outer"), 2.0 * rock.shear_modulus_pa / ring.outer_radius_m,
                      rock.density_kg_per_m3 * rock.dilatational_speed_m_per_s());
  }
  model.add_pressure(mesh.edge_sets.at("inner"),
                     spec.decay_s > 0 ? TimeHistory::pulse(spec.pressure_pa, 0.0, spec.decay_s)
                                      : TimeHistory::constant(spec.pressure_pa));
  model.initialize(0.0);
  LinerRun res;
  const auto t0 = std::chrono::steady_clock::now();
  double t = 0.0;
  try {
    run(model, 0.0, spec.end_s, [&](double now, std::int64_t s) {
      t = now;
      res.steps = s;
    });
    t = spec.end_s;
  } catch (const NumericalStop& e) {
    res.stopped = true;
    res.stop_message = e.what();
  }
  res.seconds = seconds_since(t0);
  res.end_s = t;
  res.energies = model.energies();
  res.inner_work_j = model.work_j(mesh.node_sets.at("inner"));
  res.outer_work_j = model.work_j(mesh.node_sets.at("outer"));
  for (std::size_t n = 0; n < mesh.node_count(); ++n)
    res.max_radius_m = std::fmax(res.max_radius_m, std::hypot(model.nodes.x[n], model.nodes.y[n]));
  return res;
}

}  // namespace rb::fem::verification
