// Element kinematics and the element loop: exact gradients of linear fields, hourglass
// orthogonality, force equilibrium, the patch test and incremental objectivity.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "modules/fem/mesh.hpp"
#include "modules/fem/model.hpp"
#include "modules/fem/quad.hpp"

namespace rb::fem {
namespace {

const double kX[4] = {0.1, 1.3, 1.1, -0.2};
const double kY[4] = {-0.1, 0.2, 1.4, 0.9};

TEST(FemQuad, GradientIsExactForLinearFields) {
  const QuadGradient g = quad_gradient(kX, kY);
  // Shoelace area of the same polygon.
  double shoelace = 0.0;
  for (int k = 0; k < 4; ++k) shoelace += kX[k] * kY[(k + 1) % 4] - kX[(k + 1) % 4] * kY[k];
  EXPECT_NEAR(g.area, 0.5 * shoelace, 1e-15);
  // u = 3 + 2x - 5y: sum u_I b_xI = 2, sum u_I b_yI = -5.
  double ux = 0.0, uy = 0.0, sx = 0.0, sy = 0.0;
  for (int k = 0; k < 4; ++k) {
    const double u = 3.0 + 2.0 * kX[k] - 5.0 * kY[k];
    ux += u * g.bx[k];
    uy += u * g.by[k];
    sx += g.bx[k];
    sy += g.by[k];
  }
  EXPECT_NEAR(ux, 2.0, 1e-14);
  EXPECT_NEAR(uy, -5.0, 1e-14);
  EXPECT_NEAR(sx, 0.0, 1e-14);
  EXPECT_NEAR(sy, 0.0, 1e-14);
}

TEST(FemQuad, HourglassShapeIsOrthogonalToLinearFields) {
  const QuadGradient g = quad_gradient(kX, kY);
  double gam[4];
  hourglass_shape(kX, kY, g, gam);
  double s1 = 0, sx = 0, sy = 0, sh = 0;
  const double h[4] = {1, -1, 1, -1};
  for (int k = 0; k < 4; ++k) {
    s1 += gam[k];
    sx += gam[k] * kX[k];
    sy += gam[k] * kY[k];
    sh += gam[k] * h[k];
  }
  EXPECT_NEAR(s1, 0.0, 1e-15);
  EXPECT_NEAR(sx, 0.0, 1e-15);
  EXPECT_NEAR(sy, 0.0, 1e-15);
  EXPECT_NEAR(sh, 1.0, 1e-15);  // gamma . h = 1 by the 1/4 normalisation
}

TEST(FemQuad, QualityOfSquareAndSkewedQuad) {
  const double sx[4] = {0, 1, 1, 0}, sy[4] = {0, 0, 1, 1};
  const QuadQuality q = quad_quality(sx, sy);
  EXPECT_NEAR(q.min_angle_deg, 90.0, 1e-12);
  EXPECT_NEAR(q.max_angle_deg, 90.0, 1e-12);
  EXPECT_NEAR(q.aspect, 1.0, 1e-15);
  EXPECT_NEAR(q.min_corner_jacobian_m2, 1.0, 1e-15);
  EXPECT_EQ(quad_flags(sx, sy, std::cos(10 * M_PI / 180), std::cos(170 * M_PI / 180), 400.0), 0);
  // Rhombus with a 5 degree corner: angle flag only.
  const double a = 5.0 * M_PI / 180.0;
  const double rx[4] = {0, 1, 1 + std::cos(a), std::cos(a)},
               ry[4] = {0, 0, std::sin(a), std::sin(a)};
  EXPECT_EQ(quad_flags(rx, ry, std::cos(10 * M_PI / 180), std::cos(170 * M_PI / 180), 400.0), 2);
  // A bow-tie (crossed) quad: non-positive Jacobian.
  const double bx[4] = {0, 1, 0, 1}, by[4] = {0, 0, 1, 1};
  EXPECT_TRUE(quad_flags(bx, by, std::cos(10 * M_PI / 180), std::cos(170 * M_PI / 180), 400.0) & 1);
  // A 30 x 1 sliver: aspect flag only.
  const double lx[4] = {0, 30, 30, 0}, ly[4] = {0, 0, 1, 1};
  EXPECT_EQ(quad_flags(lx, ly, std::cos(10 * M_PI / 180), std::cos(170 * M_PI / 180), 400.0), 4);
}

Material copper() {
  return make_material(MaterialKind::kElastic, 8960.0, 119e9, 0.34);
}

// A 4 x 4 patch with every interior node moved off the grid.
Mesh distorted_patch() {
  Mesh m = make_rectangle({0.0, 0.0, 1.0, 1.0, 4, 4, 0});
  for (std::size_t n = 0; n < m.node_count(); ++n) {
    const double x = m.x_m[n], y = m.y_m[n];
    if (x > 0 && x < 1 && y > 0 && y < 1) {
      m.x_m[n] += 0.07 * std::sin(11.0 * x + 3.0 * y);
      m.y_m[n] += 0.06 * std::cos(5.0 * x - 7.0 * y);
    }
  }
  return m;
}

std::vector<bool> boundary_flags(const Mesh& m) {
  std::vector<bool> b(m.node_count(), false);
  for (const auto& [name, set] : m.node_sets)
    for (auto n : set) b[n] = true;
  return b;
}

// Patch test (Irons): a homogeneous deformation of an irregular patch must give the same stress
// in every element and zero net internal force at every interior node.
TEST(FemElement, PatchTestUniformStressAndInteriorEquilibrium) {
  const Mesh mesh = distorted_patch();
  Model model(mesh, {copper()});
  model.initialize(0.0);
  // Symmetric velocity gradient G: v = G x0 for one step of dt.
  const double gxx = 2.0e-3, gyy = -1.0e-3, gxy = 1.5e-3, dt = 0.1;
  for (std::size_t n = 0; n < mesh.node_count(); ++n) {
    model.nodes.vx[n] = gxx * mesh.x_m[n] + gxy * mesh.y_m[n];
    model.nodes.vy[n] = gxy * mesh.x_m[n] + gyy * mesh.y_m[n];
    model.nodes.x[n] += dt * model.nodes.vx[n];
    model.nodes.y[n] += dt * model.nodes.vy[n];
  }
  model.compute_forces(0.0, dt);
  model.gather_forces();
  // Expected: L at the mid-step geometry is G (I + dt G / 2)^-1 (symmetric, no spin).
  const double a = 1 + 0.5 * dt * gxx, b = 0.5 * dt * gxy, d = 1 + 0.5 * dt * gyy;
  const double det = a * d - b * b;
  const double ia = d / det, ib = -b / det, id = a / det;
  const double lxx = gxx * ia + gxy * ib, lxy = gxx * ib + gxy * id, lyy = gxy * ib + gyy * id;
  const Material mat = copper();
  const double ev = dt * (lxx + lyy);
  const double exx = mat.lame_lambda_pa * ev + 2 * mat.shear_modulus_pa * dt * lxx;
  const double eyy = mat.lame_lambda_pa * ev + 2 * mat.shear_modulus_pa * dt * lyy;
  const double exy = 2 * mat.shear_modulus_pa * dt * lxy;
  const double scale = std::fabs(exx) + std::fabs(eyy) + std::fabs(exy);
  for (std::size_t e = 0; e < mesh.element_count(); ++e) {
    EXPECT_NEAR(model.elements.sxx[e], exx, 1e-11 * scale) << "element " << e;
    EXPECT_NEAR(model.elements.syy[e], eyy, 1e-11 * scale) << "element " << e;
    EXPECT_NEAR(model.elements.sxy[e], exy, 1e-11 * scale) << "element " << e;
    EXPECT_NEAR(model.elements.hg_qx[e], 0.0, 1e-11 * scale * 0.25);
    EXPECT_NEAR(model.elements.hg_qy[e], 0.0, 1e-11 * scale * 0.25);
  }
  const auto boundary = boundary_flags(mesh);
  const double force_scale = scale * 0.25;  // stress times an element edge
  for (std::size_t n = 0; n < mesh.node_count(); ++n) {
    if (boundary[n]) continue;
    EXPECT_NEAR(model.nodes.fx_int[n], 0.0, 1e-11 * force_scale) << "node " << n;
    EXPECT_NEAR(model.nodes.fy_int[n], 0.0, 1e-11 * force_scale) << "node " << n;
  }
}

// Element forces of any stress and hourglass state are self-equilibrated: no net force, no net
// moment (Newton's third law inside the element).
TEST(FemElement, ElementForcesHaveNoNetForceOrMoment) {
  const Mesh mesh = distorted_patch();
  Model model(mesh, {copper()});
  for (std::size_t e = 0; e < mesh.element_count(); ++e) {
    model.elements.sxx[e] = 1e8 * std::sin(1.0 + e);
    model.elements.syy[e] = -3e7 * std::cos(2.0 * e);
    model.elements.sxy[e] = 5e7 * std::sin(0.3 * e);
    model.elements.hg_qx[e] = 1e5 * std::cos(0.7 * e);
    model.elements.hg_qy[e] = -2e5 * std::sin(0.9 * e);
  }
  model.initialize(0.0);
  for (std::size_t e = 0; e < mesh.element_count(); ++e) {
    double fx = 0, fy = 0, mz = 0;
    for (int k = 0; k < 4; ++k) {
      const auto n = mesh.conn[4 * e + k];
      const double gx = model.elements.force[8 * e + 2 * k],
                   gy = model.elements.force[8 * e + 2 * k + 1];
      fx += gx;
      fy += gy;
      mz += mesh.x_m[n] * gy - mesh.y_m[n] * gx;
    }
    EXPECT_NEAR(fx, 0.0, 1e-7) << e;  // forces are ~1e7 N/m
    EXPECT_NEAR(fy, 0.0, 1e-7) << e;
    EXPECT_NEAR(mz, 0.0, 1e-7) << e;
  }
}

// Moves all nodes rigidly: x(n+1) = R(dtheta) (x(n) - c) + c, v = (x(n+1) - x(n)) / dt, then one
// element pass, as the predict stage would leave them.
void rigid_rotation_step(Model& model, double dtheta, double dt, double t) {
  const double c = std::cos(dtheta), s = std::sin(dtheta);
  for (std::size_t n = 0; n < model.nodes.size(); ++n) {
    const double x = model.nodes.x[n], y = model.nodes.y[n];
    const double xn = c * x - s * y, yn = s * x + c * y;
    model.nodes.vx[n] = (xn - x) / dt;
    model.nodes.vy[n] = (yn - y) / dt;
    model.nodes.x[n] = xn;
    model.nodes.y[n] = yn;
  }
  model.compute_forces(t, dt);
}

// Objectivity: ten turns of rigid rotation, in 1000 large steps (0.063 rad each), leave an
// unstressed ring unstressed. The mid-step gradient of a rigid rotation is skew, so the strain
// increment is zero up to round-off.
TEST(FemElement, RigidRotationCreatesNoStress) {
  RingSpec spec;
  spec.inner_radius_m = 2.625e-3;
  spec.outer_radius_m = 3.225e-3;
  spec.elements_through = 4;
  spec.elements_around = 64;
  Model model(make_ring(spec), {copper()});
  model.initialize(0.0);
  const int steps = 1000;
  const double dt = 1e-8, dtheta = 10 * 2 * M_PI / steps;
  for (int k = 0; k < steps; ++k) rigid_rotation_step(model, dtheta, dt, k * dt);
  double worst = 0;
  for (std::size_t e = 0; e < model.elements.size(); ++e)
    for (double v : {model.elements.sxx[e], model.elements.syy[e], model.elements.sxy[e],
                     model.elements.szz[e]})
      worst = std::fmax(worst, std::fabs(v));
  // Round-off level: strain ~ 1e-16 per step, E = 1.19e11 Pa, 1000 steps -> ~1e-2 Pa.
  EXPECT_LT(worst, 1.0) << "largest stress after 10 rigid turns (Pa)";
}

// A stress state carried through a rigid quarter turn is rotated with the body:
// sigma' = R sigma R^T (sigma_xx and sigma_yy swap, sigma_xy changes sign).
TEST(FemElement, PrestressRotatesWithTheBody) {
  Model model(make_rectangle({-0.5, -0.5, 1.0, 1.0, 3, 3, 0}), {copper()});
  for (std::size_t e = 0; e < model.elements.size(); ++e) {
    model.elements.sxx[e] = 1.0e8;
    model.elements.syy[e] = -2.0e7;
    model.elements.sxy[e] = 3.0e7;
    model.elements.szz[e] = 2.7e7;
  }
  model.initialize(0.0);
  const int steps = 400;
  for (int k = 0; k < steps; ++k) rigid_rotation_step(model, 0.5 * M_PI / steps, 1e-6, k * 1e-6);
  // Round-off: a strain error ~1e-16 per step times E ~ 1e11 Pa over 400 steps is ~0.01 Pa;
  // allowed 0.1 Pa, i.e. 1e-9 of the stress.
  for (std::size_t e = 0; e < model.elements.size(); ++e) {
    EXPECT_NEAR(model.elements.sxx[e], -2.0e7, 0.1);
    EXPECT_NEAR(model.elements.syy[e], 1.0e8, 0.1);
    EXPECT_NEAR(model.elements.sxy[e], -3.0e7, 0.1);
    EXPECT_NEAR(model.elements.szz[e], 2.7e7, 0.1);
  }
}

// A spinning, stretching body: x(t) = R(theta(t)) U(t) X with U = diag(1 + e(t), 1). The stress
// seen in the co-rotating frame, R^T sigma R, must equal that of the same stretch without spin:
// the Jaumann rate removes exactly the rigid spin. Both runs use the same step; the difference
// is the time-discretisation error of the spin/stretch coupling, which must be second order
// (the strain increment is turned into the end-of-step frame; without that it is first order,
// 2e-3 of the stress at 2000 steps).
TEST(FemElement, SpinningStretchMatchesNonSpinningStretch) {
  const RectangleSpec rect{-0.5, -0.25, 1.0, 0.5, 4, 2, 0};
  auto drive = [&](double omega, int steps) {
    Model model(make_rectangle(rect), {copper()});
    model.initialize(0.0);
    const Mesh& m = model.mesh();
    const double t_end = 1e-3, dt = t_end / steps, strain_rate = 1.0;  // 0.1 % total stretch
    for (int k = 0; k < steps; ++k) {
      const double t1 = (k + 1) * dt;
      const double th = omega * t1, st = 1 + strain_rate * t1;
      const double c = std::cos(th), s = std::sin(th);
      for (std::size_t n = 0; n < m.node_count(); ++n) {
        const double ux = st * m.x_m[n], uy = m.y_m[n];
        const double xn = c * ux - s * uy, yn = s * ux + c * uy;
        model.nodes.vx[n] = (xn - model.nodes.x[n]) / dt;
        model.nodes.vy[n] = (yn - model.nodes.y[n]) / dt;
        model.nodes.x[n] = xn;
        model.nodes.y[n] = yn;
      }
      model.compute_forces(k * dt, dt);
    }
    const double th = omega * t_end, c = std::cos(th), s = std::sin(th);
    const Stress g = model.element_stress(0);
    // R^T sigma R
    return Stress{c * c * g.xx + 2 * c * s * g.xy + s * s * g.yy,
                  s * s * g.xx - 2 * c * s * g.xy + c * c * g.yy,
                  -c * s * g.xx + (c * c - s * s) * g.xy + c * s * g.yy, g.zz};
  };
  auto error = [&](int steps) {
    const Stress still = drive(0.0, steps);
    const Stress spun = drive(2 * M_PI / 1e-3 * 3, steps);  // three turns during the stretch
    EXPECT_GT(still.xx, 1e8);                               // (lambda + 2 mu) * 1e-3 ~ 1.8e8 Pa
    return std::fmax(std::fmax(std::fabs(spun.xx - still.xx), std::fabs(spun.yy - still.yy)),
                     std::fmax(std::fabs(spun.xy - still.xy), std::fabs(spun.zz - still.zz))) /
           still.xx;
  };
  const double e1 = error(1000), e2 = error(2000);
  std::printf("spin+stretch, relative stress error: 1000 steps %.3g, 2000 steps %.3g\n", e1, e2);
  EXPECT_LT(e2, 1e-4);      // measured 2.2e-5
  EXPECT_GT(e1 / e2, 3.5);  // second order: 4
}

}  // namespace
}  // namespace rb::fem

namespace rb::fem {
namespace {

// FB81's stability bound: the largest frequency of the uniform-strain element with a quarter of
// its mass at each corner satisfies omega^2 <= 4 c^2 sum b.b, i.e. 2 / omega >= L / c with
// L = quad_length. Checked against the element's largest eigenvalue (power iteration on the
// 8 x 8 stiffness A B^T C B) for a square, a 3:1 rectangle and a skewed quad.
TEST(FemQuad, StableLengthBoundsTheElementFrequency) {
  const Material m = make_material(MaterialKind::kElastic, 8960.0, 119e9, 0.34);
  const double quads[3][2][4] = {{{0, 1, 1, 0}, {0, 0, 1, 1}},
                                 {{0, 3, 3, 0}, {0, 0, 1, 1}},
                                 {{0, 1, 1.5, 0.2}, {0, 0, 1.3, 0.8}}};
  for (const auto& q : quads) {
    const QuadGradient g = quad_gradient(q[0], q[1]);
    // B rows: eps_xx, eps_yy, gamma_xy; columns (u0, v0, u1, v1, ...).
    double B[3][8] = {};
    for (int k = 0; k < 4; ++k) {
      B[0][2 * k] = g.bx[k];
      B[1][2 * k + 1] = g.by[k];
      B[2][2 * k] = g.by[k];
      B[2][2 * k + 1] = g.bx[k];
    }
    const double C[3][3] = {{m.p_wave_modulus_pa, m.lame_lambda_pa, 0},
                            {m.lame_lambda_pa, m.p_wave_modulus_pa, 0},
                            {0, 0, m.shear_modulus_pa}};
    double K[8][8] = {};
    for (int i = 0; i < 8; ++i)
      for (int j = 0; j < 8; ++j)
        for (int a = 0; a < 3; ++a)
          for (int b = 0; b < 3; ++b) K[i][j] += g.area * B[a][i] * C[a][b] * B[b][j];
    const double mass = 0.25 * m.density_kg_per_m3 * g.area;
    double v[8] = {1, -0.3, 0.7, 0.2, -0.5, 0.9, 0.1, -0.8}, lambda = 0;
    for (int it = 0; it < 500; ++it) {
      double w[8] = {};
      for (int i = 0; i < 8; ++i)
        for (int j = 0; j < 8; ++j) w[i] += K[i][j] * v[j] / mass;
      double n = 0;
      for (double x : w) n += x * x;
      n = std::sqrt(n);
      lambda = n;
      for (int i = 0; i < 8; ++i) v[i] = w[i] / n;
    }
    const double dt_exact = 2.0 / std::sqrt(lambda);
    const double dt_bound = quad_length(q[0], q[1], g.area) / m.dilatational_speed_m_per_s();
    EXPECT_LE(dt_bound, dt_exact * (1 + 1e-9));
    EXPECT_GT(dt_bound, 0.7 * dt_exact);  // and not needlessly small (measured 0.87-0.97)
  }
}

}  // namespace
}  // namespace rb::fem
