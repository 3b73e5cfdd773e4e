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
//    a_I, the three exponents, φ_c(μ_p) (φ_c0, φ_c∞, μ_ref), μ_c(μ_p) (μ_c0, μ_c∞, μ_ref), dmu,
//    I0, with m = 1 kept, and the restitution terms, all at once at e = 0.5–0.95. They describe
//    this project's linear spring–dashpot spheres; the paper's own values may differ. The form of
//    φ_c(μ_p), μ_c(μ_p) and a_qs(μ_p) (exponential in μ_p) is ours, and so are the restitution
//    factor and the e-shift of φ_c (params); its effective restitution is Chialvo & Sundaresan's
//    (2013).
// Eigen-using functions are templates (template <int Lazy = 0>), instantiated only where called: flow_state.hpp.
#pragma once

#include <Eigen/Core>

#include <cmath>
#include <limits>

#include "rheodem/closure/flow_state.hpp"
#include "rheodem/core/error.hpp"

namespace rheodem::closure::chialvo {

struct params {
  // Defaults: calibrated on the project's DEM (validation/medium, 2026-12-21) by chialvo_fit.hpp,
  // every constant at once on the 143 training states (op_nu, op_kstar, models, rop_kt, op_mu,
  // op_e, op_edge: ν = 0.45–0.65, μ_p = 0–1.0, e = 0.5–0.95, k* = 1e4–1e7), weighted by the DEM's
  // standard errors and a model scatter: fit_closures --model chialvo --a-qs law --exponents
  // --joint. Standard errors in docs/physics.md. The three pressure exponents are fitted (the
  // paper's are 2/3, 1/2 and 2; see the header comment and physics.md).
  // Jamming point φ_c(μ_p) = φ_c∞ + (φ_c0 − φ_c∞) exp(−μ_p/μ_ref), or phi_c_override if > 0.
  double phi_c_0 = 0.6270;
  double phi_c_inf = 0.5725;
  double phi_c_mu_ref = 0.3414;
  double phi_c_override = 0.0;
  // Pressure asymptotes. exp_qs ≈ 1 is the linear growth of the static pressure of harmonic
  // (linear-spring) packings above jamming.
  double a_qs = 0.6090, exp_qs = 0.9715;
  // Friction dependence of the quasi-static prefactor (ours): a_qs(μ_p) = a_qs + (a_qs_0 − a_qs)
  // exp(−μ_p/a_qs_mu_ref), so a_qs is the μ_p → ∞ value; a_qs_mu_ref = 0: a_qs for every μ_p.
  // Frictionless states above jamming (op_edge) fix the μ_p = 0 end: a_qs_0 = 0.25 ± 0.05.
  double a_qs_0 = 0.2522, a_qs_mu_ref = 0.6134;
  double a_int = 0.1354, exp_int = 0.6643;
  double a_inertial = 0.05351, exp_inertial = 1.736;
  // Stress ratio μ = μ_c(μ_p) + dmu/(1 + (I0/I)^mu_exponent), μ_c(μ_p) = μ_c∞ + (μ_c0 − μ_c∞)
  // exp(−μ_p/μ_ref). mu_exponent = 1 is the Jop form; the Chialvo et al. implementation cited in
  // docs/physics.md uses 3/2 (our DEM gave 1.40 ± 0.09 when it was fitted, with no gain in τ).
  double mu_c_0 = 0.1566, mu_c_inf = 0.3886, mu_c_ref = 0.1765;
  double dmu = 0.6411, I0 = 0.9350, mu_exponent = 1.0;
  // Restitution (ours: the paper's model has no e). The inertial asymptote is scaled by
  //   F(e, μ_p, Δφ) = ((1 − e_eff)/(1 − e_ref))^(−β (D/D_0)^c exp(−μ_p/μ_e)),  D = −Δφ = φ_c − ν,
  // the kinetic-theory growth of a collisional pressure as the grains get elastic (p ∝ 1/(1 − e)
  // for smooth spheres: β = 1). e_eff = e − a_f μ_p exp(−b_f μ_p) is an effective restitution that
  // counts the energy friction takes in sliding collisions (restitution_friction_shift a_f,
  // _decay b_f: the form of Chialvo & Sundaresan 2013, a_f = 3/2, b_f = 3): largest near μ_p = 1/b_f,
  // small for smooth grains and for very rough ones, which stick and roll. With a_f > 0, F < 1 at
  // e_ref for rough grains, so the main constants are calibrated with it (fit_pressure, restitution).
  // a_f = 0: e_eff = e and F = 1 at e_ref. The fade exp(−μ_p/μ_e) is off with μ_e = 0 (the default:
  // the effective restitution carries the friction dependence); β = 0 switches F off.
  double e_ref = 0.7, restitution_exponent = 1.141, restitution_mu_ref = 0.0;  // β ± 0.071
  double restitution_friction_shift = 1.5, restitution_friction_decay = 3.0;
  // The restitution exponent grows with the distance to jamming (ours): β → β (D/D_0)^c, D = φ_c − ν,
  // D_0 = restitution_distance_ref (not fitted): collisional, kinetic-theory-like far from jamming,
  // fading where the contact network carries the stress. c = 1.012 ± 0.16; c = 0: one β everywhere.
  double restitution_distance_exponent = 1.012, restitution_distance_ref = 0.15;
  // Restitution-dependent jamming point (ours): φ_c(μ_p, e) = φ_c(μ_p) + s (e − e_ref), s =
  // phi_c_restitution_slope, on the law or the override — elastic grains jam denser if s > 0.
  // Linear, not in ln(1 − e), so that φ_c stays finite as e → 1. s = 0.0030 ± 0.0008; 0: off.
  double phi_c_restitution_slope = 0.002957;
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

/// e_eff = e − a_f μ_p exp(−b_f μ_p) (params: restitution_friction_shift a_f, _decay b_f): the
/// restitution of smooth grains that would dissipate as much as these rough ones; exactly e at
/// a_f = 0 or μ_p = 0.
inline double effective_restitution(double e, double mu_p, const params& p = {}) {
  if (p.restitution_friction_shift == 0.0) return e;
  rheodem::detail::require_non_negative("restitution_friction_shift", p.restitution_friction_shift);
  rheodem::detail::require_non_negative("restitution_friction_decay", p.restitution_friction_decay);
  rheodem::detail::require_non_negative("mu_p", mu_p);
  return e - p.restitution_friction_shift * mu_p * std::exp(-p.restitution_friction_decay * mu_p);
}

/// exp(−μ_p/μ_e) of the restitution exponent (params: restitution_mu_ref); 1 when μ_e = 0 (off).
inline double restitution_fade(double mu_p, const params& p = {}) {
  if (p.restitution_mu_ref == 0.0) return 1.0;
  rheodem::detail::require_positive("restitution_mu_ref", p.restitution_mu_ref);
  return std::exp(-mu_p / p.restitution_mu_ref);
}

/// F(e, μ_p, Δφ) of the inertial asymptote (params: restitution); 1 when β = 0, and at e = e_ref
/// when a_f = 0. Without Δφ (NaN), at the reference distance D_0 of the distance weight.
inline double restitution_factor(double e, double mu_p, const params& p = {},
                                 double delta_phi = std::numeric_limits<double>::quiet_NaN()) {
  if (p.restitution_exponent == 0.0) return 1.0;
  rheodem::detail::require_open("e (with a restitution dependence)", e, 0.0, 1.0);
  rheodem::detail::require_open("e_ref", p.e_ref, 0.0, 1.0);
  rheodem::detail::require_non_negative("mu_p", mu_p);
  return std::pow((1.0 - effective_restitution(e, mu_p, p)) / (1.0 - p.e_ref),
                  -p.restitution_exponent * restitution_distance_weight(delta_phi, p) * restitution_fade(mu_p, p));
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

/// The asymptotes of p̂ at (Δφ, γ̂), unchecked: the intermediate one always, the quasi-static one
/// above jamming (Δφ ≥ 0), the inertial one below (each 0 where it does not apply). One
/// definition for pressure_hat and for the fits' model and derivatives (chialvo_fit.hpp).
struct pressure_asymptotes {
  double p_int = 0, p_qs = 0, p_in = 0;
};
inline pressure_asymptotes pressure_asymptotes_of(double delta_phi, double gamma_hat, const params& p,
                                                  double inertial_factor, double qs_factor) {
  pressure_asymptotes a;
  a.p_int = p.a_int * std::pow(gamma_hat, p.exp_int);
  if (delta_phi >= 0.0) a.p_qs = qs_factor * p.a_qs * std::pow(delta_phi, p.exp_qs);
  else a.p_in = inertial_factor * p.a_inertial * gamma_hat * gamma_hat * std::pow(-delta_phi, -p.exp_inertial);
  return a;
}

/// Blended dimensionless pressure p̂(Δφ, γ̂); inertial_factor scales the inertial asymptote
/// (restitution_factor), qs_factor the quasi-static one (quasi_static_factor).
inline pressure_parts pressure_hat(double delta_phi, double gamma_hat, const params& p = {},
                                   double inertial_factor = 1.0, double qs_factor = 1.0) {
  rheodem::detail::require_finite("delta_phi", delta_phi);
  rheodem::detail::require_non_negative("gamma_hat", gamma_hat);
  rheodem::detail::require_positive("a_qs", p.a_qs);
  rheodem::detail::require_positive("a_int", p.a_int);
  rheodem::detail::require_positive("a_inertial", p.a_inertial);
  const pressure_asymptotes a = pressure_asymptotes_of(delta_phi, gamma_hat, p, inertial_factor, qs_factor);
  if (delta_phi >= 0.0) return {a.p_qs + a.p_int, a.p_qs >= a.p_int ? regime::quasi_static : regime::intermediate};
  if (a.p_in == 0.0 || a.p_int == 0.0) return {0.0, regime::inertial};
  return {1.0 / (1.0 / a.p_in + 1.0 / a.p_int), a.p_in <= a.p_int ? regime::inertial : regime::intermediate};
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
