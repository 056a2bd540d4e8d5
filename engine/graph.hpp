#pragma once
// The step as a oneTBB flow graph. Modules attach coarse tasks to a fixed sequence of named
// stages and declare which fields each task reads and writes; the graph is built once from
// the tasks of the case's modules and then run every step. Tasks of one stage run
// concurrently, so two tasks of a stage may not write the same field (checked at build).
#include <array>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

namespace rb {

enum class Stage : int {
  kPredict,      // drift (positions from velocities)
  kGrid,         // neighbour structures
  kForces,       // per-pair / per-element forces of each module
  kCoupling,     // forces between modules
  kGather,       // per-entity sums of per-pair forces, in fixed order
  kIntegrate,    // kick (velocities from forces), module state updates
  kDiagnostics,  // health checks, energies
  kOutput,       // series, frames, logs
};
inline constexpr int kStageCount = 8;
std::string_view stage_name(Stage s);

/// What every task gets: the time at the start of the step and the step number. Each module
/// owns its own step size.
struct StepContext {
  double t_s = 0.0;
  std::int64_t step = 0;
};

struct Task {
  Stage stage;
  std::string name;
  std::vector<std::string> reads, writes;  // field names, e.g. "disks.force"
  std::function<void(const StepContext&)> run;
};

class StepGraph {
 public:
  StepGraph();
  ~StepGraph();
  StepGraph(const StepGraph&) = delete;
  StepGraph& operator=(const StepGraph&) = delete;

  void add(Stage stage, std::string name, std::vector<std::string> reads,
           std::vector<std::string> writes, std::function<void(const StepContext&)> run);
  /// Builds the flow graph; throws std::logic_error on a write conflict inside a stage.
  void build();
  /// Runs one step: every task once, stages in order. Exceptions of tasks surface here.
  void run(const StepContext& ctx);
  /// The graph in Graphviz DOT, stages as clusters.
  std::string dot() const;
  const std::vector<Task>& tasks() const { return tasks_; }

 private:
  struct Impl;
  std::vector<Task> tasks_;
  std::unique_ptr<Impl> impl_;
  StepContext ctx_;
};

}  // namespace rb
