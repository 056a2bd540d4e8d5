// Random trials of the gas on hard set-ups (bench_sph --trials [--kind tubes|boxes] [--count N]
// [--first K] [--seed S] [--t-end-factor F] [--courant C] [--check-threads]): each trial draws
// its set-up from a seeded generator, runs it and reports its largest relative energy change at
// ten legs' ends and its health; the run exits with status 1 if any trial fails (an unhealthy
// state, a step so short that a leg does not reach its end in 400,000 steps, or |dE/E| above
// 1e-2; with --check-threads also a final state whose bits differ from the same trial run on
// one thread). Trial k of seed S is always the same set-up, on any machine and thread count.
//   tubes: shock tubes (cases::shock_tube, 120 along the tube) with densities drawn over 1e-3..1e3
//          (ratio at most 300), pressures over 1e-4..1e4, velocities up to 5 sound speeds either
//          way, gamma 1.4, 5/3 or 3, a sharp or a smoothed pressure step, either shock
//          capturing, to F / (fastest wave) (F = 0.25: before the waves reach the walls; 2: after
//          several reflections).
//   boxes: one or two of the paper's charges (1,000-3,000 particles each, rings or glass; two
//          with their edges 1-9 mm apart), thrown at up to 3 km/s (two: at each other), in
//          vacuum, a box of walls or a periodic box, either shock capturing, cubic spline or
//          Wendland C2, to F x 12 us (3 us at the default F = 0.25).
#include <tbb/global_control.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <random>
#include <string>

#include "modules/sph/cases.hpp"
#include "modules/sph/diagnostics.hpp"

namespace {

using namespace rb::sph;

double g_courant = 0.0;        // --courant: the scheme's Courant number, if given
bool g_check_threads = false;  // --check-threads: rerun each trial on one thread, compare bits

SchemeParams trial_scheme() {
  SchemeParams p;
  if (g_courant > 0.0) p.courant = g_courant;
  return p;
}

struct Trial {
  std::string what, health;
  std::size_t particles = 0;
  long long steps = 0;
  double worst = 0.0;  ///< largest |E / E0 - 1| at the legs' ends
};

// Runs the problem in ten legs to t_end; the largest |dE/E| at the legs' ends into `worst`.
// Returns the health: empty, the solver's message, or that a leg stalled.
std::string legs(cases::Problem& pb, double t_end, double& worst, long long& steps) {
  auto g = cases::make_solver(pb);
  const double e0 = g->totals().energy_j();
  std::string health;
  for (int leg = 1; leg <= 10 && health.empty(); ++leg) {
    const double t_leg = t_end * leg / 10;
    health = cases::run_to(*g, t_leg, 400000).error;
    worst = std::max(worst, std::abs(g->totals().energy_j() / e0 - 1.0));
    if (health.empty() && g->time_s() < t_leg) {
      char msg[160];
      std::snprintf(msg, sizeof msg,
                    "stalled: 400,000 steps left the leg at %.4g of %.4g s (step %.3g s)",
                    g->time_s(), t_leg, g->critical_dt_s());
      health = msg;
    }
  }
  steps = g->stats().steps;
  return health;
}

Trial run_legs(cases::Problem& pb, double t_end, std::string what) {
  Trial t;
  t.what = std::move(what);
  t.particles = pb.store.count;
  try {
    cases::Problem one_thread;
    if (g_check_threads) one_thread = pb;
    t.health = legs(pb, t_end, t.worst, t.steps);
    if (g_check_threads && t.health.empty()) {
      tbb::global_control one(tbb::global_control::max_allowed_parallelism, 1);
      double worst1 = 0.0;
      long long steps1 = 0;
      const std::string health1 = legs(one_thread, t_end, worst1, steps1);
      if (!health1.empty())
        t.health = "on one thread: " + health1;
      else if (rb::sph::diag::state_hash(one_thread.store) != rb::sph::diag::state_hash(pb.store))
        t.health = "the final state's bits differ between one thread and the default";
    }
  } catch (const std::exception& e) {
    t.health = e.what();
  }
  return t;
}

Trial tube_trial(std::mt19937_64& rng, double t_factor) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  auto log_uniform = [&](double lo, double hi) {
    return std::exp(std::log(lo) + u(rng) * (std::log(hi) - std::log(lo)));
  };
  cases::TubeSpec t;
  t.gamma = u(rng) < 0.5 ? 1.4 : (u(rng) < 0.5 ? 5.0 / 3.0 : 3.0);
  const double rl = log_uniform(1e-3, 1e3);
  double rr = log_uniform(1e-3, 1e3);
  const double pl = log_uniform(1e-4, 1e4), pr = log_uniform(1e-4, 1e4);
  rr = std::clamp(rr, rl / 300.0, rl * 300.0);  // keeps the lattice of the thin side in reach
  const double cl = std::sqrt(t.gamma * pl / rl), cr = std::sqrt(t.gamma * pr / rr);
  const double ul = (u(rng) - 0.5) * 10.0 * cl, ur = (u(rng) - 0.5) * 10.0 * cr;
  t.left = {rl, ul, pl};
  t.right = {rr, ur, pr};
  t.n_along = 120;
  t.pressure_step_spacings = u(rng) < 0.5 ? 0.0 : 1.0;
  SchemeParams p = trial_scheme();
  const bool riemann = u(rng) < 0.5;
  if (riemann) p.dissipation = Dissipation::riemann;
  const double t_end = t_factor / std::max(std::abs(ul) + cl, std::abs(ur) + cr);
  char what[256];
  std::snprintf(what, sizeof what, "gamma %.3g %s, (rho, v, p) %.3g %.3g %.3g | %.3g %.3g %.3g",
                t.gamma, riemann ? "riemann" : "viscosity", rl, ul, pl, rr, ur, pr);
  cases::Problem pb = cases::shock_tube(t, p);
  return run_legs(pb, t_end, what);
}

Trial box_trial(std::mt19937_64& rng, double t_factor) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  SchemeParams p = trial_scheme();
  const bool riemann = u(rng) < 0.5;
  if (riemann) p.dissipation = Dissipation::riemann;
  const bool wendland = u(rng) < 0.3;
  if (wendland) {
    p.kernel = KernelKind::wendland_c2;
    p.eta = 1.5;
  }
  cases::ChargeSpec c;
  c.n = 1000 + static_cast<int>(u(rng) * 2000);
  c.layout = u(rng) < 0.5 ? cases::Layout::hex : cases::Layout::glass;
  const bool two = u(rng) < 0.4;
  const double gap = two ? 1e-3 + u(rng) * 8e-3 : 0.0;
  cases::Problem pb = two ? cases::two_charges_in_vacuum(c, gap, p) : cases::charge_in_vacuum(c, p);
  const double vx = (u(rng) - 0.5) * 6000.0, vy = (u(rng) - 0.5) * 6000.0;
  const double shift = (u(rng) - 0.5) * 1e-3;
  for (std::size_t i = 0; i < pb.store.count; ++i) {
    pb.store.vx[i] += !two || i < static_cast<std::size_t>(c.n) ? vx : -vx;
    pb.store.vy[i] += vy;
    pb.store.x[i] += shift;
  }
  const int kind = static_cast<int>(u(rng) * 3);  // open, walls, periodic
  const double half = (two ? 7e-3 : 2.2e-3) + u(rng) * 6e-3;
  if (kind > 0) {
    const BoundaryKind b = kind == 1 ? BoundaryKind::walls : BoundaryKind::periodic;
    pb.bounds.x = {b, -half, half};
    pb.bounds.y = {b, -half, half};
  }
  const char* kinds[] = {"vacuum", "walls", "periodic"};
  char what[256];
  std::snprintf(what, sizeof what,
                "%s %s %s, %s%d particles, gap %.3f mm, v (%.0f, %.0f) m/s, shift %+.3f mm, "
                "%s %.2f mm",
                riemann ? "riemann" : "viscosity", wendland ? "wendland_c2" : "cubic_spline",
                c.layout == cases::Layout::hex ? "rings" : "glass", two ? "2 x " : "", c.n,
                1e3 * gap, vx, vy, 1e3 * shift, kinds[kind], kind ? 2e3 * half : 0.0);
  return run_legs(pb, 12e-6 * t_factor, what);
}

}  // namespace

int sph_trials_main(int argc, char** argv) {
  std::string kind = "boxes";
  int count = 100, first = 0;
  unsigned long long seed = 1;
  double t_factor = 0.25;
  for (int k = 1; k < argc; ++k) {
    auto is = [&](const char* flag, bool takes_value) {
      if (std::strcmp(argv[k], flag) != 0) return false;
      if (takes_value && k + 1 >= argc) {
        std::fprintf(stderr, "bench_sph: %s needs a value\n", flag);
        std::exit(2);
      }
      return true;
    };
    if (is("--trials", false)) continue;
    if (is("--kind", true))
      kind = argv[++k];
    else if (is("--count", true))
      count = std::atoi(argv[++k]);
    else if (is("--first", true))
      first = std::atoi(argv[++k]);
    else if (is("--courant", true)) {
      g_courant = std::atof(argv[++k]);
      if (!(g_courant > 0.0)) g_courant = -1.0;  // refused below, not taken as "not given"
    } else if (is("--seed", true))
      seed = std::strtoull(argv[++k], nullptr, 10);
    else if (is("--t-end-factor", true))
      t_factor = std::atof(argv[++k]);
    else if (is("--check-threads", false))
      g_check_threads = true;
    else {
      std::fprintf(stderr,
                   "bench_sph --trials: unknown argument %s (takes --kind tubes|boxes, --count N, "
                   "--first K, --seed S, --t-end-factor F, --courant C, --check-threads)\n",
                   argv[k]);
      return 2;
    }
  }
  if (count < 1 || first < 0 || !(t_factor > 0.0) || g_courant < 0.0 || g_courant > 1.0) {
    std::fprintf(stderr,
                 "bench_sph --trials: --count must be at least 1, --first at least 0, "
                 "--t-end-factor above 0 and --courant in (0, 1]\n");
    return 2;
  }
  if (kind != "tubes" && kind != "boxes") {
    std::fprintf(stderr, "bench_sph: --kind must be tubes or boxes, got %s\n", kind.c_str());
    return 2;
  }
  int failed = 0;
  double worst = 0.0;
  for (int k = first; k < first + count; ++k) {
    std::mt19937_64 rng(seed * 1000003ull + static_cast<unsigned long long>(k));
    const Trial t = kind == "tubes" ? tube_trial(rng, t_factor) : box_trial(rng, t_factor);
    const bool fail = !t.health.empty() || !(t.worst < 1e-2);
    failed += fail;
    worst = std::max(worst, t.worst);
    std::printf("%s %3d  %-90s  %7zu particles %6lld steps  max|dE/E| %.2e %s\n",
                fail ? "FAIL" : "ok  ", k, t.what.c_str(), t.particles, t.steps, t.worst,
                t.health.c_str());
    std::fflush(stdout);
  }
  std::printf("%s, seed %llu: %d of %d trials failed; largest |dE/E| %.2e\n", kind.c_str(), seed,
              failed, count, worst);
  return failed ? 1 : 0;
}
