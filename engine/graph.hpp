#pragma once
// The step as oneTBB flow graphs, one per time level. Modules attach coarse tasks to a level
// and to a fixed sequence of named stages, and declare which fields each task reads, writes or
// accumulates into; the graphs are built once from the tasks of the case's modules. Each slow
// step the engine first runs the fast level's graph once per substep (Simulation: the substeps
// follow the fast modules' own stable steps and land exactly on the end of the slow step), then
// the slow level's graph once (after LAMMPS's rRESPA levels, Tuckerman, Berne & Martyna 1992).
// Tasks of one stage run concurrently; the build checks what they touch (StepGraph::build).
#include <array>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

namespace rb {

class FieldCatalog;

enum class Stage : int {
  kPredict,      // drift (positions from velocities)
  kConstrain,    // what acts on the drift just taken: collisions, reflections
  kGrid,         // neighbour structures
  kForces,       // per-pair / per-element forces of each module
  kCoupling,     // forces between modules
  kGather,       // per-entity sums of per-pair forces, in fixed order
  kIntegrate,    // kick (velocities from forces), module state updates
  kDiagnostics,  // health checks, energies
  kOutput,       // series, frames, logs
};
inline constexpr int kStageCount = 9;
std::string_view stage_name(Stage s);

/// Time levels. The slow level is the engine step (the rock, the liner); the fast level runs
/// several substeps inside each slow step (the gas and the gas-solid contacts).
enum class Level : int { kSlow = 0, kFast = 1 };
inline constexpr int kLevelCount = 2;
std::string_view level_name(Level l);

/// What every task gets. t_s is the time at the start of the task's own (sub)step and dt_s its
/// length: a task never reads a step size of its own. For a fast task, step is the slow step it
/// lies in, substep counts from 0 inside it and last_substep is true on the one that lands on
/// the slow step's end; for a slow task substep is 0 and last_substep true. slow_t_s and
/// slow_dt_s are the enclosing slow step's start and length (for a slow task, t_s and dt_s).
struct StepContext {
  double t_s = 0.0;
  double dt_s = 0.0;
  std::int64_t step = 0;
  int substep = 0;
  bool last_substep = true;
  Level level = Level::kSlow;
  double slow_t_s = 0.0;
  double slow_dt_s = 0.0;
};

/// How a task touches a field. Two tasks of one stage and level may not both write a field, nor
/// may one read what another writes or accumulates. Accumulating tasks (adding their share
/// into a field another task of the stage also adds to) run one after the other, in the order
/// they were attached, so that the sum is the same every run.
enum class Access { kRead, kWrite, kAccumulate };

struct Task {
  Level level = Level::kSlow;
  Stage stage = Stage::kPredict;
  std::string name;
  std::vector<std::string> reads, writes, accumulates;  // field names, e.g. "disks.force"
  std::function<void(const StepContext&)> run;
};

class StepGraph {
 public:
  StepGraph();
  ~StepGraph();
  StepGraph(const StepGraph&) = delete;
  StepGraph& operator=(const StepGraph&) = delete;

  /// A slow-level task.
  void add(Stage stage, std::string name, std::vector<std::string> reads,
           std::vector<std::string> writes, std::function<void(const StepContext&)> run);
  void add(Level level, Stage stage, std::string name, std::vector<std::string> reads,
           std::vector<std::string> writes, std::function<void(const StepContext&)> run,
           std::vector<std::string> accumulates = {});
  /// Builds the flow graphs; throws std::logic_error on a conflict inside a stage of a level.
  /// With a catalog, every declared name must be a store field, a field group or a module's
  /// resource (engine/fields.hpp), and conflicts are checked on the fields names stand for.
  void build(const FieldCatalog* catalog = nullptr);
  /// Runs one (sub)step of a level: each of its tasks once, stages in order. Exceptions of tasks
  /// surface here.
  void run(Level level, const StepContext& ctx);
  void run(const StepContext& ctx) { run(Level::kSlow, ctx); }
  bool has_tasks(Level level) const;
  /// The graphs in Graphviz DOT, a cluster per level holding a cluster per stage.
  std::string dot() const;
  const std::vector<Task>& tasks() const { return tasks_; }

 private:
  struct Impl;
  std::vector<Task> tasks_;
  std::unique_ptr<Impl> impl_;
  StepContext ctx_;
};

}  // namespace rb
