#pragma once
// The coupling module: forces between the stores of two other modules. Today the gas-disk
// contact (Lanari & Fakhimi 2015, Sec. 3): every smoothed gas particle is a small disk of
// contact radius r_c that the rock's disks push back with the case's law (gas_disk_law.hpp).
//
// Time levels. The contact forces are computed on the fast level, in every gas substep, with
// the gas at its predicted end-of-substep state and each disk where it is at that moment: the
// rock's leapfrog drifts every disk at its half-step velocity over the slow step, so a disk's
// position at time tau inside the step is x(t) + v(t + dt/2) (tau - t), exactly the path the
// slow drift takes. The gas gets the force at once (GasStore::fx_ext, in its kick-drift-kick
// integrator: half the substep now, half at the start of the next); the disks' share of the same
// impulses is summed per disk, in the same halves, and applied on the slow level as the disks'
// coupling force impulse / dt (DiskStore::fx_cpl). The two sides' impulses are equal and
// opposite to round-off over every slow step, so momentum is conserved exactly.
#include <cstdint>
#include <string>
#include <vector>

#include "engine/grid.hpp"
#include "engine/module.hpp"
#include "modules/coupling/gas_disk_law.hpp"

namespace rb::coupling {

class CouplingModule final : public Module {
 public:
  CouplingModule(const CaseNode& node, Scene& scene);

  std::string_view name() const override { return "coupling"; }
  /// The penalty spring's stable step while any pair is listed (infinite otherwise).
  double critical_dt_s() const override { return dt_bound_s_; }
  void set_dt_s(double dt_s) override { slow_dt_s_ = dt_s; }
  double dt_s() const override { return slow_dt_s_; }
  Level level() const override { return Level::kFast; }
  void attach(StepGraph& graph) override;
  void declare_output(ResultFile& out) override;
  void sample_series(std::vector<double>& row) override;
  void write_frame(ResultFile&, double) override {}
  void hash_state(StateHasher& h) const override;
  void summarize(nlohmann::json& out) const override;
  double entities() const override { return 0.0; }
  double ns_per_entity_step() const override { return 0.0; }
  double entity_steps(std::int64_t) const override { return 0.0; }
  nlohmann::json describe() const override;

  /// Fast level: the contact forces at the end of the substep c (gas on the gas store, the
  /// disks' share into their impulse).
  void gas_disk_forces(const StepContext& c);
  /// Slow level: the step's impulse on each disk as its coupling force.
  void apply_impulse(const StepContext& c);

  // Diagnostics.
  std::size_t pairs() const { return pg_.size(); }
  std::size_t active_contacts() const { return active_; }
  /// Largest penetration over the disk's radius since the start.
  double max_penetration_ratio() const { return max_pen_run_; }
  double stored_energy_j() const { return stored_j_; }
  /// The contacts' work on the gas and on the rock, J/m, as each module measures it in its own
  /// integrator (Scene::ledger: sph.external_work_j, dem.coupling_work_j).
  double work_on_gas_j() const { return ledger("sph.external_work_j"); }
  double work_on_disks_j() const { return ledger("dem.coupling_work_j"); }
  /// Energy taken out by the contacts: -(work on gas + work on rock) - stored energy.
  double dissipated_energy_j() const { return -(work_on_gas_j() + work_on_disks_j()) - stored_j_; }
  double contact_radius_m(std::size_t g) const { return rc_[g]; }
  const GasDiskLaw& law() const { return law_; }

 private:
  void rebuild(double s_into_step);
  /// Bound on any disk's move since the build over this slow step; also sets the disks'
  /// largest speed.
  double disk_drift_bound(double slow_dt_s);
  /// The energy audit of summary.json and the series (fields of Scene::ledger).
  double audit_error() const;
  double ledger(const char* key) const;

  Scene& scene_;
  GasDiskLaw law_;
  double kn_pa_ = 0.0;
  double safety_ = 0.1;
  double max_penetration_ = 0.02;
  double skin_m_ = 0.0;
  double contact_factor_ = 0.5;
  double slow_dt_s_ = 0.0;
  double dt_bound_s_ = 0.0;
  std::vector<double> rc_;  ///< contact radius of each gas particle, m

  // Candidate pairs (gas g, disk d) within r_c + r_d + skin at the last build, sorted by (g, d).
  std::vector<std::uint32_t> pg_, pd_;
  std::vector<std::uint32_t> gas_first_;  ///< pairs of gas g: [gas_first_[g], gas_first_[g+1])
  Csr by_disk_;                           ///< pairs of disk d, increasing
  std::vector<std::uint32_t> pair_disks_; ///< disks with pairs, increasing index
  std::vector<double> fpx_, fpy_, delta_, energy_;  ///< per pair: force on the gas, penetration
  std::vector<double> xg_build_, yg_build_, xd_build_, yd_build_;
  std::uint64_t epoch_build_ = ~0ull;
  double disk_drift_ = 0.0;  ///< bound on any disk's move since the build, over this slow step
  double disk_drift_speed_ = 0.0;  ///< the disks' largest speed this slow step
  double gas_drift_ = 0.0;   ///< the gas's largest move since the build
  double r_min_ = 0.0;       ///< the smallest disk radius
  std::vector<double> scratch_x_, scratch_y_, scratch_r_;
  std::vector<std::uint32_t> scratch_subset_;
  std::int64_t rebuilds_ = 0;

  // Per disk id: the impulse of this slow step, and the force of the last substep (whose second
  // half the gas receives at the start of the next substep).
  std::vector<double> jx_, jy_, fx_prev_, fy_prev_;
  std::vector<std::uint32_t> prev_ids_;  ///< ids with a non-zero last force

  // Energies (J/m) and diagnostics.
  double stored_j_ = 0.0;
  std::size_t active_ = 0, active_max_ = 0;
  double max_pen_sample_ = 0.0, max_pen_run_ = 0.0;
  std::int64_t contact_substeps_ = 0;
};

std::unique_ptr<Module> make_coupling_module(const CaseNode& node, Scene& scene);

}  // namespace rb::coupling
