#include "modules/coupling/coupling_module.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <sstream>

#include "engine/errors.hpp"
#include "engine/parallel.hpp"

namespace rb::coupling {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

/// A gas particle deeper than this fraction of a disk's radius inside it has gone through the
/// contact: the run stops (numerical stop) rather than go on with gas inside the rock.
constexpr double kDeepPenetration = 0.5;

/// Sweeps over a particle's pairs for a law that moves it out of the disks
/// (CouplingModule::gas_disk_forces).
constexpr int kSweeps = 32;

/// Pairs per particle whose disks' recoil a sweep tracks (beyond, a disk is taken as held; a
/// particle has at most a handful of disks within reach).
constexpr std::uint32_t kRecoilPairs = 32;

}  // namespace

CouplingModule::CouplingModule(const CaseNode& node, Scene& scene) : scene_(scene) {
  const auto gd = node.object_opt("gas_disk");
  if (!gd)
    node.fail("gas_disk",
              "declare the coupling to compute, e.g. \"gas_disk\": {\"law\": \"penalty\"}");
  if (scene_.disks.size() == 0)
    gd->fail("law", "couples gas and disks, but the case has no rock: add modules.dem");
  if (scene_.gas.count == 0)
    gd->fail("law", "couples gas and disks, but the case has no gas: add modules.sph");
  const std::string law = gd->choice_or("law", {"elastic", "penalty", "paper"}, "elastic");
  if (law == "elastic") {
    if (gd->has("kn_pa")) gd->fail("kn_pa", "the elastic law has no spring; remove kn_pa");
    law_ = RestitutionLaw{gd->number_or("restitution", 1.0, between(0.0, 1.0))};
  } else {
    if (gd->has("restitution"))
      gd->fail("restitution", "applies to the elastic law only; remove it");
    const auto kn_it = scene_.published.find("dem.kn_pa");
    if (gd->has("kn_pa") || kn_it == scene_.published.end())
      kn_pa_ = gd->number("kn_pa", positive());
    else
      kn_pa_ = kn_it->second;
    if (law == "paper")
      law_ = PaperLaw{kn_pa_};
    else
      law_ = PenaltyLaw{kn_pa_};
  }
  contact_factor_ = gd->number_or("contact_radius_factor", 0.5, {0.05, 2.0, true, true});
  // Leapfrog on a spring of stiffness k and mass m is stable for dt < 2 sqrt(m / k); the
  // safety factor multiplies that limit.
  safety_ = gd->number_or("safety_factor", 0.1, {0.0, 1.0, true, false});
  // The deepest a particle closing on a disk may get in one step, as a fraction of the disk's
  // radius (the paper accepts 2-5 %, Sec. 3): it bounds the gas's step near the rock.
  max_penetration_ = gd->number_or("max_penetration_per_step", 0.02, {0.0, 0.5, true, true});

  const GasStore& g = scene_.gas;
  const DiskStore& d = scene_.disks;
  // The contact radius: contact_radius_factor times the particle's own spacing sqrt(m / rho)
  // in the initial state, so that a gas of such disks would just touch at that factor 0.5.
  rc_.resize(g.count);
  double rc_max = 0.0;
  const double rc_fixed = gd->number_or("contact_radius_m", 0.0, non_negative());
  if (rc_fixed > 0.0 && gd->has("contact_radius_factor"))
    gd->fail("contact_radius_m", "give contact_radius_m or contact_radius_factor, not both");
  for (std::size_t i = 0; i < g.count; ++i) {
    rc_[i] = rc_fixed > 0.0 ? rc_fixed : contact_factor_ * std::sqrt(g.m[i] / g.rho[i]);
    rc_max = std::max(rc_max, rc_[i]);
  }
  double r_min = kInf;
  for (double r : d.radius_m) r_min = std::min(r_min, r);
  r_min_ = r_min;
  skin_m_ = gd->number_or("skin_m", std::max(4.0 * rc_max, 0.25 * r_min), positive());

  // No gas inside the rock at the start: a charge outside the borehole, or disks overlapping
  // it, is an input error.
  {
    const PairList pl = find_cross_pairs(std::span<const double>(g.x.data(), g.count),
                                         std::span<const double>(g.y.data(), g.count), rc_, d.x,
                                         d.y, d.radius_m, 0.0);
    if (pl.size() > 0) {
      const auto a = pl.i[0], b = pl.j[0];
      std::ostringstream os;
      os.precision(6);
      os << pl.size() << " gas-disk pairs overlap at the start, e.g. gas particle " << g.id[a]
         << " at (" << g.x[a] << ", " << g.y[a] << ") m with disk " << d.id[b] << " at ("
         << d.x[b] << ", " << d.y[b] << ") m, radius " << d.radius_m[b]
         << " m; the charge must lie inside the borehole with a gap of at least its contact "
            "radius (contact_radius_factor times the particle spacing, "
         << rc_[a] << " m here) to every disk";
      gd->fail("law", os.str());
    }
  }
  // The rock's local damping is built from each disk's whole force, the gas's impulse
  // included: it would take part of the impulse, and momentum would no longer balance.
  if (const auto it = scene_.published.find("dem.local_damping");
      it != scene_.published.end() && it->second > 0.0)
    gd->fail("law", "the rock's local_damping (" + std::to_string(it->second) +
                        ") would take part of the gas's impulse on the disks; set "
                        "modules.dem.local_damping to 0 in a case with gas");
  scene_.disks_coupled = true;
  const std::size_t n = d.size();
  jx_.assign(n, 0.0);
  jy_.assign(n, 0.0);
  fx_prev_.assign(n, 0.0);
  fy_prev_.assign(n, 0.0);
  dt_bound_s_ = kInf;
}

void CouplingModule::attach(StepGraph& g) {
  // An impulsive law acts on the drift, before the gas's neighbours and forces; a smooth
  // force beside the gas's own forces.
  if (law_is_impulsive(law_))
    g.add(Level::kFast, Stage::kConstrain, "coupling.gas_disk",
          {"gas.acceleration", "disks.position", "disks.velocity", "disks.order"},
          {"gas.position", "gas.velocity", "gas.external_impulse", "coupling.gas_disk_pairs",
           "coupling.disk_impulse", "disks.gas_touched"},
          [this](const StepContext& c) { gas_disk_forces(c); });
  else
    g.add(Level::kFast, Stage::kCoupling, "coupling.gas_disk",
          {"gas.position", "gas.velocity", "disks.position", "disks.velocity", "disks.order"},
          {"coupling.gas_disk_pairs", "coupling.disk_impulse", "disks.gas_touched"},
          [this](const StepContext& c) { gas_disk_forces(c); }, {"gas.external_force"});
  g.add(Level::kSlow, Stage::kCoupling, "coupling.apply_impulse", {"coupling.disk_impulse"},
        {"disks.coupling_force"}, [this](const StepContext& c) { apply_impulse(c); });
}

double CouplingModule::disk_drift_bound(double slow_dt_s) {
  // Disks move on straight lines inside the slow step, so their distance from the build
  // position is largest at one end of it.
  const DiskStore& d = scene_.disks;
  struct Largest {
    double drift2 = 0.0, speed2 = 0.0;
  };
  double drift2 = 0.0, speed2 = 0.0;
  for (const Largest& c : chunk_results(d.size(), [&](std::size_t b, std::size_t e) {
         Largest m;
         for (std::size_t k = b; k < e; ++k) {
           const double x0 = d.x[k] - xd_build_[k], y0 = d.y[k] - yd_build_[k];
           const double x1 = x0 + d.vx[k] * slow_dt_s, y1 = y0 + d.vy[k] * slow_dt_s;
           m.drift2 = std::max({m.drift2, x0 * x0 + y0 * y0, x1 * x1 + y1 * y1});
           m.speed2 = std::max(m.speed2, d.vx[k] * d.vx[k] + d.vy[k] * d.vy[k]);
         }
         return m;
       })) {
    drift2 = std::max(drift2, c.drift2);
    speed2 = std::max(speed2, c.speed2);
  }
  disk_drift_speed_ = std::sqrt(speed2);
  return std::sqrt(drift2);
}

void CouplingModule::rebuild(double s) {
  const GasStore& g = scene_.gas;
  const DiskStore& d = scene_.disks;
  const std::size_t ng = g.count, nd = d.size();
  // The disks that can matter: those inside the gas's box widened by every reach.
  double lx = kInf, ly = kInf, hx = -kInf, hy = -kInf, rc_max = 0.0;
  for (std::size_t i = 0; i < ng; ++i) {
    lx = std::min(lx, g.x[i]);
    hx = std::max(hx, g.x[i]);
    ly = std::min(ly, g.y[i]);
    hy = std::max(hy, g.y[i]);
    rc_max = std::max(rc_max, rc_[i]);
  }
  double rd_max = 0.0;
  for (double r : d.radius_m) rd_max = std::max(rd_max, r);
  const double w = rc_max + rd_max + skin_m_;
  lx -= w;
  ly -= w;
  hx += w;
  hy += w;
  scratch_subset_.clear();
  scratch_x_.clear();
  scratch_y_.clear();
  scratch_r_.clear();
  xd_build_.resize(nd);
  yd_build_.resize(nd);
  for (std::size_t k = 0; k < nd; ++k) {
    const double x = d.x[k] + d.vx[k] * s, y = d.y[k] + d.vy[k] * s;
    xd_build_[k] = x;
    yd_build_[k] = y;
    if (x < lx || x > hx || y < ly || y > hy) continue;
    scratch_subset_.push_back(static_cast<std::uint32_t>(k));
    scratch_x_.push_back(x);
    scratch_y_.push_back(y);
    scratch_r_.push_back(d.radius_m[k]);
  }
  const PairList pl = find_cross_pairs(std::span<const double>(g.x.data(), ng),
                                       std::span<const double>(g.y.data(), ng), rc_, scratch_x_,
                                       scratch_y_, scratch_r_, skin_m_);
  pg_ = pl.i;
  pd_.resize(pl.size());
  // The subset is in increasing disk index, so the pairs stay sorted by (gas, disk).
  for (std::size_t p = 0; p < pl.size(); ++p) pd_[p] = scratch_subset_[pl.j[p]];
  gas_first_.assign(ng + 1, 0);
  for (auto a : pg_) ++gas_first_[a + 1];
  for (std::size_t i = 0; i < ng; ++i) gas_first_[i + 1] += gas_first_[i];
  by_disk_ = rows_of(pd_, nd);
  pair_disks_.clear();
  for (std::uint32_t k = 0; k < nd; ++k)
    if (by_disk_.offset[k + 1] > by_disk_.offset[k]) pair_disks_.push_back(k);
  const std::size_t np = pg_.size();
  fpx_.assign(np, 0.0);
  fpy_.assign(np, 0.0);
  delta_.assign(np, 0.0);
  energy_.assign(np, 0.0);
  xg_build_.assign(g.x.begin(), g.x.begin() + static_cast<std::ptrdiff_t>(ng));
  yg_build_.assign(g.y.begin(), g.y.begin() + static_cast<std::ptrdiff_t>(ng));
  epoch_build_ = scene_.disk_order_epoch;
  ++rebuilds_;
}

void CouplingModule::gas_disk_forces(const StepContext& c) {
  GasStore& g = scene_.gas;
  DiskStore& d = scene_.disks;
  const std::size_t ng = g.count;
  // Time into the slow step at the end of this substep (the disks' positions then).
  const double s = std::clamp(c.t_s + c.dt_s - c.slow_t_s, 0.0, c.slow_dt_s);
  // The pair list holds while no pair's distance can have shrunk by the skin since the build.
  bool rebuild_now = epoch_build_ != scene_.disk_order_epoch;  // also before the first build
  if (!rebuild_now && c.substep == 0) {
    disk_drift_ = disk_drift_bound(c.slow_dt_s);
  }
  if (!rebuild_now) {
    const double gm2 = ordered_max(ng, [&](std::size_t b, std::size_t e) {
      double m = 0.0;
      for (std::size_t i = b; i < e; ++i) {
        const double dx = g.x[i] - xg_build_[i], dy = g.y[i] - yg_build_[i];
        m = std::max(m, dx * dx + dy * dy);
      }
      return m;
    });
    gas_drift_ = std::sqrt(gm2);
    rebuild_now = !(gas_drift_ + disk_drift_ < skin_m_);
  }
  if (rebuild_now) {
    rebuild(s);
    // From the new build to the end of this slow step.
    disk_drift_ = disk_drift_bound(c.slow_dt_s);
    gas_drift_ = 0.0;
  }

  const std::size_t np = pg_.size();
  const double dt = c.dt_s;
  const bool impulsive = law_is_impulsive(law_);
  const bool projects = std::visit([](const auto& law) { return law.projects; }, law_);
  // Per gas particle: its pairs' forces, its row summed in pair order. An impulsive law acts
  // on the drift just taken (CouplingModule, header): the approach is that of the half-step
  // velocity v* - a dt/2 the particle drifted with, and the impulse changes the predicted
  // velocity the forces are computed with as well as the final one (GasStore::jx_ext).
  const std::uint32_t* first = gas_first_.data();
  const double half = 0.5 * dt;
  // An impulsive law takes a particle's pairs one after the other, in pair order, each with
  // the position and velocity the ones before it left (a particle in the wedge between two
  // disks is not pushed by the first into the second).
  parallel_for(ng, [&](std::size_t b, std::size_t e) {
    for (std::size_t i = b; i < e; ++i) {
      double fx = 0.0, fy = 0.0;
      double xi = g.x[i], yi = g.y[i];
      double vx = impulsive ? g.vx[i] - half * g.ax[i] : g.vx[i];
      double vy = impulsive ? g.vy[i] - half * g.ay[i] : g.vy[i];
      for (std::uint32_t p = first[i]; p < first[i + 1]; ++p) {
        fpx_[p] = fpy_[p] = energy_[p] = delta_[p] = 0.0;
      }
      // A law that moves the particle out of the disks (restitution) sweeps its pairs again
      // while a correction pushed it into a disk it had already left (at most kSweeps times);
      // the others take each pair once. A disk met again in a later sweep moves with the
      // recoil of this particle's impulses so far (the store keeps the slow step's velocity).
      std::array<double, kRecoilPairs> rvx{}, rvy{};
      for (int sweep = 0; sweep < (projects ? kSweeps : 1); ++sweep) {
        bool acted = false;
        for (std::uint32_t p = first[i]; p < first[i + 1]; ++p) {
          const std::uint32_t k = pd_[p], q = p - first[i];
          const double xk = d.x[k] + d.vx[k] * s, yk = d.y[k] + d.vy[k] * s;
          const double dx = xi - xk, dy = yi - yk;
          const double dist = std::sqrt(dx * dx + dy * dy);
          const double delta = dist == 0.0 ? rc_[i] + d.radius_m[k] : rc_[i] + d.radius_m[k] - dist;
          if (sweep == 0) delta_[p] = std::max(delta, 0.0);
          if (!(delta > 0.0) || dist == 0.0) continue;
          const double nx = dx / dist, ny = dy / dist;  // out of the disk, towards the gas
          const bool held = d.prescribed[k] != 0;
          // The disk's velocity: its half-step velocity of the slow step, plus the recoil of the
          // impulses it has taken so far in this slow step (from earlier substeps, applied to it
          // only at the slow step's kick) and from this particle in this substep.
          double vdx = d.vx[k], vdy = d.vy[k];
          if (!held) {
            vdx += jx_[d.id[k]] / d.mass_kg[k] + (q < kRecoilPairs ? rvx[q] : 0.0);
            vdy += jy_[d.id[k]] / d.mass_kg[k] + (q < kRecoilPairs ? rvy[q] : 0.0);
          }
          PairState ps;
          ps.delta_m = delta;
          ps.approach_m_per_s = -((vx - vdx) * nx + (vy - vdy) * ny);
          ps.inv_mass_sum = 1.0 / g.m[i] + (held ? 0.0 : 1.0 / d.mass_kg[k]);
          ps.dt_s = dt;
          const double fn = std::visit([&](const auto& law) { return law.normal_force(ps); }, law_);
          fpx_[p] += fn * nx;
          fpy_[p] += fn * ny;
          if (sweep == 0) energy_[p] = std::visit([&](const auto& law) { return law.energy(delta); }, law_);
          fx += fn * nx;
          fy += fn * ny;
          if (!impulsive) continue;
          if (fn > 0.0) {
            const double j = fn * dt;
            vx += j * nx / g.m[i];
            vy += j * ny / g.m[i];
            if (!held && q < kRecoilPairs) {
              rvx[q] -= j * nx / d.mass_kg[k];
              rvy[q] -= j * ny / d.mass_kg[k];
            }
            acted = true;
          }
          if (projects) {
            // Out of the disk: by the law's separation while the impact acts, else to the
            // surface (a particle that entered while moving out, pushed by a neighbouring
            // disk). The particle takes all of it: the disk is 10^3 times heavier and its
            // position is the rock's.
            const double sep =
                fn > 0.0 ? std::visit([&](const auto& law) { return law.separation(delta); }, law_) : 0.0;
            const double out = std::max(sep, delta);
            xi += out * nx;
            yi += out * ny;
            acted = true;
          }
        }
        if (!acted) break;
      }
      if (impulsive) {
        if (xi != g.x[i] || yi != g.y[i]) {
          g.x[i] = xi;
          g.y[i] = yi;
        }
        if (fx == 0.0 && fy == 0.0) continue;
        const double jx = fx * dt, jy = fy * dt;
        g.jx_ext[i] += jx;
        g.jy_ext[i] += jy;
        g.vx[i] += jx / g.m[i];
        g.vy[i] += jy / g.m[i];
      } else if (fx != 0.0 || fy != 0.0) {
        g.fx_ext[i] += fx;
        g.fy_ext[i] += fy;
      }
    }
  });

  // Pair diagnostics, in pair order: the deepest penetration (a stop if too deep), the
  // contacts, the stored energy, the lightest pair for the stable step.
  double worst = 0.0, stored = 0.0, m_eff_min = kInf;
  std::size_t worst_p = np, active = 0;
  for (std::size_t p = 0; p < np; ++p) {
    const double ratio = delta_[p] / d.radius_m[pd_[p]];
    if (ratio > worst) {
      worst = ratio;
      worst_p = p;
    }
    if (fpx_[p] != 0.0 || fpy_[p] != 0.0) ++active;
    stored += energy_[p];
    const auto k = pd_[p];
    const double ims = 1.0 / g.m[pg_[p]] + (d.prescribed[k] ? 0.0 : 1.0 / d.mass_kg[k]);
    m_eff_min = std::min(m_eff_min, 1.0 / ims);
  }
  if (worst > kDeepPenetration) {
    const auto i = pg_[worst_p], k = pd_[worst_p];
    std::ostringstream os;
    os.precision(4);
    os << "coupling: gas particle " << g.id[i] << " at (" << g.x[i] << ", " << g.y[i]
       << ") m is " << worst << " of the radius of disk " << d.id[k] << " (at ("
       << d.x[k] + d.vx[k] * s << ", " << d.y[k] + d.vy[k] * s << ") m, radius "
       << d.radius_m[k] << " m) inside it at t = " << c.t_s + c.dt_s
       << " s: the contact let it through; raise modules.coupling.gas_disk.kn_pa or lower its "
          "safety_factor";
    throw NumericalStop(os.str());
  }
  active_ = active;
  active_max_ = std::max(active_max_, active);
  if (active > 0) ++contact_substeps_;
  max_pen_sample_ = std::max(max_pen_sample_, worst);
  max_pen_run_ = std::max(max_pen_run_, worst);
  stored_j_ = stored;
  const double kmax = std::visit([](const auto& law) { return law.stiffness_bound(); }, law_);
  dt_bound_s_ = np > 0 && kmax > 0.0 ? safety_ * 2.0 * std::sqrt(m_eff_min / kmax) : kInf;
  // A particle closing on a disk may go no deeper than the allowed penetration in one step:
  // the next step is at most (gap + allowed) / closing speed over the listed pairs, with the
  // velocities the particle leaves this substep with (GasDynamics bounds its steps towards its
  // own walls the same way).
  const double closing_dt = ordered_max(ng, [&](std::size_t b, std::size_t e) {
    double worst = 0.0;  // the largest closing speed over (gap + allowed), 1/s
    for (std::size_t i = b; i < e; ++i)
      for (std::uint32_t p = first[i]; p < first[i + 1]; ++p) {
        const std::uint32_t k = pd_[p];
        const double xk = d.x[k] + d.vx[k] * s, yk = d.y[k] + d.vy[k] * s;
        const double dx = g.x[i] - xk, dy = g.y[i] - yk;
        const double dist = std::sqrt(dx * dx + dy * dy);
        if (dist == 0.0) continue;
        const double u = -((g.vx[i] - d.vx[k]) * dx + (g.vy[i] - d.vy[k]) * dy) / dist;
        if (!(u > 0.0)) continue;
        const double room = std::max(dist - rc_[i] - d.radius_m[k], 0.0) +
                            max_penetration_ * d.radius_m[k];
        worst = std::max(worst, u / room);
      }
    return worst;
  });
  if (closing_dt > 0.0) dt_bound_s_ = std::min(dt_bound_s_, 1.0 / closing_dt);
  // A particle that is not listed is farther from every disk than what is left of the skin:
  // the next step may carry none of them further than that (and the allowed penetration),
  // so that no pair is met before it is listed.
  const double v_gas = std::sqrt(ordered_max(ng, [&](std::size_t b, std::size_t e) {
    double m = 0.0;
    for (std::size_t i = b; i < e; ++i) m = std::max(m, g.vx[i] * g.vx[i] + g.vy[i] * g.vy[i]);
    return m;
  }));
  const double v_disk = slow_dt_s_ > 0.0 ? disk_drift_speed_ : 0.0;
  if (v_gas + v_disk > 0.0) {
    const double room = std::max(skin_m_ - gas_drift_ - disk_drift_, 0.0) + max_penetration_ * r_min_;
    dt_bound_s_ = std::min(dt_bound_s_, room / (v_gas + v_disk));
  }

  // The disks' share. A smooth force in the gas's two halves of the substep: the last substep's
  // force for the first half (which the gas receives in this substep's first half kick), this
  // one's for the second. An impulsive law's impulse whole, as the gas receives it. Each disk
  // sums its pairs in pair order.
  for (const auto id : prev_ids_) {
    jx_[id] += fx_prev_[id] * half;
    jy_[id] += fy_prev_[id] * half;
    fx_prev_[id] = fy_prev_[id] = 0.0;
  }
  prev_ids_.clear();
  for (const auto k : pair_disks_) {
    double fx = 0.0, fy = 0.0;
    for (auto q = by_disk_.offset[k]; q < by_disk_.offset[k + 1]; ++q) {
      const auto p = by_disk_.item[q];
      fx -= fpx_[p];
      fy -= fpy_[p];
    }
    if (fx == 0.0 && fy == 0.0) continue;
    const auto id = d.id[k];
    d.gas_touched[k] = 1;
    if (impulsive) {
      // The gas takes the whole impulse in this substep (GasStore::jx_ext).
      jx_[id] += fx * dt;
      jy_[id] += fy * dt;
      continue;
    }
    jx_[id] += fx * half;
    jy_[id] += fy * half;
    fx_prev_[id] = fx;
    fy_prev_[id] = fy;
    prev_ids_.push_back(id);
  }
}

void CouplingModule::apply_impulse(const StepContext& c) {
  DiskStore& d = scene_.disks;
  const double inv = 1.0 / c.dt_s;
  for (std::size_t k = 0; k < d.size(); ++k) {
    const auto id = d.id[k];
    d.fx_cpl[k] = jx_[id] * inv;
    d.fy_cpl[k] = jy_[id] * inv;
    d.torque_cpl[k] = 0.0;  // the contact force points through the disk's centre
    jx_[id] = jy_[id] = 0.0;
  }
}

double CouplingModule::ledger(const char* key) const {
  const auto it = scene_.ledger.find(key);
  return it == scene_.ledger.end() ? 0.0 : it->second;
}

double CouplingModule::audit_error() const {
  // Explosive energy = gas internal + kinetic + stored in and dissipated by the contacts + the
  // rock's kinetic, strain and dissipated energy (its initial energy subtracted).
  const double e0 = ledger("sph.initial_j") + ledger("dem.initial_j");
  const double now = ledger("sph.total_j") + stored_j_ + dissipated_energy_j() +
                     ledger("dem.kinetic_j") + ledger("dem.strain_j") + ledger("dem.dissipated_j");
  return e0 > 0.0 ? (now - e0) / e0 : 0.0;
}

void CouplingModule::declare_output(ResultFile& out) {
  out.add_series_column("coupling.gas_disk_contacts", "1");
  out.add_series_column("coupling.max_penetration_over_radius", "1");
  for (const char* n : {"stored_energy_j", "dissipated_energy_j", "work_on_gas_j",
                        "work_on_disks_j"})
    out.add_series_column(std::string("coupling.") + n, "J/m");
  out.add_series_column("coupling.energy_audit_error", "1");
}

void CouplingModule::sample_series(std::vector<double>& row) {
  row.push_back(static_cast<double>(active_));
  row.push_back(max_pen_sample_);
  max_pen_sample_ = 0.0;
  row.push_back(stored_j_);
  row.push_back(dissipated_energy_j());
  row.push_back(work_on_gas_j());
  row.push_back(work_on_disks_j());
  row.push_back(audit_error());
}

void CouplingModule::hash_state(StateHasher& h) const {
  // The state it carries between steps (the impulses are spent every slow step; the last
  // substep's forces of a smooth law are not), and what it has seen.
  h.add(fx_prev_);
  h.add(fy_prev_);
  h.add_value(max_pen_run_);
  h.add_value(active_);
  h.add_value(rebuilds_);
  h.add_value(contact_substeps_);
}

void CouplingModule::summarize(nlohmann::json& out) const {
  out["law"] = std::string(law_name(law_));
  out["kn_pa"] = kn_pa_;
  out["skin_m"] = skin_m_;
  out["pairs"] = pg_.size();
  out["pair_rebuilds"] = rebuilds_;
  out["gas_disk_contacts"] = active_;
  out["max_gas_disk_contacts"] = active_max_;
  out["substeps_with_contact"] = contact_substeps_;
  out["max_penetration_over_radius"] = max_pen_run_;
  out["stored_energy_j"] = stored_j_;
  out["dissipated_energy_j"] = dissipated_energy_j();
  out["work_on_gas_j"] = work_on_gas_j();
  out["work_on_disks_j"] = work_on_disks_j();
  out["energy_audit_error"] = audit_error();
  const auto& L = scene_.ledger;
  nlohmann::json a;
  for (const auto& [k, v] : L) a[k] = v;
  a["coupling.stored_j"] = stored_j_;
  a["coupling.dissipated_j"] = dissipated_energy_j();
  out["energy_audit_j"] = a;
}

nlohmann::json CouplingModule::describe() const {
  nlohmann::json j;
  j["gas_disk"] = {{"law", std::string(law_name(law_))},
                   {"kn_pa", kn_pa_},
                   {"contact_radius_factor", contact_factor_},
                   {"contact_radius_m", rc_.empty() ? 0.0 : rc_.front()},
                   {"safety_factor", safety_},
                   {"skin_m", skin_m_}};
  return j;
}

std::unique_ptr<Module> make_coupling_module(const CaseNode& node, Scene& scene) {
  return std::make_unique<CouplingModule>(node, scene);
}

}  // namespace rb::coupling
