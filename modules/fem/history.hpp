#pragma once
// A load or velocity as a function of time: piecewise linear through (t_s, value) points, held
// constant before the first and after the last point; or a pulse (linear rise to a peak, then
// exponential decay), the borehole pressure shape the rock module uses as well.
#include <cmath>
#include <cstddef>
#include <stdexcept>
#include <string>
#include <vector>

namespace rb::fem {

class TimeHistory {
 public:
  TimeHistory() : t_s_{0.0}, value_{0.0} {}
  /// Constant value for all times.
  static TimeHistory constant(double value) { return TimeHistory({0.0}, {value}); }
  /// 0 at t = 0, rising linearly to `value` at `ramp_s`, constant afterwards.
  static TimeHistory ramp(double value, double ramp_s) {
    return TimeHistory({0.0, ramp_s}, {0.0, value});
  }
  /// 0 at t <= 0, linear rise to `peak` at rise_s (0: a jump at t = 0), then
  /// peak * exp(-(t - rise_s) / decay_s).
  static TimeHistory pulse(double peak, double rise_s, double decay_s) {
    if (!(rise_s >= 0.0 && decay_s > 0.0))
      throw std::invalid_argument("time history: pulse needs rise >= 0 and decay > 0");
    TimeHistory h;
    h.pulse_ = true;
    h.peak_ = peak;
    h.rise_s_ = rise_s;
    h.decay_s_ = decay_s;
    return h;
  }
  /// Points must have strictly increasing times; throws std::invalid_argument otherwise.
  TimeHistory(std::vector<double> t_s, std::vector<double> value)
      : t_s_(std::move(t_s)), value_(std::move(value)) {
    if (t_s_.empty() || t_s_.size() != value_.size())
      throw std::invalid_argument("time history: need as many values as times, at least one");
    for (std::size_t k = 1; k < t_s_.size(); ++k)
      if (!(t_s_[k] > t_s_[k - 1]))
        throw std::invalid_argument("time history: times must increase strictly, got " +
                                    std::to_string(t_s_[k - 1]) + " then " +
                                    std::to_string(t_s_[k]));
  }

  double operator()(double t) const {
    if (pulse_) {
      if (t < 0.0 || (t == 0.0 && rise_s_ > 0.0)) return 0.0;
      if (t < rise_s_) return peak_ * t / rise_s_;
      return peak_ * std::exp(-(t - rise_s_) / decay_s_);
    }
    if (t <= t_s_.front()) return value_.front();
    if (t >= t_s_.back()) return value_.back();
    std::size_t k = 1;
    while (t_s_[k] < t) ++k;  // tables are short (a handful of points)
    const double w = (t - t_s_[k - 1]) / (t_s_[k] - t_s_[k - 1]);
    return value_[k - 1] + w * (value_[k] - value_[k - 1]);
  }

  const std::vector<double>& times_s() const { return t_s_; }
  const std::vector<double>& values() const { return value_; }

 private:
  std::vector<double> t_s_, value_;
  bool pulse_ = false;
  double peak_ = 0.0, rise_s_ = 0.0, decay_s_ = 1.0;
};

}  // namespace rb::fem
