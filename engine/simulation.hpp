#pragma once
// The run: reads the case, builds the modules the case declares, chooses the step, builds the
// step graph once and runs it to the end time, writing result.h5 and summary.json.
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "engine/case.hpp"
#include "engine/graph.hpp"
#include "engine/module.hpp"
#include "engine/scene.hpp"

namespace rb {

struct TimeControl {
  double end_s = 0.0;
  double dt_s = 0.0;           // the step used (adaptive: the first)
  double critical_dt_s = 0.0;  // min over modules, safety included
  bool dt_auto = true;
  /// Every module sub-cycles and time.dt_s is "auto": each step is the modules' smallest
  /// current critical step, the last one shortened (halved before it, if need be) to land on
  /// end_s; series and frames are written at the first step ending at or after each interval.
  bool adaptive = false;
};

struct OutputControl {
  double series_interval_s = 0.0;
  double frame_interval_s = 0.0;  // 0: no frames but the first and the last
  double progress_interval_wall_s = 2.0;
};

class Simulation {
 public:
  /// Builds everything from the case; throws InputError naming the key on bad input.
  Simulation(CaseReader& reader, const ModuleRegistry& registry);
  ~Simulation();

  /// Resolved set-up: modules, counts, time step, estimated cost.
  nlohmann::json describe() const;
  /// Runs to the end time, writing into out_dir. Returns the summary (also written as
  /// summary.json). A NumericalStop is rethrown after output and summary are written.
  nlohmann::json run(const std::filesystem::path& out_dir, int threads);

  Scene& scene() { return scene_; }
  const std::vector<std::unique_ptr<Module>>& modules() const { return modules_; }
  const TimeControl& time() const { return time_; }
  StepGraph& graph() { return graph_; }
  /// Runs engine step number `step` of a fixed-step run (t = step dt_s) without output: the
  /// fast level's substeps, then the slow level. For tests and benchmarks that look inside.
  void advance(std::int64_t step);
  std::uint64_t state_hash() const;
  /// Requests a clean stop at the end of the current step (signal handlers use it).
  static void request_stop();
  /// SIGINT and SIGTERM request a clean stop (idempotent; the CLI calls it first thing).
  static void install_signal_handlers();

 private:
  /// One slow step's fast substeps (Level::kFast), landing on t_s + dt_s.
  void run_fast_level(double t_s, double dt_s, std::int64_t step);

  Scene scene_;
  std::vector<std::unique_ptr<Module>> modules_;
  bool has_fast_ = false;
  /// The fast level's clock: the sum of its substeps (it may differ from the slow clock in the
  /// last bits; each level's tasks get their own).
  double fast_t_s_ = 0.0;
  std::int64_t substeps_total_ = 0;
  int substeps_max_ = 0;
  static constexpr int kMaxSubsteps = 100000;
  TimeControl time_;
  OutputControl output_;
  StepGraph graph_;
  nlohmann::json case_json_;
};

}  // namespace rb
