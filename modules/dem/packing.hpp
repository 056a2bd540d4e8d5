#pragma once
// Specimen generation: a dense, isotropic polydisperse disk packing built by a closed
// advancing front (Feng, Han & Owen 2003, "Filling domains with disks: an advancing front
// approach", IJNME 56:699). Every new disk is placed exactly tangent to two disks of the
// front, so the packing is dense (solid fraction ~0.83 for radii spread 1:1.5) and has no
// overlaps at all: bonding the touching pairs gives a specimen free of locked-in forces.
// The front grows from the centre outwards, so there is no preferred direction.
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace rb::dem {

struct Packing {
  std::vector<double> x, y, r;
  std::size_t size() const { return x.size(); }
};

/// What to cut out of the packed plane.
struct SpecimenShape {
  enum class Kind { kDisc, kRectangle } kind = Kind::kDisc;
  double diameter_m = 0.144;          // disc
  double borehole_diameter_m = 0.0;   // disc; 0 for none
  double width_m = 0.0, height_m = 0.0;  // rectangle, centred at the origin
};

struct PackingParams {
  SpecimenShape shape;
  double radius_min_m = 0.34e-3;
  double radius_max_m = 0.51e-3;
  std::uint64_t seed = 1;
};

/// Statistics reported for a packing.
struct PackingStats {
  std::size_t disks = 0;
  double solid_fraction = 0.0;  // disk area / specimen area
  double max_overlap_m = 0.0;   // largest overlap of any pair (0 for an exact front)
  double mean_radius_m = 0.0;
  double coordination = 0.0;       // touching pairs (gap <= 1e-9 m) per disk, times 2
  double fabric_anisotropy = 0.0;  // (l1 - l2)/(l1 + l2) of sum n(x)n over touching pairs; 0: isotropic
  double seconds = 0.0;         // generation time (0 when read from the cache)
  bool from_cache = false;
};

/// Packs the plane around the origin out to the shape's extent and keeps the disks lying
/// entirely inside the specimen (outside the borehole). Deterministic for given params.
Packing generate_packing(const PackingParams& p);

/// Area of the specimen shape, m^2 per metre.
double specimen_area(const SpecimenShape& s);

/// Solid fraction and overlap statistics.
PackingStats packing_stats(const Packing& pk, const SpecimenShape& s);

/// generate_packing with an HDF5 cache in `dir` keyed by the parameters.
Packing cached_packing(const PackingParams& p, const std::filesystem::path& dir,
                       PackingStats& stats);

/// Default cache folder: $ROCKBLAST_CACHE, else $XDG_CACHE_HOME/rockblast, else
/// ~/.cache/rockblast.
std::filesystem::path default_cache_dir();

}  // namespace rb::dem
