#pragma once
// Prescribed loads of the rock module: a pressure pulse on the borehole wall and regions of
// disks with prescribed or initial velocities.
#include <algorithm>
#include <cmath>
#include <string>

#include "engine/case.hpp"

namespace rb::dem {

/// Pressure history: linear rise to the peak over rise_time_s, then exponential decay with
/// time constant decay_time_s.
struct PressurePulse {
  double peak_pa = 0.0;
  double rise_time_s = 0.0;
  double decay_time_s = 0.0;
  double at(double t_s) const {
    if (t_s <= 0.0) return 0.0;
    if (t_s < rise_time_s) return peak_pa * t_s / rise_time_s;
    return peak_pa * std::exp(-(t_s - rise_time_s) / decay_time_s);
  }
};

/// A region of the plane selecting disks by their centre.
struct Region {
  enum class Kind { kAnnulus, kBox } kind = Kind::kAnnulus;
  double cx = 0, cy = 0, inner = 0, outer = 0;  // annulus
  double x0 = 0, y0 = 0, x1 = 0, y1 = 0;        // box
  bool contains(double x, double y) const {
    if (kind == Kind::kBox) return x >= x0 && x <= x1 && y >= y0 && y <= y1;
    const double d = std::hypot(x - cx, y - cy);
    return d >= inner && d <= outer;
  }
};

inline Region read_region(const CaseNode& n) {
  Region r;
  const std::string shape = n.choice("shape", {"annulus", "box"});
  if (shape == "annulus") {
    r.kind = Region::Kind::kAnnulus;
    const auto c = n.numbers("center_m", 2, any_number());
    r.cx = c[0];
    r.cy = c[1];
    r.inner = n.number_or("inner_radius_m", 0.0, non_negative());
    r.outer = n.number("outer_radius_m", positive());
    if (r.outer <= r.inner) n.fail("outer_radius_m", "must be larger than inner_radius_m");
  } else {
    r.kind = Region::Kind::kBox;
    const auto lo = n.numbers("min_m", 2, any_number()), hi = n.numbers("max_m", 2, any_number());
    r.x0 = lo[0];
    r.y0 = lo[1];
    r.x1 = hi[0];
    r.y1 = hi[1];
    if (r.x1 <= r.x0 || r.y1 <= r.y0) n.fail("max_m", "must exceed min_m in both coordinates");
  }
  return r;
}

}  // namespace rb::dem
