#include "modules/dem/dem_module.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>

#include <spdlog/spdlog.h>

#include "engine/errors.hpp"
#include "engine/parallel.hpp"

namespace rb::dem {
namespace {

ContactMaterial read_material(const CaseNode& n, double strength_factor) {
  ContactMaterial m;
  m.kn_pa = n.number("kn_pa", positive());
  m.ks_pa = n.number("ks_pa", positive());
  m.nb_n_per_m = n.number("normal_bond_n_per_m", positive()) * strength_factor;
  m.sb_n_per_m = n.number("shear_bond_n_per_m", positive()) * strength_factor;
  m.friction = n.number("friction", non_negative());
  return m;
}

constexpr double kPi = std::numbers::pi;

}  // namespace

DemModule::DemModule(const CaseNode& node, Scene& scene)
    : scene_(scene), disks_(scene.disks), contacts_(scene.contacts) {
  density_kg_per_m3_ = node.number("density_kg_per_m3", positive());
  {
    CaseNode c = node.object("contact");
    const double factor = c.number_or("strength_factor", 1.0, positive());
    materials_.push_back(read_material(c, factor));
  }
  if (auto jn = node.object_opt("joints")) {
    materials_.push_back(read_material(jn->object("contact"), 1.0));
    for (const auto& j : jn->objects("planes")) {
      const auto p = j.numbers("point_m", 2, any_number());
      const double deg = j.number("direction_deg", between(-360, 360));
      joints_.push_back({p[0], p[1], std::cos(deg * kPi / 180), std::sin(deg * kPi / 180)});
    }
    if (joints_.empty()) jn->fail("planes", "list at least one joint plane or remove \"joints\"");
  }
  damping_ = node.number_or("local_damping", 0.0, between(0.0, 0.9));
  safety_factor_ = node.number_or("safety_factor", 0.25, {0.0, 1.0, true, false});
  reorder_every_ = static_cast<int>(node.integer_or("reorder_every_rebuilds", 32, at_least(0)));
  build_specimen(node.object("specimen"));
  double rmin = disks_.radius_m.empty() ? 0 : disks_.radius_m[0];
  for (double r : disks_.radius_m) rmin = std::min(rmin, r);
  // Half the smallest radius: measured fastest on the cracking Ø144 mm case (0.2 r_min: 108
  // rebuilds in 60 us and 5.4 s; 0.5 r_min: 43 and 4.4 s; 1.0 r_min: 21 and 4.6 s, one thread).
  skin_m_ = node.number_or("neighbour_skin_m", 0.5 * rmin, positive());
  read_loading(node.object_opt("loading") ? node.object("loading") : node);
  walls_.read(node, materials_[0], disks_);
  // For modules built after this one: the rock's normal stiffness is the default stiffness of
  // the gas-disk penalty contact (Lanari & Fakhimi 2015, Sec. 3: Kn = the disks' kn).
  scene_.published["dem.kn_pa"] = materials_[0].kn_pa;
  scene_.published["dem.local_damping"] = damping_;
  if (auto lt = node.object_opt("lab_test"))
    lab_ = std::make_unique<LabTest>(*lt, disks_, shape_, materials_[0], density_kg_per_m3_, walls_);

  // Stable step of the disk springs: sqrt(m/k) for the lightest disk and the stiffest spring
  // (the single-contact oscillator limit is 2*sqrt(m/k); several contacts and the
  // tangential-rotational coupling (effective 3*ks) lower it, see ARCHITECTURE.md).
  double kmax = 0;
  for (const auto& m : materials_) kmax = std::max({kmax, m.kn_pa, m.ks_pa});
  kmax = std::max(kmax, walls_.max_stiffness_pa());
  double mmin = std::numeric_limits<double>::infinity();
  for (double m : disks_.mass_kg) mmin = std::min(mmin, m);
  critical_dt_s_ = safety_factor_ * std::sqrt(mmin / kmax);

  damping_scratch_.assign(damping_ > 0 ? disks_.size() : 0, 0.0);
  moved_chunk_.assign((disks_.size() + kDiskChunk - 1) / kDiskChunk, 0.0);
  rebuild_neighbours(true);
  // Bonds at all initially touching pairs, cemented stress-free in the packed state.
  for (std::size_t c = 0; c < contacts_.size(); ++c) {
    const auto a = contacts_.i[c], b = contacts_.j[c];
    const double gap = std::hypot(disks_.x[b] - disks_.x[a], disks_.y[b] - disks_.y[a]) -
                       disks_.radius_m[a] - disks_.radius_m[b];
    if (gap <= bond_gap_tolerance_m_) {
      contacts_.flags[c] = kBonded | kWasBonded;
      contacts_.un_ref_m[c] = -gap;
    }
  }
  // Forces of the initial state, for the first half kick.
  external_loads(0.0);
  contact_forces();
  walls_.compute(disks_, 0.0, 0.0);
  gather();
  initial_energy_j_ = kinetic_energy() + strain_energy();
  load_power_w_ = 0.0;
  for (std::size_t k = 0; k < load_disk_.size(); ++k) {
    const auto d = load_disk_[k];
    load_power_w_ += disks_.fx_ext[d] * disks_.vx[d] + disks_.fy_ext[d] * disks_.vy[d];
  }
}

void DemModule::build_specimen(const CaseNode& n) {
  Packing pk;
  const std::string shape = n.choice("shape", {"disc", "rectangle", "list"});
  if (shape == "list") {
    // Explicit disks [[x_m, y_m, radius_m], ...], for small verification set-ups.
    const auto& list = n.raw("disks");
    if (!list.is_array() || list.empty())
      n.fail("disks", "must be a non-empty array of [x_m, y_m, radius_m]");
    for (std::size_t k = 0; k < list.size(); ++k) {
      const auto& d = list[k];
      if (!d.is_array() || d.size() != 3 || !d[0].is_number() || !d[1].is_number() ||
          !d[2].is_number() || !(d[2].get<double>() > 0))
        n.fail("disks", "element " + std::to_string(k) +
                            " must be [x_m, y_m, radius_m] with radius_m > 0, got " + d.dump());
      pk.x.push_back(d[0].get<double>());
      pk.y.push_back(d[1].get<double>());
      pk.r.push_back(d[2].get<double>());
    }
    shape_.kind = SpecimenShape::Kind::kRectangle;
    packing_stats_ = {};
    packing_stats_.disks = pk.size();
  } else {
    PackingParams p;
    if (shape == "disc") {
      p.shape.kind = SpecimenShape::Kind::kDisc;
      p.shape.diameter_m = n.number("diameter_m", positive());
      p.shape.borehole_diameter_m = n.number_or("borehole_diameter_m", 0.0, non_negative());
      if (p.shape.borehole_diameter_m >= p.shape.diameter_m)
        n.fail("borehole_diameter_m", "must be smaller than diameter_m");
    } else {
      p.shape.kind = SpecimenShape::Kind::kRectangle;
      p.shape.width_m = n.number("width_m", positive());
      p.shape.height_m = n.number("height_m", positive());
    }
    p.radius_min_m = n.number("radius_min_m", positive());
    p.radius_max_m = n.number("radius_max_m", positive());
    if (p.radius_max_m < p.radius_min_m)
      n.fail("radius_max_m", "must be >= radius_min_m");
    const double smallest =
        p.shape.kind == SpecimenShape::Kind::kDisc
            ? 0.5 * (p.shape.diameter_m - p.shape.borehole_diameter_m)
            : std::min(p.shape.width_m, p.shape.height_m);
    if (smallest < 6 * p.radius_max_m)
      n.fail("radius_max_m", "disks too large for the specimen: it must be at least 6 disk radii "
                             "across; use smaller radii or a larger specimen");
    const double est = specimen_area(p.shape) * 0.83 /
                       (kPi * (p.radius_min_m * p.radius_min_m + p.radius_min_m * p.radius_max_m +
                               p.radius_max_m * p.radius_max_m) / 3);
    if (est > 5e6)
      n.fail("radius_min_m", "would give about " + std::to_string(static_cast<long>(est)) +
                                 " disks (limit 5,000,000); use larger radii");
    p.seed = static_cast<std::uint64_t>(n.integer_or("seed", 1, at_least(0)));
    const bool cache = n.boolean_or("cache", true);
    if (cache) {
      pk = cached_packing(p, default_cache_dir(), packing_stats_);
    } else {
      pk = generate_packing(p);
      packing_stats_ = rb::dem::packing_stats(pk, p.shape);
    }
    shape_ = p.shape;
  }
  bond_gap_tolerance_m_ = n.number_or("bond_gap_tolerance_m", 1e-9, non_negative());

  // Overlapping geometry is refused: the bonded state would start loaded.
  {
    const PairList pairs = find_pairs(pk.x, pk.y, pk.r, 0.0);
    for (std::size_t k = 0; k < pairs.size(); ++k) {
      const auto a = pairs.i[k], b = pairs.j[k];
      const double ov = pk.r[a] + pk.r[b] - std::hypot(pk.x[b] - pk.x[a], pk.y[b] - pk.y[a]);
      if (ov > std::max(bond_gap_tolerance_m_, 1e-12 * pk.r[a])) {
        std::ostringstream os;
        os.precision(6);
        os << "disks " << a << " and " << b << " overlap by " << ov << " m (at " << pk.x[a]
           << ", " << pk.y[a] << "); move them apart so that they at most touch";
        n.fail(shape == "list" ? "disks" : "shape", os.str());
      }
    }
  }

  const std::size_t count = pk.size();
  disks_.resize(count);
  for (std::size_t k = 0; k < count; ++k) {
    disks_.id[k] = static_cast<std::uint32_t>(k);
    disks_.x[k] = pk.x[k];
    disks_.y[k] = pk.y[k];
    disks_.radius_m[k] = pk.r[k];
    disks_.mass_kg[k] = density_kg_per_m3_ * kPi * pk.r[k] * pk.r[k];
    disks_.inertia_kg_m2[k] = 0.5 * disks_.mass_kg[k] * pk.r[k] * pk.r[k];
  }
}

void DemModule::read_loading(const CaseNode& node) {
  if (auto bp = node.object_opt("borehole_pressure")) {
    has_pressure_ = true;
    pulse_.peak_pa = bp->number("peak_pa", positive());
    pulse_.rise_time_s = bp->number("rise_time_s", positive());
    pulse_.decay_time_s = bp->number("decay_time_s", positive());
    rays_ = static_cast<int>(bp->integer_or("rays", 4096, between(16, 1 << 20)));
    if (shape_.kind != SpecimenShape::Kind::kDisc || shape_.borehole_diameter_m <= 0)
      bp->fail("peak_pa", "a borehole pressure needs a disc specimen with borehole_diameter_m > 0");
    borehole_radius_m_ = 0.5 * shape_.borehole_diameter_m;
    setup_borehole_rays();
  }
  auto groups = [&](const char* key, bool hold) {
    if (!node.has(key)) return;
    for (const auto& g : node.objects(key)) {
      VelocityGroup vg;
      vg.region = read_region(g.object("region"));
      if (g.has("radial_velocity_m_per_s")) {
        vg.radial = true;
        vg.v_radial = g.number("radial_velocity_m_per_s", any_number());
        if (vg.region.kind != Region::Kind::kAnnulus)
          g.fail("radial_velocity_m_per_s", "needs an annulus region (its centre is the origin)");
      } else {
        const auto v = g.numbers("velocity_m_per_s", 2, any_number());
        vg.vx = v[0];
        vg.vy = v[1];
      }
      for (std::uint32_t d = 0; d < disks_.size(); ++d)
        if (vg.region.contains(disks_.x[d], disks_.y[d])) vg.disks.push_back(d);
      if (vg.disks.empty())
        g.fail("region", "selects no disk; check its coordinates against the specimen");
      for (auto d : vg.disks) {
        double vx = vg.vx, vy = vg.vy;
        if (vg.radial) {
          const double dx = disks_.x[d] - vg.region.cx, dy = disks_.y[d] - vg.region.cy;
          const double r = std::hypot(dx, dy);
          vx = r > 0 ? vg.v_radial * dx / r : 0.0;
          vy = r > 0 ? vg.v_radial * dy / r : 0.0;
        }
        disks_.vx[d] = vx;
        disks_.vy[d] = vy;
        if (hold) disks_.prescribed[d] = 1;
      }
      if (hold) prescribed_.push_back(std::move(vg));
    }
  };
  groups("initial_velocity", false);
  groups("prescribed_velocity", true);
  for (std::uint32_t d = 0; d < disks_.size(); ++d)
    if (disks_.prescribed[d]) prescribed_disks_.push_back(d);
}

void DemModule::setup_borehole_rays() {
  // Each of `rays_` rays from the borehole centre carries the force P*R*dtheta of its sector
  // to the first disk it meets: the pressure acts on the exposed wall, and the total equals
  // P times the perimeter exactly.
  const double reach = borehole_radius_m_ + 4.0 * *std::max_element(disks_.radius_m.begin(),
                                                                      disks_.radius_m.end());
  std::vector<std::uint32_t> near;
  for (std::uint32_t d = 0; d < disks_.size(); ++d)
    if (std::hypot(disks_.x[d], disks_.y[d]) - disks_.radius_m[d] < reach) near.push_back(d);
  std::vector<double> ux(disks_.size(), 0.0), uy(disks_.size(), 0.0);
  const double dtheta = 2 * kPi / rays_;
  std::size_t missed = 0;
  for (int k = 0; k < rays_; ++k) {
    const double th = (k + 0.5) * dtheta, ex = std::cos(th), ey = std::sin(th);
    double best = std::numeric_limits<double>::infinity();
    std::uint32_t hit = 0;
    for (auto d : near) {
      const double b = disks_.x[d] * ex + disks_.y[d] * ey;
      const double c = disks_.x[d] * disks_.x[d] + disks_.y[d] * disks_.y[d] -
                       disks_.radius_m[d] * disks_.radius_m[d];
      const double disc = b * b - c;
      if (disc < 0 || b <= 0) continue;
      const double s = b - std::sqrt(disc);
      if (s > 0 && s < best) {
        best = s;
        hit = d;
      }
    }
    if (!std::isfinite(best)) {
      ++missed;
      continue;
    }
    ux[hit] += ex * borehole_radius_m_ * dtheta;
    uy[hit] += ey * borehole_radius_m_ * dtheta;
  }
  if (missed > static_cast<std::size_t>(rays_ / 100))
    throw InputError("modules.dem.loading.borehole_pressure: " + std::to_string(missed) + " of " +
                     std::to_string(rays_) +
                     " rays from the borehole centre meet no disk; is the borehole inside the "
                     "specimen?");
  for (std::uint32_t d = 0; d < disks_.size(); ++d)
    if (ux[d] != 0.0 || uy[d] != 0.0) {
      load_disk_.push_back(d);
      load_ux_.push_back(ux[d]);
      load_uy_.push_back(uy[d]);
    }
}

std::uint8_t DemModule::contact_material(std::uint32_t a, std::uint32_t b) const {
  for (const auto& j : joints_) {
    const double sa = (disks_.x[a] - j.px) * j.dy - (disks_.y[a] - j.py) * j.dx;
    const double sb = (disks_.x[b] - j.px) * j.dy - (disks_.y[b] - j.py) * j.dx;
    if ((sa < 0) != (sb < 0)) return 1;
  }
  return 0;
}

void DemModule::remap_after_reorder(std::span<const std::uint32_t> new_to_old) {
  std::vector<std::uint32_t> old_to_new(new_to_old.size());
  for (std::uint32_t k = 0; k < new_to_old.size(); ++k) old_to_new[new_to_old[k]] = k;
  for (auto& d : load_disk_) d = old_to_new[d];
  for (auto& g : prescribed_)
    for (auto& d : g.disks) d = old_to_new[d];
  for (auto& d : prescribed_disks_) d = old_to_new[d];
  std::sort(prescribed_disks_.begin(), prescribed_disks_.end());
  // Loaded disks in index order, with their weights.
  std::vector<std::size_t> o(load_disk_.size());
  for (std::size_t k = 0; k < o.size(); ++k) o[k] = k;
  std::sort(o.begin(), o.end(), [&](auto p, auto q) { return load_disk_[p] < load_disk_[q]; });
  std::vector<std::uint32_t> ld;
  std::vector<double> lx, ly;
  for (auto k : o) {
    ld.push_back(load_disk_[k]);
    lx.push_back(load_ux_[k]);
    ly.push_back(load_uy_[k]);
  }
  load_disk_.swap(ld);
  load_ux_.swap(lx);
  load_uy_.swap(ly);
  // Contacts: renumber, keep i < j (flipping a pair flips the sign of its shear force), sort.
  const std::size_t nc = contacts_.size();
  for (std::size_t c = 0; c < nc; ++c) {
    auto a = old_to_new[contacts_.i[c]], b = old_to_new[contacts_.j[c]];
    if (a > b) {
      std::swap(a, b);
      // Shear force on j along t = (-ny, nx): swapping i and j reverses n and t, and the
      // force on the new j is the opposite of that on the old j: fs is unchanged.
    }
    contacts_.i[c] = a;
    contacts_.j[c] = b;
  }
  std::vector<std::uint32_t> order(nc);
  for (std::uint32_t c = 0; c < nc; ++c) order[c] = c;
  std::sort(order.begin(), order.end(), [&](auto p, auto q) {
    return contacts_.i[p] != contacts_.i[q] ? contacts_.i[p] < contacts_.i[q]
                                            : contacts_.j[p] < contacts_.j[q];
  });
  permute_store(contacts_, order);
  ++scene_.disk_order_epoch;
}

void DemModule::rebuild_neighbours(bool reorder) {
  const std::size_t n = disks_.size();
  if (reorder) {
    const double rmax = *std::max_element(disks_.radius_m.begin(), disks_.radius_m.end());
    auto order = morton_order(disks_.x, disks_.y, 2 * rmax);
    permute_store(disks_, order);
    remap_after_reorder(order);
  }
  PairList cand = find_pairs(disks_.x, disks_.y, disks_.radius_m, skin_m_);
  // Merge with the existing contacts (both sorted by (i, j)): state carries over, bonded
  // contacts are kept even beyond the cutoff so that no bond is ever lost silently.
  ContactStore merged;
  const std::size_t old_n = contacts_.size();
  merged.reserve(cand.size() + old_n / 8);
  auto push_old = [&](std::size_t c) {
    merged.i.push_back(contacts_.i[c]);
    merged.j.push_back(contacts_.j[c]);
    merged.fn.push_back(contacts_.fn[c]);
    merged.fs.push_back(contacts_.fs[c]);
    merged.un_ref_m.push_back(contacts_.un_ref_m[c]);
    merged.flags.push_back(contacts_.flags[c]);
    merged.material.push_back(contacts_.material[c]);
  };
  auto push_new = [&](std::uint32_t a, std::uint32_t b) {
    merged.i.push_back(a);
    merged.j.push_back(b);
    merged.fn.push_back(0.0);
    merged.fs.push_back(0.0);
    merged.un_ref_m.push_back(0.0);
    merged.flags.push_back(0);
    merged.material.push_back(contact_material(a, b));
  };
  std::size_t p = 0, q = 0;
  while (p < old_n || q < cand.size()) {
    const bool take_old =
        q == cand.size() ||
        (p < old_n && (contacts_.i[p] < cand.i[q] ||
                       (contacts_.i[p] == cand.i[q] && contacts_.j[p] <= cand.j[q])));
    if (take_old) {
      const bool same = q < cand.size() && contacts_.i[p] == cand.i[q] && contacts_.j[p] == cand.j[q];
      if (same || (contacts_.flags[p] & (kBonded | kTouching))) push_old(p);
      if (same) ++q;
      ++p;
    } else {
      push_new(cand.i[q], cand.j[q]);
      ++q;
    }
  }
  const std::size_t m = merged.i.size();
  merged.fx.assign(m, 0.0);
  merged.fy.assign(m, 0.0);
  contacts_ = std::move(merged);
  // Contacts are sorted by i, so a disk's i-side contacts are one contiguous range; its j-side
  // contacts are listed in increasing order.
  as_i_ = rows_of(contacts_.i, n).offset;
  as_j_ = rows_of(contacts_.j, n);
  x_ref_ = disks_.x;
  y_ref_ = disks_.y;
  block_broke_.assign((m + kContactBlock - 1) / kContactBlock, 0);
  block_dissipated_.assign(block_broke_.size(), 0.0);
  walls_.rebuild(disks_, skin_m_);
  ++rebuilds_;
}

void DemModule::update_neighbours() {
  const double limit = 0.25 * skin_m_ * skin_m_;  // (skin/2)^2
  double moved = 0.0;
  for (double m : moved_chunk_) moved = std::max(moved, m);
  if (moved > limit || !std::isfinite(moved) || walls_.moved_since_rebuild_m() > 0.5 * skin_m_)
    rebuild_neighbours(reorder_every_ > 0 && rebuilds_ % reorder_every_ == 0);
}

void DemModule::contact_forces() {
  const std::size_t nc = contacts_.size();
  const double dt = dt_s_;
  const double* X_ = disks_.x.data();
  const double* Y_ = disks_.y.data();
  const double* VX_ = disks_.vx.data();
  const double* VY_ = disks_.vy.data();
  const double* W_ = disks_.omega.data();
  const double* R_ = disks_.radius_m.data();
  const std::uint32_t* CI_ = contacts_.i.data();
  const std::uint32_t* CJ_ = contacts_.j.data();
  double* FN_ = contacts_.fn.data();
  double* FS_ = contacts_.fs.data();
  double* UREF_ = contacts_.un_ref_m.data();
  std::uint8_t* FL_ = contacts_.flags.data();
  const std::uint8_t* MAT_ = contacts_.material.data();
  double* FX_ = contacts_.fx.data();
  double* FY_ = contacts_.fy.data();
  const ContactMaterial* mats = materials_.data();
  std::uint8_t* block_broke = block_broke_.data();
  double* block_dissipated = block_dissipated_.data();
  const std::size_t blocks = block_broke_.size();
  parallel_for(
      blocks,
      [=](std::size_t b0, std::size_t b1) {
        const double* __restrict X = X_;
        const double* __restrict Y = Y_;
        const double* __restrict VX = VX_;
        const double* __restrict VY = VY_;
        const double* __restrict W = W_;
        const double* __restrict R = R_;
        const std::uint32_t* __restrict CI = CI_;
        const std::uint32_t* __restrict CJ = CJ_;
        double* __restrict FN = FN_;
        double* __restrict FS = FS_;
        double* __restrict UREF = UREF_;
        std::uint8_t* __restrict FL = FL_;
        const std::uint8_t* __restrict MAT = MAT_;
        double* __restrict FX = FX_;
        double* __restrict FY = FY_;
        for (std::size_t blk = b0; blk < b1; ++blk) {
          std::uint8_t broke = 0;
          double dissipated = 0.0;  // summed in contact order within the block
          const std::size_t end = std::min(nc, (blk + 1) * kContactBlock);
          for (std::size_t c = blk * kContactBlock; c < end; ++c) {
            const auto a = CI[c], b = CJ[c];
            const double dx = X[b] - X[a], dy = Y[b] - Y[a];
            const double d = std::sqrt(dx * dx + dy * dy);
            const double un = R[a] + R[b] - d;
            if (un - UREF[c] <= 0.0 && !(FL[c] & (kBonded | kTouching))) {
              // The common case for candidates that are apart: nothing to do.
              if (un <= 0.0) UREF[c] = 0.0;
              FX[c] = FY[c] = FS[c] = 0.0;
              continue;
            }
            ContactState s{FN[c], FS[c], UREF[c], FL[c]};
            const double inv_d = 1.0 / d;
            const double nx = dx * inv_d, ny = dy * inv_d;
            // Relative velocity of j's contact point with respect to i's, along t = (-ny, nx).
            const double vt = (VX[b] - VX[a]) * -ny + (VY[b] - VY[a]) * nx -
                              (W[a] * R[a] + W[b] * R[b]);
            const ContactGeometry g{nx, ny, un, vt * dt};
            const ContactEvent ev = update_contact(mats[MAT[c]], g, s);
            FN[c] = s.fn_n;
            FS[c] = s.fs_n;
            UREF[c] = s.un_ref_m;
            FL[c] = static_cast<std::uint8_t>(s.flags | ev.broke);
            dissipated += ev.dissipated_j;
            broke |= ev.broke;
            // Force on j: Fn along n, Fs along t.
            FX[c] = s.fn_n * nx - s.fs_n * ny;
            FY[c] = s.fn_n * ny + s.fs_n * nx;
          }
          block_broke[blk] = broke;
          block_dissipated[blk] = dissipated;
        }
      },
      4);
}

void DemModule::external_loads(double t_s) {
  if (!has_pressure_) return;
  const double p = pulse_.at(t_s);
  for (std::size_t k = 0; k < load_disk_.size(); ++k) {
    disks_.fx_ext[load_disk_[k]] = p * load_ux_[k];
    disks_.fy_ext[load_disk_[k]] = p * load_uy_[k];
  }
}

void DemModule::gather() {
  const std::size_t n = disks_.size();
  const std::uint32_t* __restrict first_i = as_i_.data();
  const std::uint32_t* __restrict off_j = as_j_.offset.data();
  const std::uint32_t* __restrict item_j = as_j_.item.data();
  const double* __restrict FX = contacts_.fx.data();
  const double* __restrict FY = contacts_.fy.data();
  const double* __restrict FS = contacts_.fs.data();
  const double* __restrict R = disks_.radius_m.data();
  const double* __restrict EX = disks_.fx_ext.data();
  const double* __restrict EY = disks_.fy_ext.data();
  double* __restrict GX = disks_.fx.data();
  double* __restrict GY = disks_.fy.data();
  double* __restrict GT = disks_.torque.data();
  // The coupling slot, when a coupling module writes it (added only then: adding zeros could
  // turn a -0.0 into +0.0 and change the state's bits).
  const bool coupled = scene_.disks_coupled;
  const double* __restrict CX = coupled ? disks_.fx_cpl.data() : nullptr;
  const double* __restrict CY = coupled ? disks_.fy_cpl.data() : nullptr;
  const double* __restrict CT = coupled ? disks_.torque_cpl.data() : nullptr;
  parallel_for(n, [=](std::size_t b, std::size_t e) {
    const std::uint32_t* __restrict fi = first_i;
    const std::uint32_t* __restrict oj = off_j;
    const std::uint32_t* __restrict it = item_j;
    const double* __restrict cfx = FX;
    const double* __restrict cfy = FY;
    const double* __restrict cfs = FS;
    const double* __restrict r = R;
    const double* __restrict ex = EX;
    const double* __restrict ey = EY;
    double* __restrict gx = GX;
    double* __restrict gy = GY;
    double* __restrict gt = GT;
    for (std::size_t d = b; d < e; ++d) {
      // Fixed order: the contacts where d is i (the stored force acts on j: subtract), then
      // those where d is j.
      double fx = 0, fy = 0, fs = 0;
      for (auto c = fi[d]; c < fi[d + 1]; ++c) {
        fx -= cfx[c];
        fy -= cfy[c];
        fs += cfs[c];
      }
      for (auto k = oj[d]; k < oj[d + 1]; ++k) {
        const auto c = it[k];
        fx += cfx[c];
        fy += cfy[c];
        fs += cfs[c];
      }
      gx[d] = fx + ex[d];
      gy[d] = fy + ey[d];
      gt[d] = -r[d] * fs;  // every contact's torque on a disk is -radius * Fs
      if (coupled) {
        gx[d] += CX[d];
        gy[d] += CY[d];
        gt[d] += CT[d];
      }
    }
  });
  walls_.add_forces(disks_);
}

void DemModule::kick(double dt) {
  const std::size_t n = disks_.size();
  const double alpha = damping_;
  const std::uint8_t* __restrict held = disks_.prescribed.data();
  const double* __restrict FX = disks_.fx.data();
  const double* __restrict FY = disks_.fy.data();
  const double* __restrict T = disks_.torque.data();
  const double* __restrict M = disks_.mass_kg.data();
  const double* __restrict I = disks_.inertia_kg_m2.data();
  double* __restrict VX = disks_.vx.data();
  double* __restrict VY = disks_.vy.data();
  double* __restrict W = disks_.omega.data();
  if (alpha == 0.0) {
      // Pointers captured by value and re-declared restrict inside: the loop then keeps them in
    // registers instead of reloading them through the closure on every iteration.
    parallel_for(n, [=](std::size_t b, std::size_t e) {
      const std::uint8_t* __restrict h = held;
      const double* __restrict fx = FX;
      const double* __restrict fy = FY;
      const double* __restrict tq = T;
      const double* __restrict m = M;
      const double* __restrict in = I;
      double* __restrict vx = VX;
      double* __restrict vy = VY;
      double* __restrict w = W;
      for (std::size_t d = b; d < e; ++d) {
        if (h[d]) continue;
        const double im = dt / m[d];
        vx[d] += fx[d] * im;
        vy[d] += fy[d] * im;
        w[d] += tq[d] * dt / in[d];
      }
    });
    return;
  }
  // Local non-viscous damping (Cundall): a force -alpha*|F|*sign(v) per degree of freedom; its
  // work (always negative) is booked as dissipated.
  double* __restrict work = damping_scratch_.data();
  parallel_for(n, [&](std::size_t b, std::size_t e) {
    auto sgn = [](double v) { return v > 0 ? 1.0 : v < 0 ? -1.0 : 0.0; };
    for (std::size_t d = b; d < e; ++d) {
      work[d] = 0.0;
      if (held[d]) continue;
      const double dfx = alpha * std::abs(FX[d]) * sgn(VX[d]);
      const double dfy = alpha * std::abs(FY[d]) * sgn(VY[d]);
      const double dtq = alpha * std::abs(T[d]) * sgn(W[d]);
      const double im = dt / M[d], ii = dt / I[d];
      // Energy the damping force takes out of this kick: the kinetic energy the undamped kick
      // would have given minus what the damped one gives.
      const double ux = VX[d] + FX[d] * im, uy = VY[d] + FY[d] * im, uw = W[d] + T[d] * ii;
      VX[d] += (FX[d] - dfx) * im;
      VY[d] += (FY[d] - dfy) * im;
      W[d] += (T[d] - dtq) * ii;
      work[d] = 0.5 * M[d] * (ux * ux + uy * uy - VX[d] * VX[d] - VY[d] * VY[d]) +
                0.5 * I[d] * (uw * uw - W[d] * W[d]);
    }
  });
  dissipated_j_ += ordered_sum(n, [&](std::size_t b, std::size_t e) {
    double s = 0;
    for (std::size_t d = b; d < e; ++d) s += work[d];
    return s;
  });
}

void DemModule::predict() {
  if (!started_) {
    // Velocities in the store are half-step velocities from here on: v(dt/2) = v(0) + a(0) dt/2.
    kick(0.5 * dt_s_);
    started_ = true;
  }
  const std::size_t n = disks_.size();
  const double dt = dt_s_;
  double* __restrict X = disks_.x.data();
  double* __restrict Y = disks_.y.data();
  double* __restrict TH = disks_.theta.data();
  const double* __restrict VX = disks_.vx.data();
  const double* __restrict VY = disks_.vy.data();
  const double* __restrict W = disks_.omega.data();
  const double* __restrict X0 = x_ref_.data();
  const double* __restrict Y0 = y_ref_.data();
  // Drift, and the largest displacement since the last rebuild for the skin check (a max:
  // independent of the partition).
  const std::size_t chunks = moved_chunk_.size();
  double* moved = moved_chunk_.data();
  parallel_for(
      chunks,
      [=](std::size_t c0, std::size_t c1) {
        double* __restrict x = X;
        double* __restrict y = Y;
        double* __restrict th = TH;
        const double* __restrict vx = VX;
        const double* __restrict vy = VY;
        const double* __restrict w = W;
        const double* __restrict x0 = X0;
        const double* __restrict y0 = Y0;
        for (std::size_t ch = c0; ch < c1; ++ch) {
          double mx = 0;
          const std::size_t end = std::min(n, (ch + 1) * kDiskChunk);
          for (std::size_t d = ch * kDiskChunk; d < end; ++d) {
            x[d] += vx[d] * dt;
            y[d] += vy[d] * dt;
            th[d] += w[d] * dt;
            const double ux = x[d] - x0[d], uy = y[d] - y0[d];
            mx = std::max(mx, ux * ux + uy * uy);
          }
          moved[ch] = mx;
        }
      },
      1);
}

void DemModule::finish_step(double t_end_s) {
  // Work of the loads, trapezoidal in time with the synchronous velocities of the end of the
  // step (v(t+dt) = v(t+dt/2) + a(t+dt) dt/2), before the kick moves them on.
  double power = 0.0;
  for (std::size_t k = 0; k < load_disk_.size(); ++k) {
    const auto d = load_disk_[k];
    power += disks_.fx_ext[d] * end_velocity(d, 0) + disks_.fy_ext[d] * end_velocity(d, 1);
  }
  // A prescribed disk is held by whatever force cancels the others: its power is -F.v.
  for (auto d : prescribed_disks_)
    power -= disks_.fx[d] * disks_.vx[d] + disks_.fy[d] * disks_.vy[d] +
             disks_.torque[d] * disks_.omega[d];
  power += walls_.power_w(t_end_s);  // the platens move at prescribed (synchronous) velocity
  external_work_j_ += 0.5 * dt_s_ * (load_power_w_ + power);
  load_power_w_ = power;
  if (scene_.disks_coupled) {
    // The coupling forces on every disk (the gas's impulse of the step), trapezoidal in time as
    // the loads; part of the external work, and kept apart as the work the coupling did.
    const double cpl = ordered_sum(disks_.size(), [&](std::size_t b, std::size_t e) {
      double p = 0.0;
      for (std::size_t d = b; d < e; ++d) {
        if (disks_.fx_cpl[d] == 0.0 && disks_.fy_cpl[d] == 0.0 && disks_.torque_cpl[d] == 0.0)
          continue;
        p += disks_.fx_cpl[d] * end_velocity(d, 0) + disks_.fy_cpl[d] * end_velocity(d, 1) +
             disks_.torque_cpl[d] * end_velocity(d, 2);
      }
      return p;
    });
    const double w = 0.5 * dt_s_ * (coupling_power_w_ + cpl);
    coupling_work_j_ += w;
    external_work_j_ += w;
    coupling_power_w_ = cpl;
  }
  // Leapfrog: the two half kicks of velocity Verlet fused into one, v(t+3dt/2) = v(t+dt/2) +
  // a(t+dt) dt (Cundall & Strack's central difference scheme).
  kick(dt_s_);
}

double DemModule::half_kicked_velocity(std::size_t d, int component, double sign) const {
  const double v = component == 0 ? disks_.vx[d] : component == 1 ? disks_.vy[d] : disks_.omega[d];
  if (!started_ || disks_.prescribed[d]) return v;
  const double f = component == 0 ? disks_.fx[d] : component == 1 ? disks_.fy[d] : disks_.torque[d];
  const double inertia = component == 2 ? disks_.inertia_kg_m2[d] : disks_.mass_kg[d];
  return v + sign * 0.5 * dt_s_ * f / inertia;
}

void DemModule::collect_cracks(double t_s) {
  for (std::size_t blk = 0; blk < block_broke_.size(); ++blk) {
    if (!block_broke_[blk]) continue;
    const std::size_t end = std::min(contacts_.size(), (blk + 1) * kContactBlock);
    for (std::size_t c = blk * kContactBlock; c < end; ++c) {
      const std::uint8_t f = contacts_.flags[c];
      if (!(f & (kBrokeTensile | kBrokeShear))) continue;
      contacts_.flags[c] = static_cast<std::uint8_t>(f & ~(kBrokeTensile | kBrokeShear));
      const auto a = contacts_.i[c], b = contacts_.j[c];
      const double dx = disks_.x[b] - disks_.x[a], dy = disks_.y[b] - disks_.y[a];
      const double d = std::hypot(dx, dy);
      const double nx = dx / d, ny = dy / d;
      const double un = disks_.radius_m[a] + disks_.radius_m[b] - d;
      const double lever = disks_.radius_m[a] - 0.5 * un;
      pending_.t.push_back(t_s);
      pending_.x.push_back(disks_.x[a] + lever * nx);
      pending_.y.push_back(disks_.y[a] + lever * ny);
      pending_.angle.push_back(std::atan2(nx, -ny));  // along t: perpendicular to the centre line
      pending_.length.push_back(2.0 * std::min(disks_.radius_m[a], disks_.radius_m[b]));
      const bool tensile = f & kBrokeTensile;
      pending_.type.push_back(tensile ? 1.0 : 2.0);
      const bool gas = disks_.gas_touched[a] || disks_.gas_touched[b];
      pending_.gas.push_back(gas ? 1.0 : 0.0);
      if (gas) (tensile ? gas_tensile_cracks_ : gas_shear_cracks_)++;
      pending_.id_i.push_back(disks_.id[a]);
      pending_.id_j.push_back(disks_.id[b]);
      (tensile ? tensile_cracks_ : shear_cracks_)++;
    }
    block_broke_[blk] = 0;
  }
  // Energy dissipated this step (friction slip and failing bonds): per-block sums of the
  // force task, added in block order.
  for (double d : block_dissipated_) dissipated_j_ += d;
}

void DemModule::check_health(double t_s) {
  const std::size_t n = disks_.size();
  const double worst = ordered_max(n, [&](std::size_t b, std::size_t e) {
    double m = 0;
    for (std::size_t d = b; d < e; ++d) {
      const double v2 = disks_.vx[d] * disks_.vx[d] + disks_.vy[d] * disks_.vy[d];
      if (!std::isfinite(v2) || !std::isfinite(disks_.x[d]) || !std::isfinite(disks_.y[d]))
        return std::numeric_limits<double>::infinity();
      m = std::max(m, v2);
    }
    return m;
  });
  constexpr double kSpeedLimit = 1e5;  // m/s: far beyond any physical disk speed here
  // Energy: kinetic + strain + dissipated may exceed the initial energy plus the work of the
  // loads only by the integration error (< 1 % in stable runs); an unstable step makes it grow
  // without bound.
  constexpr double kEnergyLimit = 0.2;
  // The scale has a floor (a thousandth of the energy of one bond per disk at its strength) so
  // that round-off of a system nearly at rest is not taken for a blow-up.
  const auto& rock = materials_[0];
  const double floor_j = 1e-3 * static_cast<double>(n) * 0.5 * rock.nb_n_per_m *
                         rock.nb_n_per_m / rock.kn_pa;
  const double total = kinetic_energy() + strain_energy() + dissipated_energy();
  const double energy_err = (total - initial_energy_j_ - external_work_j_) /
                            std::max({initial_energy_j_, external_work_j_, total, floor_j});
  const bool energy_bad = !(energy_err < kEnergyLimit);
  if (worst > kSpeedLimit * kSpeedLimit || energy_bad) {
    // Name the fastest disk (the first non-finite one if any).
    std::size_t bad = 0;
    double fastest = -1;
    for (std::size_t d = 0; d < n; ++d) {
      const double v2 = disks_.vx[d] * disks_.vx[d] + disks_.vy[d] * disks_.vy[d];
      if (!std::isfinite(v2) || !std::isfinite(disks_.x[d])) {
        bad = d;
        break;
      }
      if (v2 > fastest) {
        fastest = v2;
        bad = d;
      }
    }
    std::ostringstream os;
    os.precision(4);
    os << "dem: disk " << disks_.id[bad] << " at (" << disks_.x[bad] << ", " << disks_.y[bad]
       << ") m has speed " << std::hypot(disks_.vx[bad], disks_.vy[bad]) << " m/s at t = " << t_s
       << " s";
    if (energy_bad) os << " and the energy balance is off by " << 100 * energy_err << " %";
    os << ": the integration is unstable; lower time.dt_s or use \"auto\"";
    throw NumericalStop(os.str());
  }
}

void DemModule::attach(StepGraph& g) {
  g.add(Stage::kPredict, "dem.predict", {"disks.force", "disks.velocity"},
        {"disks.position", "disks.velocity"}, [this](const StepContext&) { predict(); });
  g.add(Stage::kGrid, "dem.neighbours", {"disks.position"}, {"contacts.pairs", "disks.order"},
        [this](const StepContext&) { update_neighbours(); });
  g.add(Stage::kForces, "dem.contact_forces",
        {"disks.position", "disks.velocity", "contacts.pairs"}, {"contacts.forces"},
        [this](const StepContext&) { contact_forces(); });
  g.add(Stage::kForces, "dem.loads", {}, {"disks.external_force"},
        [this](const StepContext& c) { external_loads(c.t_s + dt_s_); });
  if (!walls_.empty())
    g.add(Stage::kForces, "dem.walls", {"disks.position", "disks.velocity"}, {"dem.walls_forces"},
          [this](const StepContext& c) { walls_.compute(disks_, c.t_s + dt_s_, dt_s_); });
  g.add(Stage::kGather, "dem.gather", {"contacts.forces", "dem.walls_forces", "disks.coupling_force"},
        {"disks.force"},
        [this](const StepContext&) { gather(); });
  g.add(Stage::kIntegrate, "dem.kick", {"disks.force", "disks.external_force", "disks.coupling_force"},
        {"disks.velocity"}, [this](const StepContext& c) { finish_step(c.t_s + dt_s_); });
  g.add(Stage::kDiagnostics, "dem.cracks_health", {"contacts.forces", "disks.velocity"},
        {"dem.crack_log"}, [this](const StepContext& c) {
          collect_cracks(c.t_s + dt_s_);
          if (c.step % 32 == 0) check_health(c.t_s + dt_s_);
        });
  if (lab_)
    g.add(Stage::kOutput, "dem.lab_test", {"disks.position", "dem.walls_forces", "dem.crack_log"},
          {"dem.lab_curve"}, [this](const StepContext& c) {
            lab_->record(disks_, scene_.disk_order_epoch, walls_, c.t_s + dt_s_, dt_s_,
                         tensile_cracks_, shear_cracks_);
          });
}

std::string DemModule::stop_reason() const { return lab_ ? lab_->stop_reason() : std::string(); }

std::unique_ptr<Module> make_dem_module(const CaseNode& node, Scene& scene) {
  return std::make_unique<DemModule>(node, scene);
}

}  // namespace rb::dem
