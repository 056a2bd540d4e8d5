#pragma once
// The bonded-disk rock (Lanari & Fakhimi 2015, §2.1): disks with translation and rotation,
// the contact bond law of contact_law.hpp on every candidate pair of a Verlet neighbour list,
// cracks logged where bonds fail, and prescribed loads. Stepped with velocity Verlet
// in its leapfrog form (half-step velocities, one kick per step), symplectic for the elastic
// part so that energy is conserved to O(dt^2).
#include <memory>
#include <vector>

#include "engine/grid.hpp"
#include "engine/module.hpp"
#include "modules/dem/contact_law.hpp"
#include "modules/dem/lab_test.hpp"
#include "modules/dem/loading.hpp"
#include "modules/dem/packing.hpp"
#include "modules/dem/walls.hpp"

namespace rb::dem {

/// A straight joint: contacts whose centre line crosses it take the joint material.
struct Joint {
  double px, py;  // a point on the joint, m
  double dx, dy;  // unit direction
};

struct VelocityGroup {
  Region region;
  bool radial = false;
  double vx = 0, vy = 0, v_radial = 0;
  std::vector<std::uint32_t> disks;  // current indices
};

class DemModule final : public Module {
 public:
  DemModule(const CaseNode& node, Scene& scene);

  std::string_view name() const override { return "dem"; }
  double critical_dt_s() const override { return critical_dt_s_; }
  void set_dt_s(double dt_s) override { dt_s_ = dt_s; }
  double dt_s() const override { return dt_s_; }
  void attach(StepGraph& graph) override;
  void declare_output(ResultFile& out) override;
  void sample_series(std::vector<double>& row) override;
  void write_frame(ResultFile& out, double t_s) override;
  void write_events(ResultFile& out) override;
  void hash_state(StateHasher& h) const override;
  void summarize(nlohmann::json& out) const override;
  double entities() const override { return static_cast<double>(disks_.size()); }
  /// 25.8 ns intact, 34.3 ns while cracking (bench/RESULTS.md, whole cases).
  double ns_per_entity_step() const override { return 30.0; }
  nlohmann::json describe() const override;
  std::string stop_reason() const override;

  // ---- the stages, public so tests and benchmarks can time and drive them one by one ----
  void predict();                 // drift (and the initial half kick on the first call)
  void update_neighbours();       // rebuild the candidate list when the skin is used up
  void contact_forces();          // the law on every candidate pair
  void external_loads(double t_s);  // borehole pressure into fx_ext / fy_ext
  void gather();                  // per-disk sums in fixed order
  void finish_step(double t_end_s);  // work of the loads, kick
  void collect_cracks(double t_s);
  void check_health(double t_s);
  /// Rebuilds the candidate list now (and optionally reorders disks along a Morton curve).
  void rebuild_neighbours(bool reorder);

  // ---- diagnostics ----
  double kinetic_energy() const;
  double strain_energy() const;
  double dissipated_energy() const { return dissipated_j_ + walls_.dissipated_j(); }
  double external_work() const { return external_work_j_; }
  /// The part of external_work() the coupling slot did (the gas on the rock).
  double coupling_work() const { return coupling_work_j_; }
  /// (kinetic + strain + dissipated - external work - initial) / max(initial, external work).
  double energy_error() const;
  std::size_t tensile_cracks() const { return tensile_cracks_; }
  std::size_t shear_cracks() const { return shear_cracks_; }
  std::size_t gas_tensile_cracks() const { return gas_tensile_cracks_; }
  std::size_t gas_shear_cracks() const { return gas_shear_cracks_; }
  std::size_t bonded_contacts() const;
  std::size_t neighbour_rebuilds() const { return rebuilds_; }
  const PackingStats& packing_stats() const { return packing_stats_; }
  /// Mean stress of the contact forces over the specimen area, Pa (compression > 0).
  double mean_contact_stress_pa() const;
  const std::vector<ContactMaterial>& materials() const { return materials_; }
  const Walls& walls() const { return walls_; }
  /// The laboratory test of the case (lab_test), or null.
  const LabTest* lab_test() const { return lab_.get(); }

 private:
  void build_specimen(const CaseNode& node);
  void read_loading(const CaseNode& node);
  void setup_borehole_rays();
  void remap_after_reorder(std::span<const std::uint32_t> new_to_old);
  std::uint8_t contact_material(std::uint32_t a, std::uint32_t b) const;
  void kick(double dt);
  /// The rock's energy accounts into Scene::ledger.
  void post_ledger() const;
  /// Velocity (component 0, 1) or angular velocity (2) at the end of the last step; the store
  /// holds half-step velocities once the run has started.
  double sync_velocity(std::size_t d, int component) const {
    return half_kicked_velocity(d, component, -1.0);
  }
  /// The same inside finish_step, before the kick: v(t + dt) = v(t + dt/2) + a(t + dt) dt / 2.
  double end_velocity(std::size_t d, int component) const {
    return half_kicked_velocity(d, component, 1.0);
  }
  /// The stored velocity (component 0, 1, or 2 for omega) moved by sign half a kick of the
  /// step's force; the stored one itself before the run starts or for a prescribed disk.
  double half_kicked_velocity(std::size_t d, int component, double sign) const;
  bool started_ = false;

  Scene& scene_;
  DiskStore& disks_;
  ContactStore& contacts_;
  std::vector<ContactMaterial> materials_;  // [0] rock, [1] joint
  std::vector<Joint> joints_;
  double density_kg_per_m3_ = 2661.0;
  double damping_ = 0.0;
  double skin_m_ = 0.0;
  double bond_gap_tolerance_m_ = 0.0;
  double safety_factor_ = 0.25;
  int reorder_every_ = 32;
  double critical_dt_s_ = 0.0;
  double dt_s_ = 0.0;
  SpecimenShape shape_;
  PackingStats packing_stats_;

  // Neighbour list state.
  std::vector<std::uint32_t> as_i_;  // contacts [as_i_[d], as_i_[d+1]) have i == d
  Csr as_j_;                         // per disk: the contacts with j == d, increasing
  std::vector<double> x_ref_, y_ref_;  // positions at the last rebuild
  std::size_t rebuilds_ = 0;
  std::vector<std::uint8_t> block_broke_;  // per block of contacts: a bond failed this step
  std::vector<double> block_dissipated_;    // per block of contacts: energy dissipated this step
  static constexpr std::size_t kContactBlock = 1024;
  std::vector<double> moved_chunk_;  // per chunk of disks: largest squared displacement
  static constexpr std::size_t kDiskChunk = 2048;

  // Loads.
  bool has_pressure_ = false;
  PressurePulse pulse_;
  double borehole_radius_m_ = 0.0;
  int rays_ = 2048;
  std::vector<std::uint32_t> load_disk_;      // disks hit by rays (current indices)
  std::vector<double> load_ux_, load_uy_;     // sum of ray directions * R*dtheta per disk, m
  std::vector<VelocityGroup> prescribed_;
  std::vector<std::uint32_t> prescribed_disks_;  // all prescribed, sorted

  // Energy bookkeeping (J per metre of thickness).
  double dissipated_j_ = 0.0, external_work_j_ = 0.0, load_power_w_ = 0.0;
  double coupling_work_j_ = 0.0, coupling_power_w_ = 0.0;  // of the coupling slot
  double initial_energy_j_ = 0.0;
  std::vector<double> damping_scratch_;  // per-disk damping work of the current half kick

  // Cracks.
  std::size_t tensile_cracks_ = 0, shear_cracks_ = 0;
  std::size_t gas_tensile_cracks_ = 0, gas_shear_cracks_ = 0;  // of those, with gas (gas_touched)
  int crack_log_ = -1, frame_set_ = -1;
  struct PendingCracks {
    std::vector<double> t, x, y, angle, length, type, id_i, id_j, gas;
    void clear() {
      for (auto* v : {&t, &x, &y, &angle, &length, &type, &id_i, &id_j, &gas}) v->clear();
    }
  } pending_;
  std::vector<double> frame_buffer_;

  // Platens and other rigid walls (walls.hpp), and the laboratory test driving them.
  Walls walls_;
  std::unique_ptr<LabTest> lab_;
};

std::unique_ptr<Module> make_dem_module(const CaseNode& node, Scene& scene);

}  // namespace rb::dem
