#pragma once
// Gas-disk contact laws: the normal force between a smoothed gas particle and a disk (or, later,
// a finite element's edge) that it penetrates by delta. Each law is a small struct with its
// parameters, its name, the force, the energy it stores and the stiffness that bounds the
// stable step; the coupling module selects one per case through the GasDiskLaw variant and
// calls it from one loop. Pure: no access outside the arguments.
//
// Lanari & Fakhimi (2015), Sec. 3:
//   fn1 = dvn / (dt (1/mD + 1/mSP))   stops the relative normal approach in one step (Eq. 7)
//   fn2 = Kn delta                    a penalty spring (Eq. 8)
//   fn  = max(fn1, fn2)               (Eq. 9)
// with dvn the relative normal approach speed (> 0 closing), dt the step the force acts over and
// Kn the disks' kn in the paper. fn1 takes the normal kinetic energy of the approach out of the
// pair (a perfectly plastic impact); the penalty law alone is conservative: what the spring
// takes on the way in it gives back on the way out.
#include <algorithm>
#include <string_view>
#include <variant>

namespace rb::coupling {

/// One gas-disk pair at the time its force is computed.
struct PairState {
  double delta_m = 0.0;          ///< penetration r_disk + r_contact - distance (> 0: in contact)
  double approach_m_per_s = 0.0; ///< relative normal speed, > 0 when the gas moves into the disk
  double inv_mass_sum = 0.0;     ///< 1/m_disk + 1/m_gas, per kg/m (1/m_gas for a held disk)
  double dt_s = 0.0;             ///< the step the force acts over
};

/// The paper's law, Eqs. 7-9.
struct PaperLaw {
  static constexpr std::string_view name = "paper";
  /// Acts within the step it is computed in (an impulse fn dt), so that Eq. 7 does stop the
  /// approach in that step: see CouplingModule.
  static constexpr bool impulsive = true;
  /// After the impulse the particle is put back on the disk's surface: the penetration Eq. 8's
  /// spring would push out over the next steps is removed at once, so the spring holds no
  /// energy between steps. Left to the spring alone (positions untouched), the max() of Eq. 9
  /// with the gas's varying step gained the gas 49 % of its energy in 10 us in the rigid
  /// borehole (measured), the penetration reaching 9 % of a disk radius.
  static constexpr bool projects = true;
  double kn_pa = 0.0;
  double normal_force(const PairState& p) const {
    if (p.delta_m <= 0.0) return 0.0;
    const double fn1 = p.approach_m_per_s / (p.dt_s * p.inv_mass_sum);
    const double fn2 = kn_pa * p.delta_m;
    return std::max(fn1, fn2);
  }
  double energy(double) const { return 0.0; }
  double stiffness_bound() const { return kn_pa; }
  double separation(double delta_m) const { return delta_m; }
};

/// A linear penalty spring, Eq. 8 alone: conservative.
struct PenaltyLaw {
  static constexpr std::string_view name = "penalty";
  /// A smooth force, integrated by the gas's kick-drift-kick scheme like its own forces.
  static constexpr bool impulsive = false;
  static constexpr bool projects = false;
  double kn_pa = 0.0;
  double normal_force(const PairState& p) const {
    return p.delta_m > 0.0 ? kn_pa * p.delta_m : 0.0;
  }
  double energy(double delta_m) const { return delta_m > 0.0 ? 0.5 * kn_pa * delta_m * delta_m : 0.0; }
  double stiffness_bound() const { return kn_pa; }
  double separation(double) const { return 0.0; }
};

/// Eq. 7 with a coefficient of restitution e: while the gas moves into the disk, the impulse that
/// takes (1 + e) times the relative normal approach out in the step, and nothing else, with the
/// particle moved back out by (1 + e) times its penetration. With e = 1 the impact is elastic:
/// the pair's normal kinetic energy is kept and the particle reflected specularly off the
/// moving surface; the penetration is at most the approach speed times one step, and there is
/// no stiffness to bound the step. e = 0 is the paper's fn1 alone, with the particle put back on
/// the surface.
struct RestitutionLaw {
  static constexpr std::string_view name = "elastic";
  static constexpr bool impulsive = true;
  /// Moves the particle back out of the disk (separation).
  static constexpr bool projects = true;
  double restitution = 1.0;
  double normal_force(const PairState& p) const {
    if (p.delta_m <= 0.0 || p.approach_m_per_s <= 0.0) return 0.0;
    return (1.0 + restitution) * p.approach_m_per_s / (p.dt_s * p.inv_mass_sum);
  }
  double energy(double) const { return 0.0; }
  double stiffness_bound() const { return 0.0; }
  /// How far the pair is moved apart along the normal when the impact acts: (1 + e) delta, the
  /// point where it would be had it bounced at the surface with the reversed speed e times the
  /// approach (specular reflection for e = 1, as a straight wall reflects in GasDynamics).
  double separation(double delta_m) const { return (1.0 + restitution) * delta_m; }
};

using GasDiskLaw = std::variant<RestitutionLaw, PenaltyLaw, PaperLaw>;

inline std::string_view law_name(const GasDiskLaw& law) {
  return std::visit([](const auto& l) { return l.name; }, law);
}

inline bool law_is_impulsive(const GasDiskLaw& law) {
  return std::visit([](const auto& l) { return l.impulsive; }, law);
}

}  // namespace rb::coupling
