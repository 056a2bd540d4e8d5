#pragma once
// The contact bond model of Lanari & Fakhimi (2015), §2.1, after Potyondy & Cundall (2004):
// linear springs on increments (Eq. 1a/1b), a bond that fails in tension at the normal bond nb
// or in shear at the shear bond sb, and Coulomb friction |Fs| <= mu*Fn (Eq. 2) on failed or
// never-bonded contacts, which carry no tension.
//
// Bonded contacts start stress-free: the overlap at bonding time is the reference un_ref of the
// normal spring, Fn = kn*(un - un_ref) (the incremental law of Eq. 1a integrated from the
// bonded state). A specimen cemented in its packed state therefore has no locked-in forces.
// After a bond fails the reference is kept until the disks separate, then it returns to 0
// (purely geometric contact), so the force never jumps.
#include <cmath>
#include <cstdint>

#include "engine/stores.hpp"

namespace rb::dem {

/// Micro-parameters of one contact material, SI, per metre of thickness.
struct ContactMaterial {
  double kn_pa = 6.2e10;        // normal stiffness, N/m per m of thickness = Pa
  double ks_pa = 3.54e10;       // shear stiffness, Pa
  double nb_n_per_m = 10.5e3;   // normal (tensile) bond strength, N/m
  double sb_n_per_m = 105e3;    // shear bond strength, N/m
  double friction = 0.5;        // Coulomb coefficient mu
};

/// Kinematics of one contact at the current step.
struct ContactGeometry {
  double nx, ny;   // unit normal from i to j
  double un_m;     // overlap r_i + r_j - d (> 0: overlapping)
  double dus_m;    // tangential displacement increment of j relative to i along t = (-ny, nx)
};

/// State carried by a contact between steps.
struct ContactState {
  double fn_n;      // normal force, compression > 0
  double fs_n;      // shear force on j along t
  double un_ref_m;  // reference overlap of the bonded state
  std::uint8_t flags;
};

/// What the law reports for one step besides the new state.
struct ContactEvent {
  double dissipated_j;  // friction slip work and energy released by a failing bond
  std::uint8_t broke;   // kBrokeTensile, kBrokeShear or 0
};

/// One step of the law for one contact. Pure: no access outside its arguments.
inline ContactEvent update_contact(const ContactMaterial& m, const ContactGeometry& g,
                                   ContactState& s) {
  ContactEvent ev{0.0, 0};
  const bool bonded = s.flags & kBonded;
  const double u = g.un_m - s.un_ref_m;  // normal spring extension (compression > 0)
  if (bonded) {
    s.fn_n = m.kn_pa * u;
    s.fs_n -= m.ks_pa * g.dus_m;
    s.flags |= kTouching;
    if (-s.fn_n >= m.nb_n_per_m) {
      // Tension failure: the bond lets go completely, the pair separates.
      ev.dissipated_j = 0.5 * s.fn_n * s.fn_n / m.kn_pa + 0.5 * s.fs_n * s.fs_n / m.ks_pa;
      s.fn_n = 0.0;
      s.fs_n = 0.0;
      s.flags = static_cast<std::uint8_t>(s.flags & ~(kBonded | kTouching));
      ev.broke = kBrokeTensile;
    } else if (std::abs(s.fs_n) >= m.sb_n_per_m) {
      // Shear failure: what is left is a frictional contact (or nothing, in tension).
      const double e0 = 0.5 * s.fn_n * s.fn_n / m.kn_pa + 0.5 * s.fs_n * s.fs_n / m.ks_pa;
      s.flags = static_cast<std::uint8_t>(s.flags & ~kBonded);
      if (s.fn_n <= 0.0) {
        s.fn_n = 0.0;
        s.fs_n = 0.0;
        s.flags = static_cast<std::uint8_t>(s.flags & ~kTouching);
      } else {
        const double cap = m.friction * s.fn_n;
        s.fs_n = std::copysign(std::min(std::abs(s.fs_n), cap), s.fs_n);
      }
      ev.dissipated_j =
          e0 - (0.5 * s.fn_n * s.fn_n / m.kn_pa + 0.5 * s.fs_n * s.fs_n / m.ks_pa);
      ev.broke = kBrokeShear;
    }
    return ev;
  }
  if (u <= 0.0) {
    // Apart: no force. Once the disks are geometrically apart the bonded reference is gone.
    s.fn_n = 0.0;
    s.fs_n = 0.0;
    if (g.un_m <= 0.0) s.un_ref_m = 0.0;
    s.flags = static_cast<std::uint8_t>(s.flags & ~kTouching);
    return ev;
  }
  if (!(s.flags & kTouching)) s.fs_n = 0.0;  // a new contact starts without shear
  s.flags |= kTouching;
  s.fn_n = m.kn_pa * u;
  const double trial = s.fs_n - m.ks_pa * g.dus_m;
  const double cap = m.friction * s.fn_n;
  if (std::abs(trial) > cap) {
    // Slip: the spring is held at the Coulomb limit; the excess is frictional work.
    const double slip = (std::abs(trial) - cap) / m.ks_pa;
    ev.dissipated_j = cap * slip;
    s.fs_n = std::copysign(cap, trial);
  } else {
    s.fs_n = trial;
  }
  return ev;
}

/// Elastic energy stored in a contact, J/m.
inline double contact_energy(const ContactMaterial& m, double fn, double fs) {
  return 0.5 * fn * fn / m.kn_pa + 0.5 * fs * fs / m.ks_pa;
}

}  // namespace rb::dem
