// Whole-case speed against error for the gas module
// (bench_sph --table [--quick] [--only sod|sedov|noh|gresho|square|kh|charge|blasts]
//  [--repeat N] [--profiles FILE]
//  [--csv FILE]
//  [--dissipation viscosity|riemann] [--kernel cubic_spline|wendland_c2] [--conductivity A]
//  [--switch on|off]):
// Sod in a 2D strip (720 and 1440 particles along the tube and coarser), the cylindrical Sedov
// blast (gamma = 1.4, E = 1, rho0 = 1, t = 0.1) at up to 10,000 particles, each on 1 and 2
// threads, and gamma = 3 at the same three spacings on 2 threads; with --only noh instead, Noh's
// cylindrical implosion at 2,500, 10,000 and 40,000 particles, and with --only gresho the
// Gresho-Chan vortex at 32, 64 and 128 particles per unit length, and with --only square the
// pressure-equilibrium square at the same resolutions, and with --only kh the Kelvin-Helmholtz
// shear layers at 64, 128 and 256, and with --only charge the paper's PETN charge expanding
// into vacuum at 2,430 (the paper's), 9,720 and 38,880 particles, and with --only blasts
// Woodward and Colella's interacting blast waves at 200 to 1,600 particles per unit length along
// the tube, on 1 and 2 threads. The two
// thread counts must give the same state hash (printed); the time per particle-step is the stepping
// wall time over (gas particles x steps), and beside it the process CPU time (all threads) over the
// same, which a loaded machine inflates less. With
// --repeat N each row is run N times and the fastest run is reported; every rerun must give the
// same state hash (else the table exits with status 1).
#include <tbb/global_control.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <memory>
#include <numbers>
#include <optional>
#include <string>
#include <vector>

#include "common_cpu_probe.hpp"
#include "modules/sph/cases.hpp"
#include "modules/sph/diagnostics.hpp"
#include "modules/sph/exact/riemann.hpp"
#include "modules/sph/exact/sedov.hpp"

namespace {

using namespace rb::sph;

struct Row {
  std::string name;
  int resolution = 0;
  std::size_t particles = 0;
  int threads = 0;
  std::int64_t steps = 0;
  double wall_s = 0, ns_per_particle_step = 0, cpu_ns_per_particle_step = 0, l1 = 0,
         l1_particle = 0, extra1 = 0, extra2 = 0, extra3 = 0, neighbours = 0;
  // Sedov only: the viscous share of d^2/dt^2 sum m r^2 and the shell's angular spread.
  double viscous_share = 0, shell_spread = 0;
  std::uint64_t hash = 0;
  // Wall time per particle-step in the neighbour rebuilds, the density/h solve and the force
  // pass (the rest: integration, step size, images, health checks), and the rebuild count.
  double ns_rebuild = 0, ns_density = 0, ns_force = 0;
  std::int64_t rebuilds = 0;
};

// The row's cost fields from a finished run (steps, wall and CPU time per particle-step and
// their breakdown), its neighbours and its state hash.
void fill_cost(const GasDynamics& g, const cases::Problem& pb, const cases::RunResult& rr,
               double cpu, Row& r) {
  const SolverStats& st = g.stats();
  const double ps = static_cast<double>(rr.steps) * static_cast<double>(pb.store.count);
  r.particles = pb.store.count;
  r.steps = rr.steps;
  r.wall_s = rr.wall_s;
  r.ns_per_particle_step = 1e9 * rr.wall_s / ps;
  r.cpu_ns_per_particle_step = 1e9 * cpu / ps;
  r.ns_rebuild = 1e9 * (st.time_rebuild_s + st.time_drift_test_s) / ps;
  r.ns_density = 1e9 * st.time_density_s / ps;
  r.ns_force = 1e9 * st.time_force_s / ps;
  r.rebuilds = st.rebuilds;
  r.neighbours = st.mean_neighbours;
  r.hash = diag::state_hash(pb.store);
}

// Runs the problem to t_end (on the threads the caller allows) and fills the row's cost fields.
std::unique_ptr<GasDynamics> run_timed(cases::Problem& pb, double t_end, Row& r,
                                       Totals* at_start = nullptr) {
  auto g = cases::make_solver(pb);
  if (at_start) *at_start = g->totals();
  const std::clock_t c0 = std::clock();
  const cases::RunResult rr = cases::run_to(*g, t_end);
  fill_cost(*g, pb, rr, static_cast<double>(std::clock() - c0) / CLOCKS_PER_SEC, r);
  return g;
}

// The shock capturing, the kernel, the conductivity, the pressure gradient and the h factor of
// every row (--dissipation, --kernel, --conductivity, --gradient, --eta; the default scheme's
// unless given). Wendland C2 takes the case files' h factor for it, 1.5 (about 29 neighbours
// against the cubic spline's 18), unless --eta gives another.
Dissipation g_dissipation = Dissipation::viscosity;
KernelKind g_kernel = KernelKind::cubic_spline;
std::optional<double> g_conductivity;
std::optional<double> g_eta;
GradientKind g_gradient = GradientKind::iad;
bool g_switch = true;

SchemeParams scheme() {
  SchemeParams p;
  p.dissipation = g_dissipation;
  p.kernel = g_kernel;
  if (g_kernel == KernelKind::wendland_c2) p.eta = 1.5;
  if (g_eta) p.eta = *g_eta;
  if (g_conductivity) p.alpha_u = *g_conductivity;
  p.gradient = g_gradient;
  p.viscosity_switch = g_switch;
  return p;
}

Row run_sod(int n_along, int threads) {
  tbb::global_control gc(tbb::global_control::max_allowed_parallelism, threads);
  const SchemeParams p = scheme();
  cases::TubeSpec t;
  t.n_along = n_along;
  cases::Problem pb = cases::shock_tube(t, p);
  Row r{.name = "sod", .resolution = n_along, .threads = threads};
  const auto g = run_timed(pb, 0.2, r);
  const exact::RiemannSolution ex(t.left, t.right, t.gamma);
  const diag::TubeErrors e = diag::tube_errors(pb.store, ex, g->time_s(), 0.0, -0.4, 0.4);
  r.l1 = e.l1_rho;
  r.l1_particle = e.l1_rho_particle;
  r.extra1 = e.overshoot_rho;
  r.extra2 = e.overshoot_u;
  r.extra3 = e.particle_excess_u;
  return r;
}

Row run_sedov(int n_side, int threads, double gamma) {
  tbb::global_control gc(tbb::global_control::max_allowed_parallelism, threads);
  const SchemeParams p = scheme();
  cases::SedovSpec s;
  // gamma = 3 has the larger blast (R(0.1) = 0.513): a box of half-width 0.7 at the same spacing
  // keeps it clear of its periodic images.
  s.half_width_m = gamma < 2.0 ? 0.5 : 0.7;
  s.n_side = static_cast<int>(std::lround(n_side * 2.0 * s.half_width_m));
  s.gamma = gamma;
  cases::Problem pb = cases::sedov(s, p);
  Row r{.name = gamma == 1.4 ? "sedov" : "sedov_g3", .resolution = n_side, .threads = threads};
  const auto g = run_timed(pb, 0.1, r);
  const exact::SedovSolution ex(gamma, 2);
  const double bin = 2.0 * s.half_width_m / s.n_side;
  const diag::SedovErrors e =
      diag::sedov_errors(pb.store, ex, g->time_s(), s.energy_j, s.rho0, bin, pb.initial_r2_m2);
  r.l1 = e.l1_rho;
  r.l1_particle = e.l1_rho_radial;
  r.extra1 = e.peak_rho;
  r.extra2 = e.r_moment / e.r_exact - 1.0;
  r.extra3 = e.r_shock / e.r_exact - 1.0;
  r.viscous_share = e.viscous_virial_share;
  r.shell_spread = e.shell_radius_spread;
  return r;
}

// The Gresho-Chan vortex to t = 1 (0.8 of a turn at its peak, r = 0.2, where the period is
// 0.4 pi): steady, so every change is the scheme's error.
Row run_gresho(int n_side, int threads) {
  tbb::global_control gc(tbb::global_control::max_allowed_parallelism, threads);
  const SchemeParams p = scheme();
  cases::GreshoSpec s;
  s.n_side = n_side;
  cases::Problem pb = cases::gresho(s, p);
  Row r{.name = "gresho", .resolution = n_side, .threads = threads};
  const double l0 = diag::vortex_errors(pb.store, 1.0 / n_side).angular_momentum;
  run_timed(pb, 1.0, r);
  const diag::VortexErrors e = diag::vortex_errors(pb.store, 1.0 / n_side);
  r.l1 = e.l1_v_phi;
  r.l1_particle = e.v_r_rms;
  r.extra1 = e.peak_v_phi;
  r.extra2 = e.alpha_mean;
  r.extra3 = e.angular_momentum / l0 - 1.0;
  return r;
}

// The pressure-equilibrium square at rest to t = 2 (four sound crossings of the box): steady,
// so every change is the scheme's error.
Row run_square(int n_side, int threads) {
  tbb::global_control gc(tbb::global_control::max_allowed_parallelism, threads);
  const SchemeParams p = scheme();
  cases::SquareSpec s;
  s.n_side = n_side;
  cases::Problem pb = cases::pressure_square(s, p);
  Row r{.name = "square", .resolution = n_side, .threads = threads};
  const auto g = run_timed(pb, 2.0, r);
  const diag::SquareErrors e =
      diag::square_errors(pb.store, cases::square_exact(s), g->time_s(), pb.dense_count);
  r.l1 = e.l1_rho;
  r.l1_particle = e.l1_p;
  r.extra1 = e.max_p;
  r.extra2 = e.squareness;
  r.extra3 = e.v_noise_mach;
  return r;
}

// Kelvin-Helmholtz shear layers seeded with their linear eigenmode, to t = 0.6: the growth rate
// fitted over t = 0.1-0.6 against linear theory (cases::run_shear_growth, as the tests).
Row run_shear(int n_side, int threads) {
  tbb::global_control gc(tbb::global_control::max_allowed_parallelism, threads);
  const SchemeParams p = scheme();
  cases::ShearSpec s;
  s.n_side = n_side;
  cases::Problem pb = cases::kelvin_helmholtz(s, p);
  Row r{.name = "kh", .resolution = n_side, .threads = threads};
  auto g = cases::make_solver(pb);
  const std::clock_t c0 = std::clock();
  const cases::ShearGrowth sg = cases::run_shear_growth(*g, pb, s);
  fill_cost(*g, pb, sg.run, static_cast<double>(std::clock() - c0) / CLOCKS_PER_SEC, r);
  r.l1 = sg.rate_per_s / sg.linear_per_s;
  r.l1_particle = sg.rate_per_s;
  r.extra1 = sg.linear_per_s;
  r.extra2 = sg.lower_end / sg.upper_end - 1.0;
  r.extra3 = 0.5 * (sg.lower_end + sg.upper_end);
  return r;
}

// Noh's cylindrical implosion (n particles on rings in a disc of radius 1) to t = 0.6.
Row run_noh(int n, int threads) {
  tbb::global_control gc(tbb::global_control::max_allowed_parallelism, threads);
  const SchemeParams p = scheme();
  cases::NohSpec s;
  s.n = n;
  cases::Problem pb = cases::noh(s, p);
  Row r{.name = "noh", .resolution = n, .threads = threads};
  const auto g = run_timed(pb, 0.6, r);
  const diag::NohErrors e =
      diag::noh_errors(pb.store, exact::NohSolution{s.gamma, s.rho0, s.v0}, g->time_s());
  r.l1 = e.l1_rho;
  r.l1_particle = e.core_rho;
  r.extra1 = e.plateau_rho;
  r.extra2 = e.r_shock / e.r_exact - 1.0;
  r.extra3 = e.min_u;
  return r;
}

// The paper's PETN charge (n particles on rings in a 1.65 mm disc, gamma = 3) expanding into
// vacuum until the exact front has moved 1.5 radii (as SphBlast.PetnChargeExpandsIntoVacuum).
Row run_charge(int n, int threads) {
  tbb::global_control gc(tbb::global_control::max_allowed_parallelism, threads);
  const SchemeParams p = scheme();
  cases::ChargeSpec s;
  s.n = n;
  cases::Problem pb = cases::charge_in_vacuum(s, p);
  Row r{.name = "charge", .resolution = n, .threads = threads};
  const double c0 = std::sqrt(s.gamma * (s.gamma - 1.0) * s.u_j_per_kg);
  const double t_end = 1.5 * s.radius_m / (2.0 * c0 / (s.gamma - 1.0));
  // The charge's u is set directly (not from the SPH density), so its energy is known before
  // the solver starts.
  double e0 = 0.0;
  for (std::size_t i = 0; i < pb.store.count; ++i) e0 += pb.store.m[i] * pb.store.u[i];
  const auto g = run_timed(pb, t_end, r);
  const Totals t1 = g->totals();
  const diag::ChargeFront f = diag::charge_front(pb.store, s.radius_m, c0, s.gamma, g->time_s());
  r.l1 = t1.energy_j() / e0 - 1.0;
  r.l1_particle = f.travel_ratio;
  r.extra1 = f.v_edge / c0;
  r.extra2 = std::hypot(t1.momentum_x, t1.momentum_y);
  r.extra3 = f.min_u / s.u_j_per_kg;
  return r;
}

// Woodward and Colella's interacting blast waves (cases::blast_waves) at n_along particles per
// unit length to t = 0.038, against the Godunov reference `ref` at that time.
// --profiles FILE: the particles' density along the tube at the end of each blast-waves row on 2
// threads, and the reference's, for tools/plot_blast_waves.py.
std::string g_profiles;

Row run_blasts(int n_along, int threads, const exact::Euler1d& ref) {
  tbb::global_control gc(tbb::global_control::max_allowed_parallelism, threads);
  cases::BlastWavesSpec b;
  b.n_along = n_along;
  cases::Problem pb = cases::blast_waves(b, scheme());
  Row r{.name = "blasts", .resolution = n_along, .threads = threads};
  Totals t0;  // after the first density pass, which sets u from the bands' pressures
  const auto g = run_timed(pb, b.t_end_s, r, &t0);
  const auto [e, peak] = cases::blast_waves_errors(pb.store, b, ref);
  r.l1 = e.l1_rho;
  r.l1_particle = e.l1_u;
  r.extra1 = e.peak_rho / peak.rho;
  r.extra2 = e.min_rho;
  r.extra3 = g->totals().energy_j() / t0.energy_j() - 1.0;
  if (!g_profiles.empty() && threads == 2)
    if (FILE* f = std::fopen(g_profiles.c_str(), "a")) {
      for (std::size_t i = 0; i < pb.store.count; ++i)
        std::fprintf(f, "sph,%d,%.9g,%.9g\n", n_along, pb.store.x[i], pb.store.rho[i]);
      std::fclose(f);
    }
  return r;
}

// A two-way option's value: false for `first`, true for `second`; anything else is reported
// (naming the choices) and gives no value.
std::optional<bool> pick(const char* option, const char* value, const char* first,
                         const char* second) {
  if (std::strcmp(value, first) == 0) return false;
  if (std::strcmp(value, second) == 0) return true;
  std::fprintf(stderr, "bench_sph: %s must be %s or %s, got %s\n", option, first, second, value);
  return std::nullopt;
}

// A number option's value within [lo, hi]; anything else is reported (naming the range) and
// gives no value.
std::optional<double> number(const char* option, const char* value, double lo, double hi) {
  char* end = nullptr;
  const double v = std::strtod(value, &end);
  if (end != value && *end == '\0' && v >= lo && v <= hi) return v;
  if (hi == HUGE_VAL)
    std::fprintf(stderr, "bench_sph: %s must be a number >= %g, got %s\n", option, lo, value);
  else
    std::fprintf(stderr, "bench_sph: %s must be a number in [%g, %g], got %s\n", option, lo, hi,
                 value);
  return std::nullopt;
}

}  // namespace

int sph_table_main(int argc, char** argv) {
  bool quick = false;
  int repeat = 1;  // runs per row: the fastest is reported, and all must give the same state
  std::string csv = "sph_table.csv", only;
  for (int k = 1; k < argc; ++k) {
    if (std::strcmp(argv[k], "--quick") == 0) quick = true;
    if (std::strcmp(argv[k], "--only") == 0 && k + 1 < argc) only = argv[++k];
    if (std::strcmp(argv[k], "--csv") == 0 && k + 1 < argc) csv = argv[++k];
    if (std::strcmp(argv[k], "--repeat") == 0 && k + 1 < argc) repeat = std::atoi(argv[++k]);
    if (std::strcmp(argv[k], "--profiles") == 0 && k + 1 < argc) g_profiles = argv[++k];
    if (std::strcmp(argv[k], "--dissipation") == 0 && k + 1 < argc) {
      const auto riemann = pick("--dissipation", argv[++k], "viscosity", "riemann");
      if (!riemann) return 2;
      g_dissipation = *riemann ? Dissipation::riemann : Dissipation::viscosity;
    }
    if (std::strcmp(argv[k], "--conductivity") == 0 && k + 1 < argc) {
      g_conductivity = number("--conductivity", argv[++k], 0.0, HUGE_VAL);
      if (!g_conductivity) return 2;
    }
    if (std::strcmp(argv[k], "--eta") == 0 && k + 1 < argc) {
      // h = eta (m / rho)^(1/2)
      g_eta = number("--eta", argv[++k], 0.8, 3.0);
      if (!g_eta) return 2;
    }
    if (std::strcmp(argv[k], "--gradient") == 0 && k + 1 < argc) {
      const auto kernel = pick("--gradient", argv[++k], "iad", "kernel");
      if (!kernel) return 2;
      g_gradient = *kernel ? GradientKind::kernel : GradientKind::iad;
    }
    if (std::strcmp(argv[k], "--switch") == 0 && k + 1 < argc) {
      const auto on = pick("--switch", argv[++k], "off", "on");
      if (!on) return 2;
      g_switch = *on;
    }
    if (std::strcmp(argv[k], "--kernel") == 0 && k + 1 < argc) {
      const auto wendland = pick("--kernel", argv[++k], "cubic_spline", "wendland_c2");
      if (!wendland) return 2;
      g_kernel = *wendland ? KernelKind::wendland_c2 : KernelKind::cubic_spline;
    }
  }
  std::printf(
      "dissipation: %s, kernel: %s (h = %g (m/rho)^(1/2)), conductivity: %g, viscosity switch: "
      "%s, pressure gradient: %s\n",
      g_dissipation == Dissipation::riemann ? "riemann" : "viscosity",
      g_kernel == KernelKind::wendland_c2 ? "wendland_c2" : "cubic_spline", scheme().eta,
      scheme().alpha_u, g_switch ? "on" : "off",
      g_gradient == GradientKind::kernel ? "kernel" : "iad");
  // The machine's state before and after the rows (see common_cpu_probe.hpp).
  std::printf("cpu probe before (dependent additions per ns): %s\n",
              rb::bench::cpu_probe().c_str());
  std::vector<Row> rows;
  const std::vector<int> sod_n =
      quick ? std::vector<int>{180, 360} : std::vector<int>{180, 360, 720, 1440};
  const std::vector<int> sedov_n = quick ? std::vector<int>{50} : std::vector<int>{50, 71, 93};
  std::printf("%-9s %6s %9s %3s %6s %9s %10s %10s %9s %9s %9s %9s %9s %5s %7s %7s %7s %5s %s\n",
              "case", "res", "particles", "thr", "steps", "wall_s", "ns/p-step", "cpu-ns/p-s",
              "L1rho", "L1alt", "x1", "x2", "x3", "nbrs", "ns:nbr", "ns:rho", "ns:frc", "rebld",
              "hash");
  bool reruns_differ = false;
  // The fastest of `repeat` runs of a row (this machine's speed drifts between runs); every
  // rerun must reproduce the first run's state hash.
  auto best_of = [&](auto&& run) {
    Row best = run();
    for (int k = 1; k < repeat; ++k) {
      const Row r = run();
      if (r.hash != best.hash) {
        std::fprintf(
            stderr, "bench_sph: %s %d on %d threads: rerun %d gave state %016llx, not %016llx\n",
            r.name.c_str(), r.resolution, r.threads, k, static_cast<unsigned long long>(r.hash),
            static_cast<unsigned long long>(best.hash));
        reruns_differ = true;
      }
      if (r.wall_s < best.wall_s) best = r;
    }
    return best;
  };
  auto emit = [&](const Row& r) {
    rows.push_back(r);
    std::printf(
        "%-9s %6d %9zu %3d %6lld %9.3f %10.1f %10.1f %9.5f %9.5f %9.4f %9.4f %9.4f "
        "%5.1f %7.1f %7.1f %7.1f %5lld %016llx\n",
        r.name.c_str(), r.resolution, r.particles, r.threads, static_cast<long long>(r.steps),
        r.wall_s, r.ns_per_particle_step, r.cpu_ns_per_particle_step, r.l1, r.l1_particle, r.extra1,
        r.extra2, r.extra3, r.neighbours, r.ns_rebuild, r.ns_density, r.ns_force,
        static_cast<long long>(r.rebuilds), static_cast<unsigned long long>(r.hash));
    if (r.name.rfind("sedov", 0) == 0)
      std::printf("          viscous share of d2I/dt2 %.4f, shell radius spread %.4f R\n",
                  r.viscous_share, r.shell_spread);
    std::fflush(stdout);
  };
  if (only.empty() || only == "sod")
    for (int n : sod_n)
      for (int t : {1, 2}) emit(best_of([&] { return run_sod(n, t); }));
  if (only.empty() || only == "sedov")
    for (int n : sedov_n)
      for (int t : {1, 2}) emit(best_of([&] { return run_sedov(n, t, 1.4); }));
  if (!quick && (only.empty() || only == "sedov"))
    for (int n : sedov_n) emit(best_of([&] { return run_sedov(n, 2, 3.0); }));
  // The implosion, the vortex and the square only when asked for (--only noh, gresho,
  // square): the full table's rows stay those of the tube and the blast.
  if (only == "noh")
    for (int n : quick ? std::vector<int>{2500} : std::vector<int>{2500, 10000, 40000})
      for (int t : {1, 2}) emit(best_of([&] { return run_noh(n, t); }));
  if (only == "gresho")
    for (int n : quick ? std::vector<int>{32} : std::vector<int>{32, 64, 128})
      for (int t : {1, 2}) emit(best_of([&] { return run_gresho(n, t); }));
  if (only == "kh")
    for (int n : quick ? std::vector<int>{64} : std::vector<int>{64, 128, 256})
      for (int t : {1, 2}) emit(best_of([&] { return run_shear(n, t); }));
  if (only == "square")
    for (int n : quick ? std::vector<int>{32} : std::vector<int>{32, 64, 128})
      for (int t : {1, 2}) emit(best_of([&] { return run_square(n, t); }));
  if (only == "blasts") {
    // The reference once for every row: 8,000 cells (its own L1 error, against itself on
    // 16,000, about 0.005).
    const cases::BlastWavesSpec b;
    exact::Euler1d ref = cases::blast_waves_reference(b, quick ? 2000 : 8000);
    ref.advance_to(b.t_end_s);
    if (!g_profiles.empty())
      if (FILE* f = std::fopen(g_profiles.c_str(), "w")) {
        std::fprintf(f, "kind,resolution,x_m,density_kg_per_m3\n");
        for (int i = 0; i < ref.cells(); ++i)
          std::fprintf(f, "reference,%d,%.9g,%.9g\n", ref.cells(), ref.centre_m(i),
                       ref.state(i).rho);
        std::fclose(f);
      }
    for (int n : quick ? std::vector<int>{200} : std::vector<int>{200, 400, 800, 1600})
      for (int t : {1, 2}) emit(best_of([&] { return run_blasts(n, t, ref); }));
  }
  if (only == "charge")
    for (int n : quick ? std::vector<int>{2430} : std::vector<int>{2430, 9720, 38880})
      for (int t : {1, 2}) emit(best_of([&] { return run_charge(n, t); }));
  std::printf(
      "columns: sod: L1alt = particle-mean L1, x1 = density overshoot, x2 = velocity "
      "overshoot (relative to the post-shock state, cross-section means), x3 = largest "
      "single-particle velocity excess (lattice noise); sedov (res = particles per unit length; "
      "gamma = 3 in a box of half-width 0.7): "
      "L1alt = radial-profile L1, x1 = peak density of the binned profile, x2 = R_moment / "
      "R_exact - 1, x3 = R_front (half peak) / R_exact - 1; gresho (res = particles per unit "
      "length, t = 1): L1rho = L1 of v_phi, L1alt = rms radial velocity, x1 = peak of the "
      "binned v_phi (exact 1), x2 = mean alpha over r < 0.4, x3 = angular momentum change; noh "
      "(res = particles, t = 0.6): L1alt = core density (r < R_s / 4), x1 = plateau density "
      "(exact 16), x2 = R_s (shocked mass) / R_exact - 1, x3 = smallest specific energy; square "
      "(res = particles per unit length outside, t = 2): L1alt = L1 of |P - p0| / p0, x1 = "
      "largest |P - p0| / p0, x2 = squareness of the dense gas (1 square, 0 disc), x3 = rms "
      "|v - v0| in Mach units; charge (res = particles, until the exact front has moved 1.5 "
      "radii): L1rho = energy error dE/E, L1alt = distance the outermost particle travelled / "
      "the exact front's, x1 = its radial speed / c0, x2 = |momentum| (kg m/s per m), x3 = "
      "smallest u / u0; blasts (res = particles per unit length, t = 0.038, against the Godunov "
      "reference on 8,000 cells): L1alt = L1 of the velocity, x1 = densest slab / the "
      "reference's peak, x2 = smallest density, x3 = dE/E; kh (res = particles per unit length, t "
      "= 0.6): L1rho = growth rate "
      "fitted over t = 0.1-0.6 / linear theory, L1alt = that rate (1/s), x1 = linear theory's "
      "rate, x2 = lower / upper layer's mode - 1, x3 = the mode's size at t = 0.6 (m/s); ns:nbr, "
      "ns:rho, ns:frc = wall "
      "ns per particle-step in the neighbour rows (rebuilds and the test for them), the density/h "
      "solve and the force pass; "
      "rebld = rebuilds\n");
  std::printf("cpu probe after (dependent additions per ns): %s\n", rb::bench::cpu_probe().c_str());
  if (FILE* f = std::fopen(csv.c_str(), "w")) {
    std::fprintf(f,
                 "case,resolution,particles,threads,steps,wall_s,ns_per_particle_step,"
                 "cpu_ns_per_particle_step,l1_rho,l1_alt,x1,x2,x3,neighbours,ns_rebuild,"
                 "ns_density,ns_force,rebuilds,viscous_share,shell_spread\n");
    for (const Row& r : rows)
      std::fprintf(f,
                   "%s,%d,%zu,%d,%lld,%.6f,%.3f,%.3f,%.6g,%.6g,%.6g,%.6g,%.6g,%.2f,%.2f,%.2f,%.2f,%"
                   "lld,%.6g,%.6g\n",
                   r.name.c_str(), r.resolution, r.particles, r.threads,
                   static_cast<long long>(r.steps), r.wall_s, r.ns_per_particle_step,
                   r.cpu_ns_per_particle_step, r.l1, r.l1_particle, r.extra1, r.extra2, r.extra3,
                   r.neighbours, r.ns_rebuild, r.ns_density, r.ns_force,
                   static_cast<long long>(r.rebuilds), r.viscous_share, r.shell_spread);
    std::fclose(f);
    std::printf("wrote %s\n", csv.c_str());
  }
  return reruns_differ ? 1 : 0;
}
