#pragma once
// The smoothed-particle gas module: the solver of solver.hpp on the scene's gas store. Reads its
// case block strictly (keys in README.md), steps on the engine's fast level with its own
// adaptive stable step, attaches its stages to the step graph and writes particle frames and
// per-sample totals of mass, momentum and energy into result.h5.
#include <memory>
#include <string>
#include <vector>

#include "engine/module.hpp"
#include "modules/sph/cases.hpp"
#include "modules/sph/solver.hpp"

namespace rb::sph {

class SphModule final : public Module {
 public:
  SphModule(const CaseNode& node, Scene& scene);

  std::string_view name() const override { return "sph"; }
  double critical_dt_s() const override { return solver_->critical_dt_s(); }
  void set_dt_s(double dt_s) override { dt_s_ = dt_s; }
  double dt_s() const override { return dt_s_; }
  /// The gas steps on the fast level: its stable step bounds the engine's substeps.
  Level level() const override { return Level::kFast; }
  void attach(StepGraph& graph) override;
  void declare_output(ResultFile& out) override;
  void sample_series(std::vector<double>& row) override;
  void write_frame(ResultFile& out, double t_s) override;
  void hash_state(StateHasher& h) const override;
  void summarize(nlohmann::json& out) const override;
  /// The particles times the substeps an engine step of dt_s takes at the first stable step.
  double entities() const override;
  /// 190-270 ns per particle-step at the default 18 neighbours, about 1.3 times that at 29
  /// (Wendland C2) and with the Riemann force pass (bench/RESULTS.md, SPH).
  double ns_per_entity_step() const override;
  double entity_steps(std::int64_t) const override {
    return static_cast<double>(scene_.gas.count) * static_cast<double>(substeps_total_);
  }
  nlohmann::json describe() const override;

  /// Predict stage of a fast substep: half kick, drift, predicted v and u (GasDynamics::predict).
  void predict_substep(const StepContext& c);
  void check_health() const;
  void integrate_substep();
  /// Work of the external forces in one half kick of length `half`, s (before the first half
  /// kick of a substep, or after the second).
  double external_kick_work(double half, bool after) const;
  GasDynamics& solver() { return *solver_; }
  std::int64_t substeps_total() const { return substeps_total_; }

 private:
  /// The gas's energy accounts into Scene::ledger.
  void post_ledger(const Totals& t) const;

  Scene& scene_;
  std::vector<Eos> eos_;
  std::vector<std::string> material_names_;
  std::unique_ptr<GasDynamics> solver_;
  double dt_s_ = 0.0;
  std::int64_t substeps_total_ = 0;
  int substeps_last_ = 0, substeps_max_ = 0;
  double external_work_j_ = 0.0;
  double last_dt_ = 0.0;
  Totals initial_;
  // For verification set-ups: what to compare with at the end.
  std::string setup_kind_;
  cases::TubeSpec tube_;
  cases::BlastWavesSpec blasts_;
  int blasts_reference_cells_ = 0;
  cases::SedovSpec sedov_;
  std::vector<double> sedov_initial_r2_;  ///< by particle id, for the moment blast radius
  cases::ChargeSpec charge_;
  cases::GreshoSpec gresho_;
  cases::NohSpec noh_;
  cases::SquareSpec square_;
  cases::ShearSpec shear_;
  double shear_fit_from_s_ = 0.0;          ///< the growth fit's first sample time
  double shear_linear_rate_ = 0.0;         ///< linear theory's growth rate, 1/s
  std::vector<double> shear_t_, shear_a_;  ///< series samples of the v_y mode
  std::size_t square_dense_ = 0;   ///< the dense gas: ids [0, square_dense_)
  double square_initial_ = 0.0;    ///< squareness of the dense gas at the start
  double gresho_initial_l_ = 0.0;  ///< angular momentum of the vortex at the start
  int frames_ = -1;
  std::vector<double> buf_, x_out_, y_out_;  ///< ids; positions wrapped into periodic boxes
};

std::unique_ptr<Module> make_sph_module(const CaseNode& node, Scene& scene);

}  // namespace rb::sph
