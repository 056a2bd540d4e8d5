#pragma once
// Compressible SPH for a 2D ideal (or any EOS) gas, after Price 2012 (JCP 231:759, "P12") and
// Price et al. 2018 (PASA 35:e031, "Phantom"):
//  - density by summation with h = eta (m/rho)^(1/2), solved per particle by Newton-Raphson,
//    grad-h factor Omega (P12 Eqs. 27-33; Springel & Hernquist 2002 MNRAS 333:649);
//  - momentum and energy equations from the variational principle (P12 Eqs. 35, 37), written per
//    pair so that the force on b is exactly minus the force on a and the pair's work on the
//    kinetic energy is exactly minus its heating;
//  - artificial viscosity with signal velocity v_sig = alpha c + beta |v_ab.r_ab| (Monaghan 1997
//    JCP 136:298; Phantom Eqs. 39-41), alpha from the Cullen & Dehnen 2010 (MNRAS 408:669) switch
//    in Phantom's form (Eqs. 46-48) with a Balsara (1995) limiter, gradients from the exactly
//    linear estimator (CD10 Eqs. 16-17);
//  - artificial conductivity on u with v_sig^u = sqrt(|P_a - P_b| / rho_ab) (Price 2008 JCP
//    227:10040; Phantom Eq. 43);
//  - kick-drift-kick leapfrog with predicted v, u for the velocity-dependent terms (Phantom
//    Sec. 2.3.1), one global step chosen every step from a Courant, a force and an energy
//    criterion (Phantom Eqs. 72-74; the energy criterion keeps u > 0 in rarefactions).
// Boundaries: reflecting walls by mirror images, periodic axes by periodic images.
#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "engine/grid.hpp"
#include "engine/parallel.hpp"
#include "modules/sph/eos.hpp"
#include "modules/sph/gas_store.hpp"
#include "modules/sph/kernel.hpp"

namespace rb::sph {

enum class BoundaryKind { open, periodic, walls };

struct AxisBoundary {
  BoundaryKind kind = BoundaryKind::open;
  double lo_m = 0.0;
  double hi_m = 0.0;
};

struct Boundaries {
  AxisBoundary x, y;
};

/// Pressure-gradient discretisation.
enum class GradientKind {
  /// grad_a W_ab with grad-h factors Omega: the variational scheme of Springel & Hernquist 2002
  /// and Price 2012 (Eqs. 35, 37).
  kernel,
  /// Integral-approach derivative (IAD0; Garcia-Senz, Cabezon & Escartin 2012, A&A 538:A9;
  /// Rosswog 2015, MNRAS 448:3628, Eqs. 8-12): grad_a W_ab -> C_a (x_b - x_a) W_ab(h_a) with
  /// C_a = [sum_b V_b (x_b - x_a)(x) (x_b - x_a) W_ab(h_a)]^-1, exact for linear fields on any
  /// particle arrangement (no lattice-dependent E0 error in the pressure force) and still
  /// antisymmetric per pair, so momentum and energy stay conserved. Viscosity and conductivity
  /// keep the kernel-gradient form.
  iad,
};

/// How shocks are captured.
enum class Dissipation {
  /// Artificial viscosity with the Cullen & Dehnen switch, plus artificial conductivity.
  viscosity,
  /// No artificial viscosity or conductivity: each pair's pressure is the star pressure P* of an
  /// HLLC Riemann problem along the pair's line (Toro 2009, Sec. 10.4; wave speeds after Davis
  /// 1988) between the two ends' states reconstructed linearly to the pair's midpoint, each
  /// side's face value limited to lie between its own value and the pair mean; the force is
  /// -m_a m_b P* times the pair vector of the pressure gradient (IAD or kernel), and a's heating
  /// is F_a . (v* - v_a), v* the contact velocity (the work term of Godunov SPH, Inutsuka 2002,
  /// J. Comput. Phys. 179:238, and of meshless finite mass, Hopkins 2015, MNRAS 450:53). The
  /// ends' heating shares always sum to the pair's -F_a . v_ab (energy is conserved pair by
  /// pair); an end whose share would cool it by more than riemann_cooling_cap of its u in this
  /// step (shared over its neighbours) gives only that much, the other end the rest, which keeps
  /// a cold end from being drained (our choice: without it the contact-velocity share drains the
  /// expanding edge of the PETN charge to u = 0). The Courant step's signal velocity is the
  /// fastest wave of each pair's fan relative to the particle, max(S_R - u_a, u_a - S_L) with
  /// Davis's speeds (there is no viscosity, so the viscosity's beta does not enter).
  riemann,
};

/// The h cap h_max acts smoothly from this fraction of it (solver.cpp, soft_cap): below it h
/// follows rho as everywhere, above it h only approaches h_max.
inline constexpr double kSoftCapStart = 0.8;
/// The smallest h_max that leaves a set-up's own gas below the cap's reach: 1 / kSoftCapStart
/// times its largest h (the case reader refuses less).
inline constexpr double kMinCapOverH = 1.0 / kSoftCapStart;

struct SchemeParams {
  KernelKind kernel = KernelKind::cubic_spline;
  Dissipation dissipation = Dissipation::viscosity;
  double riemann_cooling_cap = 0.2;  ///< see Dissipation::riemann
  GradientKind gradient = GradientKind::iad;
  double eta = 1.2;                  ///< h = eta (m / rho)^(1/2)
  double h_tolerance = 1.0e-4;       ///< relative Newton tolerance on h
  int h_max_iterations = 40;
  double h_max_m = std::numeric_limits<double>::infinity();  ///< cap (vacuum); inf = 20 h0 max
  double courant = 0.3;              ///< C in dt = C h / v_sig
  double force_factor = 0.25;        ///< C_f in dt = C_f sqrt(h / |a|)
  double energy_factor = 0.3;        ///< C_u in dt = C_u u / |du/dt| where du/dt < 0
  bool viscosity_switch = true;      ///< false: alpha = alpha_max everywhere
  double alpha_max = 1.0;
  double alpha_min = 0.1;            ///< floor: damps lattice noise left behind shocks
  double alpha_initial = 0.0;
  double beta = 2.0;
  double alpha_decay = 0.05;         ///< sigma in tau = 2h / (sigma c); CD10 use 0.1, we decay
                                     ///< twice as slowly (less noise behind shocks)
  double alpha_u = 0.3;              ///< conductivity coefficient (0 switches it off)
  /// IAD -> kernel-gradient blend (free surfaces): with r = lambda_min / lambda_max of the IAD
  /// matrix sum m W d d^T, the particle's pressure gradient is (1 - f) C d W + f grad W, with
  /// f = 1 for r <= iad_blend_lo, 0 for r >= iad_blend_hi, smoothstep between. Our choice, after
  /// the conditioning argument of Garcia-Senz, Cabezon & Escartin 2012 (A&A 538:A9, Sec. 2): C
  /// inverts that matrix and amplifies any error by 1 / lambda_min. The values are set from
  /// measured ratios (modules/sph/README.md): Sod at 720 along the tube, strained fan included,
  /// has r >= 0.54 (no particle blended) and the interior of the 2.5:1 strained lattice of
  /// SphIad.LinearPressureGradientIsExact stays unblended (exact to 1e-9); the detaching edge
  /// of a gas expanding into vacuum falls below 0.3 and a row left alone reaches 1e-9 (the
  /// young Sedov shock shell, compressed 3x along r, briefly reaches 0.19: 82 particle-steps).
  double iad_blend_lo = 0.1;
  double iad_blend_hi = 0.3;
  double reach_margin = 0.05;        ///< neighbour reach = 2 h (1 + margin)
  /// Where div v > 0 the reach also covers the growth of h predicted from div v over this many
  /// steps (capped at a factor e), so that expanding gas does not outgrow its rows each step.
  double reach_growth_steps = 4.0;
  double skin = 0.3;                 ///< Verlet skin as a fraction of the mean 2h
};

struct Totals {
  double mass_kg = 0.0;
  double momentum_x = 0.0, momentum_y = 0.0;  ///< kg m/s
  double kinetic_j = 0.0, internal_j = 0.0;
  double energy_j() const { return kinetic_j + internal_j; }
};

struct SolverStats {
  std::int64_t steps = 0;
  std::int64_t rebuilds = 0;
  std::int64_t rebuilds_h = 0;       ///< of which because an h outgrew the reach of its row
  std::int64_t rows_kept_by_cells = 0;  ///< steps whose rows only the local drift bound kept
  std::int64_t density_passes = 0;   ///< neighbour sweeps in the h solve, summed over steps
  std::int64_t h_not_converged = 0;  ///< particles whose Newton iteration hit the limit
  std::int64_t h_capped = 0;         ///< particle-steps with h above kSoftCapStart h_max
  std::int64_t omega_floored = 0;    ///< particle-steps with Omega < 0.2 (floored)
  std::int64_t wall_reflections = 0; ///< particles that crossed a wall and were reflected
  std::int64_t contact_limited_steps = 0;   ///< steps an exposed particle's contact terms set
  std::int64_t exposed_particle_steps = 0;  ///< particle-steps with a partly empty support
  std::int64_t contact_grids = 0;      ///< steps that laid contact_dt's grid of unlisted matter
  std::int64_t contact_rebuilds = 0;   ///< rebuilds that listed matter before it cut the step
  std::int64_t force_row_filters = 0;  ///< force passes that filtered the rows themselves (an
                                       ///< h grew by more than 5 % in the density pass)
  std::int64_t iad_blended = 0;      ///< particle-steps with a kernel-gradient share f > 0
  double iad_ratio_min = 1.0;        ///< smallest eigenvalue ratio of the IAD matrix seen
  double mean_neighbours = 0.0;      ///< mean count within 2 h_i at the last step
  double mean_row_length = 0.0;      ///< candidates per row (skin, lane padding), last rebuild
  // Wall time per phase, s (steady clock), for the benchmarks' breakdown.
  double time_rebuild_s = 0.0, time_density_s = 0.0, time_force_s = 0.0;
  double time_drift_test_s = 0.0;  ///< the rebuild test (pair_drift_bound, cell_drift_bound)
};

class GasDynamics {
 public:
  GasDynamics(GasStore& store, std::vector<Eos> eos, SchemeParams params, Boundaries bounds);

  /// Neighbours, densities, pressures and forces at the initial state. External forces already
  /// in the store's fx_ext / fy_ext (a coupling's forces at t = 0) are part of the initial
  /// acceleration, so the first half kick carries them as every later one does.
  void initialise();

  // The stages of one step (the module attaches them to the engine's stages).
  /// Half kick, drift, predicted v*, u*; zeroes the external forces and impulses (a coupling
  /// writes them anew each step).
  void predict(double dt_s);
  void update_neighbours();    ///< rebuilds lists when the skin is used up; refreshes images
  void compute_forces() {      ///< h, density, switch, EOS, pair forces (hydro part)
    compute_density();
    compute_hydro_forces();
  }
  void compute_density();      ///< h solve, density, Omega, gradients, switch, EOS, images
  void compute_hydro_forces(); ///< pair forces, each particle summing its row
  void integrate();            ///< second half kick with a + f_ext/m, then v += j_ext/m; next
                               ///< critical step

  void step(double dt_s) {
    predict(dt_s);
    update_neighbours();
    compute_forces();
    integrate();
  }

  /// Largest stable step for the current state (already includes the Courant factors).
  double critical_dt_s() const { return critical_dt_; }
  double time_s() const { return time_; }

  Totals totals() const;
  /// Empty if healthy, else a message naming the first bad particle.
  std::optional<std::string> check_health() const;
  /// Pairs the current rows miss, by brute force (O(N^2), for tests): every real particle a and
  /// every real particle or image b' of one (its periodic copies one period away and its
  /// mirrors in the walls, on either axis and both) with |x_a - x_b'| < 2 max(h_a, h_b) must
  /// be in a's row, as b or as an image of b with the same transform. While the last force
  /// pass used the density pass's pair lists (stats().force_row_filters did not grow), the
  /// pairs must be in those lists, a subset of the rows.
  std::size_t missing_pairs() const;
  /// Whether real particle i's support was partly empty at the last density pass (its h at the
  /// cap, or the kernel-weighted centre of its neighbours' mass more than 0.1 h away): the
  /// particles whose step also looks beyond the support (the contact terms of the step).
  bool exposed(std::size_t i) const { return i < exposed_.size() && exposed_[i] != 0; }

  /// The rebuild test's bound on how far any pair's separation may have drifted since the last
  /// build, m: the global bound, or where that has reached the skin, the local one (see .cpp).
  /// The rows are rebuilt when it reaches the skin's width.
  double rows_drift_bound() { return drift_bounds().bound; }
  /// Brute force (O(N^2), for tests): the largest |D_a - D_b'| over every real particle a and
  /// every real particle or image b' (periodic copies one period away; mirrors in the walls, of
  /// particles within the largest reach of the wall) whose build separation from a is below
  /// within_m, D the displacements since the build (an image's its source's, mirrored).
  /// rows_drift_bound() must bound it for within_m = largest reach + skin + that bound.
  double brute_force_drift(double within_m) const;
  /// Largest reach plus skin at the last build, m.
  double rows_reach_m() const { return reach_max_; }
  double skin_m() const { return pad_; }

  const SolverStats& stats() const { return stats_; }
  const SchemeParams& params() const { return params_; }
  const Boundaries& boundaries() const { return bounds_; }
  GasStore& store() { return s_; }
  const GasStore& store() const { return s_; }
  double h_max_m() const { return h_max_; }

 private:
  template <class K> void density_pass(bool& need_rebuild);
  template <class K, bool kIad> void force_pass();
  template <class K>
  void riemann_force_pass();
  void fill_reach_pack();
  void rebuild();
  void make_images();
  void refresh_image_kinematics();
  void set_image_identity();
  void compute_critical_dt();
  double contact_dt(double dt_now);
  void fill_density_pack();
  void refine_unlisted(double dt_now, double v_max);
  double contact_vsig(double c_a, double w) const;
  double unlisted_gap(std::size_t i) const;

  GasStore& s_;
  std::vector<Eos> eos_;
  SchemeParams params_;
  Boundaries bounds_;
  double h_max_ = 0.0;
  double time_ = 0.0;
  double dt_ = 0.0;            ///< step in progress (0 before the first)
  double critical_dt_ = 0.0;

  // Images: image k (index count + k) is T(source[k]) with x -> sx x + ox, y -> sy y + oy.
  struct Image {
    std::uint32_t source;
    double sx, ox, sy, oy;
  };
  std::vector<Image> images_;

  // Neighbour rows of the real particles (rb::NeighbourRows: every particle, real or image,
  // within max(reach_a, reach_b) + pad), each padded to whole lanes with the index of a far,
  // massless dummy particle (the last pack entry) so the lane loops need no remainder.
  static constexpr std::uint32_t kLanes = 8;
  rb::NeighbourRows rows_;
  std::vector<double> x_build_, y_build_, reach_build_;
  double pad_ = 0.0;
  double reach_max_ = 0.0;  ///< largest reach + pad at the last build
  bool lists_valid_ = false;
  /// Bound on how much any pair's separation has changed since the last build (see .cpp).
  double pair_drift_bound() const;
  struct WallsNear {
    bool x[2], y[2];  ///< lo, hi
  };
  WallsNear walls_near(std::size_t i) const;
  /// The same bound for the pairs that can matter, from the displacements' boxes per cell of
  /// side >= cell_m over the build positions (see .cpp); collect_mirrored_points() first.
  double cell_drift_bound(double cell_m);
  void build_drift_grid();
  void collect_mirrored_points();
  struct DriftBound {
    double global = 0.0;  ///< pair_drift_bound()
    double bound = 0.0;   ///< the smaller of that and the local bounds
  };
  DriftBound drift_bounds();
  /// The local drift bound's grid and working memory.
  /// The box around a set of 2D points (positions, displacements or velocities); empty until
  /// the first point widens it.
  struct Box {
    static constexpr double kInf = std::numeric_limits<double>::infinity();
    double x_lo = kInf, x_hi = -kInf, y_lo = kInf, y_hi = -kInf;
    void widen(double x, double y) {
      x_lo = std::min(x_lo, x);
      x_hi = std::max(x_hi, x);
      y_lo = std::min(y_lo, y);
      y_hi = std::max(y_hi, y);
    }
    bool empty() const { return x_lo > x_hi; }
  };
  struct DriftGrid {
    struct Point {
      double x, y, dx, dy;
    };
    std::array<double, 2> lo{}, hi{};  ///< the grid's span (build positions, beyond walls)
    std::vector<Point> mirrored;       ///< mirrored points of the particles near walls
    std::vector<Box> box;              ///< the displacements' box per cell
  };
  DriftGrid drift_;

  // Packed copies of the fields each neighbour loop reads (one or two cache lines per
  // neighbour instead of one per field), refreshed before the loop.
  // Fields come in groups of four or eight that the lane loops load and transpose together.
  struct alignas(64) DensityPack {
    double x, y, m, h0, vx, vy, ax, ay;  ///< h0: h as the pass starts (the source's, for images)
  };
  // With the kernel gradient p_term is P / (Omega rho^2) and c00..c11 are 0. With IAD,
  // c00..c11 hold (1 - f) P / rho^2 C and p_term the kernel-gradient share f P / (Omega rho^2).
  struct alignas(64) ForcePack {
    double x, y, vx, vy, inv_h, m, cs, alpha_cs, u, p, rho, p_term, c00, c01, c11,
        inv_rho_omega;
  };
  // Position and 1/h: all that the force pass's row compaction reads.
  struct alignas(32) ReachPack {
    double x, y, inv_h, pad;
  };
  std::vector<DensityPack> dpack_;
  // The force pass's pairs, found by the density pass while it packs each row: the candidates
  // b of real particle a with r_ab < 2 max(h_cover_a, kPairGrowth h_b0), h_b0 the h of b as the
  // pass starts, stored in a's own slot of the rows and padded to whole lanes. They include
  // every pair within 2 max(h_a, h_b) of the final h as long as no h grew beyond kPairGrowth
  // times its start during the pass (pairs_valid_; else the force pass filters the rows
  // itself). Extra pairs add exact zeros.
  std::vector<std::uint32_t> pairs_, pairs_len_;
  bool pairs_valid_ = false;
  std::vector<ReachPack> rpack_;
  std::vector<ForcePack> fpack_;
  // Per-particle integrator state.
  std::vector<double> vx_half_, vy_half_, u_half_, vsig_;
  std::vector<std::uint32_t> nnb_;
  std::vector<std::uint8_t> exposed_;  ///< support partly empty (density pass), real particles
  double drift_now_ = 0.0;             ///< the rows' drift bound at this step (0 after a rebuild)
  bool unlisted_cut_ = false;          ///< contact_dt: unlisted matter set its bound
  /// A cell of contact_dt's grid: the box of its points' positions and of their velocities.
  struct ContactCell {
    Box pos, vel;
  };
  std::vector<ContactCell> scratch_contact_cells_;
  std::vector<std::uint32_t> scratch_exposed_;  ///< contact_dt: the exposed particles
  std::vector<double> scratch_contact_t_;       ///< contact_dt: each one's bound
  std::vector<double> scratch_contact_listed_;  ///< contact_dt: its listed pairs' bound alone
  std::vector<std::uint8_t> scratch_contact_refine_;                ///< the grid's bound is needed
  std::vector<std::uint32_t> scratch_passes_;
  std::vector<std::uint8_t> scratch_state_;
  std::vector<double> scratch_reach_;
  std::vector<double> c00_, c01_, c11_;  ///< (1 - f) C (symmetric), real particles
  std::vector<double> blend_;            ///< f, the kernel-gradient share, real particles
  std::vector<double> scratch_ratio_;    ///< eigenvalue ratio of the IAD matrix, real
  // Dissipation::riemann: gradients of rho and P, the velocity gradient's symmetric part (G00,
  // G01 + G10, G11) and Gamma_1 (real particles), and the force pass's pack.
  std::vector<double> grad_rho_x_, grad_rho_y_, grad_p_x_, grad_p_y_, gv00_, gv01_, gv11_, gamma1_;
  struct alignas(64) RiemannPack {
    double x, y, vx, vy, inv_h, m, cs, p, rho, p_term, c00, c01, c11, grx, gry, gpx;
    double gpy, g00, gsym, g11, gamma1, cool_allow, pad0, pad1;
  };
  std::vector<RiemannPack> riemann_pack_;

  SolverStats stats_;
};

}  // namespace rb::sph
