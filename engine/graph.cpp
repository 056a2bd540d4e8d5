#include "engine/graph.hpp"

#include <set>
#include <sstream>
#include <stdexcept>

#include <tbb/flow_graph.h>

namespace rb {

std::string_view stage_name(Stage s) {
  static constexpr std::array<std::string_view, kStageCount> names = {
      "predict", "grid", "forces", "coupling", "gather", "integrate", "diagnostics", "output"};
  return names[static_cast<int>(s)];
}

struct StepGraph::Impl {
  tbb::flow::graph g;
  std::unique_ptr<tbb::flow::broadcast_node<tbb::flow::continue_msg>> start;
  std::vector<std::unique_ptr<tbb::flow::continue_node<tbb::flow::continue_msg>>> nodes;
};

StepGraph::StepGraph() = default;
StepGraph::~StepGraph() = default;

void StepGraph::add(Stage stage, std::string name, std::vector<std::string> reads,
                    std::vector<std::string> writes, std::function<void(const StepContext&)> run) {
  if (impl_) throw std::logic_error("StepGraph::add after build");
  tasks_.push_back({stage, std::move(name), std::move(reads), std::move(writes), std::move(run)});
}

void StepGraph::build() {
  using namespace tbb::flow;
  impl_ = std::make_unique<Impl>();
  impl_->start = std::make_unique<broadcast_node<continue_msg>>(impl_->g);
  // Tasks grouped by stage in the order modules added them.
  std::array<std::vector<std::size_t>, kStageCount> by_stage;
  for (std::size_t k = 0; k < tasks_.size(); ++k)
    by_stage[static_cast<int>(tasks_[k].stage)].push_back(k);
  for (const auto& group : by_stage) {
    std::set<std::string> written;
    for (auto k : group)
      for (const auto& w : tasks_[k].writes)
        if (!written.insert(w).second)
          throw std::logic_error("two tasks of stage " +
                                 std::string(stage_name(tasks_[k].stage)) + " write " + w);
  }
  impl_->nodes.resize(tasks_.size());
  for (std::size_t k = 0; k < tasks_.size(); ++k) {
    auto* task = &tasks_[k];
    auto* ctx = &ctx_;
    impl_->nodes[k] = std::make_unique<continue_node<continue_msg>>(
        impl_->g, [task, ctx](const continue_msg&) {
          task->run(*ctx);
          return continue_msg();
        });
  }
  // Each non-empty stage waits for every task of the previous non-empty stage.
  std::vector<std::size_t> prev;
  for (const auto& group : by_stage) {
    if (group.empty()) continue;
    for (auto k : group) {
      if (prev.empty())
        make_edge(*impl_->start, *impl_->nodes[k]);
      else
        for (auto p : prev) make_edge(*impl_->nodes[p], *impl_->nodes[k]);
    }
    prev = group;
  }
}

void StepGraph::run(const StepContext& ctx) {
  if (!impl_) build();
  ctx_ = ctx;
  if (tasks_.empty()) return;
  impl_->start->try_put(tbb::flow::continue_msg());
  impl_->g.wait_for_all();
}

std::string StepGraph::dot() const {
  std::ostringstream os;
  os << "digraph step {\n  rankdir=TB;\n  node [shape=box];\n";
  std::vector<std::size_t> prev;
  for (int s = 0; s < kStageCount; ++s) {
    std::vector<std::size_t> group;
    for (std::size_t k = 0; k < tasks_.size(); ++k)
      if (static_cast<int>(tasks_[k].stage) == s) group.push_back(k);
    if (group.empty()) continue;
    os << "  subgraph cluster_" << s << " {\n    label=\"" << stage_name(static_cast<Stage>(s))
       << "\";\n";
    for (auto k : group) {
      os << "    t" << k << " [label=\"" << tasks_[k].name;
      if (!tasks_[k].reads.empty()) {
        os << "\\nreads:";
        for (const auto& r : tasks_[k].reads) os << ' ' << r;
      }
      if (!tasks_[k].writes.empty()) {
        os << "\\nwrites:";
        for (const auto& w : tasks_[k].writes) os << ' ' << w;
      }
      os << "\"];\n";
    }
    os << "  }\n";
    for (auto p : prev)
      for (auto k : group) os << "  t" << p << " -> t" << k << ";\n";
    prev = group;
  }
  os << "}\n";
  return os.str();
}

}  // namespace rb
