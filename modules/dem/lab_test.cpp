#include "modules/dem/lab_test.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <sstream>

#include "engine/errors.hpp"
#include "engine/output.hpp"

namespace rb::dem {
namespace {

constexpr double kPi = std::numbers::pi;

// Least-squares slope of y against x.
double slope(const std::vector<double>& x, const std::vector<double>& y) {
  const double n = static_cast<double>(x.size());
  if (x.size() < 2) return std::numeric_limits<double>::quiet_NaN();
  double mx = 0, my = 0;
  for (std::size_t k = 0; k < x.size(); ++k) {
    mx += x[k] / n;
    my += y[k] / n;
  }
  double sxy = 0, sxx = 0;
  for (std::size_t k = 0; k < x.size(); ++k) {
    sxy += (x[k] - mx) * (y[k] - my);
    sxx += (x[k] - mx) * (x[k] - mx);
  }
  return sxx > 0 ? sxy / sxx : std::numeric_limits<double>::quiet_NaN();
}

std::string fmt(double v, int precision = 4) {
  std::ostringstream os;
  os.precision(precision);
  os << v;
  return os.str();
}

}  // namespace

LabTest::LabTest(const CaseNode& n, const DiskStore& disks, const SpecimenShape& shape,
                 const ContactMaterial& rock, double density_kg_per_m3, Walls& walls) {
  const std::string kind = n.choice("kind", {"uniaxial", "brazilian"});
  kind_ = kind == "uniaxial" ? Kind::kUniaxial : Kind::kBrazilian;
  if (kind_ == Kind::kUniaxial && shape.kind != SpecimenShape::Kind::kRectangle)
    n.fail("kind", "a uniaxial test needs a rectangular specimen (specimen.shape \"rectangle\")");
  if (kind_ == Kind::kBrazilian &&
      (shape.kind != SpecimenShape::Kind::kDisc || shape.borehole_diameter_m > 0))
    n.fail("kind", "a Brazilian test needs a disc specimen without a borehole");
  if (disks.size() < 10) n.fail("kind", "the specimen has fewer than 10 disks");
  strain_rate_ = n.number("strain_rate_per_s", positive());
  stop_fraction_ = n.number_or("stop_below_fraction_of_peak", 0.7, {0.0, 1.0, true, true});
  min_cracks_ = static_cast<std::size_t>(n.integer_or("min_cracks_before_stop", 20, at_least(0)));
  record_strain_ = n.number_or("record_strain_step", 2e-6, positive());
  if (kind_ == Kind::kBrazilian) {
    jaw_arc_deg_ = n.number_or("jaw_arc_deg", 10.0, {0.0, 90.0, true, false});
    failure_drop_ = n.number_or("failure_drop_fraction", 0.05, {0.0, 1.0, true, true});
  }

  double x0 = std::numeric_limits<double>::infinity(), x1 = -x0, y0 = x0, y1 = -x0, rmax = 0;
  for (std::size_t k = 0; k < disks.size(); ++k) {
    const double r = disks.radius_m[k];
    x0 = std::min(x0, disks.x[k] - r);
    x1 = std::max(x1, disks.x[k] + r);
    y0 = std::min(y0, disks.y[k] - r);
    y1 = std::max(y1, disks.y[k] + r);
    rmax = std::max(rmax, r);
  }
  xc_ = 0.5 * (x0 + x1);
  yc_ = 0.5 * (y0 + y1);
  w0_ = x1 - x0;

  ContactMaterial platen = rock;
  if (auto p = n.object_opt("platen")) {
    platen.kn_pa = p->number_or("kn_pa", rock.kn_pa, positive());
    platen.ks_pa = p->number_or("ks_pa", rock.ks_pa, positive());
    platen.friction = p->number_or("friction", rock.friction, non_negative());
  }
  // Platens twice as wide as the specimen (room for its lateral expansion), just outside it,
  // then snapped onto it and seated.
  const double half_len = kind_ == Kind::kUniaxial ? w0_ : 0.5 * w0_;
  const double span = y1 - y0;
  Wall bottom, top;
  bottom.name = "bottom";
  top.name = "top";
  bottom.ax = top.ax = xc_ - half_len;
  bottom.bx = top.bx = xc_ + half_len;
  bottom.ay = bottom.by = y0 - 0.01 * span;
  top.ay = top.by = y1 + 0.01 * span;
  bottom.material = top.material = platen;
  const double seat_half = kind_ == Kind::kUniaxial
                               ? std::numeric_limits<double>::infinity()
                               : 0.5 * w0_ * std::sin(0.5 * jaw_arc_deg_ * kPi / 180.0);
  bottom_ = walls.add(bottom, disks, true, true, seat_half, n.path());
  top_ = walls.add(top, disks, true, true, seat_half, n.path());
  h0_ = walls[top_].ay - walls[bottom_].ay;
  const double v = strain_rate_ * h0_ / 2;
  // Ramp: by default five transits of a wave at sqrt(kn/rho) over the specimen, so that the
  // platens' start does not ring through the curve.
  const double c0 = std::sqrt(rock.kn_pa / density_kg_per_m3);
  ramp_time_s_ = n.number_or("ramp_time_s", 5.0 * h0_ / c0, non_negative());
  for (std::size_t w : {bottom_, top_}) {
    walls[w].ramp_time_s = ramp_time_s_;
    walls[w].vx = 0.0;
    walls[w].vy = w == bottom_ ? v : -v;
  }

  if (kind_ == Kind::kUniaxial) {
    // Gauges: disks exposed on each side within the middle half of the height.
    const double q = 0.25 * h0_;
    for (const auto& [k, gap] : exposed_disks(disks, x0, yc_, 1.0, 0.0, -q, q, 6 * rmax)) {
      left_id_.push_back(disks.id[k]);
      left_x0_.push_back(disks.x[k]);
    }
    for (const auto& [k, gap] : exposed_disks(disks, x1, yc_, -1.0, 0.0, -q, q, 6 * rmax)) {
      right_id_.push_back(disks.id[k]);
      right_x0_.push_back(disks.x[k]);
    }
    if (left_id_.empty() || right_id_.empty())
      n.fail("kind", "found no disk on a side of the specimen for the lateral strain");
  }
  map_ids(disks);
}

void LabTest::map_ids(const DiskStore& disks) {
  std::uint32_t max_id = 0;
  for (auto id : disks.id) max_id = std::max(max_id, id);
  index_of_id_.assign(static_cast<std::size_t>(max_id) + 1, 0);
  for (std::uint32_t k = 0; k < disks.size(); ++k) index_of_id_[disks.id[k]] = k;
}

void LabTest::record(const DiskStore& disks, std::uint64_t epoch, const Walls& walls, double t_s,
                     double dt_s, std::size_t tensile, std::size_t shear) {
  if (epoch != epoch_) {
    map_ids(disks);
    epoch_ = epoch;
  }
  if (block_steps_ == 0)
    block_steps_ = std::max<std::int64_t>(1, std::llround(record_strain_ / (strain_rate_ * dt_s)));
  const Wall& bot = walls[bottom_];
  const Wall& top = walls[top_];
  LabCurvePoint p;
  p.t_s = t_s;
  const double h = h0_ + top.dy - bot.dy;
  p.axial_strain = (h0_ - h) / h0_;
  p.force_n_per_m = 0.5 * (top.force_y - bot.force_y);
  p.stress_pa =
      kind_ == Kind::kUniaxial ? p.force_n_per_m / w0_ : 2.0 * p.force_n_per_m / (kPi * h0_);
  if (kind_ == Kind::kUniaxial) {
    double left = 0, right = 0;
    for (std::size_t k = 0; k < left_id_.size(); ++k)
      left += disks.x[index_of_id_[left_id_[k]]] - left_x0_[k];
    for (std::size_t k = 0; k < right_id_.size(); ++k)
      right += disks.x[index_of_id_[right_id_[k]]] - right_x0_[k];
    p.lateral_strain = (right / static_cast<double>(right_id_.size()) -
                        left / static_cast<double>(left_id_.size())) /
                       w0_;
  }
  p.tensile_cracks = static_cast<double>(tensile);
  p.shear_cracks = static_cast<double>(shear);
  last_ = p;

  sum_.axial_strain += p.axial_strain;
  sum_.stress_pa += p.stress_pa;
  sum_.lateral_strain += p.lateral_strain;
  sum_.force_n_per_m += p.force_n_per_m;
  if (++in_block_ < block_steps_) return;
  const double inv = 1.0 / static_cast<double>(in_block_);
  LabCurvePoint avg;
  avg.t_s = t_s;
  avg.axial_strain = sum_.axial_strain * inv;
  avg.stress_pa = sum_.stress_pa * inv;
  avg.lateral_strain = sum_.lateral_strain * inv;
  avg.force_n_per_m = sum_.force_n_per_m * inv;
  avg.tensile_cracks = p.tensile_cracks;
  avg.shear_cracks = p.shear_cracks;
  sum_ = {};
  in_block_ = 0;
  curve_.push_back(avg);
  if (avg.stress_pa > curve_[peak_].stress_pa) peak_ = curve_.size() - 1;
  const double peak = curve_[peak_].stress_pa;
  if (stop_reason_.empty() && peak > 0 && avg.stress_pa < stop_fraction_ * peak &&
      tensile + shear >= min_cracks_) {
    stop_reason_ = std::string("dem.lab_test: the ") +
                   (kind_ == Kind::kUniaxial ? "axial stress" : "Brazilian load") + " fell below " +
                   fmt(100 * stop_fraction_, 3) + " % of its peak (" + fmt(peak * 1e-6) +
                   " MPa at strain " + fmt(curve_[peak_].axial_strain) + ")";
  }
}

void LabTest::declare_output(ResultFile& out) {
  out.add_series_column("dem.lab.axial_strain", "1");
  out.add_series_column(
      kind_ == Kind::kUniaxial ? "dem.lab.axial_stress_pa" : "dem.lab.tensile_stress_pa", "Pa");
  out.add_series_column("dem.lab.lateral_strain", "1");
  out.add_series_column("dem.lab.platen_force_n_per_m", "N/m");
  log_ = out.add_log("lab_curve");
  for (const auto& [name, unit] : std::vector<std::pair<std::string, std::string>>{
           {"time_s", "s"},
           {"axial_strain", "1"},
           {"stress_pa",
            kind_ == Kind::kUniaxial ? "Pa (axial stress)" : "Pa (2F/(pi D t), Brazilian)"},
           {"lateral_strain", "1"},
           {"platen_force_n_per_m", "N/m"},
           {"tensile_cracks", "1"},
           {"shear_cracks", "1"}})
    out.add_log_column(log_, name, unit);
}

void LabTest::sample_series(std::vector<double>& row) const {
  row.push_back(last_.axial_strain);
  row.push_back(last_.stress_pa);
  row.push_back(last_.lateral_strain);
  row.push_back(last_.force_n_per_m);
}

void LabTest::write_events(ResultFile& out) {
  if (written_ == curve_.size()) return;
  const std::size_t n = curve_.size() - written_;
  std::vector<std::vector<double>> cols(7, std::vector<double>(n));
  for (std::size_t k = 0; k < n; ++k) {
    const auto& p = curve_[written_ + k];
    cols[0][k] = p.t_s;
    cols[1][k] = p.axial_strain;
    cols[2][k] = p.stress_pa;
    cols[3][k] = p.lateral_strain;
    cols[4][k] = p.force_n_per_m;
    cols[5][k] = p.tensile_cracks;
    cols[6][k] = p.shear_cracks;
  }
  std::vector<std::span<const double>> spans(cols.begin(), cols.end());
  out.append_log(log_, spans);
  written_ = curve_.size();
}

nlohmann::json LabTest::results(const DiskStore& disks, const ContactStore& contacts) const {
  nlohmann::json j;
  j["kind"] = kind_ == Kind::kUniaxial ? "uniaxial" : "brazilian";
  j["strain_rate_per_s"] = strain_rate_;
  j["ramp_time_s"] = ramp_time_s_;
  j["curve_points"] = curve_.size();
  j["peak_passed"] = !stop_reason_.empty();
  if (curve_.empty()) return j;
  const auto& pk = curve_[peak_];
  j["strain_at_peak"] = pk.axial_strain;
  j["cracks_at_peak"] = pk.tensile_cracks + pk.shear_cracks;
  if (kind_ == Kind::kUniaxial) {
    j["initial_height_m"] = h0_;
    j["initial_width_m"] = w0_;
    j["ucs_pa"] = pk.stress_pa;
    // Secant at half the peak, on the rising branch.
    const double half = 0.5 * pk.stress_pa;
    for (std::size_t k = 0; k <= peak_; ++k) {
      if (curve_[k].stress_pa < half) continue;
      double e = curve_[k].axial_strain, l = curve_[k].lateral_strain;
      if (k > 0) {
        const auto& a = curve_[k - 1];
        const auto& b = curve_[k];
        const double f = (half - a.stress_pa) / (b.stress_pa - a.stress_pa);
        e = a.axial_strain + f * (b.axial_strain - a.axial_strain);
        l = a.lateral_strain + f * (b.lateral_strain - a.lateral_strain);
      }
      j["youngs_modulus_pa"] = half / e;
      j["poissons_ratio"] = l / e;
      j["strain_at_half_peak"] = e;
      break;
    }
    std::vector<double> ea, sa, el;
    for (std::size_t k = 0; k <= peak_; ++k)
      if (curve_[k].stress_pa >= 0.1 * pk.stress_pa && curve_[k].stress_pa <= half) {
        ea.push_back(curve_[k].axial_strain);
        sa.push_back(curve_[k].stress_pa);
        el.push_back(curve_[k].lateral_strain);
      }
    j["tangent_youngs_modulus_pa"] = slope(ea, sa);
    j["tangent_poissons_ratio"] = slope(ea, el);
    j["definitions"] = {
        {"youngs_modulus_pa", "secant at 50 % of the peak axial stress"},
        {"poissons_ratio", "secant at 50 % of the peak: lateral over axial strain"},
        {"tangent_youngs_modulus_pa", "least-squares slope over 10..50 % of the peak"},
        {"lateral_strain",
         "mean x-displacement of the disks exposed on each side, middle half of the height"}};
  } else {
    // The failure load is the first maximum after which the load falls by more than
    // failure_drop_fraction: the central split. A disc whose first split arrests can carry
    // more afterwards, wedged between the jaws, but that is no longer its tensile strength
    // (and taking the later maximum would make sigma_t jump between realisations).
    std::size_t fail = peak_;
    double top = -std::numeric_limits<double>::infinity();
    std::size_t at = 0;
    for (std::size_t k = 0; k < curve_.size(); ++k) {
      if (curve_[k].stress_pa > top) {
        top = curve_[k].stress_pa;
        at = k;
      } else if (curve_[k].stress_pa < (1.0 - failure_drop_) * top) {
        fail = at;
        break;
      }
    }
    const auto& f = curve_[fail];
    j["strain_at_peak"] = f.axial_strain;
    j["cracks_at_peak"] = f.tensile_cracks + f.shear_cracks;
    j["diameter_m"] = h0_;
    j["peak_force_n_per_m"] = f.force_n_per_m;
    j["tensile_strength_pa"] = f.stress_pa;
    j["max_stress_pa"] = pk.stress_pa;
    // Where the bonds broke: the split of a Brazilian disc runs along the loaded diameter.
    std::size_t broken = 0, central = 0;
    for (std::size_t c = 0; c < contacts.size(); ++c) {
      if (!(contacts.flags[c] & kWasBonded) || (contacts.flags[c] & kBonded)) continue;
      const auto a = contacts.i[c], b = contacts.j[c];
      const double x = 0.5 * (disks.x[a] + disks.x[b]);
      ++broken;
      if (std::abs(x - xc_) <= 0.1 * h0_) ++central;
    }
    j["broken_bonds"] = broken;
    j["central_band_fraction"] = broken ? static_cast<double>(central) / broken : 0.0;
    j["definitions"] = {
        {"tensile_strength_pa",
         "2 F/(pi D t), t = 1 m, F the first maximum of the load followed by a drop of more "
         "than failure_drop_fraction (the split)"},
        {"central_band_fraction", "share of broken bonds within 0.1 D of the loaded diameter"}};
  }
  return j;
}

}  // namespace rb::dem
