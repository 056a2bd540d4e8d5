#pragma once
// A stand-alone time loop for one FEM model (tests, benchmarks): each step uses the model's own
// critical step, capped by max_dt_s and by the end time, and ends with the health check. In a
// scene the engine's run loop plays this part.
#include <algorithm>
#include <cstdint>
#include <limits>

#include "modules/fem/model.hpp"

namespace rb::fem {

/// Advances from t_s to t_end_s; calls observe(t_s, step) after every step. Returns the end time.
template <class Observe>
double run(Model& model, double t_s, double t_end_s, Observe&& observe,
           double max_dt_s = std::numeric_limits<double>::infinity()) {
  std::int64_t step = 0;
  while (t_s < t_end_s) {
    double dt = std::min(model.critical_dt_s(), max_dt_s);
    // Avoid a sliver of a last step: split the remainder evenly when it is under two steps.
    const double left = t_end_s - t_s;
    if (left <= dt)
      dt = left;
    else if (left < 2.0 * dt)
      dt = 0.5 * left;
    model.step(t_s, dt);
    t_s = (left <= dt) ? t_end_s : t_s + dt;
    model.check_health(t_s);
    observe(t_s, ++step);
  }
  return t_s;
}

inline double run(Model& model, double t_s, double t_end_s,
                  double max_dt_s = std::numeric_limits<double>::infinity()) {
  return run(
      model, t_s, t_end_s, [](double, std::int64_t) {}, max_dt_s);
}

}  // namespace rb::fem
