// Bit-identical gas states on 1 and 2 threads, through the library (tbb::global_control caps
// the worker count): every parallel loop writes per-item results, gathers run in a fixed order
// and reductions use fixed chunks.
#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <cstdio>

#include "modules/sph/cases.hpp"
#include "modules/sph/diagnostics.hpp"

namespace rb::sph {
namespace {

template <class Make>
std::uint64_t hash_after(int threads, Make&& make, int steps) {
  tbb::global_control gc(tbb::global_control::max_allowed_parallelism, threads);
  cases::Problem pb = make();
  auto g = cases::make_solver(pb);
  for (int k = 0; k < steps; ++k) g->step(g->critical_dt_s());
  return diag::state_hash(pb.store);
}

TEST(SphThreads, SodAndSedovBitIdenticalOnOneAndTwoThreads) {
  auto sod = [] {
    cases::TubeSpec t;
    t.n_along = 120;
    return cases::shock_tube(t, SchemeParams{});
  };
  auto sedov = [] {
    cases::SedovSpec s;
    s.n_side = 40;
    return cases::sedov(s, SchemeParams{});
  };
  EXPECT_EQ(hash_after(1, sod, 40), hash_after(2, sod, 40));
  EXPECT_EQ(hash_after(1, sedov, 40), hash_after(2, sedov, 40));
  EXPECT_EQ(hash_after(2, sedov, 40), hash_after(2, sedov, 40));
}

// The step's contact terms (gases meeting across vacuum): with the h cap of 4 h0 their grid of
// unlisted matter is laid in many of these steps and the terms set some of them.
TEST(SphThreads, ChargesMeetingAcrossVacuumBitIdenticalOnOneAndTwoThreads) {
  std::uint64_t hash[2] = {};
  for (const int threads : {1, 2}) {
    tbb::global_control gc(tbb::global_control::max_allowed_parallelism, threads);
    cases::ChargeSpec c;
    c.h_max_factor = 4.0;
    cases::Problem pb = cases::two_charges_in_vacuum(c, 8e-3, SchemeParams{});
    auto g = cases::make_solver(pb);
    for (int k = 0; k < 519; ++k) g->step(g->critical_dt_s());
    EXPECT_GT(g->stats().contact_grids, 0);
    EXPECT_GT(g->stats().contact_limited_steps, 0);
    hash[threads - 1] = diag::state_hash(pb.store);
  }
  EXPECT_EQ(hash[0], hash[1]);
}

// The blast waves in their 6-row periodic strip, Riemann scheme: the shocks expose particles,
// and the contact terms' grid, which wraps the strip's periodic axis, is laid in many steps. The
// same bits on 1 and 2 threads; and the grid, not the coarse bound, decides, so the terms
// rebuild the rows in only a few of the rebuilds (before the grid wrapped periodic axes: 487 of
// 634 at 400 per unit length; now 8 of 426).
TEST(SphThreads, BlastWavesInAPeriodicStripBitIdenticalOnOneAndTwoThreads) {
  std::uint64_t hash[2] = {};
  for (const int threads : {1, 2}) {
    tbb::global_control gc(tbb::global_control::max_allowed_parallelism, threads);
    SchemeParams p;
    p.dissipation = Dissipation::riemann;
    cases::BlastWavesSpec b;
    b.n_along = 200;
    cases::Problem pb = cases::blast_waves(b, p);
    auto g = cases::make_solver(pb);
    ASSERT_TRUE(cases::run_to(*g, b.t_end_s).error.empty());
    const SolverStats& st = g->stats();
    std::printf(
        "%d thread(s): %lld steps, %lld rebuilds, %lld of them for the contact terms, "
        "their grid laid in %lld steps\n",
        threads, static_cast<long long>(st.steps), static_cast<long long>(st.rebuilds),
        static_cast<long long>(st.contact_rebuilds), static_cast<long long>(st.contact_grids));
    EXPECT_GT(st.contact_grids, 0);
    EXPECT_LT(st.contact_rebuilds * 20, st.rebuilds);
    hash[threads - 1] = diag::state_hash(pb.store);
  }
  EXPECT_EQ(hash[0], hash[1]);
}

}  // namespace
}  // namespace rb::sph
