// Adaptive engine steps (rb::TimeControl::adaptive), on a test module on the fast level whose
// stable step follows a schedule: the engine takes exactly the module's step each time, lands
// on the end time, writes series rows at the first step ending at or after each interval, and
// stops cleanly, with its output and summary written, when the module's step collapses.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <functional>
#include <memory>
#include <vector>

#include "engine/case.hpp"
#include "engine/errors.hpp"
#include "engine/module.hpp"
#include "engine/simulation.hpp"
#include "support/cli.hpp"
#include "support/h5.hpp"

using namespace rb;

namespace {

/// A module with one scalar state whose stable step is a given function of its time and of the
/// number of steps it has taken.
class ClockModule final : public Module {
 public:
  ClockModule(std::function<double(double, std::size_t)> stable, bool subcycles)
      : stable_(std::move(stable)), subcycles_(subcycles) {}
  std::string_view name() const override { return "clock"; }
  double critical_dt_s() const override { return stable_(t_, steps.size()); }
  void set_dt_s(double dt_s) override { dt_ = dt_s; }
  double dt_s() const override { return dt_; }
  Level level() const override { return subcycles_ ? Level::kFast : Level::kSlow; }
  void attach(StepGraph& g) override {
    // The engine steps (the slow step enclosing the substep, for a fast clock: one substep
    // each, since the clock alone sets the step).
    g.add(level(), Stage::kIntegrate, "clock.tick", {}, {"clock.time"},
          [this](const StepContext& c) {
            EXPECT_EQ(c.slow_dt_s, dt_);
            starts.push_back(c.slow_t_s);
            steps.push_back(c.slow_dt_s);
            t_ += c.slow_dt_s;
          });
  }
  void declare_output(ResultFile& out) override { out.add_series_column("clock_time_s", "s"); }
  void sample_series(std::vector<double>& row) override { row.push_back(t_); }
  void write_frame(ResultFile&, double) override {}
  void hash_state(StateHasher& h) const override { h.add_bytes(&t_, sizeof t_); }
  void summarize(nlohmann::json& out) const override { out["time_s"] = t_; }
  double entities() const override { return 1.0; }
  double ns_per_entity_step() const override { return 1.0; }
  nlohmann::json describe() const override { return {}; }

  std::vector<double> starts, steps;

 private:
  std::function<double(double, std::size_t)> stable_;
  bool subcycles_;
  double t_ = 0.0, dt_ = 0.0;
};

struct ClockRun {
  nlohmann::json summary;
  std::vector<double> starts, steps;  ///< the clock's step start times and steps
  std::vector<double> series_t;
  bool stopped = false;
};

ClockRun run_clock(std::function<double(double, std::size_t)> stable, bool subcycles,
                   const std::string& name) {
  ClockRun r;
  ClockModule* clock = nullptr;
  ModuleRegistry registry{{"clock", "test clock", [&](const CaseNode&, Scene&) {
                             auto m = std::make_unique<ClockModule>(stable, subcycles);
                             clock = m.get();
                             return std::unique_ptr<Module>(std::move(m));
                           }}};
  CaseReader reader(nlohmann::json::parse(R"({"modules": {"clock": {}},
      "time": {"end_s": 1.0, "dt_s": "auto"}, "output": {"series_interval_s": 0.1}})"));
  Simulation sim(reader, registry);
  const auto dir = test::scratch(name);
  try {
    r.summary = sim.run(dir, 1);
  } catch (const NumericalStop&) {
    r.stopped = true;
    r.summary = test::read_json(dir / "summary.json");
  }
  r.starts = clock->starts;
  r.steps = clock->steps;
  const hid_t f = H5Fopen((dir / "result.h5").c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  if (f >= 0) {
    r.series_t = test::read_all(f, "/series/time_s");
    H5Fclose(f);
  }
  return r;
}

}  // namespace

TEST(EngineAdaptive, StepsAreTheModulesOwnAndLandOnTheEnd) {
  // The stable step grows from 0.01 to 0.03 over the run.
  const ClockRun r =
      run_clock([](double t, std::size_t) { return 0.01 * (1.0 + 2.0 * t); }, true, "adaptive");
  ASSERT_EQ(r.summary["status"], "completed");
  EXPECT_TRUE(r.summary["dt_adaptive"].get<bool>());
  const auto& dt = r.steps;
  ASSERT_GT(dt.size(), 3u);
  double t = 0.0;
  for (std::size_t k = 0; k + 2 < dt.size(); ++k) {
    EXPECT_EQ(r.starts[k], t) << k;
    EXPECT_EQ(dt[k], 0.01 * (1.0 + 2.0 * t)) << k;  // exactly the module's step
    t += dt[k];
  }
  // The last two steps share what was left (neither a sliver), and the run ends on 1 s.
  EXPECT_EQ(r.summary["t_end_s"].get<double>(), 1.0);
  EXPECT_GT(dt.back(), 0.25 * dt[dt.size() - 3]);
  EXPECT_EQ(r.summary["steps"].get<std::size_t>(), dt.size());
  // Series: at 0, then at the first step ending at or after each 0.1 s, and at the end.
  ASSERT_EQ(r.series_t.size(), 11u);
  for (std::size_t k = 1; k < r.series_t.size(); ++k) {
    EXPECT_GE(r.series_t[k], 0.1 * static_cast<double>(k) * (1.0 - 1e-12)) << k;
    EXPECT_LT(r.series_t[k], 0.1 * static_cast<double>(k) + 0.03) << k;
  }
}

TEST(EngineAdaptive, AModuleThatDoesNotSubcycleFixesTheStep) {
  // The same module, not sub-cycling: the engine step is its first stable step, for the whole
  // run (100 steps of 0.01 s).
  const ClockRun r =
      run_clock([](double t, std::size_t) { return 0.01 * (1.0 + 2.0 * t); }, false, "fixed");
  ASSERT_EQ(r.summary["status"], "completed");
  EXPECT_FALSE(r.summary["dt_adaptive"].get<bool>());
  EXPECT_EQ(r.summary["steps"], 100);
  for (const double d : r.steps) EXPECT_EQ(d, 0.01);
}

TEST(EngineAdaptive, ACollapsingStepStopsTheRunWithItsOutput) {
  // The stable step falls tenfold every step: below 1e-5 of the first step (at the sixth
  // step) the run must stop as a numerical stop, with the summary and the series written.
  const ClockRun r =
      run_clock([](double, std::size_t n) { return 0.01 * std::pow(0.1, static_cast<double>(n)); },
                true, "collapse");
  EXPECT_TRUE(r.stopped);
  EXPECT_EQ(r.summary["status"], "numerical_stop");
  EXPECT_NE(r.summary["message"].get<std::string>().find("below 1e-5 of the first step"),
            std::string::npos)
      << r.summary["message"];
  EXPECT_EQ(r.steps.size(), 6u);  // 0.01 ... 1e-7 s; the seventh, 1e-8 s, is refused
  EXPECT_GT(r.summary["t_end_s"].get<double>(), 0.0111);
  ASSERT_GE(r.series_t.size(), 2u);
  EXPECT_EQ(r.series_t.back(), r.summary["t_end_s"].get<double>());
}

TEST(EngineAdaptive, AStopRightAfterASeriesRowDoesNotRepeatIt) {
  // Two steps of 0.05 s reach the first series time, 0.1 s; then the step collapses and the
  // run stops before the third: the stopped state is the one just written, so the series ends
  // with that one row at 0.1 s, not two.
  const ClockRun r =
      run_clock([](double, std::size_t n) { return n < 2 ? 0.05 : 1e-9; }, true, "stop-after-row");
  EXPECT_EQ(r.summary["status"], "numerical_stop");
  EXPECT_EQ(r.steps.size(), 2u);
  ASSERT_EQ(r.series_t.size(), 2u);
  EXPECT_EQ(r.series_t[0], 0.0);
  EXPECT_EQ(r.series_t[1], 0.1);
}
