#pragma once
// Structure-of-arrays stores of the FEM module. They are plain data, public on purpose: a coupling
// module adds contact forces to fx_ext / fy_ext of the nodes it touches (between the FEM force
// stage and its integrate stage) and reads positions and velocities of boundary nodes.
// Plane strain, unit thickness: masses in kg/m, forces in N/m, energies in J/m.
#include <cstdint>
#include <string_view>
#include <vector>

namespace rb::fem {

struct NodeStore {
  std::vector<double> x, y;        // current position (m)
  std::vector<double> x0, y0;      // reference position (m)
  std::vector<double> vx, vy;      // velocity (m/s): full step after integrate, mid-step after predict
  std::vector<double> mass;        // lumped mass (kg/m)
  std::vector<double> fx_int, fy_int;  // internal (resisting) force from the elements (N/m)
  std::vector<double> fx_ext, fy_ext;  // external force: this module's loads + coupling (N/m)
  std::vector<double> fx_rct, fy_rct;  // reaction of prescribed-velocity constraints (N/m)
  // Work accumulated since the start, per node (J/m): W = int F . v dt (Lanari & Fakhimi 2015,
  // Eq. 12) of the external + reaction forces, and of the internal and damping forces.
  std::vector<double> work_ext, work_int, work_damp;

  std::size_t size() const { return x.size(); }
  template <class V>
  void visit_fields(V&& v) {
    v("x", x); v("y", y); v("x0", x0); v("y0", y0); v("vx", vx); v("vy", vy); v("mass", mass);
    v("fx_int", fx_int); v("fy_int", fy_int); v("fx_ext", fx_ext); v("fy_ext", fy_ext);
    v("fx_rct", fx_rct); v("fy_rct", fy_rct);
    v("work_ext", work_ext); v("work_int", work_int); v("work_damp", work_damp);
  }
};

struct ElementStore {
  std::vector<std::uint32_t> conn;    // 4 node indices per element, counter-clockwise
  std::vector<std::uint16_t> material;
  std::vector<double> sxx, syy, sxy, szz;  // Cauchy stress at the element's one point (Pa)
  std::vector<double> eps_p;               // equivalent plastic strain
  std::vector<double> hg_qx, hg_qy;        // hourglass generalized forces (N/m)
  std::vector<double> mass;                // rho0 * A0 (kg/m): the density is mass / area
  // Energies accumulated since the start (J/m): stress work int sigma : D dA dt (elastic +
  // plastic), plastic dissipation, hourglass work, bulk-viscosity dissipation.
  std::vector<double> e_stress_work, e_plastic, e_hourglass, e_viscous;
  // Bulk-viscosity pressure applied with the forces of the last pass (Pa) and the volumetric
  // strain rate tr D it came from (1/s).
  std::vector<double> q_bulk, ev_rate;
  // Per step scratch written by the element loop: nodal forces (8 per element, gathered per node
  // in a fixed order), stable step of the element (s) and mesh-health flags.
  std::vector<double> force;
  std::vector<double> dt_stable;
  std::vector<std::uint8_t> flags;

  std::size_t size() const { return material.size(); }
  template <class V>
  void visit_fields(V&& v) {
    v("conn", conn); v("material", material);
    v("sxx", sxx); v("syy", syy); v("sxy", sxy); v("szz", szz); v("eps_p", eps_p);
    v("hg_qx", hg_qx); v("hg_qy", hg_qy); v("mass", mass);
    v("e_stress_work", e_stress_work); v("e_plastic", e_plastic); v("e_hourglass", e_hourglass);
    v("e_viscous", e_viscous); v("q_bulk", q_bulk); v("ev_rate", ev_rate);
  }
};

}  // namespace rb::fem
