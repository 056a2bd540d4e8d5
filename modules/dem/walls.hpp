#pragma once
// Rigid walls (platens of the laboratory tests): straight segments moving with a prescribed
// velocity, in frictional, non-cohesive contact with the disks. A disk-wall contact is the
// unbonded branch of the contact law of contact_law.hpp (Lanari & Fakhimi 2015, Eqs. 1-2):
// Fn = kn*un on the overlap un with the segment, no tension, incremental shear ks*dUs capped at
// mu*Fn, the wall acting as a body that neither rotates nor deforms.
//
// Seating. A specimen cut from a packing has rough ends: the exposed disks of a face lie up
// to ~3 radii below its highest disk (measured: median 0.48 mm on the 50 x 100 mm specimen),
// so a bare flat platen would first crush the few highest disks. Laboratories cap such ends
// with a thin layer cast onto the specimen and the platen (ASTM C617 for rough concrete ends)
// or use jaws shaped to the specimen (ISRM Brazilian jaws). A seated wall models that cap: each
// disk of the face exposed to the wall (its centre ray towards the wall meets no other disk)
// keeps its initial gap g0 as the reference of its contact, un_eff = un + g0, so every exposed
// disk touches the cap at the start, stress-free. The cap is part of the wall: rigid, flat
// towards its disk, frictional and without tension, and it stays when a disk leaves it.
//
// Determinism: contacts are computed per candidate (sequentially: a face has a few hundred),
// added to the disks in a fixed order after the disk-disk gather, and a wall's total force is
// the sum over its contacts in candidate order.
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "engine/case.hpp"
#include "engine/soa.hpp"
#include "engine/stores.hpp"
#include "modules/dem/contact_law.hpp"

namespace rb {
class ResultFile;
}

namespace rb::dem {

/// Displacement factor of a wall whose speed rises linearly from 0 to 1 over ramp_s:
/// integral of min(t/ramp, 1) dt.
inline double ramp_distance(double t_s, double ramp_s) {
  if (t_s <= 0.0) return 0.0;
  if (t_s < ramp_s) return 0.5 * t_s * t_s / ramp_s;
  return t_s - 0.5 * ramp_s;
}
inline double ramp_speed(double t_s, double ramp_s) {
  if (t_s <= 0.0) return 0.0;
  return t_s < ramp_s ? t_s / ramp_s : 1.0;
}

struct Wall {
  std::string name;
  double ax = 0, ay = 0, bx = 0, by = 0;  // end points at t = 0, m
  double vx = 0, vy = 0;                  // velocity once the ramp is over, m/s
  double ramp_time_s = 0.0;
  ContactMaterial material;  // kn, ks, friction; bond strengths unused

  // Derived at set-up.
  double ux = 1, uy = 0, length_m = 0;                  // unit direction a -> b, length
  double nx = 0, ny = 1;                                // unit normal pointing into the specimen
  std::vector<std::pair<std::uint32_t, double>> seats;  // (disk id, seat gap g0 in m), by id

  // State at the current time.
  double dx = 0, dy = 0;            // displacement from the initial position, m
  double dx_ref = 0, dy_ref = 0;    // displacement at the last candidate rebuild
  double force_x = 0, force_y = 0;  // force of the disks on the wall, N/m (fixed-order sum)

  // Candidate contacts, sorted by disk index.
  std::vector<std::uint32_t> disk, disk_id;
  std::vector<double> seat_gap_m, fn, fs;
  std::vector<std::uint8_t> flags;
  // Per-step results: force and torque on the disk.
  std::vector<double> fx, fy, torque, dissipated_j;

  double seat_gap_of(std::uint32_t id) const;
  std::size_t touching() const;
};

class Walls {
 public:
  bool empty() const { return walls_.empty(); }
  std::size_t size() const { return walls_.size(); }
  Wall& operator[](std::size_t k) { return walls_[k]; }
  const Wall& operator[](std::size_t k) const { return walls_[k]; }
  const std::vector<Wall>& all() const { return walls_; }

  /// Reads `walls` (an array) if present: name, from_m, to_m, velocity_m_per_s, ramp_time_s,
  /// kn_pa, ks_pa, friction (default: the rock's), snap_to_specimen, seat, seat_half_width_m.
  void read(const CaseNode& node, const ContactMaterial& rock, const DiskStore& disks);

  /// Adds a wall; with `snap` it is first moved along its normal until it touches the nearest
  /// disk, then (with `seat`) the exposed disks within seat_half_width_m of its middle are
  /// seated. Returns the index. Throws InputError (naming `where`) if no disk faces the wall.
  std::size_t add(Wall w, const DiskStore& disks, bool snap, bool seat, double seat_half_width_m,
                  const std::string& where);

  /// Stiffest spring of any wall (for the critical step), Pa.
  double max_stiffness_pa() const;
  /// Largest wall displacement since the last rebuild, m.
  double moved_since_rebuild_m() const;
  /// Rebuilds every wall's candidates: disks within `skin_m` of it (seat gap included), with
  /// contact state carried over by disk id.
  void rebuild(const DiskStore& disks, double skin_m);
  /// Positions the walls at t_s (end of the step) and computes every contact force, with the
  /// shear increment over dt_s from the half-step velocities.
  void compute(const DiskStore& disks, double t_s, double dt_s);
  /// Adds the contact forces and torques to the disks' gathered forces, in a fixed order.
  void add_forces(DiskStore& disks) const;

  /// Power of the walls on the disks at the current time, W/m (sum of F_disk . v_wall).
  double power_w(double t_s) const;
  double strain_energy() const;
  double dissipated_j() const { return dissipated_j_; }
  void hash(StateHasher& h) const;
  /// Series per wall: force of the disks on it (x, y), displacement, touching contacts.
  void declare_output(ResultFile& out) const;
  void sample_series(std::vector<double>& row) const;

 private:
  std::vector<Wall> walls_;
  double dissipated_j_ = 0.0;
};

/// Disks of `disks` facing a straight line through (px, py) with unit normal (nx, ny) pointing
/// into the specimen: those whose ray from their nearest point towards the line meets no
/// other disk, restricted to projections along the line within [s_lo, s_hi] (s measured along
/// (-ny, nx) from (px, py)) and to gaps below max_gap_m. Returns (index, gap) sorted by index.
std::vector<std::pair<std::uint32_t, double>> exposed_disks(const DiskStore& disks, double px,
                                                            double py, double nx, double ny,
                                                            double s_lo, double s_hi,
                                                            double max_gap_m);

}  // namespace rb::dem
