// Elastic bending with the hourglass stiffness: a cantilever (L/h = 10) two elements thick
// (one-point quadrature alone has no bending stiffness at that resolution, the hourglass forces
// carry it) under a load near the tip, brought to rest by dynamic relaxation. Exact tip deflection
// (Timoshenko beam, plane strain), load P at distance a from the clamp:
// P a^2 (3 L - a) / (6 E' I) + P a / (k G h), E' = E / (1 - nu^2), I = h^3 / 12, k = 5/6.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numeric>

#include "modules/fem/driver.hpp"
#include "modules/fem/mesh.hpp"
#include "modules/fem/model.hpp"

namespace rb::fem {
namespace {

double tip_deflection_error(int along, int through) {
  constexpr double L = 1.0, h = 0.1, P = 1e3;  // N per metre of thickness
  const Material mat = make_material(MaterialKind::kElastic, 8960.0, 119e9, 0.34);
  const Mesh mesh = make_rectangle({0.0, 0.0, L, h, along, through, 0});
  Controls c;
  // First bending mode omega = 1.875^2 sqrt(E' I / (rho h L^4)) = 393 1/s: damping ratio ~0.5
  // with alpha = omega; the amplitude decays by exp(-alpha t / 2) = e^-20 in 0.1 s.
  c.mass_damping_per_s = 400.0;
  Model model(mesh, {mat}, c);
  model.prescribe_velocity(mesh.node_sets.at("left"), Direction::kX, TimeHistory::constant(0));
  model.prescribe_velocity(mesh.node_sets.at("left"), Direction::kY, TimeHistory::constant(0));
  // The tip load P is a pressure on the last top segment (pushing down on [L - dx, L]), so it
  // acts at a = L - dx / 2; the exact deflection below is for that point of application.
  const auto& top = mesh.edge_sets.at("top");
  const double dx = L / along;
  model.add_pressure({top.back()}, TimeHistory::ramp(P / dx, 0.02));
  model.initialize(0.0);
  run(model, 0.0, 0.12);
  const auto& right = mesh.node_sets.at("right");
  double tip = 0.0;
  for (auto n : right) tip += (model.nodes.y[n] - model.nodes.y0[n]) / right.size();
  const double ep = mat.youngs_modulus_pa / (1 - 0.34 * 0.34), I = h * h * h / 12;
  const double a = L - 0.5 * dx;
  const double exact =
      -(P * a * a * (3 * L - a) / (6 * ep * I) + P * a / (5.0 / 6.0 * mat.shear_modulus_pa * h));
  return tip / exact - 1.0;
}

TEST(FemBending, CantileverTwoElementsThick) {
  const double err = tip_deflection_error(20, 2);
  std::printf("cantilever 20 x 2 elements: tip deflection error %+.3f %%\n", 100 * err);
  EXPECT_LT(std::fabs(err), 0.03);  // measured -1.09 % (-0.50 % for 40 x 2 at L/h = 20)
}

}  // namespace
}  // namespace rb::fem
