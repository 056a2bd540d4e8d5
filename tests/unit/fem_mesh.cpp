// Meshers, loads and mesh health: areas, sets, edge orientation, clean stops.
#include <gtest/gtest.h>

#include <cmath>

#include "modules/fem/driver.hpp"
#include "modules/fem/errors.hpp"
#include "modules/fem/mesh.hpp"
#include "modules/fem/model.hpp"

namespace rb::fem {
namespace {

Material copper() {
  return make_material(MaterialKind::kElastic, 8960.0, 119e9, 0.34);
}

RingSpec liner(int through, int around) {
  RingSpec s;
  s.inner_radius_m = 5.25e-3 / 2;
  s.outer_radius_m = 6.45e-3 / 2;
  s.elements_through = through;
  s.elements_around = around;
  return s;
}

TEST(FemMesh, RingAreaAndSets) {
  const Mesh m = make_ring(liner(4, 96));
  EXPECT_EQ(m.element_count(), 4u * 96u);
  EXPECT_EQ(m.node_count(), 5u * 96u);
  double area = 0.0;
  for (std::size_t e = 0; e < m.element_count(); ++e) {
    double x[4], y[4];
    for (int k = 0; k < 4; ++k) {
      x[k] = m.x_m[m.conn[4 * e + k]];
      y[k] = m.y_m[m.conn[4 * e + k]];
    }
    const double a = quad_area(x, y);
    EXPECT_GT(a, 0.0) << "element " << e << " must be counter-clockwise";
    area += a;
  }
  // The polygonal annulus with N sides: N/2 (b^2 - a^2) sin(2 pi / N).
  const double a = 5.25e-3 / 2, b = 6.45e-3 / 2;
  EXPECT_NEAR(area, 48.0 * (b * b - a * a) * std::sin(2 * M_PI / 96), 1e-18);
  EXPECT_EQ(m.node_sets.at("inner").size(), 96u);
  EXPECT_EQ(m.edge_sets.at("outer").size(), 96u);
  for (auto n : m.node_sets.at("inner")) EXPECT_NEAR(std::hypot(m.x_m[n], m.y_m[n]), a, 1e-15);
  for (auto n : m.node_sets.at("outer")) EXPECT_NEAR(std::hypot(m.x_m[n], m.y_m[n]), b, 1e-15);
}

TEST(FemMesh, SectorHasRadialEdgeSets) {
  RingSpec s = liner(3, 10);
  s.end_angle_rad = 0.5 * M_PI;
  const Mesh m = make_ring(s);
  EXPECT_EQ(m.node_count(), 4u * 11u);
  for (auto n : m.node_sets.at("start")) EXPECT_NEAR(m.y_m[n], 0.0, 1e-18);
  for (auto n : m.node_sets.at("end")) EXPECT_NEAR(m.x_m[n], 0.0, 1e-18);
  EXPECT_EQ(m.edge_sets.at("start").size(), 3u);
}

TEST(FemMesh, RejectsBadGeometry) {
  RingSpec s = liner(4, 96);
  s.outer_radius_m = s.inner_radius_m;
  EXPECT_THROW(make_ring(s), std::invalid_argument);
  EXPECT_THROW(make_rectangle({0, 0, 1, -1, 2, 2, 0}), std::invalid_argument);
}

// Pressure on the inner edge set pushes outwards: total force zero (closed ring), and the radial
// nodal forces sum to p * N * a * sin(2 pi / N) (the polygon's projected lengths).
TEST(FemMesh, InnerPressurePushesOutward) {
  const Mesh m = make_ring(liner(2, 32));
  Model model(m, {copper()});
  model.add_pressure(m.edge_sets.at("inner"), TimeHistory::constant(1e9));
  model.initialize(0.0);
  double fx = 0, fy = 0, fr = 0;
  for (auto n : m.node_sets.at("inner")) {
    const double r = std::hypot(m.x_m[n], m.y_m[n]);
    fx += model.nodes.fx_ext[n];
    fy += model.nodes.fy_ext[n];
    fr += (model.nodes.fx_ext[n] * m.x_m[n] + model.nodes.fy_ext[n] * m.y_m[n]) / r;
  }
  EXPECT_NEAR(fx, 0.0, 1e-6);
  EXPECT_NEAR(fy, 0.0, 1e-6);
  EXPECT_NEAR(fr, 1e9 * 32 * 5.25e-3 / 2 * std::sin(2 * M_PI / 32), 1e-6 * fr);
}

// A crushed element stops the run with a message naming it, its position and the time.
TEST(FemHealth, DistortedElementStopsCleanly) {
  const Mesh m = make_rectangle({0, 0, 1, 1, 3, 3, 0});
  Model model(m, {copper()});
  model.initialize(0.0);
  // Drive node 5 (interior, i = 1, j = 1) towards node 10 (i = 2, j = 2) kinematically.
  const double dt = 1e-6;
  bool stopped = false;
  std::string message;
  for (int k = 0; k < 2000 && !stopped; ++k) {
    model.nodes.vx.assign(m.node_count(), 0.0);
    model.nodes.vy.assign(m.node_count(), 0.0);
    model.nodes.vx[5] = model.nodes.vy[5] = 300.0;
    model.nodes.x[5] += dt * 300.0;
    model.nodes.y[5] += dt * 300.0;
    model.compute_forces(k * dt, dt);
    try {
      model.check_health((k + 1) * dt);
    } catch (const NumericalStop& e) {
      stopped = true;
      message = e.what();
    }
  }
  ASSERT_TRUE(stopped);
  // Node 5 starts at (1/3, 1/3); the stop must come before the element around it inverts
  // (which would need a displacement of 1/3 along the diagonal: 1111 steps).
  EXPECT_NE(message.find("fem: element "), std::string::npos) << message;
  EXPECT_NE(message.find("centroid ("), std::string::npos) << message;
  EXPECT_NE(message.find("too distorted at t = "), std::string::npos) << message;
  EXPECT_NE(message.find("deg"), std::string::npos) << message;
}

TEST(FemHealth, NonFiniteNodeStopsCleanly) {
  const Mesh m = make_rectangle({0, 0, 1, 1, 2, 2, 0});
  Model model(m, {copper()});
  model.initialize(0.0);
  model.nodes.vx[4] = std::nan("");
  try {
    model.check_health(1.5e-6);
    FAIL() << "expected a NumericalStop";
  } catch (const NumericalStop& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("fem: node 4 "), std::string::npos) << msg;
    EXPECT_NE(msg.find("t = 1.5e-06 s"), std::string::npos) << msg;
  }
}

TEST(FemHealth, InitialMeshBeyondLimitsIsRefused) {
  const Mesh m = make_rectangle({0, 0, 30, 1, 1, 1, 0});  // aspect 30 > 20
  Model model(m, {copper()});
  EXPECT_THROW(model.initialize(0.0), NumericalStop);
}

}  // namespace
}  // namespace rb::fem
