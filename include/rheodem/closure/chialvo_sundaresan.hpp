// rheodem/closure/chialvo_sundaresan.hpp — beyond the thesis: a soft-particle
// rheology spanning the quasi-static, intermediate and inertial regimes, in the structure of
// Chialvo, Sun & Sundaresan 2012 (PRE 85, 021305, "Bridging the rheology of granular flows in
// three regimes").
//
// Why: at fixed ν a hard-sphere closure (KTGF, μ(I), FSM) gives either p ∝ γ̇² or rate
// independence; the thesis' failing case (Fig. 4.12, ν = 0.62, μ_p = 0.1, τ and P ∝ γ̇ⁿ,
// 0 < n < 2) is a particle-softness effect controlled by γ̂ = γ̇ √(ρ_s d³/k_n) = 1/√k*.
//
// Variables: p̂ = p d/k_n, γ̂ = |γ̇| √(ρ_s d³/k_n), Δφ = ν − φ_c(μ_p). Asymptotes
//   quasi-static  (Δφ > 0, γ̂ → 0):  p̂_qs  = a_qs(μ_p) Δφ^{2/3}
//   intermediate  (Δφ = 0):          p̂_int = a_int γ̂^{1/2}          (friction-independent)
//   inertial      (Δφ < 0, γ̂ → 0):  p̂_I   = a_I γ̂² |Δφ|^{−2}        (Bagnold)
// blended as  p̂ = p̂_qs + p̂_int (Δφ ≥ 0)  and  p̂ = (1/p̂_I + 1/p̂_int)^{−1} (Δφ < 0),
// with p̂_I scaled by a restitution factor F(e, μ_p) of ours (params; 1 at the calibration's e),
// continuous at Δφ = 0 (p̂_qs → 0, p̂_I → ∞). Stress ratio μ = μ_c(μ_p) + dmu/(1 + (I0/I)^m)
// with I = |γ̇| d/√(p/ρ_s); σ = p I − μ p 2S/|γ̇|.
//
// STATUS OF THE CONSTANTS (docs/physics.md has the sources and the numbers):
//  - from the paper's abstract (ar5iv 1201.5862): three regimes; collapse with powers of |Δφ|;
//    φ_c depends on μ_p; at φ_c the p–γ̇ relation is friction-independent; a blended model.
//  - from a third-party implementation of the paper (S. Schneiderbauer's OpenFOAM frictional
//    stress model "ChialvoEtAl", citing PRE 85, 021305): the exponents 2/3, 1/2, 2, the
//    additive blend above φ_c and the harmonic one below, p̂_I = b² γ̂²/Δφ² (a_I = b²), and a
//    μ(I) law with exponent m = 3/2. That code reads every constant from a case dictionary, so
//    no published value of a_qs, a_int, b, φ_c or the friction constants was found.
//  - calibrated here (defaults below), on the project's DEM by chialvo_fit.hpp: a_qs(μ_p), a_int,
//    a_I, φ_c(μ_p) (φ_c0, φ_c∞, μ_ref), μ_c(μ_p) (μ_c0, μ_c∞, μ_ref), dmu, I0, with m = 1 kept, at
//    e = 0.7; then the restitution terms at e = 0.5–0.9. They describe this project's linear
//    spring–dashpot spheres; the paper's own values may differ. The form of φ_c(μ_p), μ_c(μ_p)
//    and a_qs(μ_p) (exponential in μ_p) is ours, and so are the restitution factor and the e-shift
//    of φ_c (params).
// Eigen-using functions are templates (template <int Lazy = 0>), instantiated only where called: flow_state.hpp.
#pragma once

#include <Eigen/Core>

#include <cmath>
#include <limits>

#include "rheodem/closure/flow_state.hpp"
#include "rheodem/core/error.hpp"

namespace rheodem::closure::chialvo {

struct params {
  // Defaults: calibrated on the project's DEM (validation/medium, 2026-12-21) by chialvo_fit.hpp
  // — the pressure and the stress ratio on the 71 training states at e = 0.7 (op_nu, op_kstar,
  // models, rop_kt, op_mu: ν = 0.45–0.62, μ_p = 0.05–1.0, k* = 1e4–1e7), then the restitution
  // terms on the 112 at e = 0.5–0.9 (+ op_e): fit_closures --model chialvo --a-qs law
  // --jamming-shift --restitution-distance. Standard errors in docs/physics.md. The exponents are the model's (see the
  // header comment).
  // Jamming point φ_c(μ_p) = φ_c∞ + (φ_c0 − φ_c∞) exp(−μ_p/μ_ref), or phi_c_override if > 0.
  double phi_c_0 = 0.6272;
  double phi_c_inf = 0.5718;
  double phi_c_mu_ref = 0.3955;
  double phi_c_override = 0.0;
  // Pressure asymptotes.
  double a_qs = 0.1858, exp_qs = 2.0 / 3.0;
  // Friction dependence of the quasi-static prefactor (ours): a_qs(μ_p) = a_qs + (a_qs_0 − a_qs)
  // exp(−μ_p/a_qs_mu_ref), so a_qs is the μ_p → ∞ value; a_qs_mu_ref = 0: a_qs for every μ_p.
  // Fitted per friction, our DEM's prefactor rises fourfold from μ_p = 0.1 to 1.0. The fit puts
  // a_qs_0 on its bound 0 (± 0.016): no training state below μ_p = 0.1 is quasi-static, so the
  // frictionless end is an extrapolation.
  double a_qs_0 = 0.0, a_qs_mu_ref = 0.3196;
  double a_int = 0.05987, exp_int = 0.5;
  double a_inertial = 0.02229, exp_inertial = 2.0;
  // Stress ratio μ = μ_c(μ_p) + dmu/(1 + (I0/I)^mu_exponent), μ_c(μ_p) = μ_c∞ + (μ_c0 − μ_c∞)
  // exp(−μ_p/μ_ref). mu_exponent = 1 is the Jop form; the Chialvo et al. implementation cited in
  // docs/physics.md uses 3/2 (our DEM gives 1.40 ± 0.09 when it is fitted, with no gain in τ).
  double mu_c_0 = 0.1655, mu_c_inf = 0.3828, mu_c_ref = 0.2004;
  double dmu = 0.5640, I0 = 0.6564, mu_exponent = 1.0;
  // Restitution (ours: the paper's model has no e). The inertial asymptote is scaled by
  //   F(e, μ_p, Δφ) = ((1 − e)/(1 − e_ref))^(−β (D/D_0)^c exp(−μ_p/μ_e)),  D = −Δφ = φ_c − ν,
  // the kinetic-theory growth of a collisional pressure as the grains get elastic (p ∝ 1/(1 − e)
  // for smooth spheres: β = 1), fading as the tangential dissipation of rough grains takes over
  // (μ_e; the fit leaves it poorly determined, 7.5 ± 9.9: little fade within μ_p ≤ 1). F = 1 at
  // e = e_ref, the restitution of the calibration above; β = 0 switches it off.
  double e_ref = 0.7, restitution_exponent = 0.7391, restitution_mu_ref = 7.523;  // ± 0.065, ± 9.9
  // The restitution exponent grows with the distance to jamming (ours): β → β (D/D_0)^c, D = φ_c − ν,
  // D_0 = restitution_distance_ref (not fitted): collisional, kinetic-theory-like far from jamming
  // (β (D/D_0)^c ≈ 1 at D ≈ 0.19), fading where the contact network carries the stress.
  // c = 1.242 ± 0.19 (fit_restitution, distance); c = 0: the same β everywhere.
  double restitution_distance_exponent = 1.242, restitution_distance_ref = 0.15;
  // Restitution-dependent jamming point (ours): φ_c(μ_p, e) = φ_c(μ_p) + s (e − e_ref), s =
  // phi_c_restitution_slope, on the law or the override — elastic grains jam denser if s > 0.
  // Linear, not in ln(1 − e), so that φ_c stays finite as e → 1. Fitted with β, μ_e and c by
  // fit_restitution (jamming_slope, distance, weighted): s = 0.0046 ± 0.0012; 0 switches it off.
  double phi_c_restitution_slope = 0.004637;
  double strain_rate_floor = 1e-12;
};

enum class regime { quasi_static, intermediate, inertial };

inline const char* regime_name(regime r) noexcept {
  switch (r) {
    case regime::quasi_static: return "quasi-static";
    case regime::intermediate: return "intermediate";
    case regime::inertial: return "inertial";
  }
  return "";
}

inline double jamming_fraction(double mu_p, const params& p = {}) {
  rheodem::detail::require_non_negative("mu_p", mu_p);
  if (p.phi_c_override > 0.0) {
    rheodem::detail::require_open("phi_c_override", p.phi_c_override, 0.0, 1.0);
    return p.phi_c_override;
  }
  rheodem::detail::require_positive("phi_c_mu_ref", p.phi_c_mu_ref);
  return p.phi_c_inf + (p.phi_c_0 - p.phi_c_inf) * std::exp(-mu_p / p.phi_c_mu_ref);
}

/// φ_c(μ_p, e) = jamming_fraction(μ_p) + s (e − e_ref) (params: phi_c_restitution_slope);
/// exactly jamming_fraction(μ_p) when s = 0 or e = e_ref.
inline double jamming_fraction(double mu_p, double e, const params& p = {}) {
  const double base = jamming_fraction(mu_p, p);
  if (p.phi_c_restitution_slope == 0.0) return base;
  rheodem::detail::require_finite("phi_c_restitution_slope", p.phi_c_restitution_slope);
  rheodem::detail::require_half_open("e (with an e-dependent phi_c)", e, 0.0, 1.0);
  rheodem::detail::require_open("e_ref", p.e_ref, 0.0, 1.0);
  const double phi = base + p.phi_c_restitution_slope * (e - p.e_ref);
  if (!(phi > 0.0 && phi < 1.0))
    throw domain_error("phi_c(mu_p, e)", phi, "in (0, 1) (phi_c(mu_p) + phi_c_restitution_slope (e - e_ref))");
  return phi;
}

inline double critical_friction(double mu_p, const params& p = {}) {
  rheodem::detail::require_non_negative("mu_p", mu_p);
  rheodem::detail::require_positive("mu_c_ref", p.mu_c_ref);
  return p.mu_c_inf + (p.mu_c_0 - p.mu_c_inf) * std::exp(-mu_p / p.mu_c_ref);
}

/// Stress ratio μ = τ/p at inertial number I = |γ̇| d/√(p/ρ_s) (I = γ̂/√p̂); μ_c at I = 0.
inline double stress_ratio(double mu_p, double I, const params& p = {}) {
  rheodem::detail::require_non_negative("I", I);
  rheodem::detail::require_positive("I0", p.I0);
  rheodem::detail::require_positive("mu_exponent", p.mu_exponent);
  const double mu_c = critical_friction(mu_p, p);
  if (I == 0.0) return mu_c;
  return mu_c + p.dmu / (1.0 + std::pow(p.I0 / I, p.mu_exponent));
}

/// (D/D_0)^c, D = −Δφ = φ_c − ν, of the restitution exponent (params: restitution_distance_*):
/// 1 when c = 0 or when no Δφ is given (NaN: at the reference distance D_0); 0 at or above
/// jamming for c > 0 (where the inertial asymptote it scales is not used).
inline double restitution_distance_weight(double delta_phi, const params& p = {}) {
  if (p.restitution_distance_exponent == 0.0 || std::isnan(delta_phi)) return 1.0;
  rheodem::detail::require_finite("restitution_distance_exponent", p.restitution_distance_exponent);
  rheodem::detail::require_positive("restitution_distance_ref", p.restitution_distance_ref);
  if (!(delta_phi < 0.0)) return p.restitution_distance_exponent > 0.0 ? 0.0 : 1.0;
  return std::pow(-delta_phi / p.restitution_distance_ref, p.restitution_distance_exponent);
}

/// F(e, μ_p, Δφ) of the inertial asymptote (params: restitution); 1 when β = 0 or e = e_ref.
/// Without Δφ (NaN), at the reference distance D_0 of the distance weight.
inline double restitution_factor(double e, double mu_p, const params& p = {},
                                 double delta_phi = std::numeric_limits<double>::quiet_NaN()) {
  if (p.restitution_exponent == 0.0) return 1.0;
  rheodem::detail::require_open("e (with a restitution dependence)", e, 0.0, 1.0);
  rheodem::detail::require_open("e_ref", p.e_ref, 0.0, 1.0);
  rheodem::detail::require_positive("restitution_mu_ref", p.restitution_mu_ref);
  rheodem::detail::require_non_negative("mu_p", mu_p);
  return std::pow((1.0 - e) / (1.0 - p.e_ref), -p.restitution_exponent * restitution_distance_weight(delta_phi, p) *
                                                   std::exp(-mu_p / p.restitution_mu_ref));
}

/// a_qs(μ_p)/a_qs, the factor of the quasi-static asymptote (params: a_qs_0, a_qs_mu_ref); 1 when
/// a_qs_mu_ref = 0.
inline double quasi_static_factor(double mu_p, const params& p = {}) {
  if (p.a_qs_mu_ref == 0.0) return 1.0;
  rheodem::detail::require_positive("a_qs_mu_ref", p.a_qs_mu_ref);
  rheodem::detail::require_non_negative("a_qs_0", p.a_qs_0);
  rheodem::detail::require_positive("a_qs", p.a_qs);
  rheodem::detail::require_non_negative("mu_p", mu_p);
  return 1.0 + (p.a_qs_0 / p.a_qs - 1.0) * std::exp(-mu_p / p.a_qs_mu_ref);
}

struct pressure_parts {
  double p_hat;       ///< blended p d/k_n
  regime dominant;    ///< asymptote that carries most of p̂
};

/// Blended dimensionless pressure p̂(Δφ, γ̂); inertial_factor scales the inertial asymptote
/// (restitution_factor), qs_factor the quasi-static one (quasi_static_factor).
inline pressure_parts pressure_hat(double delta_phi, double gamma_hat, const params& p = {},
                                   double inertial_factor = 1.0, double qs_factor = 1.0) {
  rheodem::detail::require_finite("delta_phi", delta_phi);
  rheodem::detail::require_non_negative("gamma_hat", gamma_hat);
  rheodem::detail::require_positive("a_qs", p.a_qs);
  rheodem::detail::require_positive("a_int", p.a_int);
  rheodem::detail::require_positive("a_inertial", p.a_inertial);
  const double p_int = p.a_int * std::pow(gamma_hat, p.exp_int);
  if (delta_phi >= 0.0) {
    const double p_qs = qs_factor * p.a_qs * std::pow(delta_phi, p.exp_qs);
    return {p_qs + p_int, p_qs >= p_int ? regime::quasi_static : regime::intermediate};
  }
  const double p_in = inertial_factor * p.a_inertial * gamma_hat * gamma_hat * std::pow(-delta_phi, -p.exp_inertial);
  if (p_in == 0.0 || p_int == 0.0) return {0.0, regime::inertial};
  return {1.0 / (1.0 / p_in + 1.0 / p_int), p_in <= p_int ? regime::inertial : regime::intermediate};
}

struct response {
  Eigen::Matrix3d stress;
  double pressure, shear_stress, gamma_hat, phi_c, inertial_number, friction;
  regime dominant;
};

/// Stress of the state (ν, ∇u, μ_p, d, ρ_s) for particles of normal stiffness k_n.
template <int Lazy = 0>
inline response evaluate(const lazy::type<flow_state, Lazy>& s, double k_n, const params& p = {}) {
  closure::detail::require_material(s);
  rheodem::detail::require_positive("k_n", k_n);
  rheodem::detail::require_open("nu", s.nu, 0.0, 1.0);
  const lazy::mat3<Lazy> S = deviator(rate_of_strain(s.grad_u));
  const double g2 = 2.0 * double_dot(S, S);
  const double gabs = std::sqrt(g2);
  response r;
  r.phi_c = jamming_fraction(s.mu_p, s.e, p);
  r.gamma_hat = gabs * std::sqrt(s.rho_s * s.d * s.d * s.d / k_n);
  const pressure_parts ph = pressure_hat(s.nu - r.phi_c, r.gamma_hat, p, restitution_factor(s.e, s.mu_p, p, s.nu - r.phi_c),
                                         quasi_static_factor(s.mu_p, p));
  r.dominant = ph.dominant;
  r.pressure = ph.p_hat * k_n / s.d;
  r.inertial_number = r.pressure > 0.0 ? gabs * s.d / std::sqrt(r.pressure / s.rho_s) : 0.0;
  r.friction = stress_ratio(s.mu_p, r.inertial_number, p);
  const double eps = p.strain_rate_floor;
  const double inv = 1.0 / std::sqrt(g2 + eps * eps);
  r.stress = r.pressure * lazy::mat3<Lazy>::Identity() - (2.0 * r.friction * r.pressure * inv) * S;
  r.shear_stress = r.friction * r.pressure * gabs * inv;
  return r;
}

/// Same, with the stiffness given as k* = k_n/(ρ_s d³ |γ̇|²) (the thesis' "shear rate" axis).
template <int Lazy = 0>
inline response evaluate_kstar(const lazy::type<flow_state, Lazy>& s, double kstar, const params& p = {}) {
  rheodem::detail::require_positive("kstar", kstar);
  closure::detail::require_material(s);
  const double gabs = shear_rate_magnitude(s.grad_u);
  if (!(gabs > 0.0)) throw domain_error("|gdot|", gabs, "> 0 when the stiffness is given as k*");
  return evaluate(s, kstar * s.rho_s * s.d * s.d * s.d * gabs * gabs, p);
}

}  // namespace rheodem::closure::chialvo
