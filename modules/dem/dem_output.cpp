// The rock module's reporting: output declared and written (series, frames, the crack log),
// its energies and diagnostics, the state hash, the summary and the description. The stepping
// is in dem_module.cpp.
#include "modules/dem/dem_module.hpp"

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "engine/parallel.hpp"

namespace rb::dem {

void DemModule::declare_output(ResultFile& out) {
  for (const char* name : {"tensile_cracks", "shear_cracks", "bonded_contacts"})
    out.add_series_column(std::string("dem.") + name, "1");
  for (const char* name : {"kinetic_energy_j", "strain_energy_j", "dissipated_energy_j",
                           "external_work_j"})
    out.add_series_column(std::string("dem.") + name, "J/m");
  out.add_series_column("dem.energy_error", "1");
  if (scene_.disks_coupled) {
    for (const char* name : {"gas_tensile_cracks", "gas_shear_cracks"})
      out.add_series_column(std::string("dem.") + name, "1");
    out.add_series_column("dem.coupling_work_j", "J/m");
  }
  crack_log_ = out.add_log("cracks");
  for (const auto& [n, u] : std::vector<std::pair<std::string, std::string>>{
           {"time_s", "s"},
           {"x_m", "m"},
           {"y_m", "m"},
           {"angle_rad", "rad"},
           {"length_m", "m"},
           {"type", "1 tensile, 2 shear"},
           {"disk_i", "id"},
           {"disk_j", "id"},
           {"gas", "1 gas had touched either disk when the bond failed, 0 not"}})
    out.add_log_column(crack_log_, n, u);
  frame_set_ = out.add_frame_set("disks", disks_.size());
  for (const auto& [n, u] : std::vector<std::pair<std::string, std::string>>{{"x_m", "m"},
                                                                             {"y_m", "m"},
                                                                             {"vx_m_per_s", "m/s"},
                                                                             {"vy_m_per_s", "m/s"},
                                                                             {"radius_m", "m"},
                                                                             {"omega_rad_per_s", "rad/s"},
                                                                             {"broken_bonds", "1"}})
    out.add_frame_field(frame_set_, n, u);
  out.set_frame_geometry(frame_set_, "x_m", "y_m");
  std::vector<double> r(disks_.size());
  for (std::size_t d = 0; d < disks_.size(); ++d) r[disks_.id[d]] = disks_.radius_m[d];
  out.write_static("disk_radius_m", r, "m");
  walls_.declare_output(out);
  if (lab_) lab_->declare_output(out);
}

void DemModule::post_ledger() const {
  auto& L = scene_.ledger;
  L["dem.initial_j"] = initial_energy_j_;
  L["dem.kinetic_j"] = kinetic_energy();
  L["dem.strain_j"] = strain_energy();
  L["dem.dissipated_j"] = dissipated_energy();
  L["dem.external_work_j"] = external_work_j_;
  L["dem.coupling_work_j"] = coupling_work_j_;
}

void DemModule::sample_series(std::vector<double>& row) {
  post_ledger();
  row.push_back(static_cast<double>(tensile_cracks_));
  row.push_back(static_cast<double>(shear_cracks_));
  row.push_back(static_cast<double>(bonded_contacts()));
  row.push_back(kinetic_energy());
  row.push_back(strain_energy());
  row.push_back(dissipated_energy());
  row.push_back(external_work_j_);
  row.push_back(energy_error());
  if (scene_.disks_coupled) {
    row.push_back(static_cast<double>(gas_tensile_cracks_));
    row.push_back(static_cast<double>(gas_shear_cracks_));
    row.push_back(coupling_work_j_);
  }
  walls_.sample_series(row);
  if (lab_) lab_->sample_series(row);
}

void DemModule::write_frame(ResultFile& out, double t_s) {
  const std::size_t n = disks_.size();
  frame_buffer_.assign(7 * n, 0.0);
  double* f = frame_buffer_.data();
  for (std::size_t d = 0; d < n; ++d) {
    const auto id = disks_.id[d];
    f[id] = disks_.x[d];
    f[n + id] = disks_.y[d];
    f[2 * n + id] = sync_velocity(d, 0);
    f[3 * n + id] = sync_velocity(d, 1);
    f[4 * n + id] = disks_.radius_m[d];
    f[5 * n + id] = sync_velocity(d, 2);
  }
  for (std::size_t c = 0; c < contacts_.size(); ++c)
    if ((contacts_.flags[c] & kWasBonded) && !(contacts_.flags[c] & kBonded)) {
      f[6 * n + disks_.id[contacts_.i[c]]] += 1;
      f[6 * n + disks_.id[contacts_.j[c]]] += 1;
    }
  std::vector<std::span<const double>> fields;
  for (int k = 0; k < 7; ++k) fields.emplace_back(f + k * n, n);
  out.append_frame(frame_set_, t_s, fields);
}

void DemModule::write_events(ResultFile& out) {
  if (lab_) lab_->write_events(out);
  if (pending_.t.empty()) return;
  out.append_log(crack_log_, {pending_.t, pending_.x, pending_.y, pending_.angle, pending_.length,
                              pending_.type, pending_.id_i, pending_.id_j, pending_.gas});
  pending_.clear();
}

double DemModule::kinetic_energy() const {
  return ordered_sum(disks_.size(), [&](std::size_t b, std::size_t e) {
    double s = 0;
    for (std::size_t d = b; d < e; ++d) {
      const double vx = sync_velocity(d, 0), vy = sync_velocity(d, 1), w = sync_velocity(d, 2);
      s += 0.5 * disks_.mass_kg[d] * (vx * vx + vy * vy) + 0.5 * disks_.inertia_kg_m2[d] * w * w;
    }
    return s;
  });
}

double DemModule::strain_energy() const {
  return walls_.strain_energy() + ordered_sum(contacts_.size(), [&](std::size_t b, std::size_t e) {
    double s = 0;
    for (std::size_t c = b; c < e; ++c)
      if (contacts_.flags[c] & kTouching)
        s += contact_energy(materials_[contacts_.material[c]], contacts_.fn[c], contacts_.fs[c]);
    return s;
  });
}

double DemModule::energy_error() const {
  const double total = kinetic_energy() + strain_energy() + dissipated_energy();
  const double scale = std::max({initial_energy_j_, external_work_j_, 1e-300});
  return (total - initial_energy_j_ - external_work_j_) / scale;
}

std::size_t DemModule::bonded_contacts() const {
  std::size_t n = 0;
  for (auto f : contacts_.flags) n += (f & kBonded) ? 1 : 0;
  return n;
}

double DemModule::mean_contact_stress_pa() const {
  // sigma = (1/A) sum_c f_c (x) l_c; the mean stress is half its trace (2D).
  double tr = 0;
  for (std::size_t c = 0; c < contacts_.size(); ++c) {
    if (!(contacts_.flags[c] & kTouching)) continue;
    const auto a = contacts_.i[c], b = contacts_.j[c];
    const double lx = disks_.x[b] - disks_.x[a], ly = disks_.y[b] - disks_.y[a];
    tr += contacts_.fx[c] * lx + contacts_.fy[c] * ly;
  }
  const double area = shape_.kind == SpecimenShape::Kind::kDisc || shape_.width_m > 0
                          ? specimen_area(shape_)
                          : 1.0;
  return 0.5 * tr / area;
}

void DemModule::hash_state(StateHasher& h) const {
  const std::size_t n = disks_.size();
  std::vector<double> buf(n);
  auto add_field = [&](const std::vector<double>& v) {
    for (std::size_t d = 0; d < n; ++d) buf[disks_.id[d]] = v[d];
    h.add(buf);
  };
  for (const auto* v : {&disks_.x, &disks_.y, &disks_.vx, &disks_.vy, &disks_.theta,
                        &disks_.omega})
    add_field(*v);
  h.add(contacts_.fn);
  h.add(contacts_.fs);
  h.add(contacts_.flags);
  h.add_value(tensile_cracks_);
  h.add_value(shear_cracks_);
  walls_.hash(h);
}

void DemModule::summarize(nlohmann::json& out) const {
  post_ledger();
  out["disks"] = disks_.size();
  out["contacts"] = contacts_.size();
  out["bonded_contacts"] = bonded_contacts();
  out["tensile_cracks"] = tensile_cracks_;
  out["shear_cracks"] = shear_cracks_;
  out["kinetic_energy_j"] = kinetic_energy();
  out["strain_energy_j"] = strain_energy();
  out["dissipated_energy_j"] = dissipated_energy();
  out["external_work_j"] = external_work_j_;
  out["energy_balance_error"] = energy_error();
  if (scene_.disks_coupled) {
    // Cracks between disks of which the gas had touched one by the time the bond failed.
    out["gas_tensile_cracks"] = gas_tensile_cracks_;
    out["gas_shear_cracks"] = gas_shear_cracks_;
    out["coupling_work_j"] = coupling_work_j_;
  }
  out["neighbour_rebuilds"] = rebuilds_;
  for (const auto& w : walls_.all())
    out["walls"][w.name] = {{"force_x_n_per_m", w.force_x}, {"force_y_n_per_m", w.force_y},
                            {"displacement_x_m", w.dx}, {"displacement_y_m", w.dy},
                            {"seated_disks", w.seats.size()}, {"touching", w.touching()}};
  if (lab_) out["lab_test"] = lab_->results(disks_, contacts_);
}

nlohmann::json DemModule::describe() const {
  nlohmann::json j;
  j["disks"] = disks_.size();
  j["candidate_contacts"] = contacts_.size();
  j["bonded_contacts"] = bonded_contacts();
  j["coordination_number"] = disks_.size() ? 2.0 * bonded_contacts() / disks_.size() : 0.0;
  j["solid_fraction"] = packing_stats_.solid_fraction;
  j["max_overlap_m"] = packing_stats_.max_overlap_m;
  j["fabric_anisotropy"] = packing_stats_.fabric_anisotropy;
  j["packing_seconds"] = packing_stats_.seconds;
  j["packing_from_cache"] = packing_stats_.from_cache;
  j["residual_mean_stress_pa"] = mean_contact_stress_pa();
  j["critical_dt_s"] = critical_dt_s_;
  j["safety_factor"] = safety_factor_;
  j["neighbour_skin_m"] = skin_m_;
  j["loaded_disks"] = load_disk_.size();
  j["prescribed_disks"] = prescribed_disks_.size();
  for (const auto& w : walls_.all())
    j["walls"][w.name] = {{"from_m", {w.ax, w.ay}}, {"to_m", {w.bx, w.by}},
                          {"velocity_m_per_s", {w.vx, w.vy}}, {"ramp_time_s", w.ramp_time_s},
                          {"seated_disks", w.seats.size()}, {"candidates", w.disk.size()}};
  return j;
}

}  // namespace rb::dem
