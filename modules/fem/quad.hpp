#pragma once
// Kinematics of the 4-node quadrilateral with one-point (uniform strain) integration:
// Flanagan & Belytschko, "A uniform strain hexahedron and quadrilateral with orthogonal
// hourglass control", Int. J. Numer. Meth. Eng. 17 (1981) 679-706 (FB81 below).
// Nodes are numbered 0..3 counter-clockwise. Pure functions of the four corner positions.
#include <cmath>
#include <cstdint>

namespace rb::fem {

/// Area and uniform-gradient vectors b_x, b_y of a quad: b_iI = (1/A) int_A dN_I/dx_i dA. For the
/// bilinear quadrilateral these equal the shape-function gradients at the centroid
/// (FB81, in 2D): b_x = [y1 - y3, y2 - y0, y3 - y1, y0 - y2] / (2A), b_y = [x3 - x1, x0 - x2,
/// x1 - x3, x2 - x0] / (2A). Any linear field u has sum_I u_I b_iI = du/dx_i exactly.
struct QuadGradient {
  double area = 0.0;
  double bx[4] = {0, 0, 0, 0};
  double by[4] = {0, 0, 0, 0};
};

/// Signed area (positive for counter-clockwise corners): half the cross product of the diagonals.
inline double quad_area(const double x[4], const double y[4]) {
  return 0.5 * ((x[2] - x[0]) * (y[3] - y[1]) - (x[3] - x[1]) * (y[2] - y[0]));
}

/// Fills g from the corners. If the area is not positive the gradients are left zero (the element
/// is degenerate; the health check stops the run before it is used again).
inline QuadGradient quad_gradient(const double x[4], const double y[4]) {
  QuadGradient g;
  g.area = quad_area(x, y);
  if (!(g.area > 0.0)) return g;
  const double inv = 0.5 / g.area;
  g.bx[0] = (y[1] - y[3]) * inv;
  g.bx[1] = (y[2] - y[0]) * inv;
  g.bx[2] = (y[3] - y[1]) * inv;
  g.bx[3] = (y[0] - y[2]) * inv;
  g.by[0] = (x[3] - x[1]) * inv;
  g.by[1] = (x[0] - x[2]) * inv;
  g.by[2] = (x[1] - x[3]) * inv;
  g.by[3] = (x[2] - x[0]) * inv;
  return g;
}

/// FB81 hourglass shape vector gamma_I = (1/4) [h_I - (h . x) b_xI - (h . y) b_yI] with
/// h = (1, -1, 1, -1) (FB81's quadrilateral). gamma is orthogonal to every linear
/// velocity field (sum_I gamma_I x_I = sum_I gamma_I y_I = sum_I gamma_I = 0), so hourglass
/// forces neither disturb the patch test nor do work in rigid motion.
inline void hourglass_shape(const double x[4], const double y[4], const QuadGradient& g,
                            double gamma[4]) {
  const double hx = x[0] - x[1] + x[2] - x[3];
  const double hy = y[0] - y[1] + y[2] - y[3];
  constexpr double h[4] = {1.0, -1.0, 1.0, -1.0};
  for (int k = 0; k < 4; ++k) gamma[k] = 0.25 * (h[k] - hx * g.bx[k] - hy * g.by[k]);
}

/// Characteristic length for the stability limit of the uniform-strain quad: FB81 bound the
/// largest element eigenfrequency by omega_max^2 <= 4 c^2 sum_iI b_iI b_iI, which gives
/// dt = 2 / omega_max >= L / c with L = 1 / sqrt(sum b.b) = sqrt(2) A / sqrt(d02^2 + d13^2)
/// (d the diagonals). A square of side h has L = h / sqrt(2).
inline double quad_length(const double x[4], const double y[4], double area) {
  const double d02 = (x[2] - x[0]) * (x[2] - x[0]) + (y[2] - y[0]) * (y[2] - y[0]);
  const double d13 = (x[3] - x[1]) * (x[3] - x[1]) + (y[3] - y[1]) * (y[3] - y[1]);
  return std::sqrt(2.0) * area / std::sqrt(d02 + d13);
}

/// Mesh-health limits: a corner Jacobian <= 0 (inverted or re-entrant corner) always stops the
/// run; so does a corner angle outside [min_angle, max_angle] or an aspect ratio (longest over
/// shortest edge) above max_aspect.
struct QualityLimits {
  double min_angle_deg = 10.0;
  double max_angle_deg = 170.0;
  double max_aspect = 20.0;
};

/// Quality of one quad, computed from the corners.
struct QuadQuality {
  double min_corner_jacobian_m2 = 0.0;  // min over corners of the cross product of the two edges
  double min_angle_deg = 0.0;
  double max_angle_deg = 0.0;
  double aspect = 0.0;
};

inline QuadQuality quad_quality(const double x[4], const double y[4]) {
  QuadQuality q;
  double len[4];
  for (int k = 0; k < 4; ++k) {
    const int n = (k + 1) & 3;
    len[k] = std::hypot(x[n] - x[k], y[n] - y[k]);
  }
  q.min_corner_jacobian_m2 = INFINITY;
  q.min_angle_deg = INFINITY;
  q.max_angle_deg = -INFINITY;
  for (int k = 0; k < 4; ++k) {
    const int n = (k + 1) & 3, p = (k + 3) & 3;
    const double ax = x[n] - x[k], ay = y[n] - y[k];  // edge to the next corner
    const double bx = x[p] - x[k], by = y[p] - y[k];  // edge to the previous corner
    const double jac = ax * by - ay * bx;
    const double ang = std::atan2(jac, ax * bx + ay * by) * (180.0 / M_PI);
    q.min_corner_jacobian_m2 = std::fmin(q.min_corner_jacobian_m2, jac);
    q.min_angle_deg = std::fmin(q.min_angle_deg, ang);
    q.max_angle_deg = std::fmax(q.max_angle_deg, ang);
  }
  const double lmax = std::fmax(std::fmax(len[0], len[1]), std::fmax(len[2], len[3]));
  const double lmin = std::fmin(std::fmin(len[0], len[1]), std::fmin(len[2], len[3]));
  q.aspect = lmax / lmin;
  return q;
}

/// Cheap per-step version of the check (no square root, no trigonometry): bit 0 set for a
/// non-positive corner Jacobian (or non-finite corners), bit 1 for an angle outside the limits,
/// bit 2 for the aspect ratio. cos_min = cos(min_angle) > 0, cos_max = cos(max_angle) < 0,
/// aspect2 = max_aspect^2. An angle is too small when cos > cos_min, i.e. for dot > 0 when
/// dot^2 > cos_min^2 |a|^2 |b|^2; too large when dot < 0 and dot^2 > cos_max^2 |a|^2 |b|^2.
inline std::uint8_t quad_flags(const double x[4], const double y[4], double cos_min, double cos_max,
                               double aspect2) {
  std::uint8_t flags = 0;
  double len2[4];
  for (int k = 0; k < 4; ++k) {
    const int n = (k + 1) & 3;
    len2[k] = (x[n] - x[k]) * (x[n] - x[k]) + (y[n] - y[k]) * (y[n] - y[k]);
  }
  const double cmin2 = cos_min * cos_min, cmax2 = cos_max * cos_max;
  for (int k = 0; k < 4; ++k) {
    const int n = (k + 1) & 3, p = (k + 3) & 3;
    const double ax = x[n] - x[k], ay = y[n] - y[k];
    const double bx = x[p] - x[k], by = y[p] - y[k];
    const double jac = ax * by - ay * bx;
    if (!(jac > 0.0)) flags |= 1;
    const double dot = ax * bx + ay * by;
    const double lim = (dot > 0.0 ? cmin2 : cmax2) * (len2[k] * len2[p]);
    if (!(dot * dot <= lim)) flags |= 2;
  }
  const double lmax = std::fmax(std::fmax(len2[0], len2[1]), std::fmax(len2[2], len2[3]));
  const double lmin = std::fmin(std::fmin(len2[0], len2[1]), std::fmin(len2[2], len2[3]));
  if (!(lmax <= aspect2 * lmin)) flags |= 4;
  return flags;
}

}  // namespace rb::fem
