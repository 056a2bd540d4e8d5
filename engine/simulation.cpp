#include "engine/simulation.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <csignal>
#include <fstream>
#include <iomanip>
#include <limits>
#include <sstream>

#include <spdlog/spdlog.h>

#include "engine/errors.hpp"
#include "engine/fields.hpp"
#include "engine/output.hpp"

namespace rb {
namespace {

std::atomic<bool> g_stop_requested{false};

std::string hex64(std::uint64_t v) {
  std::ostringstream os;
  os << std::hex << std::setw(16) << std::setfill('0') << v;
  return os.str();
}

std::string human_time(double s) {
  std::ostringstream os;
  os.precision(3);
  if (s < 1e-6)
    os << s * 1e9 << " ns";
  else if (s < 1e-3)
    os << s * 1e6 << " us";
  else if (s < 1)
    os << s * 1e3 << " ms";
  else
    os << s << " s";
  return os.str();
}

}  // namespace

void Simulation::request_stop() { g_stop_requested = true; }

void Simulation::install_signal_handlers() {
  // A request that arrives while the case is still being set up is kept: the run then stops
  // cleanly right after writing its first frame.
  auto on_signal = [](int) { Simulation::request_stop(); };
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
}

Simulation::Simulation(CaseReader& reader, const ModuleRegistry& registry)
    : case_json_(reader.json()) {
  CaseNode root = reader.root();
  CaseNode mods = root.object("modules");
  std::vector<std::string> declared = mods.keys();
  if (declared.empty()) mods.fail("", "declare at least one module");
  for (const auto& name : declared) {
    bool known = false;
    for (const auto& e : registry) known = known || e.name == name;
    if (!known) {
      std::string list;
      for (const auto& e : registry) list += (list.empty() ? "" : ", ") + e.name;
      mods.fail(name, "unknown module; available: " + list);
    }
  }
  // Registry order, not file order: the step is the same however the case is written.
  for (const auto& e : registry)
    for (const auto& name : declared)
      if (name == e.name) modules_.push_back(e.make(mods.object(name), scene_));

  CaseNode t = root.object("time");
  time_.end_s = t.number("end_s", positive());
  // The engine step (the slow level) is bounded by the slow modules; the fast modules bound
  // the substeps of the fast level inside it, whatever the engine step.
  constexpr double kInf = std::numeric_limits<double>::infinity();
  time_.critical_dt_s = kInf;
  double bound = kInf;
  std::string limiting;
  bool all_fast = !modules_.empty();
  for (const auto& m : modules_) {
    const double dt = m->critical_dt_s();
    time_.critical_dt_s = std::min(time_.critical_dt_s, dt);
    if (m->level() == Level::kFast) continue;
    all_fast = false;
    if (dt < bound) {
      bound = dt;
      limiting = std::string(m->name());
    }
  }
  const auto& dt_value = t.raw("dt_s");
  if (dt_value.is_string() && dt_value.get<std::string>() == "auto") {
    time_.dt_auto = true;
    time_.adaptive = all_fast;
    time_.dt_s = all_fast ? time_.critical_dt_s : bound;
  } else if (dt_value.is_number() && dt_value.get<double>() > 0) {
    time_.dt_auto = false;
    time_.dt_s = dt_value.get<double>();
    const bool force = t.boolean_or("force_dt", false);
    if (time_.dt_s > bound && !force) {
      std::ostringstream os;
      os.precision(4);
      os << "time.dt_s: " << time_.dt_s << " s exceeds the critical step " << bound
         << " s of module " << limiting
         << " (its safety factor included); lower it, use \"auto\", or set time.force_dt "
            "to true to run unstable on purpose";
      throw InputError(os.str());
    }
  } else {
    throw InputError("time.dt_s: must be \"auto\" or a step in seconds > 0, got " +
                     dt_value.dump());
  }
  if (!(time_.dt_s < time_.end_s))
    throw InputError("time.end_s: must be longer than one step (" + human_time(time_.dt_s) + ")");

  CaseNode o = root.object("output");
  output_.series_interval_s = o.number("series_interval_s", positive());
  output_.frame_interval_s = o.number_or("frame_interval_s", 0.0, non_negative());
  output_.progress_interval_wall_s = o.number_or("progress_interval_wall_s", 2.0, positive());

  reader.check_all_read();

  for (auto& m : modules_) m->set_dt_s(time_.dt_s);
  for (auto& m : modules_) m->attach(graph_);
  std::vector<std::string> names;
  for (const auto& m : modules_) names.emplace_back(m->name());
  const FieldCatalog catalog(scene_, names);
  graph_.build(&catalog);
  has_fast_ = graph_.has_tasks(Level::kFast);
}

void Simulation::advance(std::int64_t step) {
  const double t = static_cast<double>(step) * time_.dt_s;
  if (has_fast_) run_fast_level(t, time_.dt_s, step);
  graph_.run(Level::kSlow, {t, time_.dt_s, step, 0, true, Level::kSlow, t, time_.dt_s});
}

void Simulation::run_fast_level(double t_s, double dt_s, std::int64_t step) {
  // Substeps of the fast modules' own stable step until the rest of the slow step fits in one;
  // the one before the last is halved when the last would otherwise be a sliver, and the last
  // lands exactly on the end of the slow step (as the engine's adaptive steps land on end_s).
  const double end = fast_t_s_ + dt_s;
  for (int k = 0;; ++k) {
    const double left = end - fast_t_s_;
    double crit = std::numeric_limits<double>::infinity();
    for (const auto& m : modules_)
      if (m->level() == Level::kFast) crit = std::min(crit, m->critical_dt_s());
    if (!(crit > 0.0)) {
      std::ostringstream os;
      os << "the fast modules' stable step is " << crit << " s at t = " << fast_t_s_
         << " s: a fast module has lost its stable step (a NaN or a collapse)";
      throw NumericalStop(os.str());
    }
    const bool last = left <= crit * (1.0 + 1e-12);
    const double d = last ? left : (left < 2.0 * crit ? 0.5 * left : crit);
    graph_.run(Level::kFast, {fast_t_s_, d, step, k, last, Level::kFast, t_s, dt_s});
    fast_t_s_ += d;
    ++substeps_total_;
    if (last) {
      substeps_max_ = std::max(substeps_max_, k + 1);
      return;
    }
    if (k + 1 > kMaxSubsteps) {
      std::ostringstream os;
      os << "more than " << kMaxSubsteps << " fast substeps in one step of " << dt_s
         << " s (the fast modules' stable step fell to " << crit << " s at t = " << fast_t_s_
         << " s)";
      throw NumericalStop(os.str());
    }
  }
}

Simulation::~Simulation() = default;

nlohmann::json Simulation::describe() const {
  nlohmann::json j;
  // Adaptive runs do not know their step count in advance: they give it at the first step,
  // under another name, and the cost below is estimated from it.
  const auto steps = static_cast<std::int64_t>(std::ceil(time_.end_s / time_.dt_s - 1e-9));
  j["time"] = {{"end_s", time_.end_s},
               {"dt_s", time_.dt_s},
               {"dt_auto", time_.dt_auto},
               {"dt_adaptive", time_.adaptive},
               {"critical_dt_s", time_.critical_dt_s},
               {time_.adaptive ? "steps_at_first_dt" : "steps", steps}};
  double entity_steps = 0, wall_ns = 0;
  for (const auto& m : modules_) {
    j["modules"][std::string(m->name())] = m->describe();
    entity_steps += m->entities();
    wall_ns += m->entities() * m->ns_per_entity_step();
  }
  j["estimated_entity_steps"] = entity_steps * static_cast<double>(steps);
  j["estimated_wall_s_2_threads"] = wall_ns * 1e-9 * static_cast<double>(steps);
  if (has_fast_)
    j["estimate_note"] =
        "the fast modules' substeps are counted at their first stable step; an expanding gas's "
        "step grows, so for a blast this is an upper bound (bench/RESULTS.md has measured "
        "wall times)";
  j["graph_dot"] = graph_.dot();
  return j;
}

std::uint64_t Simulation::state_hash() const {
  StateHasher h;
  for (const auto& m : modules_) m->hash_state(h);
  return h.value();
}

nlohmann::json Simulation::run(const std::filesystem::path& out_dir, int threads) {
  std::filesystem::create_directories(out_dir);
  ResultFile out(out_dir / "result.h5");
  out.set_text_attribute("case", case_json_.dump(2));
  out.set_text_attribute("program", "rockblast");
  out.add_series_column("time_s", "s");
  out.add_series_column("step", "1");
  for (auto& m : modules_) m->declare_output(out);
  out.start();

  // Fixed step: `steps` steps of dt_s, series and frames every so many steps, t = step dt_s.
  // Adaptive (TimeControl::adaptive): steps of the modules' current critical step until end_s,
  // series and frames at the first step ending at or after each multiple of their interval.
  const bool adaptive = time_.adaptive;
  const auto steps = static_cast<std::int64_t>(std::ceil(time_.end_s / time_.dt_s - 1e-9));
  const auto series_every = std::max<std::int64_t>(
      1, static_cast<std::int64_t>(std::llround(output_.series_interval_s / time_.dt_s)));
  const auto frame_every =
      output_.frame_interval_s > 0
          ? std::max<std::int64_t>(
                1, static_cast<std::int64_t>(std::llround(output_.frame_interval_s / time_.dt_s)))
          : steps;
  std::int64_t series_k = 1, frame_k = 1;  // adaptive: the next multiples of the intervals
  // The smallest step an adaptive run takes before it stops: the sub-cycling modules' own
  // limit, a hundred-thousandth of the first step.
  const double dt_floor = time_.dt_s * 1e-5;
  double dt_min = std::numeric_limits<double>::infinity(), dt_max = 0.0;

  std::vector<double> row;
  // The state the last series row and frame were written from (a step count; -1 while a step
  // is under way), so that a stop does not write the same state twice.
  std::int64_t sampled = -1, framed = -1, state = 0;
  auto sample = [&](std::int64_t step, double t_s) {
    sampled = state;
    row.clear();
    row.push_back(t_s);
    row.push_back(static_cast<double>(step));
    for (auto& m : modules_) m->sample_series(row);
    out.append_series(row);
  };
  auto frame = [&](double t_s) {
    framed = state;
    for (auto& m : modules_) m->write_frame(out, t_s);
  };

  install_signal_handlers();

  if (adaptive)
    spdlog::info("running to {} with adaptive steps (first {}) on {} thread(s)",
                 human_time(time_.end_s), human_time(time_.dt_s), threads);
  else
    spdlog::info("running {} steps of {} to {} on {} thread(s)", steps, human_time(time_.dt_s),
                 human_time(time_.end_s), threads);
  const auto wall0 = std::chrono::steady_clock::now();
  auto last_report = wall0;
  double last_t = 0.0;
  std::string status = "completed", message, stop_reason;
  std::int64_t step = 0;
  double t = 0.0;  // time at the start of the step; then at its end
  sample(0, 0.0);
  frame(0.0);
  out.flush();
  try {
    for (step = 0; adaptive ? t < time_.end_s : step < steps; ++step) {
      double t_next = static_cast<double>(step + 1) * time_.dt_s;
      double dt_this = time_.dt_s;
      if (adaptive) {
        const double left = time_.end_s - t;
        double dt = std::numeric_limits<double>::infinity();
        for (const auto& m : modules_) dt = std::min(dt, m->critical_dt_s());
        if (!(dt >= dt_floor)) {
          std::ostringstream os;
          os << "the step fell to " << dt << " s at t = " << t
             << " s, below 1e-5 of the first step " << time_.dt_s << " s";
          throw NumericalStop(os.str());
        }
        // Land on end_s without a sliver of a last step.
        if (dt >= left)
          dt = left;
        else if (dt > 0.5 * left)
          dt = 0.5 * left;
        for (auto& m : modules_) m->set_dt_s(dt);
        dt_min = std::min(dt_min, dt);
        dt_max = std::max(dt_max, dt);
        t_next = dt == left ? time_.end_s : t + dt;
        dt_this = dt;
      }
      state = -1;
      const double t_start = adaptive ? t : static_cast<double>(step) * time_.dt_s;
      if (has_fast_) run_fast_level(t_start, dt_this, step);
      graph_.run(Level::kSlow, {t_start, dt_this, step, 0, true, Level::kSlow, t_start, dt_this});
      t = t_next;
      const std::int64_t done = step + 1;
      state = done;
      for (auto& m : modules_) m->write_events(out);
      for (auto& m : modules_)
        if (stop_reason.empty()) stop_reason = m->stop_reason();
      // A stop requested by a signal ends the run after this step, which then writes the last
      // series row and frame (read once, so that the row and the stop agree).
      const bool interrupt = g_stop_requested;
      const bool last =
          (adaptive ? t >= time_.end_s : done == steps) || !stop_reason.empty() || interrupt;
      auto due = [&](double interval, std::int64_t& k, std::int64_t every) {
        if (!adaptive) return done % every == 0;
        if (interval <= 0.0 || t < static_cast<double>(k) * interval) return false;
        while (static_cast<double>(k) * interval <= t) ++k;
        return true;
      };
      if (due(output_.series_interval_s, series_k, series_every) || last) sample(done, t);
      if (due(output_.frame_interval_s, frame_k, frame_every) || last) frame(t);
      const auto now = std::chrono::steady_clock::now();
      const double since = std::chrono::duration<double>(now - last_report).count();
      if (since >= output_.progress_interval_wall_s) {
        const double rate = (t - last_t) / since;  // simulated s per wall s
        spdlog::info("t = {} of {} ({:.1f} %), {} per wall s, ETA {:.0f} s", human_time(t),
                     human_time(time_.end_s), 100.0 * t / time_.end_s, human_time(rate),
                     (time_.end_s - t) / std::max(rate, 1e-300));
        last_report = now;
        last_t = t;
        out.flush();
      }
      if (!stop_reason.empty()) {
        spdlog::info("finished at t = {}: {}", human_time(t), stop_reason);
        ++step;
        break;
      }
      if (interrupt) {
        status = "interrupted";
        message = "stopped by a signal";
        ++step;
        break;
      }
    }
  } catch (const NumericalStop& e) {
    status = "numerical_stop";
    message = e.what();
    spdlog::error("numerical stop in step {}: {}", step, message);
    // The state the stop left (part of a step, if it came from inside one), unless it is the
    // one just written.
    if (state < 0 || sampled != state) sample(step, t);
    if (state < 0 || framed != state) frame(t);
  }
  const double wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  const std::int64_t done =
      status == "completed" && stop_reason.empty() && !adaptive ? steps : step;
  out.close();

  nlohmann::json summary;
  summary["status"] = status;
  if (!message.empty()) summary["message"] = message;
  if (!stop_reason.empty()) summary["stop_reason"] = stop_reason;
  summary["steps"] = done;
  summary["dt_s"] = time_.dt_s;
  summary["critical_dt_s"] = time_.critical_dt_s;
  summary["dt_adaptive"] = adaptive;
  if (adaptive && done > 0) {
    summary["dt_min_s"] = dt_min;
    summary["dt_max_s"] = dt_max;
  }
  summary["t_end_s"] = t;
  if (has_fast_) {
    summary["fast_substeps"] = substeps_total_;
    summary["max_fast_substeps_per_step"] = substeps_max_;
  }
  summary["wall_time_s"] = wall;
  summary["threads"] = threads;
  summary["state_hash"] = hex64(state_hash());
  double entity_steps = 0;
  for (const auto& m : modules_) entity_steps += m->entity_steps(done);
  summary["ns_per_entity_step"] = entity_steps > 0 ? wall * 1e9 / entity_steps : 0.0;
  for (const auto& m : modules_) {
    nlohmann::json ms;
    m->summarize(ms);
    // The module's own share of state_hash: with several modules in one scene it tells which
    // of them differs between two runs.
    StateHasher hm;
    m->hash_state(hm);
    ms["state_hash"] = hex64(hm.value());
    summary["modules"][std::string(m->name())] = ms;
  }
  {
    std::ofstream sj(out_dir / "summary.json");
    sj << summary.dump(2) << "\n";
  }
  spdlog::info("{}: {} steps in {:.2f} s wall, state_hash {}", status, done, wall,
               summary["state_hash"].get<std::string>());
  if (status == "numerical_stop") throw NumericalStop(message);
  return summary;
}

}  // namespace rb
