#include "modules/dem/packing.hpp"

#include <algorithm>
#include <atomic>
#include <unistd.h>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <numbers>
#include <queue>
#include <random>
#include <sstream>
#include <stdexcept>

#include <hdf5.h>

#include "engine/grid.hpp"
#include "engine/soa.hpp"

namespace rb::dem {
namespace {

constexpr int kAlgorithmVersion = 4;  // bump when the generator changes its output

// Uniform radii from a standardised engine (mt19937_64's output sequence is fixed by the C++
// standard; the distributions of the library are not), so packings are the same everywhere.
class RadiusSource {
 public:
  RadiusSource(std::uint64_t seed, double lo, double hi) : gen_(seed), lo_(lo), hi_(hi) {}
  double next() {
    const double u = static_cast<double>(gen_() >> 11) * 0x1.0p-53;
    return lo_ + (hi_ - lo_) * u;
  }

 private:
  std::mt19937_64 gen_;
  double lo_, hi_;
};

// Spatial hash of placed disks for overlap queries.
class PlacedGrid {
 public:
  PlacedGrid(double extent, double cell) : cell_(cell), x0_(-extent) {
    n_ = static_cast<std::int64_t>(2 * extent / cell) + 1;
    head_.assign(static_cast<std::size_t>(n_ * n_), -1);
  }
  void insert(std::int32_t k, double x, double y) {
    const auto c = index(x, y);
    if (c < 0) return;
    if (next_.size() <= static_cast<std::size_t>(k)) next_.resize(k + 1, -1);
    next_[k] = head_[c];
    head_[c] = k;
  }
  template <class F>
  void near(double x, double y, F&& f) const {
    const std::int64_t cx = cx_of(x), cy = cx_of(y);
    for (std::int64_t gy = std::max<std::int64_t>(cy - 1, 0); gy <= std::min(cy + 1, n_ - 1); ++gy)
      for (std::int64_t gx = std::max<std::int64_t>(cx - 1, 0); gx <= std::min(cx + 1, n_ - 1);
           ++gx)
        for (std::int32_t k = head_[gx + n_ * gy]; k >= 0; k = next_[k]) f(k);
  }

 private:
  std::int64_t cx_of(double v) const { return static_cast<std::int64_t>((v - x0_) / cell_); }
  std::int64_t index(double x, double y) const {
    const auto cx = cx_of(x), cy = cx_of(y);
    if (cx < 0 || cy < 0 || cx >= n_ || cy >= n_) return -1;
    return cx + n_ * cy;
  }
  double cell_, x0_;
  std::int64_t n_;
  std::vector<std::int32_t> head_, next_;
};

double extent_of(const SpecimenShape& s) {
  if (s.kind == SpecimenShape::Kind::kDisc) return 0.5 * s.diameter_m;
  return 0.5 * std::hypot(s.width_m, s.height_m);
}

bool inside(const SpecimenShape& s, double x, double y, double r) {
  if (s.kind == SpecimenShape::Kind::kDisc) {
    const double d = std::hypot(x, y);
    return d + r <= 0.5 * s.diameter_m && d - r >= 0.5 * s.borehole_diameter_m;
  }
  return std::abs(x) + r <= 0.5 * s.width_m && std::abs(y) + r <= 0.5 * s.height_m;
}

}  // namespace

double specimen_area(const SpecimenShape& s) {
  if (s.kind == SpecimenShape::Kind::kDisc)
    return 0.25 * std::numbers::pi *
           (s.diameter_m * s.diameter_m - s.borehole_diameter_m * s.borehole_diameter_m);
  return s.width_m * s.height_m;
}

Packing generate_packing(const PackingParams& p) {
  const double extent = extent_of(p.shape) + 2 * p.radius_max_m;
  RadiusSource radii(p.seed, p.radius_min_m, p.radius_max_m);
  std::vector<double> px, py, pr;
  std::vector<std::int32_t> nxt, prv;
  std::vector<std::uint8_t> in_front;
  std::vector<std::uint8_t> failures;
  PlacedGrid grid(extent + 4 * p.radius_max_m, 2 * p.radius_max_m);
  auto add = [&](double x, double y, double r) {
    const auto k = static_cast<std::int32_t>(px.size());
    px.push_back(x);
    py.push_back(y);
    pr.push_back(r);
    nxt.push_back(-1);
    prv.push_back(-1);
    in_front.push_back(1);
    failures.push_back(0);
    grid.insert(k, x, y);
    return k;
  };

  // Three mutually tangent disks, counter-clockwise: the outside of the front lies to the
  // right of each step prev -> next.
  {
    const double r0 = radii.next(), r1 = radii.next(), r2 = radii.next();
    const double d01 = r0 + r1, d02 = r0 + r2, d12 = r1 + r2;
    const double a = (d02 * d02 - d12 * d12 + d01 * d01) / (2 * d01);
    const double h = std::sqrt(std::max(d02 * d02 - a * a, 0.0));
    add(0.0, 0.0, r0);
    add(d01, 0.0, r1);
    add(a, h, r2);
    // Centre the seed triangle on the origin.
    const double cx = (d01 + a) / 3, cy = h / 3;
    for (int k = 0; k < 3; ++k) {
      px[k] -= cx;
      py[k] -= cy;
    }
    grid = PlacedGrid(extent + 4 * p.radius_max_m, 2 * p.radius_max_m);
    for (int k = 0; k < 3; ++k) grid.insert(k, px[k], py[k]);
    nxt = {1, 2, 0};
    prv = {2, 0, 1};
  }

  using Entry = std::pair<double, std::int32_t>;
  std::priority_queue<Entry, std::vector<Entry>, std::greater<>> front_queue;
  for (std::int32_t k = 0; k < 3; ++k) front_queue.push({std::hypot(px[k], py[k]), k});

  auto unlink_between = [&](std::int32_t a, std::int32_t c) {
    // Removes the disks strictly between a and c (forwards) from the front.
    for (std::int32_t k = nxt[a]; k != c; k = nxt[k]) in_front[k] = 0;
    nxt[a] = c;
    prv[c] = a;
  };
  constexpr int kWalk = 256;
  const double tol = 1e-12 * p.radius_min_m;
  double r = radii.next();
  std::vector<std::int32_t> hits;
  // Overlaps of a trial disk (cx, cy, rr) with the placed disks other than the two it rests on:
  // front disks go to `hits`, the most deeply overlapped interior one to `interior`.
  auto probe = [&](double cx, double cy, double rr, std::int32_t s1, std::int32_t s2,
                   std::int32_t& interior) {
    hits.clear();
    interior = -1;
    double deepest = 0;
    grid.near(cx, cy, [&](std::int32_t k) {
      if (k == s1 || k == s2) return;
      const double ox = px[k] - cx, oy = py[k] - cy, reach = pr[k] + rr - tol;
      const double d2 = ox * ox + oy * oy;
      if (d2 >= reach * reach) return;
      if (in_front[k]) {
        hits.push_back(k);
      } else if (reach - std::sqrt(d2) > deepest) {
        deepest = reach - std::sqrt(d2);
        interior = k;
      }
    });
  };
  auto insert_after = [&](std::int32_t a, double cx, double cy) {
    const std::int32_t b = nxt[a];
    const std::int32_t n = add(cx, cy, r);
    nxt[a] = n;
    prv[n] = a;
    nxt[n] = b;
    prv[b] = n;
    front_queue.push({std::hypot(cx, cy), n});
    r = radii.next();
  };
  // Centre of a disk of radius rr tangent to disks u and v on the side away from the centre;
  // false if they are too far apart.
  auto tangent_outward = [&](std::int32_t u, std::int32_t v, double rr, double& cx, double& cy) {
    const double dx = px[v] - px[u], dy = py[v] - py[u], d = std::hypot(dx, dy);
    const double ru = pr[u] + rr, rv = pr[v] + rr;
    if (!(d < ru + rv) || d <= std::abs(ru - rv)) return false;
    const double along = (ru * ru - rv * rv + d * d) / (2 * d);
    const double h = std::sqrt(std::max(ru * ru - along * along, 0.0));
    const double ex = dx / d, ey = dy / d;
    const double x1 = px[u] + along * ex + h * ey, y1 = py[u] + along * ey - h * ex;
    const double x2 = px[u] + along * ex - h * ey, y2 = py[u] + along * ey + h * ex;
    const bool first = x1 * x1 + y1 * y1 >= x2 * x2 + y2 * y2;
    cx = first ? x1 : x2;
    cy = first ? y1 : y2;
    return true;
  };
  // Gives up on a after a few radii: the front closes over it, leaving a void.
  auto fail_at = [&](std::int32_t a) {
    if (++failures[a] > 4) {
      in_front[a] = 0;
      nxt[prv[a]] = nxt[a];
      prv[nxt[a]] = prv[a];
    }
    r = radii.next();
  };
  // The disk to grow from is drawn among the kChoice front disks nearest the centre. Always
  // taking the nearest one makes the front sweep round in a spiral and leaves a spiral seam of
  // missing bonds that cracks then follow; the random choice breaks it up into short,
  // randomly oriented seams while the front stays round.
  constexpr int kChoice = 12;
  std::mt19937_64 chooser(p.seed ^ 0x9e3779b97f4a7c15ull);
  std::vector<Entry> cand;
  while (!front_queue.empty()) {
    cand.clear();
    while (!front_queue.empty() && static_cast<int>(cand.size()) < kChoice) {
      const Entry e = front_queue.top();
      front_queue.pop();
      if (in_front[e.second]) cand.push_back(e);
    }
    if (cand.empty()) break;
    const Entry pick = cand[chooser() % cand.size()];
    for (const auto& e : cand) front_queue.push(e);
    const double dist = pick.first;
    const std::int32_t a = pick.second;
    if (cand.front().first > extent) break;  // the whole front lies outside the region to fill
    if (dist > extent) continue;
    const std::int32_t b = nxt[a];
    const double dx = px[b] - px[a], dy = py[b] - py[a];
    const double d = std::hypot(dx, dy);
    const double ra = pr[a] + r, rb = pr[b] + r;
    const double ex = dx / d, ey = dy / d;
    double cx, cy;
    if (d < ra + rb) {
      const double along = (ra * ra - rb * rb + d * d) / (2 * d);
      const double h = std::sqrt(std::max(ra * ra - along * along, 0.0));
      cx = px[a] + along * ex + h * ey;
      cy = py[a] + along * ey - h * ex;
    } else {
      // The gap a-b is wider than this disk. Closing the front over such gaps left voids that
      // the following layers continued into seams of missing bonds; instead the gap is filled
      // on the line a-b: by the disk that touches both when its radius is allowed, else by this
      // disk touching a, which narrows the gap (never to a sliver: that would leave a pair
      // nearly touching but unbonded).
      const double gap = d - pr[a] - pr[b];
      if (gap <= 2 * p.radius_max_m) {
        r = 0.5 * gap;
      } else if (gap - 2 * r < p.radius_min_m) {
        r = std::max(p.radius_min_m, 0.5 * (gap - p.radius_min_m));
      }
      cx = px[a] + (pr[a] + r) * ex;
      cy = py[a] + (pr[a] + r) * ey;
    }
    std::int32_t interior = -1;
    probe(cx, cy, r, a, b, interior);
    if (hits.empty() && interior < 0) {
      insert_after(a, cx, cy);
      continue;
    }
    if (hits.empty()) {
      // Only a disk already behind the front is in the way (the front was cut over it and it
      // stands out): rest the new disk on a and that disk, or on that disk and b, rather than
      // give up the place.
      bool placed = false;
      for (int side = 0; side < 2 && !placed; ++side) {
        const std::int32_t u = side == 0 ? a : interior, v = side == 0 ? interior : b;
        double qx, qy;
        std::int32_t other = -1;
        if (!tangent_outward(u, v, r, qx, qy)) continue;
        probe(qx, qy, r, u, v, other);
        if (hits.empty() && other < 0) {
          insert_after(a, qx, qy);
          placed = true;
        }
      }
      if (!placed) fail_at(a);
      continue;
    }
    // The overlapping front disk closest along the front decides how the front is cut.
    auto is_hit = [&](std::int32_t k) {
      return std::find(hits.begin(), hits.end(), k) != hits.end();
    };
    int fwd = -1, bwd = -1;
    std::int32_t fwd_k = -1, bwd_k = -1;
    {
      std::int32_t k = nxt[b];
      for (int s = 0; s < kWalk && k != a; ++s, k = nxt[k])
        if (is_hit(k)) {
          fwd = s;
          fwd_k = k;
          break;
        }
      k = prv[a];
      for (int s = 0; s < kWalk && k != b; ++s, k = prv[k])
        if (is_hit(k)) {
          bwd = s;
          bwd_k = k;
          break;
        }
    }
    if (fwd >= 0 && (bwd < 0 || fwd <= bwd)) {
      unlink_between(a, fwd_k);  // next try: tangent to a and the hit disk
    } else if (bwd >= 0) {
      unlink_between(bwd_k, b);  // next try: tangent to the hit disk and b (a leaves the front)
    } else {
      fail_at(a);  // only front disks far along it overlap: a defect of the front near a
    }
  }

  Packing out;
  for (std::size_t k = 0; k < px.size(); ++k)
    if (inside(p.shape, px[k], py[k], pr[k])) {
      out.x.push_back(px[k]);
      out.y.push_back(py[k]);
      out.r.push_back(pr[k]);
    }
  return out;
}

PackingStats packing_stats(const Packing& pk, const SpecimenShape& s) {
  PackingStats st;
  st.disks = pk.size();
  double area = 0, rsum = 0;
  for (double r : pk.r) {
    area += std::numbers::pi * r * r;
    rsum += r;
  }
  st.solid_fraction = area / specimen_area(s);
  st.mean_radius_m = pk.size() ? rsum / pk.size() : 0.0;
  const PairList pairs = find_pairs(pk.x, pk.y, pk.r, 1e-9);
  double fxx = 0, fxy = 0, fyy = 0;
  std::size_t touching = 0;
  for (std::size_t k = 0; k < pairs.size(); ++k) {
    const auto a = pairs.i[k], b = pairs.j[k];
    const double dx = pk.x[b] - pk.x[a], dy = pk.y[b] - pk.y[a], d = std::hypot(dx, dy);
    const double ov = pk.r[a] + pk.r[b] - d;
    st.max_overlap_m = std::max(st.max_overlap_m, ov);
    if (ov >= -1e-9) {
      ++touching;
      fxx += dx * dx / (d * d);
      fxy += dx * dy / (d * d);
      fyy += dy * dy / (d * d);
    }
  }
  st.coordination = pk.size() ? 2.0 * static_cast<double>(touching) / pk.size() : 0.0;
  const double tr = fxx + fyy, diff = std::sqrt((fxx - fyy) * (fxx - fyy) + 4 * fxy * fxy);
  st.fabric_anisotropy = tr > 0 ? diff / tr : 0.0;
  return st;
}

std::filesystem::path default_cache_dir() {
  if (const char* c = std::getenv("ROCKBLAST_CACHE"); c && *c) return c;
  if (const char* c = std::getenv("XDG_CACHE_HOME"); c && *c)
    return std::filesystem::path(c) / "rockblast";
  if (const char* c = std::getenv("HOME"); c && *c)
    return std::filesystem::path(c) / ".cache" / "rockblast";
  return std::filesystem::temp_directory_path() / "rockblast-cache";
}

namespace {

std::string cache_key(const PackingParams& p) {
  StateHasher h;
  h.add_value(kAlgorithmVersion);
  h.add_value(static_cast<int>(p.shape.kind));
  h.add_value(p.shape.diameter_m);
  h.add_value(p.shape.borehole_diameter_m);
  h.add_value(p.shape.width_m);
  h.add_value(p.shape.height_m);
  h.add_value(p.radius_min_m);
  h.add_value(p.radius_max_m);
  h.add_value(p.seed);
  std::ostringstream os;
  os << "packing-" << std::hex << h.value() << ".h5";
  return os.str();
}

bool read_cache(const std::filesystem::path& file, Packing& pk) {
  if (!std::filesystem::exists(file)) return false;
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  hid_t f = H5Fopen(file.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  if (f < 0) return false;
  bool ok = true;
  auto read = [&](const char* name, std::vector<double>& v) {
    hid_t d = H5Dopen2(f, name, H5P_DEFAULT);
    if (d < 0) {
      ok = false;
      return;
    }
    hid_t s = H5Dget_space(d);
    hsize_t n = 0;
    H5Sget_simple_extent_dims(s, &n, nullptr);
    v.resize(n);
    if (n && H5Dread(d, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data()) < 0) ok = false;
    H5Sclose(s);
    H5Dclose(d);
  };
  read("x_m", pk.x);
  read("y_m", pk.y);
  read("radius_m", pk.r);
  H5Fclose(f);
  return ok && pk.x.size() == pk.y.size() && pk.x.size() == pk.r.size() && !pk.x.empty();
}

void write_cache(const std::filesystem::path& file, const Packing& pk) {
  std::error_code ec;
  std::filesystem::create_directories(file.parent_path(), ec);
  // A name of its own per writer: runs started together (a test suite, a parameter sweep) may
  // pack the same specimen at once; each writes its own file and the rename is atomic.
  static std::atomic<unsigned> counter{0};
  auto tmp = file;
  tmp += ".tmp." + std::to_string(::getpid()) + "." + std::to_string(counter++);
  hid_t f = H5Fcreate(tmp.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
  if (f < 0) return;  // an unwritable cache only costs time
  auto write = [&](const char* name, const std::vector<double>& v) {
    hsize_t n = v.size();
    hid_t s = H5Screate_simple(1, &n, nullptr);
    hid_t d = H5Dcreate2(f, name, H5T_NATIVE_DOUBLE, s, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    H5Dwrite(d, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data());
    H5Dclose(d);
    H5Sclose(s);
  };
  write("x_m", pk.x);
  write("y_m", pk.y);
  write("radius_m", pk.r);
  H5Fclose(f);
  std::filesystem::rename(tmp, file, ec);
  if (ec) std::filesystem::remove(tmp, ec);
}

}  // namespace

Packing cached_packing(const PackingParams& p, const std::filesystem::path& dir,
                       PackingStats& stats) {
  const auto file = dir / cache_key(p);
  Packing pk;
  if (read_cache(file, pk)) {
    stats = packing_stats(pk, p.shape);
    stats.from_cache = true;
    return pk;
  }
  const auto t0 = std::chrono::steady_clock::now();
  pk = generate_packing(p);
  const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  write_cache(file, pk);
  stats = packing_stats(pk, p.shape);
  stats.seconds = secs;
  return pk;
}

}  // namespace rb::dem
