#include "modules/fem/fem_module.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <sstream>
#include <stdexcept>

#include "engine/errors.hpp"
#include "modules/fem/errors.hpp"
#include "modules/fem/parallel.hpp"

namespace rb::fem {
namespace {

constexpr double kPi = std::numbers::pi;

std::string list(const std::vector<std::string>& names) {
  std::string s;
  for (const auto& n : names) s += (s.empty() ? "" : ", ") + n;
  return s;
}

template <class Map>
std::vector<std::string> keys_of(const Map& m) {
  std::vector<std::string> k;
  for (const auto& [name, v] : m) k.push_back(name);
  return k;
}

/// A time history block: {"kind": "constant" | "ramp" | "pulse" | "table", ...}, values in the
/// unit given by `unit` (the key suffix, e.g. "pa" or "m_per_s").
TimeHistory read_history(const CaseNode& h, const std::string& unit) {
  const std::string kind = h.choice("kind", {"constant", "ramp", "pulse", "table"});
  if (kind == "constant") return TimeHistory::constant(h.number("value_" + unit, any_number()));
  if (kind == "ramp")
    return TimeHistory::ramp(h.number("value_" + unit, any_number()),
                             h.number("ramp_time_s", positive()));
  if (kind == "pulse")
    return TimeHistory::pulse(h.number("peak_" + unit, any_number()),
                              h.number("rise_time_s", non_negative()),
                              h.number("decay_time_s", positive()));
  const auto t = h.numbers("times_s", 0, any_number());
  const auto v = h.numbers("values_" + unit, 0, any_number());
  if (t.empty()) h.fail("times_s", "give at least one time");
  if (v.size() != t.size())
    h.fail("values_" + unit, "must have as many entries as times_s (" + std::to_string(t.size()) +
                                 "), got " + std::to_string(v.size()));
  for (std::size_t k = 1; k < t.size(); ++k)
    if (!(t[k] > t[k - 1]))
      h.fail("times_s", "must increase strictly; entry " + std::to_string(k) + " is not after " +
                            "the one before it");
  return TimeHistory(t, v);
}

Material read_material(const CaseNode& m) {
  const std::string model = m.choice("model", {"elastic", "j2_plastic"});
  const MaterialKind kind = model == "elastic" ? MaterialKind::kElastic : MaterialKind::kJ2Plastic;
  const double rho = m.number("density_kg_per_m3", positive());
  const double e = m.number("youngs_modulus_pa", positive());
  const double nu = m.number("poisson_ratio", {-1.0, 0.5, true, true});
  const double sy = kind == MaterialKind::kJ2Plastic ? m.number("yield_stress_pa", positive()) : 0;
  Material mat = make_material(kind, rho, e, nu, sy);
  mat.hourglass_coefficient =
      m.number_or("hourglass_coefficient", mat.hourglass_coefficient, between(0.0, 10.0));
  return mat;
}

}  // namespace

FemModule::FemModule(const CaseNode& node, Scene& scene) : scene_(scene) {
  // Materials, by name (a JSON object: its keys come back sorted, so indices are stable).
  std::vector<Material> materials;
  const CaseNode mats = node.object("materials");
  for (const auto& name : mats.keys()) {
    material_names_.push_back(name);
    materials.push_back(read_material(mats.object(name)));
  }
  if (materials.empty()) mats.fail("", "define at least one material");
  if (materials.size() > 65535) mats.fail("", "at most 65535 materials");

  // Mesh.
  const CaseNode mn = node.object("mesh");
  const std::string shape = mn.choice("shape", {"ring", "rectangle"});
  const std::string mat_name = mn.choice("material", material_names_);
  const auto mat_index = static_cast<std::uint16_t>(
      std::find(material_names_.begin(), material_names_.end(), mat_name) -
      material_names_.begin());
  Mesh mesh;
  std::vector<double> mesh_center{0.0, 0.0};
  std::ostringstream summary;
  summary.precision(6);
  if (shape == "ring") {
    RingSpec s;
    s.inner_radius_m = mn.number("inner_radius_m", positive());
    s.outer_radius_m = mn.number("outer_radius_m", positive());
    if (!(s.outer_radius_m > s.inner_radius_m))
      mn.fail("outer_radius_m", "must be larger than inner_radius_m");
    s.elements_through = static_cast<int>(mn.integer("elements_through", between(1, 1e5)));
    s.elements_around = static_cast<int>(mn.integer("elements_around", between(1, 1e7)));
    if (mn.has("sector_deg")) {
      const auto sec = mn.numbers("sector_deg", 2, between(-720, 720));
      if (!(sec[1] > sec[0] && sec[1] - sec[0] <= 360))
        mn.fail("sector_deg", "must be [start, end] with start < end <= start + 360");
      s.start_angle_rad = sec[0] * kPi / 180;
      s.end_angle_rad = sec[1] * kPi / 180;
    } else if (s.elements_around < 3) {
      mn.fail("elements_around", "a full ring needs at least 3 elements around");
    }
    const auto c = mn.has("center_m") ? mn.numbers("center_m", 2, any_number())
                                      : std::vector<double>{0.0, 0.0};
    s.center_x_m = c[0];
    s.center_y_m = c[1];
    mesh_center = c;
    s.material = mat_index;
    mesh = make_ring(s);
    summary << "ring r = " << s.inner_radius_m << ".." << s.outer_radius_m << " m, "
            << s.elements_through << " x " << s.elements_around << " elements";
  } else {
    const auto lo = mn.numbers("min_m", 2, any_number());
    const auto hi = mn.numbers("max_m", 2, any_number());
    if (!(hi[0] > lo[0] && hi[1] > lo[1]))
      mn.fail("max_m", "must exceed min_m in both coordinates");
    RectangleSpec s;
    s.x0_m = lo[0];
    s.y0_m = lo[1];
    s.length_x_m = hi[0] - lo[0];
    s.length_y_m = hi[1] - lo[1];
    s.elements_x = static_cast<int>(mn.integer("elements_x", between(1, 1e7)));
    s.elements_y = static_cast<int>(mn.integer("elements_y", between(1, 1e7)));
    s.material = mat_index;
    mesh = make_rectangle(s);
    summary << "rectangle " << s.length_x_m << " x " << s.length_y_m << " m, " << s.elements_x
            << " x " << s.elements_y << " elements";
  }
  if (mesh.element_count() > 20'000'000)
    mn.fail(shape == "ring" ? "elements_around" : "elements_x",
            "more than 20,000,000 elements; use a coarser mesh");
  mesh_summary_ = summary.str();
  const auto node_sets = keys_of(mesh.node_sets);
  const auto edge_sets = keys_of(mesh.edge_sets);

  // Numerical controls.
  Controls controls;
  if (auto bv = node.object_opt("bulk_viscosity")) {
    controls.bulk_viscosity_linear = bv->number_or("linear", 0.06, non_negative());
    controls.bulk_viscosity_quadratic = bv->number_or("quadratic", 1.5, non_negative());
  }
  controls.mass_damping_per_s = node.number_or("mass_damping_per_s", 0.0, non_negative());
  safety_factor_ = node.number_or("safety_factor", controls.safety_factor, {0.0, 1.0, true, false});
  controls.safety_factor = safety_factor_;
  if (auto q = node.object_opt("quality")) {
    controls.limits.min_angle_deg = q->number_or("min_angle_deg", 10.0, {0.0, 90.0, false, true});
    controls.limits.max_angle_deg =
        q->number_or("max_angle_deg", 170.0, {90.0, 180.0, true, false});
    controls.limits.max_aspect = q->number_or("max_aspect", 20.0, at_least(1.0));
  }

  model_ =
      std::make_unique<Model>(mesh, materials, controls, &scene_.fem_nodes, &scene_.fem_elements);

  // Loads and constraints.
  if (node.has("pressure"))
    for (const auto& p : node.objects("pressure")) {
      const std::string set = p.choice("edge_set", edge_sets);
      model_->add_pressure(mesh.edge_sets.at(set), read_history(p.object("history"), "pa"));
    }
  if (node.has("support"))
    for (const auto& s : node.objects("support")) {
      const std::string set = s.choice("edge_set", edge_sets);
      double k, c;
      if (auto m = s.object_opt("medium")) {
        // Granite-like surroundings: the dashpot of its P-wave impedance and the static spring
        // 2 mu / a of a cylindrical cavity of radius a.
        const Material med =
            make_material(MaterialKind::kElastic, m->number("density_kg_per_m3", positive()),
                          m->number("youngs_modulus_pa", positive()),
                          m->number("poisson_ratio", {-1.0, 0.5, true, true}));
        const double a = m->number("cavity_radius_m", positive());
        k = 2.0 * med.shear_modulus_pa / a;
        c = med.density_kg_per_m3 * med.dilatational_speed_m_per_s();
      } else {
        k = s.number("stiffness_pa_per_m", non_negative());
        c = s.number("impedance_pa_s_per_m", non_negative());
      }
      model_->add_support(mesh.edge_sets.at(set), k, c);
    }
  if (node.has("velocity"))
    for (const auto& v : node.objects("velocity")) {
      const std::string set = v.choice("node_set", node_sets);
      const std::string dir = v.choice("direction", {"x", "y", "radial"});
      // Radial directions point away from the given centre, by default the ring's centre.
      double cx = mesh_center[0], cy = mesh_center[1];
      if (dir == "radial" && v.has("center_m")) {
        const auto c = v.numbers("center_m", 2, any_number());
        cx = c[0];
        cy = c[1];
      }
      const Direction d = dir == "x"   ? Direction::kX
                          : dir == "y" ? Direction::kY
                                       : Direction::kRadial;
      try {
        model_->prescribe_velocity(mesh.node_sets.at(set), d,
                                   read_history(v.object("history"), "m_per_s"), cx, cy);
      } catch (const std::invalid_argument& e) {
        v.fail("center_m", e.what());
      }
    }
  if (node.has("initial_velocity_m_per_s")) {
    const auto v0 = node.numbers("initial_velocity_m_per_s", 2, any_number());
    std::fill(model_->nodes.vx.begin(), model_->nodes.vx.end(), v0[0]);
    std::fill(model_->nodes.vy.begin(), model_->nodes.vy.end(), v0[1]);
  }

  // Work diagnostics (Eq. 12) per node set; all of the mesh's sets by default.
  std::vector<std::string> chosen = node_sets;
  if (node.has("work_sets")) {
    const auto& raw = node.raw("work_sets");
    chosen.clear();
    if (!raw.is_array()) node.fail("work_sets", "must be an array of node set names");
    for (const auto& item : raw) {
      if (!item.is_string() || !mesh.node_sets.count(item.get<std::string>()))
        node.fail("work_sets",
                  "unknown node set " + item.dump() + "; available: " + list(node_sets));
      chosen.push_back(item.get<std::string>());
    }
  }
  for (const auto& s : chosen) work_sets_.emplace_back(s, mesh.node_sets.at(s));

  try {
    model_->initialize(0.0);
  } catch (const NumericalStop& e) {
    throw InputError(mn.key_path("shape") + ": the initial mesh is outside the quality limits (" +
                     e.what() +
                     "); make the elements closer to square (elements_through / "
                     "elements_around) or widen modules.fem.quality");
  }
}

void FemModule::attach(StepGraph& g) {
  g.add(Stage::kPredict, "fem.predict", {"fem_nodes.force", "fem_nodes.velocity"},
        {"fem_nodes.position", "fem_nodes.velocity", "fem_nodes.coupling_force"},
        [this](const StepContext& c) { predict_stage(c.t_s); });
  g.add(Stage::kForces, "fem.elements_and_loads", {"fem_nodes.position", "fem_nodes.velocity"},
        {"fem_elements.state", "fem_elements.force", "fem_nodes.external_force"},
        [this](const StepContext&) { model_->compute_forces(sub_t_s_, sub_dt_s_); });
  g.add(Stage::kGather, "fem.gather", {"fem_elements.force"}, {"fem_nodes.force"},
        [this](const StepContext&) { model_->gather_forces(); });
  g.add(Stage::kIntegrate, "fem.integrate",
        {"fem_nodes.force", "fem_nodes.external_force", "fem_nodes.coupling_force"},
        {"fem_nodes.velocity", "fem_nodes.work"},
        [this](const StepContext&) { model_->integrate(sub_t_s_, sub_dt_s_); });
  g.add(Stage::kDiagnostics, "fem.health", {"fem_nodes.position", "fem_elements.state"}, {},
        [this](const StepContext& c) { check_health(c.t_s + dt_s_); });
}

void FemModule::predict_stage(double t_s) {
  const double crit = model_->critical_dt_s();
  const double need = std::ceil(dt_s_ / crit * (1.0 - 1e-12));
  if (!(need <= kMaxSubsteps)) {
    const std::size_t e = model_->limiting_element();
    double cx = 0, cy = 0;
    model_->element_centroid(e, cx, cy);
    std::ostringstream os;
    os.precision(6);
    os << "fem: the stable step fell to " << crit << " s at t = " << t_s << " s (element " << e
       << ", centroid (" << cx << ", " << cy << ") m, area " << model_->element_area_m2(e)
       << " m^2): more than " << kMaxSubsteps << " substeps of the step " << dt_s_ << " s";
    throw NumericalStop(os.str());
  }
  substeps_ = std::max(1, static_cast<int>(need));
  max_substeps_ = std::max(max_substeps_, substeps_);
  sub_dt_s_ = dt_s_ / substeps_;
  for (int k = 0; k + 1 < substeps_; ++k) {
    const double t = t_s + k * sub_dt_s_;
    model_->predict(t, sub_dt_s_, false);
    model_->compute_forces(t, sub_dt_s_);
    model_->gather_forces();
    model_->integrate(t, sub_dt_s_);
    model_->check_health(t + sub_dt_s_);
  }
  sub_t_s_ = t_s + (substeps_ - 1) * sub_dt_s_;
  model_->predict(sub_t_s_, sub_dt_s_, true);
}

void FemModule::check_health(double t_s) const {
  model_->check_health(t_s);
}

void FemModule::declare_output(ResultFile& out) {
  for (const char* n : {"kinetic_energy_j", "elastic_energy_j", "plastic_work_j",
                        "hourglass_work_j", "viscous_work_j", "damping_work_j", "external_work_j"})
    out.add_series_column(std::string("fem.") + n, "J/m");
  out.add_series_column("fem.energy_error", "1");
  for (const auto& [name, set] : work_sets_)
    out.add_series_column("fem.work_" + name + "_j", "J/m");
  out.add_series_column("fem.max_plastic_strain", "1");
  out.add_series_column("fem.critical_dt_s", "s");
  out.add_series_column("fem.substeps", "1");

  const auto& ns = model_->nodes;
  node_frames_ = out.add_frame_set("fem_nodes", ns.size());
  for (const auto& [n, u] :
       std::vector<std::pair<std::string, std::string>>{{"x_m", "m"},
                                                        {"y_m", "m"},
                                                        {"vx_m_per_s", "m/s"},
                                                        {"vy_m_per_s", "m/s"},
                                                        {"fx_coupling_n_per_m", "N/m"},
                                                        {"fy_coupling_n_per_m", "N/m"}})
    out.add_frame_field(node_frames_, n, u);
  out.set_frame_geometry(node_frames_, "x_m", "y_m");
  element_frames_ = out.add_frame_set("fem_elements", model_->elements.size());
  for (const auto& [n, u] :
       std::vector<std::pair<std::string, std::string>>{{"x_m", "m"},
                                                        {"y_m", "m"},
                                                        {"sxx_pa", "Pa"},
                                                        {"syy_pa", "Pa"},
                                                        {"sxy_pa", "Pa"},
                                                        {"szz_pa", "Pa"},
                                                        {"von_mises_pa", "Pa"},
                                                        {"plastic_strain", "1"}})
    out.add_frame_field(element_frames_, n, u);
  out.set_frame_geometry(element_frames_, "x_m", "y_m");
  const auto& conn = model_->elements.conn;
  std::vector<double> c(conn.begin(), conn.end());
  out.write_static("fem_connectivity", c, "node index, 4 per element, counter-clockwise");
  std::vector<double> x0(ns.x0.begin(), ns.x0.end()), y0(ns.y0.begin(), ns.y0.end());
  out.write_static("fem_x0_m", x0, "m");
  out.write_static("fem_y0_m", y0, "m");
}

double FemModule::energy_error() const {
  const Energies en = model_->energies();
  // Scale: the energy passed through the mesh, sum over nodes of |int F . v dt|; a liner that
  // takes 750 J/m in and hands 750 J/m on to the rock has a net external work near zero, which
  // would make a poor denominator.
  const auto& w = model_->nodes.work_ext;
  const double throughput = ordered_sum(w.size(), [&](std::size_t b, std::size_t e) {
    double s = 0.0;
    for (std::size_t n = b; n < e; ++n) s += std::fabs(w[n]);
    return s;
  });
  const double stored =
      en.kinetic + en.elastic + en.plastic + en.hourglass + en.viscous + en.damping;
  energy_scale_j_ = std::max({energy_scale_j_, throughput, stored});
  return energy_scale_j_ > 0 ? en.balance_error() / energy_scale_j_ : 0.0;
}

void FemModule::sample_series(std::vector<double>& row) {
  const Energies en = model_->energies();
  for (double v :
       {en.kinetic, en.elastic, en.plastic, en.hourglass, en.viscous, en.damping, en.external_work})
    row.push_back(v);
  row.push_back(energy_error());
  for (const auto& [name, set] : work_sets_) row.push_back(model_->work_j(set));
  const auto& ep = model_->elements.eps_p;
  row.push_back(ep.empty() ? 0.0 : *std::max_element(ep.begin(), ep.end()));
  row.push_back(model_->critical_dt_s());
  row.push_back(substeps_);
}

void FemModule::write_frame(ResultFile& out, double t_s) {
  const auto& ns = model_->nodes;
  const std::size_t nn = ns.size();
  out.append_frame(node_frames_, t_s, {ns.x, ns.y, ns.vx, ns.vy, ns.fx_cpl, ns.fy_cpl});
  const auto& es = model_->elements;
  const std::size_t ne = es.size();
  frame_buffer_.assign(8 * ne, 0.0);
  double* f = frame_buffer_.data();
  for (std::size_t e = 0; e < ne; ++e) {
    model_->element_centroid(e, f[e], f[ne + e]);
    f[2 * ne + e] = es.sxx[e];
    f[3 * ne + e] = es.syy[e];
    f[4 * ne + e] = es.sxy[e];
    f[5 * ne + e] = es.szz[e];
    f[6 * ne + e] = von_mises_pa(model_->element_stress(e));
    f[7 * ne + e] = es.eps_p[e];
  }
  std::vector<std::span<const double>> fields;
  for (int k = 0; k < 8; ++k) fields.emplace_back(f + k * ne, ne);
  out.append_frame(element_frames_, t_s, fields);
  (void)nn;
}

void FemModule::hash_state(StateHasher& h) const {
  const auto& ns = model_->nodes;
  const auto& es = model_->elements;
  for (const auto* v : {&ns.x, &ns.y, &ns.vx, &ns.vy, &ns.work_ext}) h.add(*v);
  for (const auto* v : {&es.sxx, &es.syy, &es.sxy, &es.szz, &es.eps_p, &es.hg_qx, &es.hg_qy,
                        &es.e_stress_work, &es.e_plastic, &es.e_hourglass, &es.e_viscous})
    h.add(*v);
}

void FemModule::summarize(nlohmann::json& out) const {
  const Energies en = model_->energies();
  out["nodes"] = model_->nodes.size();
  out["elements"] = model_->elements.size();
  out["kinetic_energy_j"] = en.kinetic;
  out["elastic_energy_j"] = en.elastic;
  out["plastic_work_j"] = en.plastic;
  out["hourglass_work_j"] = en.hourglass;
  out["viscous_work_j"] = en.viscous;
  out["damping_work_j"] = en.damping;
  out["external_work_j"] = en.external_work;
  out["energy_balance_error"] = energy_error();
  for (const auto& [name, set] : work_sets_) out["work_j"][name] = model_->work_j(set);
  const auto& ep = model_->elements.eps_p;
  out["max_plastic_strain"] = ep.empty() ? 0.0 : *std::max_element(ep.begin(), ep.end());
  out["critical_dt_s"] = model_->critical_dt_s();
  out["max_substeps"] = max_substeps_;
}

nlohmann::json FemModule::describe() const {
  nlohmann::json j;
  j["mesh"] = mesh_summary_;
  j["nodes"] = model_->nodes.size();
  j["elements"] = model_->elements.size();
  for (std::size_t k = 0; k < material_names_.size(); ++k) {
    const Material& m = model_->materials()[k];
    j["materials"][material_names_[k]] = {
        {"model", m.kind == MaterialKind::kElastic ? "elastic" : "j2_plastic"},
        {"dilatational_speed_m_per_s", m.dilatational_speed_m_per_s()},
        {"hourglass_coefficient", m.hourglass_coefficient}};
  }
  j["critical_dt_s"] = model_->critical_dt_s();
  j["safety_factor"] = safety_factor_;
  std::vector<std::string> sets;
  for (const auto& [name, set] : work_sets_) sets.push_back(name);
  j["work_sets"] = sets;
  return j;
}

std::unique_ptr<Module> make_fem_module(const CaseNode& node, Scene& scene) {
  try {
    return std::make_unique<FemModule>(node, scene);
  } catch (const std::invalid_argument& e) {
    // Mesh or material validation below the case reader: name the block.
    throw InputError(node.path() + ": " + e.what());
  }
}

}  // namespace rb::fem
