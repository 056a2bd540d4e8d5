#pragma once
// The shared state of a run: the stores every module may read or write (through the fields
// its tasks declare). Modules never call each other; coupling goes through these stores.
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
};

}  // namespace rb
