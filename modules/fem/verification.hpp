#pragma once
// Verification problems with exact answers, shared by the physics tests (small meshes) and the
// benchmarks (finer meshes, speed against error). Each builds a model, runs it with the
// stand-alone driver and reports measured and exact values.
#include <cstdint>
#include <vector>

#include "modules/fem/model.hpp"

namespace rb::fem::verification {

/// Lamé thick cylinder (a = 0.1 m, b = 0.2 m, copper E = 119 GPa, nu = 0.34) under an internal
/// pressure of 0.1 MPa, plane strain, quarter model with symmetry planes, brought to rest by
/// dynamic relaxation (ramp 1 ms, held 2 ms with mass damping 3e4 1/s). The pressure is small so
/// the updated-Lagrangian geometric effect (~ strain ~ 1.6e-6) stays far below the
/// discretisation error being measured.
struct LameResult {
  int elements = 0;
  double displacement_error = 0.0;  // max_nodes |u_r - exact| / u_r(a)
  double hoop_error = 0.0;          // max_elements |sigma_theta - exact(r_c)| / sigma_theta(a)
  double max_speed_m_per_s = 0.0;   // residual speed at the end
  std::int64_t steps = 0;
  double seconds = 0.0;  // wall time of the run
};
LameResult lame_cylinder(int elements_through);

/// Uniaxial-strain wave in a copper strip (1 m long, 1 element across, v_y = 0 everywhere): the
/// left end is set moving at 1 m/s at t = 0; the arrival of half that velocity is timed at
/// x = 0.25 m and x = 0.75 m. Exact speed c = sqrt((lambda + 2 mu) / rho).
struct WaveResult {
  double measured_m_per_s = 0.0;
  double exact_m_per_s = 0.0;
  double relative_error() const { return measured_m_per_s / exact_m_per_s - 1.0; }
};
WaveResult bar_wave(int elements_along, double safety_factor = Controls{}.safety_factor);

/// Plastic collapse of a thick cylinder (a = 0.1 m, b = 0.2 m, copper E = 119 GPa, nu = 0.34,
/// sigma_y = 220 MPa): the inner boundary is driven outwards (radial velocity ramped smoothly to
/// 1 m/s over 1 ms, then held) and the pressure needed is read from the constraint reactions.
/// Samples of (inner displacement / a, measured pressure, limit pressure of the current
/// geometry (2 / sqrt 3) sigma_y ln(b / a)).
struct CollapseSample {
  double inner_strain = 0.0;
  double pressure_pa = 0.0;
  double limit_pa = 0.0;
};
std::vector<CollapseSample> thick_cylinder_collapse(int elements_through, double end_s = 4e-3);

/// Copper liner ring (inner diameter 5.25 mm, outer 6.45 mm) under an internal pressure history
/// p(t) = p0 exp(-t / tau) (tau <= 0: held constant), run to end_s or to a numerical stop.
/// With rock_support the outer boundary carries the spring and dashpot of the paper's granite
/// (E = 40.1 GPa, nu = 0.12, rho = 2661 kg/m^3): impedance rho c_p = 1.05e7 Pa s/m, cavity
/// stiffness 2 mu / b = 1.11e13 Pa/m; otherwise the ring is free.
struct LinerRun {
  double end_s = 0.0;    // time reached
  bool stopped = false;  // ended by NumericalStop
  std::string stop_message;
  Energies energies;
  double inner_work_j = 0.0;  // work done on the ring through the inner boundary (J/m)
  double outer_work_j = 0.0;
  double max_radius_m = 0.0;  // largest node radius seen at the end
  std::int64_t steps = 0;
  double seconds = 0.0;
};
struct LinerSpec {
  double youngs_modulus_pa = 119e9;
  double yield_stress_pa = 0.0;  // 0: elastic
  double pressure_pa = 1e9;
  double decay_s = 0.0;
  double end_s = 20e-6;
  int elements_through = 4;
  int elements_around = 96;
  bool rock_support = true;
  double safety_factor = Controls{}.safety_factor;
};
LinerRun liner_ring(const LinerSpec& spec);

}  // namespace rb::fem::verification
