#include "modules/dem/walls.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <sstream>

#include "engine/errors.hpp"
#include "engine/output.hpp"

namespace rb::dem {

double Wall::seat_gap_of(std::uint32_t id) const {
  auto it = std::lower_bound(seats.begin(), seats.end(), id,
                             [](const auto& p, std::uint32_t v) { return p.first < v; });
  return it != seats.end() && it->first == id ? it->second : 0.0;
}

std::size_t Wall::touching() const {
  std::size_t n = 0;
  for (auto f : flags) n += (f & kTouching) ? 1 : 0;
  return n;
}

std::vector<std::pair<std::uint32_t, double>> exposed_disks(const DiskStore& disks, double px,
                                                            double py, double nx, double ny,
                                                            double s_lo, double s_hi,
                                                            double max_gap_m) {
  const double tx = -ny, ty = nx;
  struct Near {
    std::uint32_t k;
    double s, depth, r;  // along the line, centre depth below it, radius
  };
  std::vector<Near> near;
  for (std::uint32_t k = 0; k < disks.size(); ++k) {
    const double qx = disks.x[k] - px, qy = disks.y[k] - py;
    const double depth = qx * nx + qy * ny;
    if (depth - disks.radius_m[k] < max_gap_m)
      near.push_back({k, qx * tx + qy * ty, depth, disks.radius_m[k]});
  }
  std::sort(near.begin(), near.end(), [](const Near& a, const Near& b) { return a.s < b.s; });
  double rmax = 0;
  for (const auto& d : near) rmax = std::max(rmax, d.r);
  std::vector<std::pair<std::uint32_t, double>> out;
  for (std::size_t a = 0; a < near.size(); ++a) {
    const Near& c = near[a];
    if (c.s < s_lo || c.s > s_hi) continue;
    const double gap = c.depth - c.r;
    bool blocked = false;
    // Only disks within rmax along the line can cross the ray.
    for (std::size_t b = a; b-- > 0 && c.s - near[b].s < rmax && !blocked;) {
      const double e = c.s - near[b].s;
      if (e < near[b].r) blocked = near[b].depth - std::sqrt(near[b].r * near[b].r - e * e) < gap;
    }
    for (std::size_t b = a + 1; b < near.size() && near[b].s - c.s < rmax && !blocked; ++b) {
      const double e = near[b].s - c.s;
      if (e < near[b].r) blocked = near[b].depth - std::sqrt(near[b].r * near[b].r - e * e) < gap;
    }
    if (!blocked) out.emplace_back(c.k, std::max(gap, 0.0));
  }
  std::sort(out.begin(), out.end());
  return out;
}

void Walls::read(const CaseNode& node, const ContactMaterial& rock, const DiskStore& disks) {
  if (!node.has("walls")) return;
  const auto list = node.objects("walls");
  for (std::size_t k = 0; k < list.size(); ++k) {
    const CaseNode& n = list[k];
    Wall w;
    w.name = n.string_or("name", "wall" + std::to_string(k));
    const auto a = n.numbers("from_m", 2, any_number()), b = n.numbers("to_m", 2, any_number());
    w.ax = a[0];
    w.ay = a[1];
    w.bx = b[0];
    w.by = b[1];
    if (n.has("velocity_m_per_s")) {
      const auto v = n.numbers("velocity_m_per_s", 2, any_number());
      w.vx = v[0];
      w.vy = v[1];
    }
    w.ramp_time_s = n.number_or("ramp_time_s", 0.0, non_negative());
    w.material = rock;
    w.material.kn_pa = n.number_or("kn_pa", rock.kn_pa, positive());
    w.material.ks_pa = n.number_or("ks_pa", rock.ks_pa, positive());
    w.material.friction = n.number_or("friction", rock.friction, non_negative());
    const bool snap = n.boolean_or("snap_to_specimen", false);
    const bool seat = n.boolean_or("seat", false);
    const double half =
        n.number_or("seat_half_width_m", std::numeric_limits<double>::infinity(), positive());
    if (!seat && n.has("seat_half_width_m"))
      n.fail("seat_half_width_m", "only applies with \"seat\": true");
    if (std::hypot(w.bx - w.ax, w.by - w.ay) <= 0)
      n.fail("to_m", "must differ from from_m (a wall is a segment of non-zero length)");
    add(std::move(w), disks, snap, seat, half, n.path());
  }
}

std::size_t Walls::add(Wall w, const DiskStore& disks, bool snap, bool seat,
                       double seat_half_width_m, const std::string& where) {
  w.length_m = std::hypot(w.bx - w.ax, w.by - w.ay);
  w.ux = (w.bx - w.ax) / w.length_m;
  w.uy = (w.by - w.ay) / w.length_m;
  // The normal points to the side of the disks' centroid.
  double cx = 0, cy = 0;
  for (std::size_t k = 0; k < disks.size(); ++k) {
    cx += disks.x[k];
    cy += disks.y[k];
  }
  cx /= std::max<std::size_t>(disks.size(), 1);
  cy /= std::max<std::size_t>(disks.size(), 1);
  w.nx = -w.uy;
  w.ny = w.ux;
  if ((cx - w.ax) * w.nx + (cy - w.ay) * w.ny < 0) {
    w.nx = -w.nx;
    w.ny = -w.ny;
  }
  if (snap) {
    double gap = std::numeric_limits<double>::infinity();
    for (std::size_t k = 0; k < disks.size(); ++k) {
      const double qx = disks.x[k] - w.ax, qy = disks.y[k] - w.ay;
      const double s = qx * w.ux + qy * w.uy;
      if (s < 0 || s > w.length_m) continue;
      gap = std::min(gap, qx * w.nx + qy * w.ny - disks.radius_m[k]);
    }
    if (!std::isfinite(gap))
      throw InputError(where + ": no disk lies in front of wall \"" + w.name +
                       "\"; place the segment alongside the specimen");
    w.ax += gap * w.nx;
    w.ay += gap * w.ny;
    w.bx += gap * w.nx;
    w.by += gap * w.ny;
  }
  // Refuse walls that start inside the specimen: they would start with a shock.
  for (std::size_t k = 0; k < disks.size(); ++k) {
    const double qx = disks.x[k] - w.ax, qy = disks.y[k] - w.ay;
    const double s = std::clamp(qx * w.ux + qy * w.uy, 0.0, w.length_m);
    const double ov = disks.radius_m[k] - std::hypot(qx - s * w.ux, qy - s * w.uy);
    if (ov > 1e-9 * disks.radius_m[k]) {
      std::ostringstream os;
      os.precision(6);
      os << where << ": wall \"" << w.name << "\" overlaps disk " << disks.id[k] << " by " << ov
         << " m; move it out of the specimen or set \"snap_to_specimen\": true";
      throw InputError(os.str());
    }
  }
  if (seat) {
    double rmax = 0;
    for (double r : disks.radius_m) rmax = std::max(rmax, r);
    const double mid = 0.5 * w.length_m;
    // s of exposed_disks runs along (-ny, nx): map the window around the middle onto it.
    const double sign = (-w.ny) * w.ux + w.nx * w.uy;  // +1 or -1
    const double s_mid = sign * mid;
    const double half = std::min(seat_half_width_m, 0.5 * w.length_m);
    const auto faced =
        exposed_disks(disks, w.ax, w.ay, w.nx, w.ny, s_mid - half, s_mid + half, 6.0 * rmax);
    for (const auto& [k, gap] : faced) w.seats.emplace_back(disks.id[k], gap);
    std::sort(w.seats.begin(), w.seats.end());
    if (w.seats.empty())
      throw InputError(where + ": wall \"" + w.name + "\" has no exposed disk to seat");
  }
  walls_.push_back(std::move(w));
  return walls_.size() - 1;
}

double Walls::max_stiffness_pa() const {
  double k = 0;
  for (const auto& w : walls_) k = std::max({k, w.material.kn_pa, w.material.ks_pa});
  return k;
}

double Walls::moved_since_rebuild_m() const {
  double m = 0;
  for (const auto& w : walls_) m = std::max(m, std::hypot(w.dx - w.dx_ref, w.dy - w.dy_ref));
  return m;
}

void Walls::rebuild(const DiskStore& disks, double skin_m) {
  for (auto& w : walls_) {
    const double ax = w.ax + w.dx, ay = w.ay + w.dy;
    // Old state by disk id.
    std::vector<std::uint32_t> order(w.disk_id.size());
    std::iota(order.begin(), order.end(), 0u);
    std::sort(order.begin(), order.end(),
              [&](auto p, auto q) { return w.disk_id[p] < w.disk_id[q]; });
    std::vector<std::uint32_t> disk, disk_id;
    std::vector<double> seat, fn, fs;
    std::vector<std::uint8_t> flags;
    for (std::uint32_t k = 0; k < disks.size(); ++k) {
      const double qx = disks.x[k] - ax, qy = disks.y[k] - ay;
      const double s = std::clamp(qx * w.ux + qy * w.uy, 0.0, w.length_m);
      const double dist = std::hypot(qx - s * w.ux, qy - s * w.uy);
      const double g0 = w.seats.empty() ? 0.0 : w.seat_gap_of(disks.id[k]);
      if (dist - disks.radius_m[k] - g0 >= skin_m) continue;
      disk.push_back(k);
      disk_id.push_back(disks.id[k]);
      seat.push_back(g0);
      auto it =
          std::lower_bound(order.begin(), order.end(), disks.id[k],
                           [&](std::uint32_t c, std::uint32_t id) { return w.disk_id[c] < id; });
      if (it != order.end() && w.disk_id[*it] == disks.id[k]) {
        fn.push_back(w.fn[*it]);
        fs.push_back(w.fs[*it]);
        flags.push_back(w.flags[*it]);
      } else {
        fn.push_back(0.0);
        fs.push_back(0.0);
        flags.push_back(0);
      }
    }
    w.disk = std::move(disk);
    w.disk_id = std::move(disk_id);
    w.seat_gap_m = std::move(seat);
    w.fn = std::move(fn);
    w.fs = std::move(fs);
    w.flags = std::move(flags);
    const std::size_t n = w.disk.size();
    w.fx.assign(n, 0.0);
    w.fy.assign(n, 0.0);
    w.torque.assign(n, 0.0);
    w.dissipated_j.assign(n, 0.0);
    w.dx_ref = w.dx;
    w.dy_ref = w.dy;
  }
}

void Walls::compute(const DiskStore& disks, double t_s, double dt_s) {
  for (auto& w : walls_) {
    const double reach = ramp_distance(t_s, w.ramp_time_s);
    w.dx = w.vx * reach;
    w.dy = w.vy * reach;
    const double vf = ramp_speed(t_s - 0.5 * dt_s, w.ramp_time_s);  // half-step velocity
    const double wvx = w.vx * vf, wvy = w.vy * vf;
    const double ax = w.ax + w.dx, ay = w.ay + w.dy;
    double sum_x = 0, sum_y = 0, dissipated = 0;
    for (std::size_t c = 0; c < w.disk.size(); ++c) {
      const auto k = w.disk[c];
      const double r = disks.radius_m[k];
      const double qx = disks.x[k] - ax, qy = disks.y[k] - ay;
      const double s = std::clamp(qx * w.ux + qy * w.uy, 0.0, w.length_m);
      const double ex = qx - s * w.ux, ey = qy - s * w.uy;
      const double dist = std::sqrt(ex * ex + ey * ey);
      const double un = r - dist + w.seat_gap_m[c];
      if (un <= 0.0 && !(w.flags[c] & kTouching)) {
        w.fx[c] = w.fy[c] = w.torque[c] = w.dissipated_j[c] = 0.0;
        continue;
      }
      // Normal from the wall to the disk: the wall's own normal along its face (and for
      // seated disks, whose cap is flat), the direction to the end point beyond it.
      double nx = w.nx, ny = w.ny;
      const bool on_face = s > 0.0 && s < w.length_m;
      if (!on_face && dist > 0.0) {
        nx = ex / dist;
        ny = ey / dist;
      }
      const double tx = -ny, ty = nx;
      const double vt = (disks.vx[k] - wvx) * tx + (disks.vy[k] - wvy) * ty - disks.omega[k] * r;
      ContactState st{w.fn[c], w.fs[c], 0.0, static_cast<std::uint8_t>(w.flags[c] & kTouching)};
      const ContactEvent ev = update_contact(w.material, {nx, ny, un, vt * dt_s}, st);
      w.fn[c] = st.fn_n;
      w.fs[c] = st.fs_n;
      w.flags[c] = st.flags;
      w.fx[c] = st.fn_n * nx - st.fs_n * ny;
      w.fy[c] = st.fn_n * ny + st.fs_n * nx;
      w.torque[c] = -r * st.fs_n;
      w.dissipated_j[c] = ev.dissipated_j;
      sum_x += w.fx[c];
      sum_y += w.fy[c];
      dissipated += ev.dissipated_j;
    }
    w.force_x = -sum_x;
    w.force_y = -sum_y;
    dissipated_j_ += dissipated;
  }
}

void Walls::add_forces(DiskStore& disks) const {
  for (const auto& w : walls_)
    for (std::size_t c = 0; c < w.disk.size(); ++c) {
      const auto k = w.disk[c];
      disks.fx[k] += w.fx[c];
      disks.fy[k] += w.fy[c];
      disks.torque[k] += w.torque[c];
    }
}

double Walls::power_w(double t_s) const {
  double p = 0;
  for (const auto& w : walls_) {
    const double vf = ramp_speed(t_s, w.ramp_time_s);
    p -= (w.force_x * w.vx + w.force_y * w.vy) * vf;
  }
  return p;
}

double Walls::strain_energy() const {
  double e = 0;
  for (const auto& w : walls_)
    for (std::size_t c = 0; c < w.disk.size(); ++c)
      if (w.flags[c] & kTouching) e += contact_energy(w.material, w.fn[c], w.fs[c]);
  return e;
}

void Walls::declare_output(ResultFile& out) const {
  for (const auto& w : walls_) {
    const std::string p = "dem.wall." + w.name + ".";
    out.add_series_column(p + "force_x_n_per_m", "N/m");
    out.add_series_column(p + "force_y_n_per_m", "N/m");
    out.add_series_column(p + "displacement_x_m", "m");
    out.add_series_column(p + "displacement_y_m", "m");
    out.add_series_column(p + "touching", "1");
  }
}

void Walls::sample_series(std::vector<double>& row) const {
  for (const auto& w : walls_) {
    row.push_back(w.force_x);
    row.push_back(w.force_y);
    row.push_back(w.dx);
    row.push_back(w.dy);
    row.push_back(static_cast<double>(w.touching()));
  }
}

void Walls::hash(StateHasher& h) const {
  for (const auto& w : walls_) {
    h.add_value(w.dx);
    h.add_value(w.dy);
    h.add_value(w.force_x);
    h.add_value(w.force_y);
  }
}

}  // namespace rb::dem
