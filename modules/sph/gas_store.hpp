#pragma once
// The gas store is shared through the scene (engine/stores.hpp: rb::GasStore) so that a
// coupling module can reach it; this header adds the sph module's helpers.
#include <cstdint>

#include "engine/stores.hpp"

namespace rb::sph {

using rb::GasStore;

/// Appends one gas particle (id = its index) with the derived fields zeroed; returns its index.
/// Only valid while the store holds no images (before the solver is initialised).
inline std::size_t add_particle(GasStore& s, double x, double y, double vx, double vy,
                                double mass, double h, double u, std::uint32_t material = 0) {
  const std::size_t i = s.x.size();
  s.resize(i + 1);
  s.id[i] = i;
  s.material[i] = material;
  s.x[i] = x;
  s.y[i] = y;
  s.vx[i] = vx;
  s.vy[i] = vy;
  s.m[i] = mass;
  s.h[i] = h;
  s.u[i] = u;
  s.omega[i] = 1.0;
  s.count = i + 1;
  return i;
}

}  // namespace rb::sph
