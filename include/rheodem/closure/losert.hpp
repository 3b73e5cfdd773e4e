// rheodem/closure/losert.hpp — Losert et al. (2000) density-dependent viscosity
// (thesis 4.35–4.36; docs/physics.md, corrections (j)):
//
//   τ = η(ν) γ̇,   η = η0 (ν_max − ν)^{−1.75}
//
// The thesis omits the viscosity scale η0 [Pa·s]; default 1 (reduced units), ν_max = 0.65. The
// model has no pressure; as a tensor it is the deviatoric σ = −2η S (τ = η γ̇ in simple shear).
// The exponent 1.75 is taken from the thesis and was not checked against the PRL.
// Eigen-using functions are templates (template <int Lazy = 0>), instantiated only where called: flow_state.hpp.
#pragma once

#include <Eigen/Core>

#include <cmath>
#include <string>

#include "rheodem/closure/flow_state.hpp"
#include "rheodem/core/error.hpp"

namespace rheodem::closure::losert {

struct params {
  double eta0 = 1.0;
  double nu_max = 0.65;
  double exponent = 1.75;
};

/// η(ν) = η0 (ν_max − ν)^{−1.75}, Eq. 4.36.
inline double viscosity(double nu, const params& p = {}) {
  rheodem::detail::require_positive("eta0", p.eta0);
  rheodem::detail::require_open("nu_max", p.nu_max, 0.0, 1.0);
  rheodem::detail::require_positive("exponent", p.exponent);
  rheodem::detail::require_finite("nu", nu);
  if (!(nu >= 0.0 && nu < p.nu_max))
    throw domain_error("nu", nu, "in [0, nu_max = " + std::to_string(p.nu_max) + ") (eta diverges at nu_max)");
  return p.eta0 * std::pow(p.nu_max - nu, -p.exponent);
}

/// σ = −2 η S, compression-positive (deviatoric only).
template <int Lazy = 0>
inline lazy::mat3<Lazy> stress(const lazy::type<flow_state, Lazy>& s, const params& p = {}) {
  closure::detail::require_finite("grad_u", s.grad_u);
  return -2.0 * viscosity(s.nu, p) * deviator(rate_of_strain(s.grad_u));
}

/// τ = η |γ̇| (4.35), with |γ̇| = √(2 S:S).
template <int Lazy = 0>
inline double shear_stress(const lazy::type<flow_state, Lazy>& s, const params& p = {}) {
  closure::detail::require_finite("grad_u", s.grad_u);
  const lazy::mat3<Lazy> S = deviator(rate_of_strain(s.grad_u));
  return viscosity(s.nu, p) * std::sqrt(2.0 * double_dot(S, S));
}

}  // namespace rheodem::closure::losert
