#include "engine/graph.hpp"

#include "engine/fields.hpp"

#include <algorithm>
#include <map>
#include <set>
#include <sstream>
#include <stdexcept>

#include <tbb/flow_graph.h>

namespace rb {

std::string_view stage_name(Stage s) {
  static constexpr std::array<std::string_view, kStageCount> names = {
      "predict", "constrain", "grid", "forces", "coupling", "gather", "integrate", "diagnostics", "output"};
  return names[static_cast<int>(s)];
}

std::string_view level_name(Level l) { return l == Level::kSlow ? "slow" : "fast"; }

struct StepGraph::Impl {
  struct PerLevel {
    tbb::flow::graph g;
    std::unique_ptr<tbb::flow::broadcast_node<tbb::flow::continue_msg>> start;
    std::vector<std::unique_ptr<tbb::flow::continue_node<tbb::flow::continue_msg>>> nodes;
    bool empty = true;
  };
  std::array<PerLevel, kLevelCount> level;
};

StepGraph::StepGraph() = default;
StepGraph::~StepGraph() = default;

void StepGraph::add(Stage stage, std::string name, std::vector<std::string> reads,
                    std::vector<std::string> writes, std::function<void(const StepContext&)> run) {
  add(Level::kSlow, stage, std::move(name), std::move(reads), std::move(writes), std::move(run));
}

void StepGraph::add(Level level, Stage stage, std::string name, std::vector<std::string> reads,
                    std::vector<std::string> writes, std::function<void(const StepContext&)> run,
                    std::vector<std::string> accumulates) {
  if (impl_) throw std::logic_error("StepGraph::add after build");
  tasks_.push_back({level, stage, std::move(name), std::move(reads), std::move(writes),
                    std::move(accumulates), std::move(run)});
}

bool StepGraph::has_tasks(Level level) const {
  for (const auto& t : tasks_)
    if (t.level == level) return true;
  return false;
}

void StepGraph::build(const FieldCatalog* catalog) {
  using namespace tbb::flow;
  // The fields each task's names stand for.
  struct Touch {
    std::vector<std::string> reads, writes, accumulates;
  };
  std::vector<Touch> touch(tasks_.size());
  for (std::size_t k = 0; k < tasks_.size(); ++k) {
    auto expand = [&](const std::vector<std::string>& names) {
      if (!catalog) return names;
      std::vector<std::string> out;
      for (const auto& n : names)
        for (auto& f : catalog->resolve(n, tasks_[k].name)) out.push_back(std::move(f));
      std::sort(out.begin(), out.end());
      out.erase(std::unique(out.begin(), out.end()), out.end());
      return out;
    };
    touch[k] = {expand(tasks_[k].reads), expand(tasks_[k].writes), expand(tasks_[k].accumulates)};
  }
  impl_ = std::make_unique<Impl>();
  for (int lv = 0; lv < kLevelCount; ++lv) {
    auto& L = impl_->level[lv];
    L.start = std::make_unique<broadcast_node<continue_msg>>(L.g);
    // Tasks grouped by stage in the order modules added them.
    std::array<std::vector<std::size_t>, kStageCount> by_stage;
    for (std::size_t k = 0; k < tasks_.size(); ++k)
      if (static_cast<int>(tasks_[k].level) == lv)
        by_stage[static_cast<int>(tasks_[k].stage)].push_back(k);
    // Conflicts inside a stage: tasks of a stage run concurrently.
    for (const auto& group : by_stage) {
      std::map<std::string, std::size_t> writer, accumulator;
      auto where = [&](std::size_t k) {
        return std::string(level_name(tasks_[k].level)) + " stage " +
               std::string(stage_name(tasks_[k].stage));
      };
      for (auto k : group) {
        for (const auto& w : touch[k].writes) {
          if (writer.count(w))
            throw std::logic_error("two tasks of the " + where(k) + " write " + w + ": " +
                                   tasks_[writer[w]].name + " and " + tasks_[k].name);
          writer[w] = k;
        }
        for (const auto& a : touch[k].accumulates) accumulator.emplace(a, k);
      }
      for (auto k : group) {
        for (const auto& a : touch[k].accumulates)
          if (writer.count(a))
            throw std::logic_error("in the " + where(k) + " " + tasks_[writer[a]].name +
                                   " writes " + a + " while " + tasks_[k].name +
                                   " accumulates into it");
        for (const auto& r : touch[k].reads) {
          auto w = writer.find(r);
          if (w != writer.end() && w->second != k)
            throw std::logic_error("in the " + where(k) + " " + tasks_[k].name + " reads " + r +
                                   " while " + tasks_[w->second].name + " writes it");
          for (auto j : group)
            if (j != k)
              for (const auto& a : touch[j].accumulates)
                if (a == r)
                  throw std::logic_error("in the " + where(k) + " " + tasks_[k].name +
                                         " reads " + r + " while " + tasks_[j].name +
                                         " accumulates into it");
        }
      }
    }
    L.nodes.resize(tasks_.size());
    for (std::size_t k = 0; k < tasks_.size(); ++k) {
      if (static_cast<int>(tasks_[k].level) != lv) continue;
      L.empty = false;
      auto* task = &tasks_[k];
      auto* ctx = &ctx_;
      L.nodes[k] = std::make_unique<continue_node<continue_msg>>(
          L.g, [task, ctx](const continue_msg&) {
            task->run(*ctx);
            return continue_msg();
          });
    }
    // Each non-empty stage waits for every task of the previous non-empty stage; inside a
    // stage, tasks accumulating into one field run in attach order.
    std::vector<std::size_t> prev;
    for (const auto& group : by_stage) {
      if (group.empty()) continue;
      std::map<std::string, std::size_t> last_acc;
      for (auto k : group) {
        std::set<std::size_t> after;
        for (const auto& a : touch[k].accumulates) {
          auto it = last_acc.find(a);
          if (it != last_acc.end()) after.insert(it->second);
          last_acc[a] = k;
        }
        if (prev.empty() && after.empty())
          make_edge(*L.start, *L.nodes[k]);
        for (auto p : prev) make_edge(*L.nodes[p], *L.nodes[k]);
        for (auto a : after) make_edge(*L.nodes[a], *L.nodes[k]);
      }
      prev = group;
    }
  }
}

void StepGraph::run(Level level, const StepContext& ctx) {
  if (!impl_) build();
  auto& L = impl_->level[static_cast<int>(level)];
  if (L.empty) return;
  ctx_ = ctx;
  ctx_.level = level;
  L.start->try_put(tbb::flow::continue_msg());
  L.g.wait_for_all();
}

std::string StepGraph::dot() const {
  std::ostringstream os;
  os << "digraph step {\n  rankdir=TB;\n  node [shape=box];\n";
  auto list = [&](const char* what, const std::vector<std::string>& fields) {
    if (fields.empty()) return;
    os << "\\n" << what << ":";
    for (const auto& f : fields) os << ' ' << f;
  };
  // The fast level first: it runs its substeps before the slow level's step.
  for (const Level lv : {Level::kFast, Level::kSlow}) {
    bool any = false;
    for (const auto& t : tasks_) any = any || t.level == lv;
    if (!any) continue;
    const int li = static_cast<int>(lv);
    os << "  subgraph cluster_level_" << level_name(lv) << " {\n    label=\"" << level_name(lv)
       << " level"
       << (lv == Level::kFast ? " (substeps: runs k times per slow step, first)" : " (the step)")
       << "\";\n";
    std::vector<std::size_t> prev;
    for (int s = 0; s < kStageCount; ++s) {
      std::vector<std::size_t> group;
      for (std::size_t k = 0; k < tasks_.size(); ++k)
        if (tasks_[k].level == lv && static_cast<int>(tasks_[k].stage) == s) group.push_back(k);
      if (group.empty()) continue;
      os << "    subgraph cluster_" << li << "_" << s << " {\n      label=\""
         << stage_name(static_cast<Stage>(s)) << "\";\n";
      for (auto k : group) {
        os << "      t" << k << " [label=\"" << tasks_[k].name;
        list("reads", tasks_[k].reads);
        list("writes", tasks_[k].writes);
        list("accumulates", tasks_[k].accumulates);
        os << "\"];\n";
      }
      os << "    }\n";
      for (auto p : prev)
        for (auto k : group) os << "    t" << p << " -> t" << k << ";\n";
      prev = group;
    }
    os << "  }\n";
  }
  os << "}\n";
  return os.str();
}

}  // namespace rb
