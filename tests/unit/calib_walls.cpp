// Disk-wall contacts of the platens (modules/dem/walls.hpp) against hand-derived forces: the
// normal spring kn*overlap, the incremental shear spring capped by Coulomb friction, the torque
// -r*Fs, the reaction on the wall, the seated cap and the exposure rule that picks the seats.
#include <gtest/gtest.h>

#include <cmath>

#include "engine/errors.hpp"
#include "modules/dem/walls.hpp"

using namespace rb;
using namespace rb::dem;

namespace {

constexpr double kR = 0.5e-3;
const ContactMaterial kRock{6.2e10, 3.54e10, 10.5e3, 105e3, 0.5};  // paper's 1x values

DiskStore disks_at(std::initializer_list<std::array<double, 3>> xyr) {
  DiskStore d;
  d.resize(xyr.size());
  std::uint32_t k = 0;
  for (const auto& [x, y, r] : xyr) {
    d.id[k] = k;
    d.x[k] = x;
    d.y[k] = y;
    d.radius_m[k] = r;
    d.mass_kg[k] = 2661 * M_PI * r * r;
    d.inertia_kg_m2[k] = 0.5 * d.mass_kg[k] * r * r;
    ++k;
  }
  return d;
}

// A floor along y = 0 from x = -2 mm to 2 mm, moving up at v.
Wall floor_wall(double v) {
  Wall w;
  w.name = "floor";
  w.ax = -2e-3;
  w.bx = 2e-3;
  w.ay = w.by = 0.0;
  w.vy = v;
  w.material = kRock;
  return w;
}

}  // namespace

TEST(Walls, NormalForceIsKnTimesOverlapAndTheWallFeelsTheReaction) {
  DiskStore d = disks_at({{{0.0, kR, kR}}});  // resting on the floor, just touching
  Walls walls;
  walls.add(floor_wall(1e-3), d, false, false, 0.0, "test");
  walls.rebuild(d, 1e-4);
  ASSERT_EQ(walls[0].disk.size(), 1u);
  // After t the floor has risen by v*t = 1e-7 m into the disk: Fn = kn * 1e-7 = 6200 N/m up.
  walls.compute(d, 1e-4, 1e-9);
  EXPECT_NEAR(walls[0].fy[0], 6.2e10 * 1e-7, 1e-6 * 6200);
  EXPECT_NEAR(walls[0].fx[0], 0.0, 1e-9);
  EXPECT_NEAR(walls[0].force_y, -6200.0, 1e-6 * 6200);  // the disk pushes the floor down
  EXPECT_NEAR(walls.strain_energy(), 0.5 * 6200.0 * 6200.0 / 6.2e10, 1e-9);
  // Gathered into the disk's force, after whatever the disk-disk gather left there.
  d.fy[0] = 10.0;
  walls.add_forces(d);
  EXPECT_NEAR(d.fy[0], 10.0 + 6200.0, 1e-6 * 6200);
  // Power of the floor on the disk: F . v_wall = 6200 * 1e-3 W/m.
  EXPECT_NEAR(walls.power_w(1e-4), 6.2, 1e-6);
}

TEST(Walls, ShearSpringThenCoulombSlipAndTheTorque) {
  DiskStore d = disks_at({{{0.0, kR - 1e-7, kR}}});
  Walls walls;
  Wall w = floor_wall(0.0);
  w.ay = w.by = -1e-6;  // start 1 um below, then let the disk sink in: it must not start loaded
  walls.add(w, d, false, false, 0.0, "test");
  walls[0].ay = walls[0].by = 0.0;  // now 0.1 um overlap
  walls.rebuild(d, 1e-4);
  const double fn = 6.2e10 * 1e-7;  // 6200 N/m
  // The disk slides along +x at u: each step the shear spring grows by ks*u*dt against it.
  const double u = 1.0, dt = 1e-9;
  d.vx[0] = u;
  walls.compute(d, dt, dt);
  EXPECT_NEAR(walls[0].fx[0], -3.54e10 * u * dt, 1e-9);  // 35.4 N/m against the sliding
  EXPECT_NEAR(walls[0].torque[0], -kR * walls[0].fs[0], 1e-15);
  // fs is along t = (-ny, nx) = (-1, 0): +35.4 N/m, and the torque -r*fs < 0 (clockwise)
  // makes the disk roll forward along +x, as the friction of a floor must.
  EXPECT_NEAR(walls[0].fs[0], 35.4, 1e-9);
  EXPECT_LT(walls[0].torque[0], 0.0);
  // Slide far: the shear force stops at mu*Fn = 3100 N/m and the excess is dissipated.
  for (int k = 0; k < 200; ++k) walls.compute(d, (k + 2) * dt, dt);
  EXPECT_NEAR(walls[0].fx[0], -0.5 * fn, 1e-6 * fn);
  EXPECT_NEAR(walls[0].fs[0], 0.5 * fn, 1e-6 * fn);
  EXPECT_GT(walls.dissipated_j(), 0.0);
  // Rolling without slipping (omega = -u/r: the contact point is at rest) adds no shear.
  d.omega[0] = -u / kR;
  const double fs_before = walls[0].fs[0];
  walls.compute(d, 300 * dt, dt);
  EXPECT_NEAR(walls[0].fs[0], fs_before, 1e-9);
}

TEST(Walls, NoTensionWhenTheDiskLeaves) {
  DiskStore d = disks_at({{{0.0, kR, kR}}});
  Walls walls;
  walls.add(floor_wall(-1e-3), d, false, false, 0.0, "test");  // the floor moves away
  walls.rebuild(d, 1e-4);
  walls.compute(d, 1e-4, 1e-9);
  EXPECT_EQ(walls[0].fy[0], 0.0);
  EXPECT_EQ(walls[0].force_y, 0.0);
}

TEST(Walls, SeatedCapTouchesAnExposedDiskAtItsInitialGap) {
  // Two disks over the floor: one 40 um above it, one 120 um above it; a third sits on top of
  // the first, shadowed by it. Snapping brings the floor to the lowest disk; seating caps both
  // exposed disks at their gaps, so the floor rising by 1e-7 loads both by kn*1e-7.
  DiskStore d = disks_at(
      {{{-1e-3, kR + 40e-6, kR}}, {{1e-3, kR + 120e-6, kR}}, {{-1e-3, 3 * kR + 40e-6, kR}}});
  Walls walls;
  Wall w = floor_wall(1e-3);
  w.ay = w.by = -1e-3;
  walls.add(w, d, true, true, 1.0, "test");
  EXPECT_NEAR(walls[0].ay, 40e-6, 1e-12);  // snapped onto disk 0
  ASSERT_EQ(walls[0].seats.size(), 2u);    // disk 2 is shadowed by disk 0
  EXPECT_EQ(walls[0].seats[0].first, 0u);
  EXPECT_NEAR(walls[0].seats[0].second, 0.0, 1e-12);
  EXPECT_EQ(walls[0].seats[1].first, 1u);
  EXPECT_NEAR(walls[0].seats[1].second, 80e-6, 1e-12);
  walls.rebuild(d, 1e-5);
  ASSERT_EQ(walls[0].disk.size(), 2u);
  walls.compute(d, 1e-4, 1e-9);
  EXPECT_NEAR(walls[0].fy[0], 6200.0, 1e-6 * 6200);
  EXPECT_NEAR(walls[0].fy[1], 6200.0, 1e-6 * 6200);
  EXPECT_NEAR(walls[0].force_y, -12400.0, 1e-6 * 12400);
}

TEST(Walls, ContactStateSurvivesARebuildInAnotherDiskOrder) {
  DiskStore d = disks_at({{{-1e-3, kR, kR}}, {{1e-3, kR, kR}}});
  Walls walls;
  walls.add(floor_wall(1e-3), d, false, false, 0.0, "test");
  walls.rebuild(d, 1e-4);
  d.vx[1] = 1e-3;
  walls.compute(d, 1e-4, 1e-9);
  const double fs1 = walls[0].fs[1];
  ASSERT_NE(fs1, 0.0);
  // Swap the two disks in the store (as a Morton reordering would): the shear state follows
  // the disk id, not the index.
  std::swap(d.x[0], d.x[1]);
  std::swap(d.id[0], d.id[1]);
  std::swap(d.vx[0], d.vx[1]);
  walls.rebuild(d, 1e-4);
  ASSERT_EQ(walls[0].disk_id.size(), 2u);
  EXPECT_EQ(walls[0].disk_id[0], 1u);
  EXPECT_EQ(walls[0].fs[0], fs1);
  EXPECT_EQ(walls[0].fs[1], 0.0);
}

TEST(Walls, AWallStartingInsideTheSpecimenIsRefused) {
  DiskStore d = disks_at({{{0.0, 0.5 * kR, kR}}});
  Walls walls;
  EXPECT_THROW(walls.add(floor_wall(0.0), d, false, false, 0.0, "modules.dem.walls[0]"),
               InputError);
}
