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
  std::vector<double> fx_ext, fy_ext;     // external loads (N/m), e.g. borehole pressure, gas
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
};

}  // namespace rb
