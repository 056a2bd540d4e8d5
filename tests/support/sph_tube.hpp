#pragma once
// Runs a shock tube (cases::shock_tube) to a time and measures it against Toro's exact solver
// over a window about the diaphragm; shared by the tube tests of both shock capturings.
#include <string>

#include "modules/sph/cases.hpp"
#include "modules/sph/diagnostics.hpp"

namespace rb::sph::test {

struct TubeRun {
  diag::TubeErrors err;
  Totals t0, t1;
  std::string health;  ///< empty if the run stayed healthy
  std::size_t particles = 0;
  GasStore final_state;  ///< the gas at t_end (real particles)
};

inline TubeRun run_tube(const cases::TubeSpec& spec, double t_end, double window = 0.4,
                        const SchemeParams& p = SchemeParams{}) {
  cases::Problem pb = cases::shock_tube(spec, p);
  auto g = cases::make_solver(pb);
  TubeRun r;
  r.t0 = g->totals();
  r.health = cases::run_to(*g, t_end).error;
  r.t1 = g->totals();
  const exact::RiemannSolution ex(spec.left, spec.right, spec.gamma);
  r.err = diag::tube_errors(pb.store, ex, g->time_s(), spec.x0, spec.x0 - window, spec.x0 + window);
  r.particles = pb.store.count;
  r.final_state = pb.store;
  return r;
}

}  // namespace rb::sph::test
