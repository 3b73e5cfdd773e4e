// rheodem/closure/order_parameter_closure.hpp — beyond the thesis: a global closure for the order
// parameter ρ(ν, μ_p, k*, e), the fraction of enduring contacts (stuck and older than 1.1 binary
// collision times, measure/order_parameter.hpp) in steady homogeneous simple shear, so that the
// ROP models (rop_compositions.hpp) can run without a DEM-measured ρ.
//
// Form (ours; no published global law was found):
//   ρ = ρ_max(μ_p, k*) · χ^n / (1 + χ^n),    χ = s(μ_p, k*, e) · ν / (φ_c (φ_c − ν))   (ν < φ_c)
//   ρ = ρ_max(μ_p, k*)                                                                  (ν ≥ φ_c)
//   ρ_max = 1 − exp(−(μ_p/μ_ρ)^q (k*/k_ref)^b)
//   s     = s_0 (k*/k_ref)^(−a_k) exp(c_e (e_ref − e)) (μ_p/μ_s)^(c_μ)
// with φ_c = φ_c(μ_p, e) the jamming point of the Chialvo–Sun–Sundaresan closure
// (chialvo_sundaresan.hpp, params::jamming), so that both closures put the jamming point at the
// same ν. Why this form (docs/validation.md §9 has the comparison on the training data):
//  - χ ∝ ν/(φ_c − ν) is the free-volume factor ν g₀ of a contact value g₀ ∝ (1 − ν/φ_c)⁻¹: the
//    training states' ln ρ steepens towards φ_c as a power of (φ_c − ν), which a logistic in ν
//    (an exponential tail; fit.hpp's per-group op_logistic) does not follow: a global logistic
//    with the same plateau and width laws has twice the median error on the training states
//    (17–19 % against 8 %); ρ → 0 as ν^n in the dilute limit.
//  - the rise completes at φ_c (ρ = ρ_max there and above, C¹ for n > 1): a fitted shift of the
//    end point from φ_c (in a variant without the ν of χ) was 0.001 ± 0.004: dropped.
//  - softness: s grows as k* falls (a_k > 0), a wider rise that starts earlier; stiff grains
//    saturate higher (b > 0: 1 − ρ_max, the share of sliding or young contacts in the jammed
//    state, shrinks as k* grows). ρ_max → 0 with μ_p (no stuck contact without friction).
//  - restitution enters the width only: the training states at e = 0.5/0.7/0.9 differ by a factor
//    ≈ 3 per 0.2 in e in the dilute tail (dissipative grains cluster) and not at all above φ_c.
// Results lie in [0, 1): ρ_max < 1 for finite arguments.
//
// Constants: fitted on the training CSVs (validation/medium op_nu, op_kstar, op_e, models, rop_kt:
// 83 distinct states, ν = 0.45–0.62, μ_p = 0.1–1, k* = 1e4–1e7, e = 0.5–0.9) by
// order_parameter_closure_fit.hpp, on ln ρ weighted by the DEM's op_err and a model scatter
// (fit_closures --model op-closure). They describe this project's linear spring–dashpot spheres.
#pragma once

#include <algorithm>
#include <cmath>

#include "rheodem/closure/chialvo_sundaresan.hpp"
#include "rheodem/core/error.hpp"

namespace rheodem::closure::op_closure {

struct params {
  // Plateau ρ_max = 1 − exp(−(μ_p/μ_ρ)^q (k*/k_ref)^b). Standard errors of the fit (defaults):
  double plateau_mu_ref = 0.35304;           // μ_ρ   ± 0.022
  double plateau_friction_exponent = 0.98642; // q    ± 0.050
  double plateau_kstar_exponent = 0.16682;   // b     ± 0.027
  // Width s = s_0 (k*/k_ref)^(−a_k) exp(c_e (e_ref − e)) (μ_p/μ_s)^(c_μ) of the rise in χ.
  double width = 0.024517;                   // s_0   ± 0.0011
  double width_kstar_exponent = 0.28538;     // a_k   ± 0.021
  double width_restitution = 1.9865;         // c_e   ± 0.13
  double width_friction_exponent = 0.52648;  // c_μ   ± 0.025
  double rise_exponent = 1.8985;             // n     ± 0.041
  // Reference scales (not fitted): where the powers above equal 1.
  double kstar_ref = 1e5, e_ref = 0.7, mu_ref = 0.5;
  // The jamming point φ_c(μ_p, e) (chialvo::jamming_fraction): the Chialvo closure's defaults.
  chialvo::params jamming{};
};

/// Checks the constants (names and ranges in the messages).
inline void check(const params& p) {
  rheodem::detail::require_positive("plateau_mu_ref", p.plateau_mu_ref);
  rheodem::detail::require_positive("plateau_friction_exponent", p.plateau_friction_exponent);
  rheodem::detail::require_finite("plateau_kstar_exponent", p.plateau_kstar_exponent);
  rheodem::detail::require_positive("width", p.width);
  rheodem::detail::require_finite("width_kstar_exponent", p.width_kstar_exponent);
  rheodem::detail::require_finite("width_restitution", p.width_restitution);
  rheodem::detail::require_finite("width_friction_exponent", p.width_friction_exponent);
  if (!(p.rise_exponent > 1.0) || !std::isfinite(p.rise_exponent))
    throw domain_error("rise_exponent", p.rise_exponent, "> 1 (finite; C1 at the jamming point)");
  rheodem::detail::require_positive("kstar_ref", p.kstar_ref);
  rheodem::detail::require_open("e_ref", p.e_ref, 0.0, 1.0);
  rheodem::detail::require_positive("mu_ref", p.mu_ref);
}

inline void check_state(double nu, double mu_p, double kstar, double e) {
  rheodem::detail::require_finite("nu", nu);
  if (!(nu >= 0.0 && nu < 1.0)) throw domain_error("nu", nu, "in [0, 1)");
  rheodem::detail::require_non_negative("mu_p", mu_p);
  rheodem::detail::require_positive("kstar", kstar);
  rheodem::detail::require_open("e", e, 0.0, 1.0);
}

/// The largest double below 1: ρ_max where 1 − exp(−A) rounds to 1 (A ≳ 37).
inline constexpr double below_one = 1.0 - 0x1p-53;

/// ρ_max(μ_p, k*) = 1 − exp(−(μ_p/μ_ρ)^q (k*/k_ref)^b), in [0, 1): the jammed state's ρ.
inline double plateau(double mu_p, double kstar, const params& p = {}) {
  rheodem::detail::require_non_negative("mu_p", mu_p);
  rheodem::detail::require_positive("kstar", kstar);
  check(p);
  const double a = std::pow(mu_p / p.plateau_mu_ref, p.plateau_friction_exponent) *
                   std::pow(kstar / p.kstar_ref, p.plateau_kstar_exponent);
  return std::min(-std::expm1(-a), below_one);
}

/// s(μ_p, k*, e) of χ (μ_p > 0).
inline double width(double mu_p, double kstar, double e, const params& p = {}) {
  rheodem::detail::require_positive("mu_p", mu_p);
  rheodem::detail::require_positive("kstar", kstar);
  rheodem::detail::require_open("e", e, 0.0, 1.0);
  check(p);
  return p.width * std::pow(kstar / p.kstar_ref, -p.width_kstar_exponent) *
         std::exp(p.width_restitution * (p.e_ref - e)) * std::pow(mu_p / p.mu_ref, p.width_friction_exponent);
}

/// The jamming point the closure uses: chialvo::jamming_fraction(μ_p, e, params::jamming).
inline double jamming_fraction(double mu_p, double e, const params& p = {}) {
  return chialvo::jamming_fraction(mu_p, e, p.jamming);
}

/// ρ(ν, μ_p, k*, e) in [0, 1): 0 at ν = 0 or μ_p = 0, non-decreasing in ν, ρ_max from φ_c on.
inline double order_parameter(double nu, double mu_p, double kstar, double e, const params& p = {}) {
  check_state(nu, mu_p, kstar, e);
  check(p);
  if (mu_p == 0.0 || nu == 0.0) return 0.0;
  const double rho_max = plateau(mu_p, kstar, p);
  const double phi_c = jamming_fraction(mu_p, e, p);
  if (nu >= phi_c) return rho_max;
  // 1/(1 + u^n), u = 1/χ = φ_c (φ_c − ν)/(s ν): no overflow as ν → φ_c
  const double u = phi_c * (phi_c - nu) / (width(mu_p, kstar, e, p) * nu);
  return rho_max / (1.0 + std::pow(u, p.rise_exponent));
}

}  // namespace rheodem::closure::op_closure
