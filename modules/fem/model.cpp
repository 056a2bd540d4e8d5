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

Model::Model(const Mesh& mesh, std::vector<Material> materials, Controls controls,
             NodeStore* node_store, ElementStore* element_store)
    : own_nodes_(node_store ? nullptr : std::make_unique<NodeStore>()),
      own_elements_(element_store ? nullptr : std::make_unique<ElementStore>()),
      nodes(node_store ? *node_store : *own_nodes_),
      elements(element_store ? *element_store : *own_elements_),
      mesh_(mesh),
      materials_(std::move(materials)),
      controls_(controls) {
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
        throw std::invalid_argument("fem mesh: element " + std::to_string(e) + " refers to node " +
                                    std::to_string(mesh.conn[4 * e + k]) + " of " +
                                    std::to_string(nn));
  }
  if (!(controls_.safety_factor > 0.0 && controls_.safety_factor <= 1.0))
    throw std::invalid_argument("fem: safety_factor must be in (0, 1], got " +
                                std::to_string(controls_.safety_factor));
  if (!(controls_.bulk_viscosity_linear >= 0.0 && controls_.bulk_viscosity_quadratic >= 0.0 &&
        controls_.mass_damping_per_s >= 0.0))
    throw std::invalid_argument("fem: bulk viscosity and damping coefficients must be >= 0");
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
                  &nodes.fy_ext, &nodes.fx_cpl, &nodes.fy_cpl, &nodes.fx_rct, &nodes.fy_rct,
                  &nodes.work_ext, &nodes.work_int, &nodes.work_damp})
    v->assign(nn, 0.0);
  elements.conn = mesh.conn;
  elements.material = mesh.material;
  for (auto* v : {&elements.sxx, &elements.syy, &elements.sxy, &elements.szz, &elements.eps_p,
                  &elements.hg_qx, &elements.hg_qy, &elements.mass, &elements.e_stress_work,
                  &elements.e_plastic, &elements.e_hourglass, &elements.e_viscous, &elements.q_bulk,
                  &elements.ev_rate, &elements.dt_stable})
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

void Model::add_support(std::vector<Segment> segments, double k, double c) {
  for (const auto& s : segments)
    if (s[0] >= nodes.size() || s[1] >= nodes.size())
      throw std::invalid_argument("fem support: segment refers to a node outside the mesh");
  if (!(k >= 0.0 && c >= 0.0))
    throw std::invalid_argument("fem support: stiffness and impedance must be >= 0");
  if (dash_xx_.empty()) {
    dash_xx_.assign(nodes.size(), 0.0);
    dash_xy_.assign(nodes.size(), 0.0);
    dash_yy_.assign(nodes.size(), 0.0);
    spring_.assign(nodes.size(), 0.0);
    has_dash_.assign(nodes.size(), 0);
  }
  for (const auto& s : segments)
    for (std::uint32_t n : s)
      if (!has_dash_[n]) {
        has_dash_[n] = 1;
        support_nodes_.push_back(n);
      }
  supports_.push_back({std::move(segments), k, c});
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
      throw std::invalid_argument("fem mesh: node " + std::to_string(n) + " belongs to no element");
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
//   v_iI; Q += dt K qdot (Q rotated with the element first); forces f_iI = Q_i gamma_I. K is the
//   bending stiffness of the element along its two axes (below), built on E / (1 - nu^2), which
//   stays finite as nu -> 1/2, so the hourglass modes do not bring back volumetric locking.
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
  const double c1 = controls_.bulk_viscosity_linear, c0 = controls_.bulk_viscosity_quadratic;
  const double prev_dt = last_dt_s_;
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
              // Element axes: e1 along the xi mid-line (corner 0,3 side to corner 1,2 side).
              double e1x = xm[1] + xm[2] - xm[0] - xm[3], e1y = ym[1] + ym[2] - ym[0] - ym[3];
              const double e1n = 1.0 / std::sqrt(e1x * e1x + e1y * e1y);
              e1x *= e1n;
              e1y *= e1n;
              double gdx = 0.0, gdy = 0.0, b11 = 0.0, b22 = 0.0;
              for (int k = 0; k < 4; ++k) {
                gdx += gam[k] * vx[k];
                gdy += gam[k] * vy[k];
                const double b1 = gm.bx[k] * e1x + gm.by[k] * e1y;
                const double b2 = -gm.bx[k] * e1y + gm.by[k] * e1x;
                b11 += b1 * b1;
                b22 += b2 * b2;
              }
              // Same half-step rotation of the hourglass rate into the end-of-step frame.
              const double qdx = hc * gdx - hs * gdy, qdy = hs * gdx + hc * gdy;
              // Hourglass stiffness tensor k1 e1 e1 + k2 e2 e2 with k_i = kappa (4/3) E' A
              // sum_I (b_I . e_i)^2, E' = E / (1 - nu^2): for a rectangle and kappa = 1 this is
              // the exact plane-strain energy of the element bent along e_i (the mode's
              // parasitic shear left out), i.e. the stiffness of Belytschko & Bindeman's (1991)
              // assumed-strain stabilisation. It rotates with the element (objective).
              const double k1 =
                  mat.hourglass_coefficient * mat.hourglass_modulus_pa * gm.area * b11;
              const double k2 =
                  mat.hourglass_coefficient * mat.hourglass_modulus_pa * gm.area * b22;
              const double q1 = qdx * e1x + qdy * e1y, q2 = -qdx * e1y + qdy * e1x;
              const double fx1 = k1 * q1, fx2 = k2 * q2;
              qx = rqx + dt * (fx1 * e1x - fx2 * e1y);
              qy = rqy + dt * (fx1 * e1y + fx2 * e1x);
              if (mat.kind == MaterialKind::kJ2Plastic) {
                // The bending that an hourglass force Q_i stands for has the fibre stress
                // amplitude 1.5 Q_i s_j, s_j = sqrt(sum_I (b_I . e_j)^2) (exact for a rectangle,
                // with s_j = 1 / (2 * side length along e_j)). It is limited to the plane-strain
                // yield stress 2 sigma_y / sqrt(3): the hourglass resistance of a strongly
                // distorted plastic element never exceeds what its material could carry.
                const double cap = 2.0 / std::sqrt(3.0) * mat.yield_stress_pa;
                double c1q = qx * e1x + qy * e1y, c2q = -qx * e1y + qy * e1x;
                const double sig1 = 1.5 * std::fabs(c1q) * std::sqrt(b22);
                const double sig2 = 1.5 * std::fabs(c2q) * std::sqrt(b11);
                if (sig1 > cap) c1q *= cap / sig1;
                if (sig2 > cap) c2q *= cap / sig2;
                qx = c1q * e1x - c2q * e1y;
                qy = c1q * e1y + c2q * e1x;
              }
              es.e_hourglass[e] += 0.5 * dt * ((rqx + qx) * qdx + (rqy + qy) * qdy);

              ev_rate = lxx + lyy;
              if (ev_rate < 0.0) {
                const double rho = es.mass[e] / gm.area;
                const double len = std::sqrt(gm.area);
                const double cd = std::sqrt(mat.p_wave_modulus_pa / rho);
                q_bulk = rho * len * (c0 * len * ev_rate * ev_rate - c1 * cd * ev_rate);
              }
              // Work of the viscous pressure of the previous pass, q(n-1/2), whose forces acted
              // at t(n) in the half kicks on either side of it: power -q A tr(D(v)), with the
              // velocity at each kick's midpoint written with the rates of the two passes
              // (v(n) interpolates v(n-1/2) and v(n+1/2) in proportion to the steps). Exact
              // against the nodal force work for a fixed geometry even when the rate changes
              // abruptly (a shock), which a q(n+1/2) tr D(n+1/2) estimate is not.
              const double q_old = es.q_bulk[e];
              if (q_old > 0.0) {
                const double h0 = 0.5 * prev_dt, h1 = 0.5 * dt;
                const double ev_old = es.ev_rate[e];
                const double ev_n = (h1 * ev_old + h0 * ev_rate) / (h0 + h1);
                double xn[4], yn[4];
                for (int k = 0; k < 4; ++k) {
                  xn[k] = x[k] - dt * vx[k];
                  yn[k] = y[k] - dt * vy[k];
                }
                es.e_viscous[e] -= q_old * quad_area(xn, yn) *
                                   (h0 * 0.5 * (ev_old + ev_n) + h1 * 0.5 * (ev_n + ev_rate));
              }
            }
          }
          es.sxx[e] = s.xx;
          es.syy[e] = s.yy;
          es.sxy[e] = s.xy;
          es.szz[e] = s.zz;
          es.hg_qx[e] = qx;
          es.hg_qy[e] = qy;
          es.q_bulk[e] = q_bulk;
          es.ev_rate[e] = ev_rate;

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
            // L / c with L = sqrt(2) A / sqrt(d02^2 + d13^2) (quad_length) and c^2 = M A / m,
            // in one square root: dt = sqrt(2 A m / (M (d02^2 + d13^2))).
            const double d02 = (x[2] - x[0]) * (x[2] - x[0]) + (y[2] - y[0]) * (y[2] - y[0]);
            const double d13 = (x[3] - x[1]) * (x[3] - x[1]) + (y[3] - y[1]) * (y[3] - y[1]);
            dt_e = std::sqrt(2.0 * g.area * es.mass[e] / (mat.p_wave_modulus_pa * (d02 + d13)));
            if (ev_rate < 0.0) {
              // With bulk viscosity the bound becomes L / (Q + sqrt(Q^2 + c^2)), Q the viscous
              // signal speed c1 c + c0 l |ev| (the usual form for artificial viscosity).
              const double len = quad_length(x, y, g.area);
              const double cd = std::sqrt(mat.p_wave_modulus_pa * g.area / es.mass[e]);
              const double qv = c1 * cd + c0 * std::sqrt(g.area) * (-ev_rate);
              dt_e = len / (qv + std::sqrt(qv * qv + cd * cd));
            }
          }
          es.dt_stable[e] = dt_e;
        }
      },
      kElementGrain);

  if (dt > 0.0) last_dt_s_ = dt;
  const double* dts = es.dt_stable.data();
  element_dt_s_ = controls_.safety_factor * ordered_min(
                                                ne,
                                                [&](std::size_t b, std::size_t e) {
                                                  double m =
                                                      std::numeric_limits<double>::infinity();
                                                  for (std::size_t i = b; i < e; ++i)
                                                    m = dts[i] < m ? dts[i] : m;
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
  // Supports: the spring is an explicit force; the dashpot is kept as a per-node damping tensor
  // C = sum c (L / 2) n n and integrated implicitly in the kicks, because with an impedance
  // near the liner's own (rho c_p ~ 4e7 Pa s/m for copper, 1e7 for granite) the explicit
  // dashpot sits at its own stability limit.
  for (std::uint32_t n : support_nodes_) dash_xx_[n] = dash_xy_[n] = dash_yy_[n] = spring_[n] = 0.0;
  for (const Support& sp : supports_) {
    for (const Segment& s : sp.segments) {
      const double dx = nodes.x[s[1]] - nodes.x[s[0]];
      const double dy = nodes.y[s[1]] - nodes.y[s[0]];
      const double len = std::hypot(dx, dy);
      if (!(len > 0.0)) continue;
      const double nx = dy / len, ny = -dx / len;
      const double c = sp.impedance_pa_s_per_m * 0.5 * len;
      for (std::uint32_t n : s) {
        const double un = (nodes.x[n] - nodes.x0[n]) * nx + (nodes.y[n] - nodes.y0[n]) * ny;
        const double t = -sp.stiffness_pa_per_m * un * 0.5 * len;
        fx[n] += t * nx;
        fy[n] += t * ny;
        dash_xx_[n] += c * nx * nx;
        dash_xy_[n] += c * nx * ny;
        dash_yy_[n] += c * ny * ny;
        spring_[n] += sp.stiffness_pa_per_m * 0.5 * len;
      }
    }
  }
  // A node on a spring k oscillates at omega^2 <= k / m on top of its element frequencies;
  // dt <= 2 / omega (times the safety factor) keeps the spring stable too.
  support_dt_s_ = std::numeric_limits<double>::infinity();
  for (std::uint32_t n : support_nodes_)
    if (spring_[n] > 0.0)
      support_dt_s_ = std::fmin(
          support_dt_s_, controls_.safety_factor * 2.0 * std::sqrt(nodes.mass[n] / spring_[n]));
}

std::size_t Model::limiting_element() const {
  const double* dts = elements.dt_stable.data();
  const double lo = ordered_min(
      elements.size(),
      [&](std::size_t b, std::size_t e) {
        double m = std::numeric_limits<double>::infinity();
        for (std::size_t i = b; i < e; ++i) m = dts[i] < m ? dts[i] : m;
        return m;
      },
      std::numeric_limits<double>::infinity());
  return first_index(elements.size(), [&](std::size_t e) { return dts[e] == lo; });
}

void Model::compute_forces(double t_s, double dt_s) {
  element_pass(dt_s);
  apply_loads(t_s + dt_s);
}

// Half kick of all nodes. With v0, v1 the velocities before and after, the work of each force F
// over the half step is h F . (v0 + v1) / 2; the sum over all forces then equals the change of
// kinetic energy exactly, so the energy balance closes to round-off at the nodes and its
// residual measures only the element (stress-work) side. A constrained component takes its
// prescribed value and the reaction R = m (v1 - v0) / h - F is recorded. Support dashpots act
// with the end velocity v1 (implicit, unconditionally stable) and count as external forces.
void Model::kick(double t_bc_s, double h, double drift_dt, bool clear_coupling) {
  for (std::size_t c = 0; c < channels_.size(); ++c) channel_value_[c] = channels_[c](t_bc_s);
  const double alpha = controls_.mass_damping_per_s;
  const double* chan = channel_value_.data();
  const bool has_dash = !support_nodes_.empty();
  NodeStore& ns = nodes;
  parallel_for(
      ns.size(),
      [&](std::size_t b, std::size_t e) {
        for (std::size_t n = b; n < e; ++n) {
          const double m = ns.mass[n];
          const double ex = ns.fx_ext[n] + ns.fx_cpl[n], ey = ns.fy_ext[n] + ns.fy_cpl[n];
          const double fx = ex - ns.fx_int[n];
          const double fy = ey - ns.fy_int[n];
          const double vx0 = ns.vx[n], vy0 = ns.vy[n];
          const bool cx = bc_x_[n] >= 0, cy = bc_y_[n] >= 0;
          const double dx = cx ? 0.0 : -alpha * m * vx0;
          const double dy = cy ? 0.0 : -alpha * m * vy0;
          double vx1 = cx ? chan[bc_x_[n]] * bc_coef_x_[n] : 0.0;
          double vy1 = cy ? chan[bc_y_[n]] * bc_coef_y_[n] : 0.0;
          // Free components: m (v1 - v0) = h (f + d - C v1), C the support dashpot tensor
          // (zero for most nodes), solved for v1 with the constrained components known.
          const double gx = m * vx0 + h * (fx + dx), gy = m * vy0 + h * (fy + dy);
          if (!has_dash || (dash_xx_[n] == 0.0 && dash_yy_[n] == 0.0)) {
            if (!cx) vx1 = gx / m;
            if (!cy) vy1 = gy / m;
          } else {
            const double cxx = h * dash_xx_[n], cxy = h * dash_xy_[n], cyy = h * dash_yy_[n];
            if (!cx && !cy) {
              const double a11 = m + cxx, a22 = m + cyy;
              const double det = a11 * a22 - cxy * cxy;
              vx1 = (a22 * gx - cxy * gy) / det;
              vy1 = (a11 * gy - cxy * gx) / det;
            } else if (!cx) {
              vx1 = (gx - cxy * vy1) / (m + cxx);
            } else if (!cy) {
              vy1 = (gy - cxy * vx1) / (m + cyy);
            }
          }
          const double fdx = has_dash ? -(dash_xx_[n] * vx1 + dash_xy_[n] * vy1) : 0.0;
          const double fdy = has_dash ? -(dash_xy_[n] * vx1 + dash_yy_[n] * vy1) : 0.0;
          const double rx = cx ? m * (vx1 - vx0) / h - (fx + fdx) : 0.0;
          const double ry = cy ? m * (vy1 - vy0) / h - (fy + fdy) : 0.0;
          const double bx = 0.5 * (vx0 + vx1), by = 0.5 * (vy0 + vy1);
          ns.work_ext[n] += h * ((ex + fdx + rx) * bx + (ey + fdy + ry) * by);
          ns.work_int[n] += h * (ns.fx_int[n] * bx + ns.fy_int[n] * by);
          ns.work_damp[n] += h * (dx * bx + dy * by);
          ns.fx_rct[n] = rx;
          ns.fy_rct[n] = ry;
          ns.vx[n] = vx1;
          ns.vy[n] = vy1;
          if (drift_dt > 0.0) {
            ns.x[n] += drift_dt * vx1;
            ns.y[n] += drift_dt * vy1;
            if (clear_coupling) ns.fx_cpl[n] = ns.fy_cpl[n] = 0.0;
          }
        }
      },
      kNodeGrain);
}

void Model::predict(double t_s, double dt_s, bool clear_coupling) {
  if (!initialized_) throw std::logic_error("fem: initialize() must be called before stepping");
  kick(t_s + 0.5 * dt_s, 0.5 * dt_s, dt_s, clear_coupling);
}

void Model::integrate(double t_s, double dt_s) {
  kick(t_s + dt_s, 0.5 * dt_s, 0.0, false);
}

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
                        ") m) has a non-finite position or velocity at t = " + fmt("%.6g", t_s) +
                        " s");
  }
  const std::size_t bad =
      first_index(elements.size(), [&](std::size_t e) { return elements.flags[e] != 0; });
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
  if (fl & 1)
    why = "non-positive corner Jacobian " + fmt("%.3g", q.min_corner_jacobian_m2) +
          " m^2 (inverted or re-entrant corner)";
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
                      fmt("%.1f", q.max_angle_deg) + " deg, aspect ratio " + fmt("%.3g", q.aspect));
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
  en.kinetic = node_sum([&](std::size_t n) {
    return 0.5 * ns.mass[n] * (ns.vx[n] * ns.vx[n] + ns.vy[n] * ns.vy[n]);
  });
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
