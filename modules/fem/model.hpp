#pragma once
// Explicit plane-strain dynamics of a quadrilateral mesh: the FEM module's solver.
//
// Time integration is central difference written as kick-drift-kick (velocity Verlet, which for a
// constant step is algebraically the same scheme):
//   predict:   v(n+1/2) = v(n) + dt/2 a(n);          x(n+1) = x(n) + dt v(n+1/2)
//   forces:    element stresses from the velocity gradient at the mid-step geometry
//              x(n+1/2) = x(n+1) - dt/2 v(n+1/2); internal forces at x(n+1); loads at t(n+1)
//   integrate: v(n+1) = v(n+1/2) + dt/2 a(n+1)
// A coupling module adds its forces to NodeStore::fx_cpl / fy_cpl in the coupling stage; predict
// clears them after its kick.
// The model owns no global step: every stage takes the dt it is to use, and critical_dt_s()
// reports the module's own stability limit.
//
// Element: one-point (uniform strain) quadrilateral with Flanagan-Belytschko hourglass control;
// objective stress update with the Jaumann rate integrated by the Hughes-Winget rotation. See
// README.md for why these were chosen.
#include <cmath>
#include <cstdint>
#include <limits>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "modules/fem/history.hpp"
#include "modules/fem/material.hpp"
#include "modules/fem/mesh.hpp"
#include "modules/fem/quad.hpp"
#include "modules/fem/store.hpp"

namespace rb::fem {

struct Controls {
  /// Bulk viscosity in compression, q = rho l (c0 l ev^2 - c1 c ev) for ev = tr D < 0, l = sqrt(A)
  /// (von Neumann & Richtmyer 1950 quadratic term, Landshoff 1955 linear term).
  double bulk_viscosity_linear = 0.06;
  double bulk_viscosity_quadratic = 1.5;
  /// Mass-proportional damping f = -alpha m v (1/s), for dynamic relaxation only; 0 by default.
  double mass_damping_per_s = 0.0;
  /// Factor on the element bound dt = L / c: covers the hourglass stiffness, the bulk viscosity
  /// bound lagging a step behind a steepening compression and the change of geometry during a
  /// step. 0.9 went unstable for a liner of E = 11.9 GPa under a sustained 15 GPa (an element
  /// compressed to a quarter of its area within 1.3 us); 0.8 and below ran and agreed with 0.2.
  double safety_factor = 0.8;
  QualityLimits limits;
};

/// Direction of a prescribed velocity.
enum class Direction : std::uint8_t {
  kX,       // vx = v(t)
  kY,       // vy = v(t)
  kRadial,  // v = v(t) e_r, e_r the unit vector from the centre to the node's reference position
};

/// Energies of the whole mesh (J/m). The balance: external_work = kinetic + elastic + plastic +
/// hourglass + viscous + damping, where external_work includes the work of the constraint
/// reactions and damping = -(work of the damping forces) >= 0.
struct Energies {
  double kinetic = 0.0;
  double elastic = 0.0;      // strain energy held by the current stresses
  double stress_work = 0.0;  // int sigma : D dV dt accumulated (elastic + plastic for a cycle)
  double plastic = 0.0;
  double hourglass = 0.0;
  double viscous = 0.0;
  double damping = 0.0;
  double external_work = 0.0;
  double internal_work = 0.0;  // work of the nodal internal forces, int f_int . v dt
  /// external_work - (kinetic + elastic + plastic + hourglass + viscous + damping).
  double balance_error() const {
    return external_work - (kinetic + elastic + plastic + hourglass + viscous + damping);
  }
};

class Model {
 public:
  /// The stores are the given ones (the scene's, in a run) or owned by the model (tests).
  Model(const Mesh& mesh, std::vector<Material> materials, Controls controls = {},
        NodeStore* node_store = nullptr, ElementStore* element_store = nullptr);
  Model(const Model&) = delete;
  Model& operator=(const Model&) = delete;

  // --- Setup (before initialize) -------------------------------------------------------------
  /// Follower pressure (Pa, positive pushes into the body) on segments, on the current geometry.
  void add_pressure(std::vector<Segment> segments, TimeHistory pressure_pa);
  /// Spring and dashpot support on segments, standing in for a surrounding medium: traction
  /// t = -(k u.n + c v.n) n on each node's share of the segment (u the displacement from the
  /// reference position, n the current outward normal). With c = rho_m c_p,m of the medium the
  /// dashpot absorbs normally incident waves (Lysmer & Kuhlemeyer 1969); k = 2 mu_m / a is the
  /// static stiffness of a cylindrical cavity of radius a in an infinite plane-strain medium
  /// (Lamé). The spring is explicit, the dashpot implicit in the kicks.
  void add_support(std::vector<Segment> segments, double stiffness_pa_per_m,
                   double impedance_pa_s_per_m);
  /// Prescribed velocity (m/s) of a node set. A later constraint on the same node and component
  /// replaces an earlier one.
  void prescribe_velocity(const std::vector<std::uint32_t>& nodes, Direction direction,
                          TimeHistory velocity_m_per_s, double center_x_m = 0.0,
                          double center_y_m = 0.0);
  /// Masses, node-element incidence and the forces at t0_s (from the current stresses and the
  /// loads at t0_s). Call once, after the setup and after setting any initial velocities.
  void initialize(double t0_s);

  // --- Step stages ---------------------------------------------------------------------------
  /// Largest stable step (s), with the safety factor, for the state after the last force pass.
  double critical_dt_s() const { return std::fmin(element_dt_s_, support_dt_s_); }
  /// The element whose stable step is the smallest (the first one on a tie).
  std::size_t limiting_element() const;
  /// First half kick with the forces of time t_s and the constraints at t_s + dt_s / 2, then
  /// drift; clears the coupling forces for the coupling stage to fill.
  void predict(double t_s, double dt_s, bool clear_coupling = true);
  /// Element pass (stresses, per-element forces), module loads at t_s + dt_s: the forces stage.
  void compute_forces(double t_s, double dt_s);
  /// Sums per-element forces per node in fixed order: the gather stage.
  void gather_forces();
  /// Second half kick with the forces of t_s + dt_s and the constraints at t_s + dt_s.
  void integrate(double t_s, double dt_s);
  /// One whole step from t_s to t_s + dt_s.
  void step(double t_s, double dt_s) {
    predict(t_s, dt_s);
    compute_forces(t_s, dt_s);
    gather_forces();
    integrate(t_s, dt_s);
  }
  /// Throws NumericalStop naming the first node with a non-finite position or velocity, else the
  /// first element beyond the mesh-health limits (its nodes, centroid, angles, aspect ratio).
  void check_health(double t_s) const;

  // --- Diagnostics ---------------------------------------------------------------------------
  Energies energies() const;
  /// Work done on the mesh through a node set since the start (J/m): the sum of the nodes'
  /// accumulated int (F_ext + F_reaction) . v dt, Lanari & Fakhimi 2015 Eq. 12.
  double work_j(const std::vector<std::uint32_t>& nodes) const;
  /// Current area of element e (m^2) and its centroid.
  double element_area_m2(std::size_t e) const;
  void element_centroid(std::size_t e, double& x_m, double& y_m) const;
  Stress element_stress(std::size_t e) const {
    return {elements.sxx[e], elements.syy[e], elements.sxy[e], elements.szz[e]};
  }

  const std::vector<Material>& materials() const { return materials_; }
  const Controls& controls() const { return controls_; }
  const Mesh& mesh() const { return mesh_; }

 private:
  std::unique_ptr<NodeStore> own_nodes_;
  std::unique_ptr<ElementStore> own_elements_;

 public:
  NodeStore& nodes;
  ElementStore& elements;

 private:
  struct Pressure {
    std::vector<Segment> segments;
    TimeHistory pressure_pa;
  };
  void element_pass(double dt_s);
  void apply_loads(double t_s);
  void kick(double t_bc_s, double half_dt_s, double drift_dt_s, bool clear_coupling);

  Mesh mesh_;
  std::vector<Material> materials_;
  Controls controls_;
  struct Support {
    std::vector<Segment> segments;
    double stiffness_pa_per_m, impedance_pa_s_per_m;
  };
  std::vector<Pressure> pressures_;
  std::vector<Support> supports_;
  std::vector<std::uint32_t> support_nodes_;  // nodes on any support segment
  std::vector<std::uint8_t> has_dash_;
  std::vector<double> dash_xx_, dash_xy_, dash_yy_, spring_;  // per node, support nodes only
  std::vector<TimeHistory> channels_;                         // prescribed-velocity histories
  std::vector<double> channel_value_;                         // their values at the current kick
  std::vector<std::int32_t> bc_x_, bc_y_;  // channel per node and component, -1 = free
  std::vector<double> bc_coef_x_, bc_coef_y_;
  std::vector<std::uint32_t> incid_offset_, incid_item_;  // node -> 2 * (4 e + corner), sorted
  double element_dt_s_ = 0.0;
  double support_dt_s_ = std::numeric_limits<double>::infinity();
  double last_dt_s_ = 0.0;  // step of the previous element pass (viscous work bookkeeping)
  bool initialized_ = false;
};

}  // namespace rb::fem
