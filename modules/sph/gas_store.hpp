#pragma once
// Structure-of-arrays store of gas particles (SI units, plane problem of unit thickness:
// masses are kg per metre of thickness, densities kg/m^3).
//
// Indices [0, count) are gas particles. Indices [count, total()) are boundary images (mirror
// copies across reflecting walls, periodic copies) that the solver appends and refreshes; they
// are not part of the state: output, hashing, totals and coupling modules use [0, count) only.
//
// Between the predict and integrate stages of a step, vx/vy and u hold the predicted
// end-of-step values v* = v^n + dt a^n, u* = u^n + dt du^n (the ones the forces are computed
// with); after integrate they hold v^{n+1}, u^{n+1}. fx_ext/fy_ext are zeroed by predict and
// may be added to by a coupling stage before integrate; they enter as a_ext = f_ext / m.
#include <cstddef>
#include <cstdint>
#include <vector>

namespace rb::sph {

struct GasStore {
  std::size_t count = 0;  ///< number of gas particles; images follow

  std::vector<std::uint64_t> id;        ///< stable identity (survives reordering)
  std::vector<std::uint32_t> material;  ///< index into the solver's EOS list
  std::vector<double> x, y;             ///< position, m
  std::vector<double> vx, vy;           ///< velocity, m/s
  std::vector<double> m;                ///< mass, kg (per metre of thickness)
  std::vector<double> h;                ///< smoothing length, m
  std::vector<double> rho;              ///< summation density, kg/m^3
  std::vector<double> u;                ///< specific internal energy, J/kg
  std::vector<double> p;                ///< pressure, Pa
  std::vector<double> cs;               ///< sound speed, m/s
  std::vector<double> omega;            ///< grad-h factor Omega (Price 2012 Eq. 29), 1
  std::vector<double> ax, ay;           ///< hydrodynamic acceleration, m/s^2
  std::vector<double> du;               ///< du/dt, W/kg
  std::vector<double> fx_ext, fy_ext;   ///< external force from coupling, N (per metre)
  std::vector<double> alpha;            ///< artificial viscosity coefficient (switch state)
  std::vector<double> div_v;            ///< velocity divergence, 1/s
  std::vector<double> curl_v;           ///< velocity curl (z component), 1/s

  std::size_t total() const { return x.size(); }

  /// Calls v(name, vector) for every per-particle field, so permutation, resizing, hashing and
  /// frame output are written once.
  template <class V>
  void visit_fields(V&& v) {
    v("id", id);
    v("material", material);
    v("x", x);
    v("y", y);
    v("vx", vx);
    v("vy", vy);
    v("m", m);
    v("h", h);
    v("rho", rho);
    v("u", u);
    v("p", p);
    v("cs", cs);
    v("omega", omega);
    v("ax", ax);
    v("ay", ay);
    v("du", du);
    v("fx_ext", fx_ext);
    v("fy_ext", fy_ext);
    v("alpha", alpha);
    v("div_v", div_v);
    v("curl_v", curl_v);
  }

  void resize(std::size_t n) {
    visit_fields([n](const char*, auto& f) { f.resize(n); });
  }

  /// Appends one particle with zeroed derived fields; returns its index.
  std::size_t add(double x0, double y0, double vx0, double vy0, double mass, double h0,
                  double u0, std::uint32_t mat = 0) {
    const std::size_t i = x.size();
    resize(i + 1);
    id[i] = i;
    material[i] = mat;
    x[i] = x0;
    y[i] = y0;
    vx[i] = vx0;
    vy[i] = vy0;
    m[i] = mass;
    h[i] = h0;
    u[i] = u0;
    rho[i] = 0.0;
    omega[i] = 1.0;
    count = i + 1;
    return i;
  }
};

}  // namespace rb::sph
