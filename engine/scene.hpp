#pragma once
// The shared state of a run: the stores every module may read or write (through the fields
// its tasks declare). Modules never call each other; coupling goes through these stores.
#include <map>
#include <string>

#include "engine/stores.hpp"

namespace rb {

struct Scene {
  DiskStore disks;
  ContactStore contacts;
  /// The finite-element mesh (filled by the fem module; empty otherwise).
  FemNodeStore fem_nodes;
  FemElementStore fem_elements;
  /// The gas particles (filled by the sph module; empty otherwise).
  GasStore gas;
  /// Bumped whenever the disk store is reordered, so that index-based structures held
  /// elsewhere (coupling pair lists) know to rebuild.
  std::uint64_t disk_order_epoch = 0;
  /// True when a coupling module writes the disks' coupling slot (fx_cpl, fy_cpl, torque_cpl);
  /// set while the modules are built, before the first step.
  bool disks_coupled = false;
  /// Parameters a module publishes for modules built after it (registry order), by name, SI:
  /// e.g. "dem.kn_pa", the rock's normal stiffness, the default of the gas-disk penalty.
  std::map<std::string, double> published;
  /// Energy accounts, J/m, by name ("dem.kinetic_j", "sph.total_j", ...): each module writes
  /// its own whenever it samples its series or summarizes, so that a module after it in the
  /// registry can audit the whole scene (the coupling's energy audit).
  std::map<std::string, double> ledger;
};

}  // namespace rb
