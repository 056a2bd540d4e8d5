#pragma once
// Structure-of-arrays stores of the entities the modules share. Plain data, no physics: the
// laws live in modules/. Every store lists its fields once in visit_fields, which serves
// permutation (one permutation for all fields), hashing and output.
#include <cstdint>
#include <vector>

namespace rb {

/// Rigid circular disks (plane, unit thickness: masses in kg per metre of thickness).
struct DiskStore {
  std::vector<std::uint32_t> id;          // stable id, survives reordering
  std::vector<double> x, y;               // centre, m
  std::vector<double> vx, vy;             // velocity, m/s
  std::vector<double> theta, omega;       // rotation, rad, and angular velocity, rad/s
  std::vector<double> radius_m, mass_kg, inertia_kg_m2;
  std::vector<double> fx, fy, torque;     // total force (N/m) and torque (N) of the step:
                                          // gathered contacts plus external loads
  std::vector<double> fx_ext, fy_ext;     // external loads of the rock module (N/m), e.g.
                                          // the borehole pressure pulse
  // Coupling slot (N/m, N): the force and torque other modules exert on each disk over the
  // slow step (the gas's impulse over its substeps divided by the step). Written, for every
  // disk, by the coupling module's slow task each step when a case couples the disks
  // (Scene::disks_coupled); added in the rock's gather, its work counted over all disks.
  std::vector<double> fx_cpl, fy_cpl, torque_cpl;
  // 1 once gas has touched the disk (set by the gas-disk coupling, never cleared): a crack
  // between two disks of which one had been touched is counted as one the gas took part in.
  std::vector<std::uint8_t> gas_touched;
  std::vector<std::uint8_t> material;     // index into the module's material table
  std::vector<std::uint8_t> prescribed;   // 1: velocity prescribed, forces do not move it

  std::size_t size() const { return x.size(); }

  template <class V>
  void visit_fields(V&& v) {
    v("id", id);
    v("x", x);
    v("y", y);
    v("vx", vx);
    v("vy", vy);
    v("theta", theta);
    v("omega", omega);
    v("radius_m", radius_m);
    v("mass_kg", mass_kg);
    v("inertia_kg_m2", inertia_kg_m2);
    v("fx", fx);
    v("fy", fy);
    v("torque", torque);
    v("fx_ext", fx_ext);
    v("fy_ext", fy_ext);
    v("fx_cpl", fx_cpl);
    v("fy_cpl", fy_cpl);
    v("torque_cpl", torque_cpl);
    v("gas_touched", gas_touched);
    v("material", material);
    v("prescribed", prescribed);
  }
  void resize(std::size_t n) {
    visit_fields([n](auto, auto& f) { f.resize(n); });
  }
};

/// Contact flags.
enum ContactFlag : std::uint8_t {
  kBonded = 1,    // carries tension up to the normal bond, shear up to the shear bond
  kTouching = 2,  // in contact this step (overlap beyond the reference)
  kBrokeTensile = 4,  // bond failed this step in tension
  kBrokeShear = 8,    // bond failed this step in shear
  kWasBonded = 16,    // bonded at the start: with kBonded clear, a crack
};

/// Disk-disk contacts: every candidate pair of the neighbour list, bonded or not. Contact
/// state (forces, bond) persists across neighbour-list rebuilds. Per-step outputs (force on j,
/// torques) are written per contact and gathered per disk in a fixed order.
struct ContactStore {
  std::vector<std::uint32_t> i, j;  // disk indices, i < j in current disk order
  std::vector<double> fn, fs;       // normal (compression > 0) and shear force, N/m
  std::vector<double> un_ref_m;     // reference overlap of the stress-free bonded state, m
  std::vector<std::uint8_t> flags;  // ContactFlag bits
  std::vector<std::uint8_t> material;  // contact law parameters (rock, joint, ...)
  // Per-step results: the force on j (on i the opposite), N/m. The torque on either disk is
  // -radius * fs, so fs serves both.
  std::vector<double> fx, fy;

  std::size_t size() const { return i.size(); }

  template <class V>
  void visit_fields(V&& v) {
    v("i", i);
    v("j", j);
    v("fn", fn);
    v("fs", fs);
    v("un_ref_m", un_ref_m);
    v("flags", flags);
    v("material", material);
    v("fx", fx);
    v("fy", fy);
  }
  void resize(std::size_t n) {
    visit_fields([n](auto, auto& f) { f.resize(n); });
  }
  void reserve(std::size_t n) {
    visit_fields([n](auto, auto& f) { f.reserve(n); });
  }
};

/// Nodes of the finite-element mesh (liner, cylinder). Plain data: the element laws live in
/// modules/fem. A coupling module adds its contact forces to fx_cpl / fy_cpl in the coupling
/// stage (the FEM module clears them in its predict stage) and reads positions and velocities.
/// Plane strain, unit thickness: masses in kg/m, forces in N/m, energies in J/m.
struct FemNodeStore {
  std::vector<double> x, y;        // current position (m)
  std::vector<double> x0, y0;      // reference position (m)
  std::vector<double> vx, vy;      // velocity (m/s): full step after integrate, mid-step after predict
  std::vector<double> mass;        // lumped mass (kg/m)
  std::vector<double> fx_int, fy_int;  // internal (resisting) force from the elements (N/m)
  std::vector<double> fx_ext, fy_ext;  // external loads of the FEM module itself (N/m)
  std::vector<double> fx_cpl, fy_cpl;  // forces added by coupling modules this step (N/m)
  std::vector<double> fx_rct, fy_rct;  // reaction of prescribed-velocity constraints (N/m)
  // Work accumulated since the start, per node (J/m): W = int F . v dt (Lanari & Fakhimi 2015,
  // Eq. 12) of the external + coupling + reaction forces, and of the internal and damping
  // forces.
  std::vector<double> work_ext, work_int, work_damp;

  std::size_t size() const { return x.size(); }
  template <class V>
  void visit_fields(V&& v) {
    v("x", x); v("y", y); v("x0", x0); v("y0", y0); v("vx", vx); v("vy", vy); v("mass", mass);
    v("fx_int", fx_int); v("fy_int", fy_int); v("fx_ext", fx_ext); v("fy_ext", fy_ext);
    v("fx_cpl", fx_cpl); v("fy_cpl", fy_cpl);
    v("fx_rct", fx_rct); v("fy_rct", fy_rct);
    v("work_ext", work_ext); v("work_int", work_int); v("work_damp", work_damp);
  }
};

/// 4-node quadrilaterals of the finite-element mesh. Never reordered: ids are indices.
struct FemElementStore {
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
    v("force", force); v("dt_stable", dt_stable); v("flags", flags);
  }
};

/// Gas particles of the smoothed-particle module (modules/sph). Plain data: the laws live in
/// modules/sph. Indices [0, count) are gas particles; [count, total()) are boundary images
/// (mirror copies across reflecting walls, periodic copies) that the sph module appends; it keeps
/// their position, velocity, id, material and mass current (its loops take the other fields
/// from the image's source), and output, hashing and coupling use [0, count) only. Between the predict and
/// integrate stages vx, vy, u hold the predicted end-of-step values (those the forces are
/// computed with). A coupling module adds forces to fx_ext / fy_ext in the coupling stage (the
/// sph module clears them in its predict stage) and reads x, y, vx, vy, m, h.
/// Plane, unit thickness: masses in kg/m, forces in N/m.
struct GasStore {
  std::size_t count = 0;                ///< number of gas particles; images follow
  std::vector<std::uint64_t> id;        ///< stable identity (survives reordering)
  std::vector<std::uint32_t> material;  ///< index into the sph module's EOS list
  std::vector<double> x, y;             ///< position, m
  std::vector<double> vx, vy;           ///< velocity, m/s
  std::vector<double> m;                ///< mass, kg/m
  std::vector<double> h;                ///< smoothing length, m
  std::vector<double> rho;              ///< summation density, kg/m^3
  std::vector<double> u;                ///< specific internal energy, J/kg
  std::vector<double> p;                ///< pressure, Pa
  std::vector<double> cs;               ///< sound speed, m/s
  std::vector<double> omega;            ///< grad-h factor Omega (Price 2012 Eq. 29)
  std::vector<double> ax, ay;           ///< acceleration, m/s^2
  std::vector<double> du;               ///< du/dt, W/kg
  std::vector<double> fx_ext, fy_ext;   ///< external force from coupling, N/m
  /// External impulse of the substep from coupling, N s/m: a velocity change applied once,
  /// after the substep's second half kick (collision-type contact laws, which must act inside
  /// the substep they are computed in); cleared with fx_ext in the predict stage.
  std::vector<double> jx_ext, jy_ext;
  std::vector<double> alpha;            ///< artificial viscosity coefficient (switch state)
  std::vector<double> div_v;            ///< velocity divergence, 1/s
  std::vector<double> curl_v;           ///< velocity curl (z component), 1/s
  std::size_t size() const { return count; }
  std::size_t total() const { return x.size(); }
  template <class V>
  void visit_fields(V&& v) {
    v("id", id); v("material", material); v("x", x); v("y", y); v("vx", vx); v("vy", vy);
    v("m", m); v("h", h); v("rho", rho); v("u", u); v("p", p); v("cs", cs); v("omega", omega);
    v("ax", ax); v("ay", ay); v("du", du); v("fx_ext", fx_ext); v("fy_ext", fy_ext);
    v("jx_ext", jx_ext); v("jy_ext", jy_ext); v("alpha", alpha); v("div_v", div_v); v("curl_v", curl_v);
  }
  void resize(std::size_t n) {
    visit_fields([n](auto, auto& f) { f.resize(n); });
  }
};

}  // namespace rb
