#include "modules/fem/model.hpp"

#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>
#include <string>

#include "modules/fem/errors.hpp"
#include "modules/fem/parallel.hpp"

namespace rb::fem {
namespace {

constexpr std::size_t kElementGrain = 256;
constexpr std::size_t kNodeGrain = 1024;

std::string fmt(const char* f, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, f, v);
  return buf;
}

}  // namespace

Model::Model(const Mesh& mesh, std::vector<Material> materials, Controls controls)
    : mesh_(mesh), materials_(std::move(materials)), controls_(controls) {
  const std::size_t nn = mesh.node_count(), ne = mesh.element_count();
  if (mesh.x_m.size() != mesh.y_m.size() || mesh.conn.size() != 4 * ne)
    throw std::invalid_argument("fem mesh: inconsistent array sizes");
  if (materials_.empty()) throw std::invalid_argument("fem: no material given");
  for (std::size_t e = 0; e < ne; ++e) {
    if (mesh.material[e] >= materials_.size())
      throw std::invalid_argument("fem mesh: element " + std::to_string(e) + " uses material " +
                                  std::to_string(mesh.material[e]) + " but only " +
                                  std::to_string(materials_.size()) + " are defined");
    for (int k = 0; k < 4; ++k)
      if (mesh.conn[4 * e + k] >= nn)
        throw std::invalid_argument("fem mesh: element " + std::to_string(e) +
                                    " refers to node " + std::to_string(mesh.conn[4 * e + k]) +
                                    " of " + std::to_string(nn));
  }
  if (!(controls_.safety_factor > 0.0 && controls_.safety_factor <= 1.0))
    throw std::invalid_argument("fem: safety_factor must be in (0, 1], got " +
                                std::to_string(controls_.safety_factor));
  if (!(controls_.hourglass_coefficient >= 0.0 && controls_.bulk_viscosity_linear >= 0.0 &&
        controls_.bulk_viscosity_quadratic >= 0.0 && controls_.mass_damping_per_s >= 0.0))
    throw std::invalid_argument("fem: hourglass, bulk viscosity and damping must be >= 0");
  const auto& lim = controls_.limits;
  if (!(lim.min_angle_deg >= 0.0 && lim.min_angle_deg < 90.0 && lim.max_angle_deg > 90.0 &&
        lim.max_angle_deg <= 180.0 && lim.max_aspect >= 1.0))
    throw std::invalid_argument(
        "fem: quality limits need 0 <= min_angle_deg < 90 < max_angle_deg <= 180 and "
        "max_aspect >= 1");

  nodes.x = mesh.x_m;
  nodes.y = mesh.y_m;
  nodes.x0 = mesh.x_m;
  nodes.y0 = mesh.y_m;
  for (auto* v : {&nodes.vx, &nodes.vy, &nodes.mass, &nodes.fx_int, &nodes.fy_int, &nodes.fx_ext,
                  &nodes.fy_ext, &nodes.fx_rct, &nodes.fy_rct, &nodes.work_ext, &nodes.work_int,
                  &nodes.work_damp})
    v->assign(nn, 0.0);
  elements.conn = mesh.conn;
  elements.material = mesh.material;
  for (auto* v : {&elements.sxx, &elements.syy, &elements.sxy, &elements.szz, &elements.eps_p,
                  &elements.hg_qx, &elements.hg_qy, &elements.mass, &elements.e_stress_work,
                  &elements.e_plastic, &elements.e_hourglass, &elements.e_viscous,
                  &elements.dt_stable})
    v->assign(ne, 0.0);
  elements.force.assign(8 * ne, 0.0);
  elements.flags.assign(ne, 0);
  bc_x_.assign(nn, -1);
  bc_y_.assign(nn, -1);
  bc_coef_x_.assign(nn, 0.0);
  bc_coef_y_.assign(nn, 0.0);
}

void Model::add_pressure(std::vector<Segment> segments, TimeHistory pressure_pa) {
  for (const auto& s : segments)
    if (s[0] >= nodes.size() || s[1] >= nodes.size())
      throw std::invalid_argument("fem pressure: segment refers to a node outside the mesh");
  pressures_.push_back({std::move(segments), std::move(pressure_pa)});
}

void Model::prescribe_velocity(const std::vector<std::uint32_t>& set, Direction direction,
                               TimeHistory velocity, double cx, double cy) {
  const auto channel = static_cast<std::int32_t>(channels_.size());
  channels_.push_back(std::move(velocity));
  channel_value_.push_back(0.0);
  for (std::uint32_t n : set) {
    if (n >= nodes.size())
      throw std::invalid_argument("fem velocity constraint: node " + std::to_string(n) +
                                  " outside the mesh");
    switch (direction) {
      case Direction::kX:
        bc_x_[n] = channel;
        bc_coef_x_[n] = 1.0;
        break;
      case Direction::kY:
        bc_y_[n] = channel;
        bc_coef_y_[n] = 1.0;
        break;
      case Direction::kRadial: {
        const double dx = nodes.x0[n] - cx, dy = nodes.y0[n] - cy;
        const double r = std::hypot(dx, dy);
        if (!(r > 0.0))
          throw std::invalid_argument("fem radial velocity: node " + std::to_string(n) +
                                      " sits on the centre");
        bc_x_[n] = bc_y_[n] = channel;
        bc_coef_x_[n] = dx / r;
        bc_coef_y_[n] = dy / r;
        break;
      }
    }
  }
}

void Model::initialize(double t0_s) {
  const std::size_t nn = nodes.size(), ne = elements.size();
  // Lumped mass: a quarter of each element's mass to each corner (the lumping FB81's stability
  // bound assumes).
  std::fill(nodes.mass.begin(), nodes.mass.end(), 0.0);
  for (std::size_t e = 0; e < ne; ++e) {
    double x[4], y[4];
    for (int k = 0; k < 4; ++k) {
      x[k] = nodes.x0[elements.conn[4 * e + k]];
      y[k] = nodes.y0[elements.conn[4 * e + k]];
    }
    const double area = quad_area(x, y);
    if (!(area > 0.0))
      throw std::invalid_argument("fem mesh: element " + std::to_string(e) +
                                  " has non-positive area " + std::to_string(area) +
                                  " m^2 (corners must run counter-clockwise)");
    elements.mass[e] = materials_[elements.material[e]].density_kg_per_m3 * area;
  }
  // Node -> (element, corner) incidence, in increasing element order: the fixed summation order
  // of the gather.
  incid_offset_.assign(nn + 1, 0);
  for (std::uint32_t n : elements.conn) ++incid_offset_[n + 1];
  for (std::size_t n = 0; n < nn; ++n) incid_offset_[n + 1] += incid_offset_[n];
  incid_item_.assign(4 * ne, 0);
  std::vector<std::uint32_t> fill(incid_offset_.begin(), incid_offset_.end() - 1);
  for (std::size_t e = 0; e < ne; ++e)
    for (int k = 0; k < 4; ++k) {
      const std::uint32_t n = elements.conn[4 * e + k];
      incid_item_[fill[n]++] = static_cast<std::uint32_t>(2 * (4 * e + k));
      nodes.mass[n] += 0.25 * elements.mass[e];
    }
  for (std::size_t n = 0; n < nn; ++n)
    if (!(nodes.mass[n] > 0.0))
      throw std::invalid_argument("fem mesh: node " + std::to_string(n) +
                                  " belongs to no element");
  element_pass(0.0);
  gather_forces();
  apply_loads(t0_s);
  initialized_ = true;
  check_health(t0_s);  // a mesh that starts beyond the limits is refused here
}

// The element loop: one pass over all elements computing, per element and independently of the
// others, the stress update over the step and the element's nodal forces at the end of the step.
//
// Stress update (per element, one point):
//   L = sum_I v_I (x) b_I(x_mid) velocity gradient at the mid-step geometry; D = sym L, spin
//   omega = (L_yx - L_xy) / 2.
//   Objective rotation of the old stress by the Hughes-Winget incremental rotation
//   R = (I - dt W / 2)^-1 (I + dt W / 2) (Hughes & Winget 1980, IJNME 15:1862), which in 2D is the
//   exact rotation by 2 atan(omega dt / 2). With the mid-step gradient, a rigid rotation gives
//   D = 0 exactly and R equal to the rotation itself, so the update is incrementally objective.
//   Material law on d_eps = D dt turned forward by half the step's rotation, so the increment
//   and the rotated old stress share the end-of-step frame (second order in a spinning body).
// Hourglass control (FB81, stiffness form): generalized hourglass rates qdot_i = sum_I gamma_I
//   v_iI; Q_i += k dt qdot_i (Q rotated with the element first); forces f_iI = Q_i gamma_I. The
//   stiffness k = kappa 2 mu A b.b scales with the shear modulus, not lambda + 2 mu, so that the
//   hourglass modes do not bring back volumetric stiffness for nearly incompressible flow.
// Bulk viscosity in compression adds the pressure q to the stress used for the forces.
// Forces: f_I = A (sigma - q I) b_I + Q gamma_I, with A, b, gamma at the end-of-step geometry.
void Model::element_pass(double dt) {
  const std::size_t ne = elements.size();
  const double* X = nodes.x.data();
  const double* Y = nodes.y.data();
  const double* VX = nodes.vx.data();
  const double* VY = nodes.vy.data();
  const std::uint32_t* conn = elements.conn.data();
  const Material* mats = materials_.data();
  const double kappa = controls_.hourglass_coefficient;
  const double c1 = controls_.bulk_viscosity_linear, c0 = controls_.bulk_viscosity_quadratic;
  const double cos_min = std::cos(controls_.limits.min_angle_deg * M_PI / 180.0);
  const double cos_max = std::cos(controls_.limits.max_angle_deg * M_PI / 180.0);
  const double aspect2 = controls_.limits.max_aspect * controls_.limits.max_aspect;
  ElementStore& es = elements;

  parallel_for(
      ne,
      [&](std::size_t begin, std::size_t end) {
        for (std::size_t e = begin; e < end; ++e) {
          double x[4], y[4], vx[4], vy[4];
          for (int k = 0; k < 4; ++k) {
            const std::uint32_t n = conn[4 * e + k];
            x[k] = X[n];
            y[k] = Y[n];
            vx[k] = VX[n];
            vy[k] = VY[n];
          }
          const Material& mat = mats[es.material[e]];
          Stress s{es.sxx[e], es.syy[e], es.sxy[e], es.szz[e]};
          double qx = es.hg_qx[e], qy = es.hg_qy[e];
          double q_bulk = 0.0, ev_rate = 0.0;

          if (dt > 0.0) {
            double xm[4], ym[4];
            for (int k = 0; k < 4; ++k) {
              xm[k] = x[k] - 0.5 * dt * vx[k];
              ym[k] = y[k] - 0.5 * dt * vy[k];
            }
            const QuadGradient gm = quad_gradient(xm, ym);
            if (gm.area > 0.0) {
              double lxx = 0.0, lyy = 0.0, lxy = 0.0, lyx = 0.0;
              for (int k = 0; k < 4; ++k) {
                lxx += vx[k] * gm.bx[k];
                lyy += vy[k] * gm.by[k];
                lxy += vx[k] * gm.by[k];
                lyx += vy[k] * gm.bx[k];
              }
              // Hughes-Winget: a = omega dt / 2, cos = (1 - a^2) / (1 + a^2), sin = 2a / (1 + a^2).
              const double a = 0.25 * dt * (lyx - lxy);
              const double inv = 1.0 / (1.0 + a * a);
              const double c = (1.0 - a * a) * inv, sn = 2.0 * a * inv;
              const double cc = c * c, ss = sn * sn, cs = c * sn;
              const Stress r{cc * s.xx - 2.0 * cs * s.xy + ss * s.yy,
                             ss * s.xx + 2.0 * cs * s.xy + cc * s.yy,
                             cs * (s.xx - s.yy) + (cc - ss) * s.xy, s.zz};
              const double rqx = c * qx - sn * qy, rqy = sn * qx + c * qy;

              // The strain increment belongs to the mid-step frame; turn it forward by half the
              // step's rotation (angle atan(a)) into the end-of-step frame of the rotated stress.
              // Adding it unrotated would misalign every increment by half a step's rotation,
              // an error that accumulates to first order in dt in a spinning body.
              const double hc = 1.0 / std::sqrt(1.0 + a * a), hs = a * hc;
              const double ex = dt * lxx, ey = dt * lyy, exy = 0.5 * dt * (lxy + lyx);
              const double hcc = hc * hc, hss = hs * hs, hcs = hc * hs;
              const StrainIncrement de{hcc * ex - 2.0 * hcs * exy + hss * ey,
                                       hss * ex + 2.0 * hcs * exy + hcc * ey,
                                       hcs * (ex - ey) + (hcc - hss) * exy};
              s = r;
              const double dep = material_increment(mat, de, s);
              es.e_stress_work[e] +=
                  0.5 * gm.area *
                  ((r.xx + s.xx) * de.xx + (r.yy + s.yy) * de.yy + 2.0 * (r.xy + s.xy) * de.xy);
              if (dep > 0.0) {
                es.eps_p[e] += dep;
                es.e_plastic[e] += gm.area * mat.yield_stress_pa * dep;
              }

              double gam[4];
              hourglass_shape(xm, ym, gm, gam);
              double gdx = 0.0, gdy = 0.0, bb = 0.0;
              for (int k = 0; k < 4; ++k) {
                gdx += gam[k] * vx[k];
                gdy += gam[k] * vy[k];
                bb += gm.bx[k] * gm.bx[k] + gm.by[k] * gm.by[k];
              }
              // Same half-step rotation of the hourglass rate into the end-of-step frame.
              const double qdx = hc * gdx - hs * gdy, qdy = hs * gdx + hc * gdy;
              const double khg = kappa * 2.0 * mat.shear_modulus_pa * gm.area * bb;
              qx = rqx + khg * dt * qdx;
              qy = rqy + khg * dt * qdy;
              es.e_hourglass[e] += 0.5 * dt * ((rqx + qx) * qdx + (rqy + qy) * qdy);

              ev_rate = lxx + lyy;
              if (ev_rate < 0.0) {
                const double rho = es.mass[e] / gm.area;
                const double len = std::sqrt(gm.area);
                const double cd = std::sqrt(mat.p_wave_modulus_pa / rho);
                q_bulk = rho * len * (c0 * len * ev_rate * ev_rate - c1 * cd * ev_rate);
                es.e_viscous[e] += q_bulk * (-ev_rate) * gm.area * dt;
              }
            }
          }
          es.sxx[e] = s.xx;
          es.syy[e] = s.yy;
          es.sxy[e] = s.xy;
          es.szz[e] = s.zz;
          es.hg_qx[e] = qx;
          es.hg_qy[e] = qy;

          const QuadGradient g = quad_gradient(x, y);
          double gam[4];
          hourglass_shape(x, y, g, gam);
          const double pxx = s.xx - q_bulk, pyy = s.yy - q_bulk;
          double* f = es.force.data() + 8 * e;
          for (int k = 0; k < 4; ++k) {
            f[2 * k] = g.area * (pxx * g.bx[k] + s.xy * g.by[k]) + qx * gam[k];
            f[2 * k + 1] = g.area * (s.xy * g.bx[k] + pyy * g.by[k]) + qy * gam[k];
          }

          es.flags[e] = quad_flags(x, y, cos_min, cos_max, aspect2);
          double dt_e = std::numeric_limits<double>::infinity();
          if (g.area > 0.0) {
            const double len = quad_length(x, y, g.area);
            const double rho = es.mass[e] / g.area;
            const double cd = std::sqrt(mat.p_wave_modulus_pa / rho);
            // With bulk viscosity the bound becomes L / (Q + sqrt(Q^2 + c^2)), Q the viscous
            // signal speed c1 c + c0 l |ev| (the usual form for artificial viscosity).
            const double qv =
                ev_rate < 0.0 ? c1 * cd + c0 * std::sqrt(g.area) * (-ev_rate) : 0.0;
            dt_e = len / (qv + std::sqrt(qv * qv + cd * cd));
          }
          es.dt_stable[e] = dt_e;
        }
      },
      kElementGrain);

  const double* dts = es.dt_stable.data();
  critical_dt_s_ = controls_.safety_factor *
                   ordered_min(
                       ne,
                       [&](std::size_t b, std::size_t e) {
                         double m = std::numeric_limits<double>::infinity();
                         for (std::size_t i = b; i < e; ++i) m = std::fmin(m, dts[i]);
                         return m;
                       },
                       std::numeric_limits<double>::infinity());
}

void Model::gather_forces() {
  const double* f = elements.force.data();
  const std::uint32_t* off = incid_offset_.data();
  const std::uint32_t* item = incid_item_.data();
  double* fx = nodes.fx_int.data();
  double* fy = nodes.fy_int.data();
  parallel_for(
      nodes.size(),
      [&](std::size_t b, std::size_t e) {
        for (std::size_t n = b; n < e; ++n) {
          double sx = 0.0, sy = 0.0;
          for (std::uint32_t k = off[n]; k < off[n + 1]; ++k) {
            sx += f[item[k]];
            sy += f[item[k] + 1];
          }
          fx[n] = sx;
          fy[n] = sy;
        }
      },
      kNodeGrain);
}

void Model::apply_loads(double t_s) {
  double* fx = nodes.fx_ext.data();
  double* fy = nodes.fy_ext.data();
  parallel_for(
      nodes.size(),
      [&](std::size_t b, std::size_t e) {
        for (std::size_t n = b; n < e; ++n) fx[n] = fy[n] = 0.0;
      },
      kNodeGrain);
  // Boundary segments are few; one sequential pass keeps the summation order fixed.
  for (const Pressure& p : pressures_) {
    const double pa = p.pressure_pa(t_s);
    if (pa == 0.0) continue;
    for (const Segment& s : p.segments) {
      // Force -p n L on the segment with outward normal n L = (dy, -dx), half to each end.
      const double dx = nodes.x[s[1]] - nodes.x[s[0]];
      const double dy = nodes.y[s[1]] - nodes.y[s[0]];
      const double hx = -0.5 * pa * dy, hy = 0.5 * pa * dx;
      fx[s[0]] += hx;
      fy[s[0]] += hy;
      fx[s[1]] += hx;
      fy[s[1]] += hy;
    }
  }
}

void Model::compute_forces(double t_s, double dt_s) {
  element_pass(dt_s);
  apply_loads(t_s + dt_s);
}

// Half kick of all nodes. With v0, v1 the velocities before and after, the work of each force F
// over the half step is h F . (v0 + v1) / 2; the sum over all forces then equals the change of
// kinetic energy exactly, so the energy balance closes to round-off at the nodes and its
// residual measures only the element (stress-work) side. A constrained component takes its
// prescribed value and the reaction R = m (v1 - v0) / h - F is recorded.
void Model::kick(double t_bc_s, double h, double drift_dt) {
  for (std::size_t c = 0; c < channels_.size(); ++c) channel_value_[c] = channels_[c](t_bc_s);
  const double alpha = controls_.mass_damping_per_s;
  const double* chan = channel_value_.data();
  NodeStore& ns = nodes;
  parallel_for(
      ns.size(),
      [&](std::size_t b, std::size_t e) {
        for (std::size_t n = b; n < e; ++n) {
          const double m = ns.mass[n];
          const double fx = ns.fx_ext[n] - ns.fx_int[n];
          const double fy = ns.fy_ext[n] - ns.fy_int[n];
          const double vx0 = ns.vx[n], vy0 = ns.vy[n];
          double vx1, vy1, rx = 0.0, ry = 0.0, dx = 0.0, dy = 0.0;
          if (bc_x_[n] >= 0) {
            vx1 = chan[bc_x_[n]] * bc_coef_x_[n];
            rx = m * (vx1 - vx0) / h - fx;
          } else {
            dx = -alpha * m * vx0;
            vx1 = vx0 + h * (fx + dx) / m;
          }
          if (bc_y_[n] >= 0) {
            vy1 = chan[bc_y_[n]] * bc_coef_y_[n];
            ry = m * (vy1 - vy0) / h - fy;
          } else {
            dy = -alpha * m * vy0;
            vy1 = vy0 + h * (fy + dy) / m;
          }
          const double bx = 0.5 * (vx0 + vx1), by = 0.5 * (vy0 + vy1);
          ns.work_ext[n] += h * ((ns.fx_ext[n] + rx) * bx + (ns.fy_ext[n] + ry) * by);
          ns.work_int[n] += h * (ns.fx_int[n] * bx + ns.fy_int[n] * by);
          ns.work_damp[n] += h * (dx * bx + dy * by);
          ns.fx_rct[n] = rx;
          ns.fy_rct[n] = ry;
          ns.vx[n] = vx1;
          ns.vy[n] = vy1;
          if (drift_dt > 0.0) {
            ns.x[n] += drift_dt * vx1;
            ns.y[n] += drift_dt * vy1;
          }
        }
      },
      kNodeGrain);
}

void Model::predict(double t_s, double dt_s) {
  if (!initialized_) throw std::logic_error("fem: initialize() must be called before stepping");
  kick(t_s + 0.5 * dt_s, 0.5 * dt_s, dt_s);
}

void Model::integrate(double t_s, double dt_s) { kick(t_s + dt_s, 0.5 * dt_s, 0.0); }

double Model::element_area_m2(std::size_t e) const {
  double x[4], y[4];
  for (int k = 0; k < 4; ++k) {
    x[k] = nodes.x[elements.conn[4 * e + k]];
    y[k] = nodes.y[elements.conn[4 * e + k]];
  }
  return quad_area(x, y);
}

void Model::element_centroid(std::size_t e, double& cx, double& cy) const {
  cx = cy = 0.0;
  for (int k = 0; k < 4; ++k) {
    cx += 0.25 * nodes.x[elements.conn[4 * e + k]];
    cy += 0.25 * nodes.y[elements.conn[4 * e + k]];
  }
}

void Model::check_health(double t_s) const {
  const NodeStore& ns = nodes;
  const std::size_t bad_node = first_index(ns.size(), [&](std::size_t n) {
    return !(std::isfinite(ns.x[n]) && std::isfinite(ns.y[n]) && std::isfinite(ns.vx[n]) &&
             std::isfinite(ns.vy[n]));
  });
  if (bad_node < ns.size()) {
    throw NumericalStop("fem: node " + std::to_string(bad_node) + " (reference position (" +
                        fmt("%.6g", ns.x0[bad_node]) + ", " + fmt("%.6g", ns.y0[bad_node]) +
                        ") m) has a non-finite position or velocity at t = " +
                        fmt("%.6g", t_s) + " s");
  }
  const std::size_t bad = first_index(elements.size(),
                                      [&](std::size_t e) { return elements.flags[e] != 0; });
  if (bad == elements.size()) return;
  double x[4], y[4];
  for (int k = 0; k < 4; ++k) {
    x[k] = ns.x[elements.conn[4 * bad + k]];
    y[k] = ns.y[elements.conn[4 * bad + k]];
  }
  const QuadQuality q = quad_quality(x, y);
  double cx, cy;
  element_centroid(bad, cx, cy);
  const auto& lim = controls_.limits;
  std::string why;
  const std::uint8_t fl = elements.flags[bad];
  if (fl & 1) why = "non-positive corner Jacobian " + fmt("%.3g", q.min_corner_jacobian_m2) + " m^2 (inverted or re-entrant corner)";
  else if (fl & 2)
    why = "corner angles " + fmt("%.1f", q.min_angle_deg) + "-" + fmt("%.1f", q.max_angle_deg) +
          " deg outside [" + fmt("%g", lim.min_angle_deg) + ", " + fmt("%g", lim.max_angle_deg) +
          "] deg";
  else
    why = "aspect ratio " + fmt("%.3g", q.aspect) + " above " + fmt("%g", lim.max_aspect);
  std::string nodes_list;
  for (int k = 0; k < 4; ++k) {
    if (k) nodes_list += ' ';
    nodes_list += std::to_string(elements.conn[4 * bad + k]);
  }
  throw NumericalStop("fem: element " + std::to_string(bad) + " (nodes " + nodes_list +
                      ", centroid (" + fmt("%.6g", cx) + ", " + fmt("%.6g", cy) +
                      ") m) is too distorted at t = " + fmt("%.6g", t_s) + " s: " + why +
                      "; its angles " + fmt("%.1f", q.min_angle_deg) + "-" +
                      fmt("%.1f", q.max_angle_deg) + " deg, aspect ratio " +
                      fmt("%.3g", q.aspect));
}

Energies Model::energies() const {
  Energies en;
  const NodeStore& ns = nodes;
  const std::size_t nn = ns.size(), ne = elements.size();
  auto node_sum = [&](auto&& term) {
    return ordered_sum(nn, [&](std::size_t b, std::size_t e) {
      double s = 0.0;
      for (std::size_t n = b; n < e; ++n) s += term(n);
      return s;
    });
  };
  auto elem_sum = [&](auto&& term) {
    return ordered_sum(ne, [&](std::size_t b, std::size_t e) {
      double s = 0.0;
      for (std::size_t i = b; i < e; ++i) s += term(i);
      return s;
    });
  };
  en.kinetic = node_sum(
      [&](std::size_t n) { return 0.5 * ns.mass[n] * (ns.vx[n] * ns.vx[n] + ns.vy[n] * ns.vy[n]); });
  en.external_work = node_sum([&](std::size_t n) { return ns.work_ext[n]; });
  en.internal_work = node_sum([&](std::size_t n) { return ns.work_int[n]; });
  en.damping = -node_sum([&](std::size_t n) { return ns.work_damp[n]; });
  en.elastic = elem_sum([&](std::size_t e) {
    return element_area_m2(e) *
           elastic_energy_density(materials_[elements.material[e]], element_stress(e));
  });
  en.stress_work = elem_sum([&](std::size_t e) { return elements.e_stress_work[e]; });
  en.plastic = elem_sum([&](std::size_t e) { return elements.e_plastic[e]; });
  en.hourglass = elem_sum([&](std::size_t e) { return elements.e_hourglass[e]; });
  en.viscous = elem_sum([&](std::size_t e) { return elements.e_viscous[e]; });
  return en;
}

double Model::work_j(const std::vector<std::uint32_t>& set) const {
  double w = 0.0;
  for (std::uint32_t n : set) w += nodes.work_ext[n];
  return w;
}

}  // namespace rb::fem
