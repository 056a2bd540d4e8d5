#pragma once
// Particle sets for initial conditions: lattices (square, hexagonal close packed, concentric
// rings for a disc) and relaxed glass-like sets, plus the helpers that turn positions into gas
// particles with a given density and internal energy.
#include <cstdint>
#include <functional>
#include <vector>

#include "modules/sph/gas_store.hpp"
#include "modules/sph/kernel.hpp"

namespace rb::sph::ic {

struct Points {
  std::vector<double> x, y;
  double area_per_point_m2 = 0.0;  ///< the lattice cell area (mean area for rings and glass)
};

/// nx x ny points at the cell centres of [x0, x1] x [y0, y1].
Points square_lattice(double x0, double x1, double y0, double y1, int nx, int ny);

/// Hexagonal close-packed rows along x, nx per row, ny rows (ny even keeps a periodic tiling):
/// spacing dx = (x1 - x0) / nx, rows dy = (y1 - y0) / ny (choose y1 - y0 = ny dx sqrt(3)/2 for a
/// regular lattice).
Points hex_lattice(double x0, double x1, double y0, double y1, int nx, int ny);

/// Exactly n points in concentric rings filling a disc of radius R centred at (cx, cy): ring k
/// at radius (k + 1/2) R / K with a count proportional to its circumference, the number of rings
/// K = round(sqrt(n / pi)) and the counts scaled so that they add up to n.
Points disc_rings(double cx, double cy, double radius_m, int n);

/// Glass-like set: n points in the periodic box [x0,x1] x [y0,y1], random start (fixed seed),
/// relaxed by particle shifting down the gradient of the kernel number density (the shifting
/// of Lind et al. 2012 JCP 231:1499, Eq. 9, with a fixed number of iterations).
Points relaxed_box(double x0, double x1, double y0, double y1, int n, std::uint64_t seed,
                   int iterations = 200);

/// Exactly n glass points in a disc: a relaxed periodic box holding about n / (pi/4) points is
/// cut to its n points closest to the centre and rescaled so that they fill the radius.
Points relaxed_disc(double cx, double cy, double radius_m, int n, std::uint64_t seed,
                    int iterations = 200);

/// Sum over an infinite lattice of W(r_j, h) * cell_area for the lattice through the origin with
/// the given spacings (hexagonal if hex): the lattice's density factor S, rho_sph = m S / area.
double lattice_density_factor(KernelKind k, double dx, double dy, bool hex, double h);

/// Mass and h that make the summation density on an infinite lattice equal rho exactly, with
/// h = eta (m / rho)^(1/2): m = rho area / S(h), iterated to a fixed point.
void lattice_consistent_mass(KernelKind k, double dx, double dy, bool hex, double rho, double eta,
                             double& mass, double& h);

/// Appends the points as particles of mass m, smoothing length h, internal energy u(x, y),
/// material mat.
void add_particles(GasStore& s, const Points& pts, double mass, double h,
                   const std::function<double(double, double)>& u, std::uint32_t mat = 0);

/// Deterministic uniform double in [0, 1) from a 64-bit state (splitmix64), identical on every
/// platform (std:: distributions are not).
double uniform01(std::uint64_t& state);

}  // namespace rb::sph::ic
