#pragma once
// Meshes of 4-node quadrilaterals for the FEM module: a ring (or ring sector) and a rectangle.
// A mesh is plain data: corner positions, connectivity (counter-clockwise), a material index per
// element, and named node sets and edge sets for loads, constraints and work diagnostics.
#include <array>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace rb::fem {

/// A boundary segment (a, b) of an element, oriented like the element's counter-clockwise
/// traversal, so its outward normal is the edge direction turned clockwise: (dy, -dx) / L.
using Segment = std::array<std::uint32_t, 2>;

struct Mesh {
  std::vector<double> x_m, y_m;         // node positions
  std::vector<std::uint32_t> conn;      // 4 node indices per element, counter-clockwise
  std::vector<std::uint16_t> material;  // material index per element
  std::map<std::string, std::vector<std::uint32_t>> node_sets;  // ordered: deterministic
  std::map<std::string, std::vector<Segment>> edge_sets;

  std::size_t node_count() const { return x_m.size(); }
  std::size_t element_count() const { return material.size(); }
};

/// Ring (full annulus, or a sector between two angles) centred at (center_x_m, center_y_m):
/// radii uniform in r, angles uniform in theta. Nodes are numbered around-major
/// (node = j * (through + 1) + i, i the radial index from the inside), so the elements sharing a
/// node are close in memory. Sets: node and edge sets "inner" and "outer"; a sector also has
/// "start" (theta = start angle) and "end" radial edges.
struct RingSpec {
  double inner_radius_m = 0.0;
  double outer_radius_m = 0.0;
  int elements_through = 1;  // radial direction
  int elements_around = 8;   // circumferential direction
  double start_angle_rad = 0.0;
  double end_angle_rad = 0.0;  // equal to start (the default) means a full ring
  double center_x_m = 0.0, center_y_m = 0.0;
  std::uint16_t material = 0;
};
Mesh make_ring(const RingSpec& spec);

/// Rectangle [x0, x0 + lx] x [y0, y0 + ly] with nx x ny elements. Sets "left", "right", "bottom",
/// "top" (node and edge sets).
struct RectangleSpec {
  double x0_m = 0.0, y0_m = 0.0, length_x_m = 1.0, length_y_m = 1.0;
  int elements_x = 1, elements_y = 1;
  std::uint16_t material = 0;
};
Mesh make_rectangle(const RectangleSpec& spec);

}  // namespace rb::fem
