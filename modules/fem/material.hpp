#pragma once
// Element materials of the FEM module: each law is a small pure function of the element's local
// state and strain increment, shared by the one element loop in model.cpp.
//
// Plane strain (unit thickness): the in-plane strain increment is (xx, yy, xy) with xy the tensor
// (half engineering) shear component, d_eps_zz = 0, and the stress keeps sigma_zz, which the
// von Mises yield condition needs (for incompressible plastic flow sigma_zz tends to the mean of
// the in-plane normal stresses).
#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <string>

namespace rb::fem {

enum class MaterialKind : std::uint8_t {
  kElastic,    // isotropic linear (hypo)elastic
  kJ2Plastic,  // elastic-perfectly-plastic, von Mises yield, radial return
};

struct Material {
  MaterialKind kind = MaterialKind::kElastic;
  double density_kg_per_m3 = 0.0;
  double youngs_modulus_pa = 0.0;
  double poisson_ratio = 0.0;
  double yield_stress_pa = 0.0;  // kJ2Plastic only (uniaxial yield stress sigma_y)
  /// kappa of the hourglass stiffness (model.cpp): 1 gives a rectangular element the exact
  /// plane-strain bending stiffness along its axes, 0 switches hourglass control off. Default 1
  /// for elastic materials; 0.1 for plastic ones, because the stiffness is elastic and a
  /// plastically flowing element would otherwise keep stiffening (a thick cylinder at 3 %
  /// expansion on an 8 x 16 mesh read 2.4 % above its limit pressure with kappa = 1, 0.6 % with
  /// 0.1).
  double hourglass_coefficient = 1.0;
  // Derived moduli (filled by make_material).
  double shear_modulus_pa = 0.0;      // mu = E / (2 (1 + nu))
  double lame_lambda_pa = 0.0;        // lambda = E nu / ((1 + nu)(1 - 2 nu))
  double bulk_modulus_pa = 0.0;       // K = lambda + 2 mu / 3
  double p_wave_modulus_pa = 0.0;     // M = lambda + 2 mu: dilatational speed c = sqrt(M / rho)
  double hourglass_modulus_pa = 0.0;  // (4/3) E / (1 - nu^2): plane-strain bending, see model.cpp

  double dilatational_speed_m_per_s() const {
    return std::sqrt(p_wave_modulus_pa / density_kg_per_m3);
  }
};

/// Validates and completes a material. Throws std::invalid_argument naming the bad parameter.
inline Material make_material(MaterialKind kind, double density_kg_per_m3, double youngs_modulus_pa,
                              double poisson_ratio, double yield_stress_pa = 0.0) {
  auto bad = [](const std::string& what, double v, const std::string& need) {
    throw std::invalid_argument("material " + what + ": must be " + need + ", got " +
                                std::to_string(v));
  };
  if (!(density_kg_per_m3 > 0.0)) bad("density_kg_per_m3", density_kg_per_m3, "> 0");
  if (!(youngs_modulus_pa > 0.0)) bad("youngs_modulus_pa", youngs_modulus_pa, "> 0");
  if (!(poisson_ratio > -1.0 && poisson_ratio < 0.5))
    bad("poisson_ratio", poisson_ratio, "in (-1, 0.5)");
  if (kind == MaterialKind::kJ2Plastic && !(yield_stress_pa > 0.0))
    bad("yield_stress_pa", yield_stress_pa, "> 0");
  Material m;
  m.kind = kind;
  m.density_kg_per_m3 = density_kg_per_m3;
  m.youngs_modulus_pa = youngs_modulus_pa;
  m.poisson_ratio = poisson_ratio;
  m.yield_stress_pa = yield_stress_pa;
  m.hourglass_coefficient = kind == MaterialKind::kJ2Plastic ? 0.1 : 1.0;
  m.shear_modulus_pa = youngs_modulus_pa / (2.0 * (1.0 + poisson_ratio));
  m.lame_lambda_pa =
      youngs_modulus_pa * poisson_ratio / ((1.0 + poisson_ratio) * (1.0 - 2.0 * poisson_ratio));
  m.bulk_modulus_pa = m.lame_lambda_pa + 2.0 * m.shear_modulus_pa / 3.0;
  m.p_wave_modulus_pa = m.lame_lambda_pa + 2.0 * m.shear_modulus_pa;
  m.hourglass_modulus_pa = 4.0 / 3.0 * youngs_modulus_pa / (1.0 - poisson_ratio * poisson_ratio);
  return m;
}

/// Cauchy stress of a plane-strain element (Pa).
struct Stress {
  double xx = 0.0, yy = 0.0, xy = 0.0, zz = 0.0;
};

/// In-plane strain increment (xy is the tensor component, half the engineering shear).
struct StrainIncrement {
  double xx = 0.0, yy = 0.0, xy = 0.0;
};

/// Hooke's law on increments, plane strain: d_sigma = lambda tr(d_eps) I + 2 mu d_eps, with
/// d_eps_zz = 0 so d_sigma_zz = lambda (d_eps_xx + d_eps_yy).
inline void elastic_increment(const Material& m, const StrainIncrement& de, Stress& s) {
  const double lam_ev = m.lame_lambda_pa * (de.xx + de.yy);
  const double two_mu = 2.0 * m.shear_modulus_pa;
  s.xx += lam_ev + two_mu * de.xx;
  s.yy += lam_ev + two_mu * de.yy;
  s.zz += lam_ev;
  s.xy += two_mu * de.xy;
}

/// Elastic-perfectly-plastic von Mises law, radial return (Wilkins 1964; Simo & Hughes,
/// "Computational Inelasticity" 1998, Box 3.1 with zero hardening). Elastic trial stress, then,
/// if the von Mises stress q = sqrt(3 J2) exceeds sigma_y, the deviator is scaled back onto the
/// yield surface: s <- s * sigma_y / q, the pressure is kept. Returns the increment of equivalent
/// plastic strain d_eps_p = (q_trial - sigma_y) / (3 mu); the plastic work per unit volume of the
/// increment is exactly sigma_y * d_eps_p (the returned stress is on the surface and the plastic
/// flow is along its deviator).
inline double j2_increment(const Material& m, const StrainIncrement& de, Stress& s) {
  elastic_increment(m, de, s);
  const double p = (s.xx + s.yy + s.zz) / 3.0;
  const double sxx = s.xx - p, syy = s.yy - p, szz = s.zz - p, sxy = s.xy;
  const double j2 = 0.5 * (sxx * sxx + syy * syy + szz * szz) + sxy * sxy;
  if (!(3.0 * j2 > m.yield_stress_pa * m.yield_stress_pa)) return 0.0;
  const double q = std::sqrt(3.0 * j2);
  const double scale = m.yield_stress_pa / q;
  s.xx = p + scale * sxx;
  s.yy = p + scale * syy;
  s.zz = p + scale * szz;
  s.xy = scale * sxy;
  return (q - m.yield_stress_pa) / (3.0 * m.shear_modulus_pa);
}

/// Von Mises equivalent stress sqrt(3 J2) of a plane-strain stress (Pa).
inline double von_mises_pa(const Stress& s) {
  const double p = (s.xx + s.yy + s.zz) / 3.0;
  const double sxx = s.xx - p, syy = s.yy - p, szz = s.zz - p;
  return std::sqrt(1.5 * (sxx * sxx + syy * syy + szz * szz) + 3.0 * s.xy * s.xy);
}

/// Elastic strain energy per unit volume held by a stress state: the complementary energy
/// s:s / (4 mu) + p^2 / (2 K) of isotropic elasticity (J/m^3).
inline double elastic_energy_density(const Material& m, const Stress& s) {
  const double p = (s.xx + s.yy + s.zz) / 3.0;
  const double sxx = s.xx - p, syy = s.yy - p, szz = s.zz - p;
  const double ss = sxx * sxx + syy * syy + szz * szz + 2.0 * s.xy * s.xy;
  return ss / (4.0 * m.shear_modulus_pa) + p * p / (2.0 * m.bulk_modulus_pa);
}

/// The element law dispatch used by the element loop: one switch, no virtual call.
inline double material_increment(const Material& m, const StrainIncrement& de, Stress& s) {
  if (m.kind == MaterialKind::kJ2Plastic) return j2_increment(m, de, s);
  elastic_increment(m, de, s);
  return 0.0;
}

}  // namespace rb::fem
