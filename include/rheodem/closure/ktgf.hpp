// rheodem/closure/ktgf.hpp — kinetic theory of granular flow: Lun et al. (1984) in the
// Srivastava & Sundaresan (2003) / MFIX `GT_PDE_LUN` form, with the thesis' transcription errors
// corrected (docs/physics.md, corrections (b)–(d)). Compression-positive stress.
//
//   p     = ρ_s ν (1 + 4 η ν g0) T                                             (4.16, isotropic part)
//   μ     = 5 ρ_s d (π T)^{1/2} / 96                                           (4.18, (πT)² → (πT)^{1/2})
//   μ_b   = 256 μ ν² g0 / (5π)                                                 (4.19)
//   μ_s   = (2+α_v)/3 { μ/(η(2−η)g0) (1 + 8/5 ηνg0)(1 + 8/5 η(3η−2) ν g0) + 3/5 η μ_b }
//                                                                              (4.16, ν restored in the last bracket)
//   σ^f   = [p − η μ_b tr D] I − 2 μ_s S
//   λ_c   = 75 ρ_s d (πT)^{1/2} / (48 η (41 − 33η))                            (4.26)
//   κ     = λ_c/g0 {(1 + 12/5 ηνg0)(1 + 12/5 η²(4η−3)νg0) + 64/(25π)(41 − 33η)(ηνg0)²}
//                                                                              (4.24, (41η−33) → (41−33η))
//   J     = 48/√π η(1−η) ρ_s ν² g0 T^{3/2} / d                                 (4.25)
// with η = (1+e)/2 (4.20). Every coefficient is a power of T times a function of ν alone, which
// `scaled_coefficients` exposes so the PTE can be solved in closed form (pte.hpp).
// Eigen-using functions are templates (template <int Lazy = 0>), instantiated only where called: flow_state.hpp.
#pragma once

#include <Eigen/Core>

#include <cmath>
#include <numbers>

#include "rheodem/closure/flow_state.hpp"
#include "rheodem/closure/radial_distribution.hpp"

namespace rheodem::closure::ktgf {

/// Model constants (the material — e, d, ρ_s — lives in flow_state).
struct params {
  radial_distribution g0{};  ///< default: thesis 4.21 with ν_max = 0.65 (reproduces Table 4.1)
  /// (2 + α_visc)/3 multiplies μ_s (4.22). Thesis: 1.3; MFIX / Johnson & Jackson 1987: 1.6;
  /// Lun's original: 1. Named alpha_visc to avoid the clash with the ROP α(ρ).
  double alpha_visc = 1.3;
};

/// Coefficients divided by their power of T: p = p_T·T, μ_s = mu_s_T·√T, ημ_b = eta_mu_b_T·√T,
/// κ = kappa_T·√T, J = J_T·T^{3/2}. Pure functions of ν (and e, d, ρ_s).
struct scaled {
  double g0;
  double p_T;
  double mu_T;        ///< dilute viscosity μ/√T
  double mu_b_T;      ///< bulk viscosity μ_b/√T
  double mu_s_T;      ///< shear viscosity μ_s/√T
  double eta_mu_b_T;  ///< η μ_b/√T, the coefficient of −tr D in the isotropic stress
  double kappa_T;
  double J_T;
};

namespace detail {
inline void check(double nu, double e, double d, double rho_s, const params& p) {
  rheodem::detail::require_half_open("e", e, 0.0, 1.0);
  rheodem::detail::require_positive("d", d);
  rheodem::detail::require_positive("rho_s", rho_s);
  rheodem::detail::require_finite("alpha_visc", p.alpha_visc);
  if (!(p.alpha_visc > -2.0)) throw domain_error("alpha_visc", p.alpha_visc, "> -2 (so (2+alpha)/3 > 0)");
  rheodem::detail::require_finite("nu", nu);
  if (!(nu > 0.0)) throw domain_error("nu", nu, "> 0");
}
inline void check_T(double T) { rheodem::detail::require_non_negative("T", T); }
}  // namespace detail

/// ν-dependent parts of every coefficient. Throws domain_error for ν ∉ (0, ν_max), e ∉ (0, 1],
/// d, ρ_s ≤ 0, α_visc ≤ −2.
inline scaled scaled_coefficients(double nu, double e, double d, double rho_s, const params& p = {}) {
  detail::check(nu, e, d, rho_s, p);
  constexpr double pi = std::numbers::pi;
  const double g0 = p.g0(nu);
  const double eta = 0.5 * (1.0 + e);
  const double nug = nu * g0;
  scaled c{};
  c.g0 = g0;
  c.p_T = rho_s * nu * (1.0 + 4.0 * eta * nug);
  c.mu_T = 5.0 * rho_s * d * std::sqrt(pi) / 96.0;
  c.mu_b_T = 256.0 * c.mu_T * nu * nug / (5.0 * pi);
  c.eta_mu_b_T = eta * c.mu_b_T;
  c.mu_s_T = (2.0 + p.alpha_visc) / 3.0 *
             (c.mu_T / (eta * (2.0 - eta) * g0) * (1.0 + 1.6 * eta * nug) *
                  (1.0 + 1.6 * eta * (3.0 * eta - 2.0) * nug) +
              0.6 * eta * c.mu_b_T);
  const double lambda_T = 75.0 * rho_s * d * std::sqrt(pi) / (48.0 * eta * (41.0 - 33.0 * eta));
  c.kappa_T = lambda_T / g0 *
              ((1.0 + 2.4 * eta * nug) * (1.0 + 2.4 * eta * eta * (4.0 * eta - 3.0) * nug) +
               64.0 / (25.0 * pi) * (41.0 - 33.0 * eta) * (eta * nug) * (eta * nug));
  c.J_T = 48.0 / std::sqrt(pi) * eta * (1.0 - eta) * rho_s * nu * nug / d;
  return c;
}

inline scaled scaled_coefficients(const flow_state& s, const params& p = {}) {
  return scaled_coefficients(s.nu, s.e, s.d, s.rho_s, p);
}

/// Dimensional coefficients at the state's temperature.
struct coefficients {
  double g0, pressure, mu, mu_b, mu_s, conductivity, dissipation;
};

inline coefficients evaluate(const flow_state& s, const params& p = {}) {
  detail::check_T(s.T);
  const scaled c = scaled_coefficients(s, p);
  const double rt = std::sqrt(s.T);
  return {c.g0, c.p_T * s.T, c.mu_T * rt, c.mu_b_T * rt, c.mu_s_T * rt, c.kappa_T * rt, c.J_T * s.T * rt};
}

inline double pressure(const flow_state& s, const params& p = {}) { return evaluate(s, p).pressure; }
inline double shear_viscosity(const flow_state& s, const params& p = {}) { return evaluate(s, p).mu_s; }
inline double bulk_viscosity(const flow_state& s, const params& p = {}) { return evaluate(s, p).mu_b; }
inline double conductivity(const flow_state& s, const params& p = {}) { return evaluate(s, p).conductivity; }
/// Collisional dissipation rate J_coll (4.25) [energy / (volume · time)].
inline double dissipation(const flow_state& s, const params& p = {}) { return evaluate(s, p).dissipation; }

/// Fluidlike stress σ^f = [p − η μ_b tr D] I − 2 μ_s S (4.16 corrected), compression-positive.
template <int Lazy = 0>
inline lazy::mat3<Lazy> stress(const lazy::type<flow_state, Lazy>& s, const params& p = {}) {
  closure::detail::require_finite("grad_u", s.grad_u);
  detail::check_T(s.T);
  const scaled c = scaled_coefficients(s, p);
  const double rt = std::sqrt(s.T);
  const lazy::mat3<Lazy> D = rate_of_strain(s.grad_u);
  const double iso = c.p_T * s.T - c.eta_mu_b_T * rt * D.trace();
  return iso * lazy::mat3<Lazy>::Identity() - 2.0 * c.mu_s_T * rt * deviator(D);
}

}  // namespace rheodem::closure::ktgf
