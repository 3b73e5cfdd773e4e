// rheodem/closure/fsm.hpp — frictional stress model (Srivastava & Sundaresan 2003) with the
// Johnson–Jackson critical-state pressure (thesis 4.33–4.34; docs/physics.md, corrections (k), (l)).
//
//   p_c(ν) = Fr (ν − ν_min)^r / (ν_max − ν)^s  for ν > ν_min, else 0                    (4.34)
//   reduced (4.33):  σ = p_c [ I − √2 sinφ S/√(S:S) ]                     (∇·u = 0, no Θ term)
//   full S&S 2003 (MFIX FRICTION_PRINCETON, SAVAGE = 2):
//     ζ = √(S:S + T/d²),  n = √3/(2 sinφ) if ∇·u ≥ 0 else n_compaction,
//     P_f = p_c (1 − ∇·u/(n √2 sinφ ζ))^{n−1}  (0 if the bracket < 0),
//     μ_f = √2 P_f sinφ [n − (n−1)(P_f/p_c)^{1/(n−1)}] / (2ζ),   σ = P_f I − 2 μ_f S.
//
// Defaults: Fr = 0.05 (Pa; MFIX 0.5 dyn/cm²), r = 2, s = 5, n_compaction = 1.03 (MFIX
// constant_mod.f), ν_min = 0.5 (MFIX EPS_F_MIN), φ = 28.5° (OpenFOAM JJ tutorial; not confirmed
// from S&S 2003 itself), ν_max = 0.65. In simple shear the reduced form gives τ/p_c = sin φ at any
// γ̇: the stress is rate-independent. S = 0 is regularised as √(S:S + ε²), ε = strain_rate_floor.
// Eigen-using functions are templates (template <int Lazy = 0>), instantiated only where called: flow_state.hpp.
#pragma once

#include <Eigen/Core>

#include <cmath>
#include <numbers>
#include <string>

#include "rheodem/closure/flow_state.hpp"
#include "rheodem/core/error.hpp"

namespace rheodem::closure::fsm {

struct params {
  double Fr = 0.05;
  double r = 2.0;
  double s = 5.0;
  double nu_min = 0.5;
  double nu_max = 0.65;
  double phi_deg = 28.5;           ///< internal friction angle φ [degrees]
  double n_compaction = 1.03;      ///< n of the full form under compaction (∇·u < 0)
  double strain_rate_floor = 1e-12;  ///< ε of √(S:S + ε²) [1/s]
};

namespace detail {
inline void check(double nu, const params& p) {
  rheodem::detail::require_positive("Fr", p.Fr);
  rheodem::detail::require_non_negative("r", p.r);
  rheodem::detail::require_non_negative("s", p.s);
  rheodem::detail::require_open("nu_max", p.nu_max, 0.0, 1.0);
  rheodem::detail::require_closed("nu_min", p.nu_min, 0.0, p.nu_max);
  rheodem::detail::require_open("phi_deg", p.phi_deg, 0.0, 90.0);
  rheodem::detail::require_positive("strain_rate_floor", p.strain_rate_floor);
  rheodem::detail::require_finite("nu", nu);
  if (!(nu >= 0.0 && nu < p.nu_max))
    throw domain_error("nu", nu, "in [0, nu_max = " + std::to_string(p.nu_max) + ") (p_c diverges at nu_max)");
}
}  // namespace detail

/// Critical-state pressure p_c(ν), Eq. 4.34.
inline double critical_pressure(double nu, const params& p = {}) {
  detail::check(nu, p);
  if (nu <= p.nu_min) return 0.0;
  return p.Fr * std::pow(nu - p.nu_min, p.r) / std::pow(p.nu_max - nu, p.s);
}

inline double sin_phi(const params& p) noexcept { return std::sin(p.phi_deg * std::numbers::pi / 180.0); }

/// Reduced form (4.33): σ = p_c [I − √2 sinφ S/√(S:S + ε²)], compression-positive.
template <int Lazy = 0>
inline lazy::mat3<Lazy> stress(const lazy::type<flow_state, Lazy>& st, const params& p = {}) {
  closure::detail::require_finite("grad_u", st.grad_u);
  const double pc = critical_pressure(st.nu, p);
  const lazy::mat3<Lazy> S = deviator(rate_of_strain(st.grad_u));
  const double eps = p.strain_rate_floor;
  const double norm = std::sqrt(double_dot(S, S) + eps * eps);
  return pc * (lazy::mat3<Lazy>::Identity() - (std::sqrt(2.0) * sin_phi(p) / norm) * S);
}

/// Full S&S 2003 form with dilatancy exponent n and the Savage fluctuation term T/d².
template <int Lazy = 0>
inline lazy::mat3<Lazy> stress_full(const lazy::type<flow_state, Lazy>& st, const params& p = {}) {
  closure::detail::require_finite("grad_u", st.grad_u);
  rheodem::detail::require_non_negative("T", st.T);
  rheodem::detail::require_positive("d", st.d);
  if (!(p.n_compaction > 1.0)) throw domain_error("n_compaction", p.n_compaction, "> 1");
  const double pc = critical_pressure(st.nu, p);
  if (pc == 0.0) return lazy::mat3<Lazy>::Zero();
  const lazy::mat3<Lazy> D = rate_of_strain(st.grad_u);
  const lazy::mat3<Lazy> S = deviator(D);
  const double divu = D.trace();
  const double sphi = sin_phi(p);
  const double eps = p.strain_rate_floor;
  const double zeta = std::sqrt(double_dot(S, S) + st.T / (st.d * st.d) + eps * eps);
  const double n = divu >= 0.0 ? std::sqrt(3.0) / (2.0 * sphi) : p.n_compaction;
  const double bracket = 1.0 - divu / (n * std::sqrt(2.0) * sphi * zeta);
  if (bracket <= 0.0) return lazy::mat3<Lazy>::Zero();
  const double Pf = pc * std::pow(bracket, n - 1.0);
  const double mu_f = std::sqrt(2.0) * Pf * sphi * (n - (n - 1.0) * std::pow(Pf / pc, 1.0 / (n - 1.0))) / (2.0 * zeta);
  return Pf * lazy::mat3<Lazy>::Identity() - 2.0 * mu_f * S;
}

}  // namespace rheodem::closure::fsm
