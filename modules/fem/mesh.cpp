#include "modules/fem/mesh.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace rb::fem {
namespace {

[[noreturn]] void reject(const std::string& what, double v, const std::string& need) {
  throw std::invalid_argument("mesh " + what + ": must be " + need + ", got " + std::to_string(v));
}

}  // namespace

Mesh make_ring(const RingSpec& s) {
  if (!(s.inner_radius_m > 0.0)) reject("inner_radius_m", s.inner_radius_m, "> 0");
  if (!(s.outer_radius_m > s.inner_radius_m))
    reject("outer_radius_m", s.outer_radius_m, "> inner_radius_m");
  if (s.elements_through < 1) reject("elements_through", s.elements_through, ">= 1");
  const bool full = s.end_angle_rad == s.start_angle_rad;
  const double span = full ? 2.0 * M_PI : s.end_angle_rad - s.start_angle_rad;
  if (full && s.elements_around < 3) reject("elements_around", s.elements_around, ">= 3");
  if (!full && s.elements_around < 1) reject("elements_around", s.elements_around, ">= 1");
  if (!(span > 0.0 && span <= 2.0 * M_PI))
    reject("end_angle_rad - start_angle_rad", span, "in (0, 2 pi]");

  const int nr = s.elements_through, nt = s.elements_around;
  const int cols = full ? nt : nt + 1;  // distinct angular node columns
  const int per_col = nr + 1;
  Mesh m;
  m.x_m.resize(static_cast<std::size_t>(cols) * per_col);
  m.y_m.resize(m.x_m.size());
  auto node = [&](int i, int j) -> std::uint32_t {
    return static_cast<std::uint32_t>((full ? j % nt : j) * per_col + i);
  };
  for (int j = 0; j < cols; ++j) {
    const double th = s.start_angle_rad + span * j / nt;
    const double c = std::cos(th), sn = std::sin(th);
    for (int i = 0; i <= nr; ++i) {
      const double r = s.inner_radius_m + (s.outer_radius_m - s.inner_radius_m) * i / nr;
      m.x_m[node(i, j)] = s.center_x_m + r * c;
      m.y_m[node(i, j)] = s.center_y_m + r * sn;
    }
  }
  // (r, theta) is right-handed, so corners (i, j), (i + 1, j), (i + 1, j + 1), (i, j + 1) run
  // counter-clockwise.
  for (int j = 0; j < nt; ++j)
    for (int i = 0; i < nr; ++i) {
      m.conn.insert(m.conn.end(), {node(i, j), node(i + 1, j), node(i + 1, j + 1), node(i, j + 1)});
      m.material.push_back(s.material);
    }
  auto& inner = m.node_sets["inner"];
  auto& outer = m.node_sets["outer"];
  for (int j = 0; j < cols; ++j) {
    inner.push_back(node(0, j));
    outer.push_back(node(nr, j));
  }
  auto& inner_e = m.edge_sets["inner"];
  auto& outer_e = m.edge_sets["outer"];
  for (int j = 0; j < nt; ++j) {
    inner_e.push_back({node(0, j + 1), node(0, j)});    // corner 3 -> 0
    outer_e.push_back({node(nr, j), node(nr, j + 1)});  // corner 1 -> 2
  }
  if (!full) {
    auto& start = m.node_sets["start"];
    auto& end = m.node_sets["end"];
    for (int i = 0; i <= nr; ++i) {
      start.push_back(node(i, 0));
      end.push_back(node(i, nt));
    }
    auto& start_e = m.edge_sets["start"];
    auto& end_e = m.edge_sets["end"];
    for (int i = 0; i < nr; ++i) {
      start_e.push_back({node(i, 0), node(i + 1, 0)});  // corner 0 -> 1
      end_e.push_back({node(i + 1, nt), node(i, nt)});  // corner 2 -> 3
    }
  }
  return m;
}

Mesh make_rectangle(const RectangleSpec& s) {
  if (!(s.length_x_m > 0.0)) reject("length_x_m", s.length_x_m, "> 0");
  if (!(s.length_y_m > 0.0)) reject("length_y_m", s.length_y_m, "> 0");
  if (s.elements_x < 1) reject("elements_x", s.elements_x, ">= 1");
  if (s.elements_y < 1) reject("elements_y", s.elements_y, ">= 1");
  const int nx = s.elements_x, ny = s.elements_y;
  Mesh m;
  auto node = [&](int i, int j) { return static_cast<std::uint32_t>(i * (ny + 1) + j); };
  m.x_m.resize(static_cast<std::size_t>(nx + 1) * (ny + 1));
  m.y_m.resize(m.x_m.size());
  for (int i = 0; i <= nx; ++i)
    for (int j = 0; j <= ny; ++j) {
      m.x_m[node(i, j)] = s.x0_m + s.length_x_m * i / nx;
      m.y_m[node(i, j)] = s.y0_m + s.length_y_m * j / ny;
    }
  for (int i = 0; i < nx; ++i)
    for (int j = 0; j < ny; ++j) {
      m.conn.insert(m.conn.end(), {node(i, j), node(i + 1, j), node(i + 1, j + 1), node(i, j + 1)});
      m.material.push_back(s.material);
    }
  for (int j = 0; j <= ny; ++j) {
    m.node_sets["left"].push_back(node(0, j));
    m.node_sets["right"].push_back(node(nx, j));
  }
  for (int i = 0; i <= nx; ++i) {
    m.node_sets["bottom"].push_back(node(i, 0));
    m.node_sets["top"].push_back(node(i, ny));
  }
  for (int j = 0; j < ny; ++j) {
    m.edge_sets["left"].push_back({node(0, j + 1), node(0, j)});
    m.edge_sets["right"].push_back({node(nx, j), node(nx, j + 1)});
  }
  for (int i = 0; i < nx; ++i) {
    m.edge_sets["bottom"].push_back({node(i, 0), node(i + 1, 0)});
    m.edge_sets["top"].push_back({node(i + 1, ny), node(i, ny)});
  }
  return m;
}

}  // namespace rb::fem
