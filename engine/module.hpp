#pragma once
// A physics module: owns its laws, its loops and its step size; attaches tasks to the step
// graph; declares and writes its own output. The engine knows modules only through this
// interface and the registry the application passes in.
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "engine/case.hpp"
#include "engine/graph.hpp"
#include "engine/output.hpp"
#include "engine/scene.hpp"
#include "engine/soa.hpp"

namespace rb {

class Module {
 public:
  virtual ~Module() = default;
  virtual std::string_view name() const = 0;

  /// The module's own stability limit, s, safety factor included.
  virtual double critical_dt_s() const = 0;
  /// Sets the step this module's integration uses (every step, when the run is adaptive).
  virtual void set_dt_s(double dt_s) = 0;
  virtual double dt_s() const = 0;
  /// The time level the module's stability limit bounds. A slow module (the rock, the liner)
  /// bounds the engine step; a fast one (the gas, the gas-solid contacts) bounds the substeps
  /// the engine runs its fast tasks in, inside each engine step (ARCHITECTURE.md, Time levels).
  /// When every module of a case is fast and time.dt_s is "auto", the run is adaptive: each
  /// engine step is the smallest current critical_dt_s (Simulation).
  virtual Level level() const { return Level::kSlow; }

  /// Adds the module's tasks to the stages of the step.
  virtual void attach(StepGraph& graph) = 0;

  /// Declares series columns, frame sets and logs; called once before the file starts.
  virtual void declare_output(ResultFile& out) = 0;
  /// Appends the module's series values, in declared order.
  virtual void sample_series(std::vector<double>& row) = 0;
  virtual void write_frame(ResultFile& out, double t_s) = 0;
  /// Writes events gathered since the last call (e.g. cracks). Called every step.
  virtual void write_events(ResultFile&) {}

  /// Bytes of the physical state, in stable-id order.
  virtual void hash_state(StateHasher& h) const = 0;
  virtual void summarize(nlohmann::json& out) const = 0;
  /// Estimated cost of one step, in entity-steps (for `rockblast check`).
  virtual double entities() const = 0;
  /// Wall time of one entity-step on two threads of the reference machine, ns, as measured in
  /// bench/RESULTS.md: with entities() the estimate of the run's wall time `rockblast check`
  /// gives. A disk-step and a gas particle-step differ by about eight times.
  virtual double ns_per_entity_step() const = 0;
  /// Entity-steps computed in the first `engine_steps` steps of the run, substeps included.
  virtual double entity_steps(std::int64_t engine_steps) const {
    return entities() * static_cast<double>(engine_steps);
  }
  /// Describes the resolved set-up (counts, parameters) for `rockblast check` and the log.
  virtual nlohmann::json describe() const = 0;
  /// Non-empty when the module has finished what the case asked of it (e.g. a laboratory test
  /// past its peak): the run then ends cleanly after this step, as completed, with the reason.
  virtual std::string stop_reason() const { return {}; }
};

using ModuleFactory = std::function<std::unique_ptr<Module>(const CaseNode&, Scene&)>;

struct ModuleEntry {
  std::string name;
  std::string summary;
  ModuleFactory make;
};

/// The modules an application offers, in the fixed order they are built and stepped.
using ModuleRegistry = std::vector<ModuleEntry>;

}  // namespace rb
