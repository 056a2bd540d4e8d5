// Neighbour rows of the gas solver: where gas expands, rows reach the growth of h that div v
// predicts (SchemeParams::reach_growth_steps), so the rarefying centre of a blast does not
// outgrow its rows every few steps (each time forcing a rebuild and a second density pass).
// Rows are rebuilt only when the pairs' separations may have drifted by a skin's width, with
// the displacements measured from the centre of their bounding box (bulk motion is free); the
// rows are checked against brute force at every step of flows with shocks, walls, periodic
// images and bulk motion.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include "modules/sph/cases.hpp"

namespace rb::sph {
namespace {

SolverStats sedov_stats(double growth_steps) {
  SchemeParams p;
  p.reach_growth_steps = growth_steps;
  cases::SedovSpec s;
  s.n_side = 50;
  cases::Problem pb = cases::sedov(s, p);
  auto g = cases::make_solver(pb);
  const cases::RunResult r = cases::run_to(*g, 0.1);
  EXPECT_TRUE(r.error.empty()) << r.error;
  return g->stats();
}

/// Steps the problem to t_end and counts the pairs the rows miss after every step (expected:
/// none).
struct RowCheck {
  std::int64_t steps = 0, rebuilds = 0, row_filters = 0, kept_by_cells = 0;
  std::size_t missing = 0;
};
RowCheck check_rows(const char* label, cases::Problem& pb, double t_end,
                    std::int64_t max_steps = 100000) {
  auto g = cases::make_solver(pb);
  RowCheck c;
  c.missing = g->missing_pairs();
  while (g->time_s() < t_end && c.steps < max_steps) {
    g->step(std::min(g->critical_dt_s(), t_end - g->time_s()));
    ++c.steps;
    c.missing += g->missing_pairs();
    if (auto e = g->check_health()) ADD_FAILURE() << *e;
  }
  c.rebuilds = g->stats().rebuilds;
  c.row_filters = g->stats().force_row_filters;
  c.kept_by_cells = g->stats().rows_kept_by_cells;
  std::printf(
      "%s, %zu particles: %lld steps, %lld rebuilds, %lld steps kept by the local bound, %lld "
      "force passes on filtered rows, %zu missing pairs\n",
      label, pb.store.count, static_cast<long long>(c.steps), static_cast<long long>(c.rebuilds),
      static_cast<long long>(c.kept_by_cells), static_cast<long long>(c.row_filters), c.missing);
  EXPECT_EQ(c.missing, 0u) << label;
  return c;
}

/// Rows with no margin beyond 2h and a thin skin: any pair the rebuild test lets drift past the
/// skin shows up as a missing pair.
SchemeParams tight() {
  SchemeParams p;
  p.reach_margin = 0.0;
  p.skin = 0.05;
  return p;
}

cases::TubeSpec small_tube() {
  cases::TubeSpec t;
  t.n_along = 60;
  t.rows_low = 4;
  return t;
}

}  // namespace

TEST(SphRows, BruteForceCheckSeesAStaleRow) {
  cases::Problem pb = cases::sedov(
      [] {
        cases::SedovSpec s;
        s.n_side = 20;
        return s;
      }(),
      SchemeParams{});
  auto g = cases::make_solver(pb);
  ASSERT_EQ(g->missing_pairs(), 0u);
  // Carry one particle three smoothing lengths away behind the rows' back.
  g->store().x[7] += 3.0 * g->store().h[7];
  EXPECT_GT(g->missing_pairs(), 0u);
}

// The force pass takes its pairs from the density pass, which keeps every candidate within
// 2 max(h_a, 1.05 h_b) of the h each particle starts the pass with. Here every h starts 40 %
// short, so the h solve grows them past that margin, and across the tube's contact the
// low-density side's h (2.8 times the other's) then reaches pairs that the dense side's lists
// lack: the force pass must notice and filter the rows itself.
TEST(SphRows, ForcePassFiltersTheRowsWhenHOutgrowsTheDensityPassPairs) {
  cases::Problem pb = cases::shock_tube(small_tube(), SchemeParams{});
  auto g = cases::make_solver(pb);
  EXPECT_EQ(g->stats().force_row_filters, 0);
  EXPECT_EQ(g->missing_pairs(), 0u);
  g->step(g->critical_dt_s());
  EXPECT_EQ(g->stats().force_row_filters, 0);
  for (std::size_t i = 0; i < g->store().count; ++i) g->store().h[i] *= 0.6;
  // A short step, so that the drift does not use up the skin: the rows stay, and the density
  // pass must grow every h within them.
  const std::int64_t rebuilds = g->stats().rebuilds;
  g->step(0.25 * g->critical_dt_s());
  EXPECT_EQ(g->stats().rebuilds, rebuilds);
  EXPECT_EQ(g->stats().force_row_filters, 1);
  EXPECT_EQ(g->missing_pairs(), 0u);
  if (auto e = g->check_health()) ADD_FAILURE() << *e;
}

// The two ways the force pass finds its pairs give the same forces: mid-way through a shock
// tube, the forces from the density pass's lists against those from the rows filtered anew,
// on the same state (predict(0) changes nothing but retires the lists). Only the order of the
// sums differs, so they agree to round-off. Both shock capturings (each has its own force pass).
TEST(SphRows, SharedListsAndFilteredRowsGiveTheSameForces) {
  for (const Dissipation d : {Dissipation::viscosity, Dissipation::riemann}) {
    SchemeParams p;
    p.dissipation = d;
    cases::Problem pb = cases::shock_tube(small_tube(), p);
    auto g = cases::make_solver(pb);
    for (int k = 0; k < 20; ++k) g->step(g->critical_dt_s());
    const GasStore& s = g->store();
    g->predict(0.0);
    g->compute_forces();  // the density pass's lists
    const std::int64_t filters = g->stats().force_row_filters;
    const std::vector<double> ax(s.ax.begin(), s.ax.begin() + s.count);
    const std::vector<double> ay(s.ay.begin(), s.ay.begin() + s.count);
    const std::vector<double> du(s.du.begin(), s.du.begin() + s.count);
    g->predict(0.0);
    g->compute_hydro_forces();
    EXPECT_EQ(g->stats().force_row_filters, filters + 1);
    double a_scale = 0, u_scale = 0, a_diff = 0, u_diff = 0;
    for (std::size_t i = 0; i < s.count; ++i) {
      a_scale = std::max(a_scale, std::hypot(ax[i], ay[i]));
      u_scale = std::max(u_scale, std::abs(du[i]));
      a_diff = std::max(a_diff, std::hypot(s.ax[i] - ax[i], s.ay[i] - ay[i]));
      u_diff = std::max(u_diff, std::abs(s.du[i] - du[i]));
    }
    std::printf("largest |a| %.3e, difference %.3e; largest |du/dt| %.3e, difference %.3e\n",
                a_scale, a_diff, u_scale, u_diff);
    EXPECT_GT(a_scale, 0.0);
    EXPECT_LT(a_diff, 1e-12 * a_scale);
    EXPECT_LT(u_diff, 1e-12 * u_scale);
  }
}

TEST(SphRows, RowsStayCompleteInAShockTube) {
  cases::Problem pb = cases::shock_tube(small_tube(), tight());
  check_rows("Sod", pb, 0.2);
}

// Gas streaming at 3 m/s (Mach 2.5) into the right wall: the wall's mirror images move against
// their sources, so their mirrored displacements must enter the bound.
TEST(SphRows, RowsStayCompleteInGasStreamingIntoAWall) {
  cases::TubeSpec t = small_tube();
  t.left = {1.0, 3.0, 1.0};
  t.right = {1.0, 3.0, 1.0};
  t.x_hi = 0.3;
  cases::Problem pb = cases::shock_tube(t, tight());
  check_rows("stream into a wall", pb, 0.1);
}

TEST(SphRows, RowsStayCompleteInABlast) {
  cases::SedovSpec s;
  s.n_side = 30;
  cases::Problem pb = cases::sedov(s, tight());
  check_rows("Sedov", pb, 0.1);
}

/// The default reach margin with a thin skin: the rows are rebuilt for the drift, not for h,
/// so the local (per-cell) drift bound decides most steps.
SchemeParams thin_skin() {
  SchemeParams p;
  p.skin = 0.15;
  return p;
}

// Flows that move each neighbourhood far less than their edges, where the local drift bound
// keeps rows that the global one would rebuild; every pair must stay in them. The Gresho-Chan
// vortex spins in the periodic box (cells wrapped around); the paper's charge expands into
// vacuum, its edge at about the sound speed while its centre is still at rest; shear layers
// slide at Mach 0.3 past each other across the periodic box (pairs across them part at the
// full shear, in adjacent cells); gas streams into a wall (its mirrored points).
TEST(SphRows, LocalDriftBoundKeepsEveryPair) {
  cases::GreshoSpec vortex;
  vortex.n_side = 24;
  cases::ChargeSpec charge;
  charge.n = 600;
  cases::ShearSpec shear;
  shear.n_side = 24;
  shear.amplitude = 0.0;
  cases::TubeSpec stream = small_tube();
  stream.left = {1.0, 3.0, 1.0};
  stream.right = {1.0, 3.0, 1.0};
  stream.x_hi = 0.3;
  struct Case {
    const char* label;
    cases::Problem pb;
    double t_end;
  };
  Case all[] = {{"Gresho vortex", cases::gresho(vortex, thin_skin()), 0.3},
                {"charge into vacuum", cases::charge_in_vacuum(charge, thin_skin()), 0.3e-6},
                {"shear layers", cases::kelvin_helmholtz(shear, thin_skin()), 0.3},
                {"stream into a wall", cases::shock_tube(stream, thin_skin()), 0.1}};
  for (Case& c : all) {
    const RowCheck r = check_rows(c.label, c.pb, c.t_end);
    EXPECT_GT(r.kept_by_cells, 0) << c.label;
  }
}

/// Lays the displacement field displace(x0, y0) -> (dx, dy) on the solver's particles (x0, y0
/// their build positions) and returns the rebuild test's bound, the brute-force drift of the
/// pairs it covers, and the global bound without mirrors: 2 x the smaller of max |D| and the
/// half-diagonal of the box around all D.
struct Drift {
  double bound, worst, global;
};
template <class Field>
Drift drift_of(GasDynamics& g, const std::vector<double>& x0, const std::vector<double>& y0,
               Field&& displace) {
  GasStore& st = g.store();
  double r2 = 0.0, lo_x = 1e300, hi_x = -1e300, lo_y = 1e300, hi_y = -1e300;
  for (std::size_t i = 0; i < x0.size(); ++i) {
    const auto [dx, dy] = displace(x0[i], y0[i]);
    st.x[i] = x0[i] + dx;
    st.y[i] = y0[i] + dy;
    r2 = std::max(r2, dx * dx + dy * dy);
    lo_x = std::min(lo_x, dx);
    hi_x = std::max(hi_x, dx);
    lo_y = std::min(lo_y, dy);
    hi_y = std::max(hi_y, dy);
  }
  const double half2 = 0.25 * ((hi_x - lo_x) * (hi_x - lo_x) + (hi_y - lo_y) * (hi_y - lo_y));
  const double bound = g.rows_drift_bound();
  return {bound, g.brute_force_drift(g.rows_reach_m() + bound),
          2.0 * std::sqrt(std::min(r2, half2))};
}

// The local drift bound against brute force, on displacement fields laid by hand on rows just
// built. A slip (the gas beyond a line moved along it by three skins) is placed in every gap
// between lattice columns, and then between rows, so that some slip falls exactly between two
// of the bound's cells, where only the adjacent cells' boxes see it; then a rotation, an
// expansion about the centre and a uniform shift (which moves a wall's mirror images against
// their sources). A periodic box (cells wrapped around), a tube between walls (mirrored points,
// periodic across) and an open charge. Checked by breaking it: with the adjacent cells left
// out, the slips exceed the bound in all three; without the mirrored points, in the tube;
// without the wrap, in the box.
TEST(SphRows, LocalDriftBoundHoldsAgainstBruteForce) {
  cases::GreshoSpec vortex;
  vortex.n_side = 24;
  cases::TubeSpec tube;
  tube.n_along = 30;
  tube.rows_low = 4;
  cases::ChargeSpec charge;
  charge.n = 300;
  struct Case {
    const char* label;
    cases::Problem pb;
  };
  Case all[] = {{"periodic box", cases::gresho(vortex, SchemeParams{})},
                {"tube between walls", cases::shock_tube(tube, SchemeParams{})},
                {"open charge", cases::charge_in_vacuum(charge, SchemeParams{})}};
  for (Case& c : all) {
    auto g = cases::make_solver(c.pb);
    const GasStore& st = g->store();
    const std::size_t n = st.count;
    const std::vector<double> x0(st.x.begin(), st.x.begin() + n),
        y0(st.y.begin(), st.y.begin() + n);
    const double shift = 3.0 * g->skin_m();
    double cx = 0.0, cy = 0.0, size = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
      cx += x0[i] / static_cast<double>(n);
      cy += y0[i] / static_cast<double>(n);
    }
    for (std::size_t i = 0; i < n; ++i) size = std::max(size, std::hypot(x0[i] - cx, y0[i] - cy));
    int fields = 0;
    auto check = [&](auto&& displace) {
      const Drift d = drift_of(*g, x0, y0, displace);
      ++fields;
      EXPECT_LE(d.worst, d.bound * (1.0 + 1e-12)) << c.label << ", field " << fields;
    };
    for (const int axis : {0, 1}) {
      std::vector<double> q(axis == 0 ? x0 : y0);
      std::sort(q.begin(), q.end());
      q.erase(std::unique(q.begin(), q.end()), q.end());
      for (std::size_t k = 0; k + 1 < q.size(); ++k) {
        const double cut = 0.5 * (q[k] + q[k + 1]);
        check([&](double x, double y) {
          const bool beyond = (axis == 0 ? x : y) > cut;
          return std::pair{beyond && axis == 1 ? shift : 0.0, beyond && axis == 0 ? shift : 0.0};
        });
      }
    }
    const double turn = shift / size;
    check([&](double x, double y) {
      return std::pair{std::cos(turn) * (x - cx) - std::sin(turn) * (y - cy) - (x - cx),
                       std::sin(turn) * (x - cx) + std::cos(turn) * (y - cy) - (y - cy)};
    });
    check([&](double x, double y) { return std::pair{turn * (x - cx), turn * (y - cy)}; });
    check([&](double, double) { return std::pair{shift, 0.0}; });
    std::printf("%s, %zu particles: %d fields\n", c.label, n, fields);
  }
}

// What the local bound is for: on the paper's charge (2,430 particles, 1.65 mm across), a
// rotation or an expansion that moves its edge by three skins moves each neighbourhood by much
// less, and the bound follows the neighbourhoods (measured: 0.25 and 0.24 of the global bound).
TEST(SphRows, LocalDriftBoundFollowsNeighbourhoodsNotTheEdge) {
  cases::Problem pb = cases::charge_in_vacuum(cases::ChargeSpec{}, SchemeParams{});
  auto g = cases::make_solver(pb);
  const GasStore& st = g->store();
  const std::size_t n = st.count;
  const std::vector<double> x0(st.x.begin(), st.x.begin() + n), y0(st.y.begin(), st.y.begin() + n);
  const double turn = 3.0 * g->skin_m() / 0.825e-3;
  const Drift spin = drift_of(*g, x0, y0, [&](double x, double y) {
    return std::pair{std::cos(turn) * x - std::sin(turn) * y - x,
                     std::sin(turn) * x + std::cos(turn) * y - y};
  });
  const Drift grow = drift_of(*g, x0, y0, [&](double x, double y) {
    return std::pair{turn * x, turn * y};
  });
  std::printf("rotation: bound %.3g of the global %.3g; expansion: %.3g of %.3g (skin %.3g m)\n",
              spin.bound, spin.global, grow.bound, grow.global, g->skin_m());
  for (const Drift& d : {spin, grow}) {
    EXPECT_LE(d.worst, d.bound * (1.0 + 1e-12));
    EXPECT_LT(d.bound, 0.3 * d.global);
  }
}

// With the default skin, the paper's charge (2,430 particles, to 0.3 us) is kept by the local
// bound in more steps than it is rebuilt (measured: 31 rebuilds, 54 steps kept; the global bound
// alone rebuilt it 61 times in the same 111 steps).
TEST(SphRows, LocalDriftBoundHalvesTheChargesRebuilds) {
  cases::Problem pb = cases::charge_in_vacuum(cases::ChargeSpec{}, SchemeParams{});
  auto g = cases::make_solver(pb);
  const cases::RunResult r = cases::run_to(*g, 0.3e-6);
  ASSERT_TRUE(r.error.empty()) << r.error;
  const SolverStats& st = g->stats();
  std::printf("charge: %lld steps, %lld rebuilds, %lld steps kept by the local bound\n",
              static_cast<long long>(r.steps), static_cast<long long>(st.rebuilds),
              static_cast<long long>(st.rows_kept_by_cells));
  EXPECT_GT(st.rows_kept_by_cells, st.rebuilds);
  EXPECT_LT(2 * st.rebuilds, r.steps);
}

// Uniform motion does not change any pair's separation: the rows built at the start serve
// throughout (with the bound from the origin, the gas below would move a skin's width in about
// two steps and be rebuilt some 25 times), across the periodic box's edges too.
TEST(SphRows, GasInUniformMotionKeepsItsRows) {
  cases::SedovSpec s;
  s.n_side = 30;
  s.energy_j = 0.0;
  s.p_background = 1.0;
  cases::Problem pb = cases::sedov(s, SchemeParams{});
  for (std::size_t i = 0; i < pb.store.count; ++i) {
    pb.store.vx[i] = 1.0;
    pb.store.vy[i] = 0.5;
  }
  const RowCheck c = check_rows("uniform motion", pb, 10.0, 50);
  EXPECT_EQ(c.rebuilds, 1);
}

// Measured at 2,900 particles to t = 0.1 (139 steps): 1 rebuild forced by h with the default
// horizon of 4 steps, 27 without it (of 31 and 41 rebuilds in all).
TEST(SphRows, ExpandingGasDoesNotOutgrowItsRows) {
  const SolverStats with = sedov_stats(4.0), without = sedov_stats(0.0);
  std::printf("rebuilds forced by h: %lld with the growth horizon, %lld without (of %lld, %lld)\n",
              static_cast<long long>(with.rebuilds_h), static_cast<long long>(without.rebuilds_h),
              static_cast<long long>(with.rebuilds), static_cast<long long>(without.rebuilds));
  EXPECT_LE(with.rebuilds_h, 2);
  EXPECT_GE(without.rebuilds_h, with.rebuilds_h + 5);
  EXPECT_LT(with.rebuilds, without.rebuilds);
}

}  // namespace rb::sph
