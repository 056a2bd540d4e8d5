#pragma once
// Builds a Simulation from an in-memory case and steps it, for tests that look inside.
#include <memory>

#include <nlohmann/json.hpp>

#include "engine/simulation.hpp"
#include "modules/dem/dem_module.hpp"
#include "modules/registry.hpp"

namespace rb::test {

class Stepper {
 public:
  explicit Stepper(const nlohmann::json& doc) {
    CaseReader reader(doc);
    sim_ = std::make_unique<Simulation>(reader, module_registry());
  }
  Simulation& sim() { return *sim_; }
  dem::DemModule& dem() { return dynamic_cast<dem::DemModule&>(*sim_->modules().at(0)); }
  double dt() const { return sim_->time().dt_s; }
  double t() const { return static_cast<double>(step_) * dt(); }
  void step(std::int64_t n = 1) {
    for (std::int64_t k = 0; k < n; ++k) {
      sim_->advance(step_);
      ++step_;
    }
  }

 private:
  std::unique_ptr<Simulation> sim_;
  std::int64_t step_ = 0;
};

/// The paper's 1x rock contact block.
inline nlohmann::json rock_contact(double strength_factor = 1.0) {
  return {{"kn_pa", 6.2e10},           {"ks_pa", 3.54e10},
          {"normal_bond_n_per_m", 10.5e3}, {"shear_bond_n_per_m", 105e3},
          {"friction", 0.5},           {"strength_factor", strength_factor}};
}

inline nlohmann::json disc_specimen(double diameter_m, double borehole_m, int seed = 1) {
  return {{"shape", "disc"},          {"diameter_m", diameter_m},
          {"borehole_diameter_m", borehole_m}, {"radius_min_m", 0.34e-3},
          {"radius_max_m", 0.51e-3},  {"seed", seed}};
}

/// "loading": a radial velocity kick of the disks within outer_radius_m of the centre.
inline nlohmann::json centre_kick(double outer_radius_m, double v_m_per_s) {
  const nlohmann::json region = {
      {"shape", "annulus"}, {"center_m", {0, 0}}, {"outer_radius_m", outer_radius_m}};
  return {{"initial_velocity", {{{"region", region}, {"radial_velocity_m_per_s", v_m_per_s}}}}};
}

inline nlohmann::json dem_case(nlohmann::json dem, double end_s, nlohmann::json dt = "auto") {
  return {{"modules", {{"dem", std::move(dem)}}},
          {"time", {{"end_s", end_s}, {"dt_s", std::move(dt)}}},
          {"output", {{"series_interval_s", end_s / 10}}}};
}

}  // namespace rb::test
