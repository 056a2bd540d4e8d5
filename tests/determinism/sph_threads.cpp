// Bit-identical gas states on 1 and 2 threads, through the library (tbb::global_control caps
// the worker count): every parallel loop writes per-item results, gathers run in a fixed order
// and reductions use fixed chunks.
#include <gtest/gtest.h>
#include <tbb/global_control.h>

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

}  // namespace
}  // namespace rb::sph
